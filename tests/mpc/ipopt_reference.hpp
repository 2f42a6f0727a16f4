// The established solver of the cross-check: a QP handed to Ipopt (interior point, Debian
// coinor-libipopt-dev) through its C interface, with tight tolerances and no bound relaxation.
#pragma once

#include <Eigen/Core>

#include "rstep/mpc/qp_solver.hpp"

namespace rstep::mpc::test {

struct IpoptResult {
  bool solved = false;      ///< Ipopt reported Solve_Succeeded (or Solved_To_Acceptable_Level)
  bool infeasible = false;  ///< Ipopt reported Infeasible_Problem_Detected
  int status = 0;           ///< Ipopt's ApplicationReturnStatus
  Eigen::VectorXd x;
  double objective = 0;
};

IpoptResult solveWithIpopt(const QpProblem& problem);

}  // namespace rstep::mpc::test
