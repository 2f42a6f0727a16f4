// The simulation loop: standing, sensors, determinism, disturbances, falls.
#include <gtest/gtest.h>

#include <cmath>

#include "mujoco_test_support.hpp"

namespace rstep::test {
namespace {

using mujoco::NaoSimulation;
using mujoco::Push;
using mujoco::SimulationOptions;

constexpr double kG = 9.80665;

double totalFsr(const SensorFrame& f) {
  double sum = 0;
  for (const auto& foot : f.fsr_force) {
    for (const double v : foot) sum += v;
  }
  return sum;
}

/// The CoP of the FSRs in the world, each FSR at its place under the (true) sole.
Eigen::Vector2d fsrCopWorld(const NaoSimulation& sim, const SensorFrame& f) {
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  double total = 0;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const Eigen::Isometry3d sole = sim.soleWorld(side);
    for (std::size_t k = 0; k < kFsrCount; ++k) {
      const Eigen::Vector2d r =
          side == Side::kLeft ? naoV5().feet.fsr[k] : mirrored(naoV5().feet.fsr[k]);
      const double force = f.fsr_force[index(side)][k];
      moment += force * (sole * Eigen::Vector3d(r.x(), r.y(), 0)).head<2>();
      total += force;
    }
  }
  return moment / total;
}

TEST(MujocoSimulation, StandingTenSecondsWithAFixedPoseDoesNotFall) {
  NaoSimulation sim = standingSimulation();
  const Eigen::Vector3d com0 = sim.comWorld();
  EXPECT_NEAR(com0.z(), 0.26, 0.005);  // the pose's CoM height above the soles
  for (int i = 0; i < 1000; ++i) {
    sim.step(standingPose());
    ASSERT_FALSE(sim.fallen()) << "t = " << sim.time() << " body " << sim.fallBody();
  }
  EXPECT_NEAR(sim.time(), 10.0, 1e-9);
  EXPECT_LT(sim.torsoTilt(), 0.05);
  EXPECT_LT((sim.comWorld() - com0).head<2>().norm(), 0.01);
  const SensorFrame& f = sim.sensors();
  // The FSRs carry the robot's weight, and their CoP lies between the feet.
  EXPECT_NEAR(totalFsr(f), naoV5Kinematics().totalMass() * kG, 0.02 * 52);
  const Eigen::Vector2d cop = fsrCopWorld(sim, f);
  const Eigen::Vector3d left = sim.soleWorld(Side::kLeft).translation();
  const Eigen::Vector3d right = sim.soleWorld(Side::kRight).translation();
  EXPECT_LT(cop.y(), left.y());
  EXPECT_GT(cop.y(), right.y());
  EXPECT_GT(cop.x(), left.x() - naoV5().feet.outline.back);
  EXPECT_LT(cop.x(), left.x() + naoV5().feet.outline.front);
  // The FSRs' CoP is the contact CoP (inside the FSR quadrilateral).
  const auto contact_cop = sim.copWorld();
  ASSERT_TRUE(contact_cop);
  EXPECT_LT((cop - contact_cop->head<2>()).norm(), 1e-6);
  // At rest: body angles about 0, the accelerometer reads +g, the gyro about 0.
  EXPECT_LT(f.body_angle.norm(), 0.05);
  EXPECT_NEAR(f.accelerometer_torso.norm(), kG, 0.05);
  EXPECT_LT(f.gyro_torso.norm(), 0.01);
  EXPECT_NEAR(f.timestamp, 10.0, 1e-9);
}

}  // namespace
}  // namespace rstep::test
