// HerdtMpc::solve (fixed size policy, warm and cold, dense and Riccati solvers) and
// QpSolver::solve allocate nothing after creation, under a replaced global operator new.
#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "rstep/mpc/herdt_mpc.hpp"

namespace rstep::mpc {
namespace {

TEST(MpcAllocations, NoneInSolveAfterCreate) {
  for (const int variant : {0, 1, 2, 3}) {
    const bool fine = variant % 2 == 1;
    MpcParameters p;
    if (variant >= 2) p.solver = MpcSolver::kRiccati;
    if (fine) {
      p.sampling_period = 0.02;
      p.horizon = 80;
    }
    auto created = HerdtMpc::create(p);
    ASSERT_TRUE(created);
    HerdtMpc mpc = std::move(created).value();
    Eigen::Vector3d sx = Eigen::Vector3d::Zero();
    Eigen::Vector3d sy = Eigen::Vector3d::Zero();
    const double t_s = p.sampling_period;
    const long before = test::allocationCount();
    for (int k = 0; k < 60; ++k) {
      const MpcSolveInfo info = mpc.solve(k * t_s, sx, sy, {0.1, 0.0}, k % 3 != 0);
      ASSERT_EQ(info.qp.status, QpStatus::kOptimal);
      const Eigen::Vector2d jerk = mpc.jerkAt(k * t_s);
      sx = integrateJerk(sx, jerk.x(), t_s);
      sy = integrateJerk(sy, jerk.y(), t_s);
    }
    EXPECT_EQ(test::allocationCount() - before, 0)
        << (fine ? "fine " : "default ") << toString(p.solver);
  }
}

}  // namespace
}  // namespace rstep::mpc
