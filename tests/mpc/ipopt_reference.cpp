#include "ipopt_reference.hpp"

#include <IpStdCInterface.h>

#include <vector>

namespace rstep::mpc::test {
namespace {

struct Data {
  const QpProblem* p;
};

Bool evalF(Index n, Number* x, Bool /*new_x*/, Number* f, UserDataPtr user) {
  const QpProblem& p = *static_cast<Data*>(user)->p;
  const Eigen::Map<const Eigen::VectorXd> v(x, n);
  *f = 0.5 * v.dot(p.hessian() * v) + p.gradient().dot(v);
  return 1;
}

Bool evalGradF(Index n, Number* x, Bool /*new_x*/, Number* grad, UserDataPtr user) {
  const QpProblem& p = *static_cast<Data*>(user)->p;
  const Eigen::Map<const Eigen::VectorXd> v(x, n);
  Eigen::Map<Eigen::VectorXd>(grad, n) = p.hessian() * v + p.gradient();
  return 1;
}

// g = (Ae x; Ai x), bounds be <= Ae x <= be, -inf <= Ai x <= bi.
Bool evalG(Index n, Number* x, Bool /*new_x*/, Index m, Number* g, UserDataPtr user) {
  const QpProblem& p = *static_cast<Data*>(user)->p;
  const Eigen::Map<const Eigen::VectorXd> v(x, n);
  Eigen::Map<Eigen::VectorXd> out(g, m);
  out.head(p.equalities()) = p.eqMatrix() * v;
  out.tail(p.inequalities()) = p.ineqMatrix() * v;
  return 1;
}

Bool evalJacG(Index n, Number* /*x*/, Bool /*new_x*/, Index m, Index /*nele*/, Index* irow,
              Index* jcol, Number* values, UserDataPtr user) {
  const QpProblem& p = *static_cast<Data*>(user)->p;
  int k = 0;
  for (Index i = 0; i < m; ++i) {
    for (Index j = 0; j < n; ++j, ++k) {
      if (values == nullptr) {
        irow[k] = i;
        jcol[k] = j;
      } else {
        values[k] = i < p.equalities() ? p.eqMatrix()(i, j) : p.ineqMatrix()(i - p.equalities(), j);
      }
    }
  }
  return 1;
}

Bool evalH(Index n, Number* /*x*/, Bool /*new_x*/, Number obj_factor, Index /*m*/,
           Number* /*lambda*/, Bool /*new_lambda*/, Index /*nele*/, Index* irow, Index* jcol,
           Number* values, UserDataPtr user) {
  const QpProblem& p = *static_cast<Data*>(user)->p;
  int k = 0;
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j <= i; ++j, ++k) {
      if (values == nullptr) {
        irow[k] = i;
        jcol[k] = j;
      } else {
        values[k] = obj_factor * p.hessian()(i, j);
      }
    }
  }
  return 1;
}

}  // namespace

IpoptResult solveWithIpopt(const QpProblem& p) {
  const int n = p.variables();
  const int me = p.equalities();
  const int m = me + p.inequalities();
  std::vector<Number> xl(n, -2e19), xu(n, 2e19), gl(m), gu(m);
  for (int i = 0; i < me; ++i) gl[i] = gu[i] = p.eqVector()(i);
  for (int i = me; i < m; ++i) {
    gl[i] = -2e19;
    gu[i] = p.ineqVector()(i - me);
  }
  IpoptProblem problem =
      CreateIpoptProblem(n, xl.data(), xu.data(), m, gl.data(), gu.data(), n * m, n * (n + 1) / 2,
                         0, evalF, evalG, evalGradF, evalJacG, evalH);
  AddIpoptIntOption(problem, const_cast<char*>("print_level"), 0);
  AddIpoptStrOption(problem, const_cast<char*>("sb"), const_cast<char*>("yes"));
  AddIpoptNumOption(problem, const_cast<char*>("tol"), 1e-12);
  AddIpoptNumOption(problem, const_cast<char*>("constr_viol_tol"), 1e-11);
  AddIpoptNumOption(problem, const_cast<char*>("bound_relax_factor"), 0.0);
  AddIpoptIntOption(problem, const_cast<char*>("max_iter"), 500);
  AddIpoptStrOption(problem, const_cast<char*>("mehrotra_algorithm"), const_cast<char*>("yes"));
  AddIpoptStrOption(problem, const_cast<char*>("hessian_constant"), const_cast<char*>("yes"));
  AddIpoptStrOption(problem, const_cast<char*>("jac_c_constant"), const_cast<char*>("yes"));
  AddIpoptStrOption(problem, const_cast<char*>("jac_d_constant"), const_cast<char*>("yes"));
  IpoptResult result;
  result.x = Eigen::VectorXd::Zero(n);
  std::vector<Number> g(m), mult(m, 0.0), mxl(n, 0.0), mxu(n, 0.0);
  Data data{&p};
  const ApplicationReturnStatus status =
      IpoptSolve(problem, result.x.data(), g.data(), &result.objective, mult.data(), mxl.data(),
                 mxu.data(), &data);
  FreeIpoptProblem(problem);
  result.status = static_cast<int>(status);
  result.solved = status == Solve_Succeeded || status == Solved_To_Acceptable_Level;
  result.infeasible = status == Infeasible_Problem_Detected;
  return result;
}

}  // namespace rstep::mpc::test
