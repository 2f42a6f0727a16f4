// The simulation loop: standing, sensors, determinism, disturbances, falls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

TEST(MujocoSimulation, HipYawPitchJointsStayCoupled) {
  NaoSimulation sim = standingSimulation();
  JointAngles command = standingPose();
  double max_difference = 0;
  for (int i = 0; i < 150; ++i) {
    // Turns both feet outwards (the one motor), up to -0.2 rad over 1 s, then holds.
    command[index(Joint::kLHipYawPitch)] = -0.2 * std::min(1.0, i / 100.0);
    command[index(Joint::kRHipYawPitch)] = 0.3;  // ignored: LHipYawPitch drives both
    sim.step(command);
    const JointAngles q = sim.jointAngles();
    max_difference = std::max(
        max_difference, std::abs(q[index(Joint::kLHipYawPitch)] - q[index(Joint::kRHipYawPitch)]));
  }
  EXPECT_LT(max_difference, 2e-3);
  EXPECT_LT(sim.jointAngles()[index(Joint::kLHipYawPitch)], -0.1);
  // One encoder: both read the same.
  EXPECT_EQ(sim.sensors().joint_angles[index(Joint::kLHipYawPitch)],
            sim.sensors().joint_angles[index(Joint::kRHipYawPitch)]);
}

TEST(MujocoSimulation, EncodersAreQuantisedToTheirResolution) {
  NaoSimulation sim = standingSimulation();
  for (int i = 0; i < 20; ++i) sim.step(standingPose());
  const double res = naoV5().encoder_resolution;
  const JointAngles exact = sim.jointAngles();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    if (joint == Joint::kLHand || joint == Joint::kRHand || joint == Joint::kRHipYawPitch) continue;
    const double q = sim.sensors().joint_angles[j];
    EXPECT_NEAR(q / res, std::round(q / res), 1e-9) << kJointNames[j];
    EXPECT_LE(std::abs(q - exact[j]), 0.5 * res + 1e-12) << kJointNames[j];
  }
}

TEST(MujocoSimulation, SensorsAreDelayedByWholeFrames) {
  SimulationOptions delayed;
  delayed.delay_frames = 3;
  NaoSimulation a = standingSimulation();
  NaoSimulation b = standingSimulation(delayed);
  std::vector<SensorFrame> frames{a.sensors()};
  JointAngles command = standingPose();
  for (int i = 1; i <= 20; ++i) {
    command[index(Joint::kHeadYaw)] = 0.02 * i;  // something that changes
    a.step(command);
    b.step(command);
    frames.push_back(a.sensors());
    // Before 3 frames exist: the reset state, timestamped as if it had stood still before 0.
    const SensorFrame& expected = frames[static_cast<std::size_t>(std::max(0, i - 3))];
    EXPECT_NEAR(b.sensors().timestamp, 0.01 * (i - 3), 1e-12) << "frame " << i;
    EXPECT_EQ(b.sensors().joint_angles, expected.joint_angles) << "frame " << i;
  }
}

/// Everything of a frame, for exact comparisons.
std::vector<double> flatten(const SensorFrame& f) {
  std::vector<double> v(f.joint_angles.begin(), f.joint_angles.end());
  v.insert(v.end(), {f.body_angle.x(), f.body_angle.y(), f.gyro_torso.x(), f.gyro_torso.y(),
                     f.gyro_torso.z(), f.accelerometer_torso.x(), f.accelerometer_torso.y(),
                     f.accelerometer_torso.z(), f.timestamp});
  for (const auto& foot : f.fsr_force) v.insert(v.end(), foot.begin(), foot.end());
  return v;
}

std::vector<std::vector<double>> noisyPushedRun(std::uint64_t seed) {
  SimulationOptions o;
  o.seed = seed;
  o.delay_frames = 2;
  o.joint_noise = 0.002;
  o.body_angle_noise = 0.005;
  o.gyro_noise = 0.01;
  o.accelerometer_noise = 0.05;
  o.fsr_noise = 0.2;
  o.pushes.push_back(Push{0.5, Eigen::Vector3d(-5, 2, 0), 0.1});
  NaoSimulation sim = standingSimulation(o);
  std::vector<std::vector<double>> log;
  for (int i = 0; i < 150; ++i) {
    sim.step(standingPose());
    log.push_back(flatten(sim.sensors()));
  }
  return log;
}

TEST(MujocoSimulation, ASeededRunWithPushAndNoiseReproducesItsSensorFramesExactly) {
  const auto first = noisyPushedRun(42);
  const auto second = noisyPushedRun(42);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) ASSERT_EQ(first[i], second[i]) << "frame " << i;
  EXPECT_NE(noisyPushedRun(43), first);  // the seed matters
}

TEST(MujocoSimulation, ResetRestartsTheRunExactly) {
  NaoSimulation sim = standingSimulation();
  std::vector<std::vector<double>> first;
  for (int i = 0; i < 30; ++i) {
    sim.step(standingPose());
    first.push_back(flatten(sim.sensors()));
  }
  sim.reset(standingPose());
  for (int i = 0; i < 30; ++i) {
    sim.step(standingPose());
    ASSERT_EQ(flatten(sim.sensors()), first[static_cast<std::size_t>(i)]) << "frame " << i;
  }
}

