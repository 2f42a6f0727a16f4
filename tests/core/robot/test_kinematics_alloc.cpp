// The kinematics allocate nothing after NaoKinematics::create: forward kinematics, the CoM and
// every inverse kinematics path (reachable, clamped, out of reach, invalid) run under a
// replaced global operator new that counts allocations.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <random>

#include "counting_new.hpp"
#include "kinematics_test_support.hpp"

namespace rstep {
namespace {

TEST(KinematicsAllocations, NoneAfterCreate) {
  const NaoKinematics& k = test::naoV5Kinematics();
  // Targets prepared before counting: reachable, clamped, out of reach, not finite.
  std::mt19937 rng(41);
  const test::PoseBox box;
  std::vector<Eigen::Isometry3d> targets;
  for (int n = 0; n < 200; ++n)
    targets.push_back(box.sample(n % 2 ? Side::kRight : Side::kLeft, rng));
  targets.push_back(test::pose(Eigen::Vector3d(0, 0.05, -0.6), Eigen::Matrix3d::Identity()));
  targets.push_back(test::pose(Eigen::Vector3d(0, 0.05, -0.13), Eigen::Matrix3d::Identity()));
  targets.push_back(
      test::pose(Eigen::Vector3d(0, 0.05, -0.29), test::yawPitchRoll(-1.2, 0.3, 0.5)));
  targets.push_back(test::pose(Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Matrix3d::Identity()));
  JointAngles q{};
  double sink = 0;

  const long before = test::allocationCount();
  for (std::size_t i = 0; i + 1 < targets.size(); ++i) {
    const Side side = i % 2 ? Side::kRight : Side::kLeft;
    const LegIkResult one = k.solveLeg(side, targets[i]);
    const LegIkResult fixed = k.solveLegWithHipYawPitch(side, targets[i], 0.3);
    const LegsIkResult both = k.solveLegs(side, targets[i], targets[i + 1]);
    both.writeTo(q);
    sink += one.position_error + fixed.orientation_error;
    sink += k.soleInTorso(side, one.angles).translation().x();
    sink += k.ankleInTorso(side, fixed.angles).translation().y();
    sink += k.comInTorso(q).z();
  }
  const long after = test::allocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(KinematicsAllocations, TheCounterCounts) {
  const long before = test::allocationCount();
  int* volatile p = new int(3);  // volatile: the allocation cannot be elided
  delete p;
  EXPECT_EQ(test::allocationCount() - before, 1);
}

}  // namespace
}  // namespace rstep