TEST(MujocoSimulation, ABigPushFromTheFrontIsAFallWithItsTime) {
  SimulationOptions o;
  const Push push{1.0, Eigen::Vector3d(-20, 0, 0), 0.5};
  o.pushes.push_back(push);
  NaoSimulation sim = standingSimulation(o);
  for (int i = 0; i < 300; ++i) sim.step(standingPose());  // 3 s: the push is over
  ASSERT_TRUE(sim.fallen());
  EXPECT_GT(*sim.fallTime(), 1.0);
  EXPECT_LT(*sim.fallTime(), 4.0);
  EXPECT_NE(sim.fallReason(), mujoco::FallReason::kNone);
  EXPECT_LT(sim.comWorld().x(), 0.0);  // backwards
  EXPECT_NEAR(sim.appliedImpulseWorld().x(), -10.0, 1e-9);
  EXPECT_EQ(mujoco::describe(push),
            "20 N for 0.5 s at t = 1 s towards azimuth 180.0 deg (from the front): impulse 10 N s");
}

TEST(MujocoSimulation, ASmallPushIsNoFall) {
  SimulationOptions o;
  o.pushes.push_back(Push{1.0, Eigen::Vector3d(-5, 0, 0), 0.1});
  NaoSimulation sim = standingSimulation(o);
  for (int i = 0; i < 300; ++i) sim.step(standingPose());
  EXPECT_FALSE(sim.fallen());
  EXPECT_NEAR(sim.appliedImpulseWorld().x(), -0.5, 1e-9);
}

TEST(MujocoSimulation, ThePendulumHitsTheChestOnceWithItsMomentum) {
  SimulationOptions o;
  o.model.pendulum = mujoco::PendulumOptions{};
  o.pendulum_release = mujoco::PendulumRelease{};  // 1.13 N s from the front at 1 s
  NaoSimulation sim = standingSimulation(o);
  for (int i = 0; i < 300; ++i) sim.step(standingPose());
  const mujoco::PendulumReport& r = sim.pendulum();
  EXPECT_TRUE(r.released);
  ASSERT_TRUE(r.hit_time);
  EXPECT_GT(*r.hit_time, 1.0);
  EXPECT_LT(*r.hit_time, 2.0);
  EXPECT_NEAR(r.momentum_at_hit, 1.13, 0.03);
  // Some of the bob's momentum goes into the robot (at most twice it, an elastic hit).
  EXPECT_GT(r.impulse_on_robot, 0.3);
  EXPECT_LT(r.impulse_on_robot, 2 * 1.13 + 0.1);
}

TEST(MujocoSimulation, TheBeamIsGround) {
  SimulationOptions o;
  o.model.beam = mujoco::BeamOptions{};
  o.model.beam->center_world = Eigen::Vector2d(0.3, 0.0);
  NaoSimulation sim = standingSimulation(o);
  for (int i = 0; i < 100; ++i) sim.step(standingPose());
  EXPECT_FALSE(sim.fallen());
  const auto bodies = sim.bodiesOnGround();
  EXPECT_EQ(bodies.size(), 2u);  // the feet
}

TEST(MujocoSimulation, BadOptionsAreRefusedWithTheirNameValueAndRange) {
  const auto refused = [](const SimulationOptions& o) {
    auto sim = NaoSimulation::create(naoV5(), o);
    return sim ? Error{} : sim.error();
  };
  SimulationOptions o;
  o.delay_frames = 40;
  EXPECT_EQ(refused(o).message(), "mujoco.delay_frames = 40: must be an integer in 0..32 (frames)");
  o = SimulationOptions{};
  o.model.timestep = 0.0015;
  EXPECT_EQ(refused(o).parameter, "mujoco.timestep");
  EXPECT_NE(refused(o).allowed.find("control_period"), std::string::npos);
  o = SimulationOptions{};
  o.pendulum_release = mujoco::PendulumRelease{};
  EXPECT_EQ(refused(o).parameter, "mujoco.pendulum_release");
  o.model.pendulum = mujoco::PendulumOptions{};
  o.pendulum_release->momentum = 100;
  EXPECT_EQ(refused(o).parameter, "mujoco.pendulum_release.momentum");
  o = SimulationOptions{};
  o.pushes.push_back(Push{1.0, Eigen::Vector3d(std::nan(""), 0, 0), 0.1});
  EXPECT_EQ(refused(o).parameter, "mujoco.pushes[0].force");
  o = SimulationOptions{};
  o.fsr_noise = -1;
  EXPECT_EQ(refused(o).message(), "mujoco.fsr_noise = -1: must be finite and in [0, 5] (N)");
  NaoSimulation sim = standingSimulation();
  const auto e = sim.addPush(Push{1.0, Eigen::Vector3d(1, 0, 0), 0});
  ASSERT_TRUE(e);
  EXPECT_EQ(e->parameter, "mujoco.push.duration");
}

}  // namespace
}  // namespace rstep::test
