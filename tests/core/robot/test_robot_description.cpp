// The robot description: data/robots/nao_v5.yaml against the Nao's public figures, the mass model's
// totals, validate() and the mirroring rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "kinematics_test_support.hpp"

namespace rstep {
namespace {

using test::naoV5;

// --- The Nao V5 file against its public figures --------------------------------------------

TEST(NaoV5Description, LoadsAndValidates) {
  const auto loaded = config::loadRobotDescription(test::naoV5Path());
  ASSERT_TRUE(loaded) << loaded.error().message();
  EXPECT_EQ(validate(*loaded), std::nullopt);
  EXPECT_EQ(loaded->name, "Nao V5 (H25)");
}

TEST(NaoV5Description, ChainMatchesNaoMd) {
  const RobotDescription& d = naoV5();
  // Kinematic chain of a leg.
  EXPECT_EQ(d.legs.hip_offset, Eigen::Vector3d(0, 0.050, -0.085));
  EXPECT_EQ(d.legs.thigh_length, 0.100);
  EXPECT_EQ(d.legs.tibia_length, 0.1029);
  EXPECT_EQ(d.legs.foot_height, 0.04519);
  EXPECT_EQ(d.head.neck_offset, Eigen::Vector3d(0, 0, 0.1265));
  EXPECT_EQ(d.arms.shoulder_offset, Eigen::Vector3d(0, 0.098, 0.100));
  EXPECT_EQ(d.arms.upper_arm_length, 0.105);
  EXPECT_EQ(d.arms.elbow_offset_y, 0.015);
  EXPECT_EQ(d.arms.lower_arm_length, 0.05595);
  // Joints.
  const JointDescription& hyp = d.legs.joints[index(LegJoint::kHipYawPitch)];
  EXPECT_NEAR((hyp.axis - Eigen::Vector3d(0, 0.7071, -0.7071)).norm(), 0, 1e-4);
  EXPECT_EQ(hyp.min, -1.14529);
  EXPECT_EQ(hyp.max, 0.740718);
  EXPECT_EQ(hyp.max_torque, 3.348);
  EXPECT_EQ(hyp.max_speed, 4.16);
  const JointDescription& knee = d.legs.joints[index(LegJoint::kKneePitch)];
  EXPECT_EQ(knee.min, -0.0923279);
  EXPECT_EQ(knee.max, 2.11255);
  EXPECT_EQ(knee.max_torque, 3.023);
  EXPECT_EQ(knee.max_speed, 6.40);
  EXPECT_EQ(d.legs.joints[index(LegJoint::kAnkleRoll)].min, -0.397761);
  // Feet and sensors.
  EXPECT_EQ(d.feet.outline.front, 0.104);
  EXPECT_EQ(d.feet.outline.back, 0.054);
  EXPECT_EQ(d.feet.fsr[index(Fsr::kRearRight)], Eigen::Vector2d(-0.02965, -0.0191));
  EXPECT_EQ(d.imu.position, Eigen::Vector3d(-0.008, 0.006, 0.027));
  EXPECT_NEAR(d.imu.accelerometer_range, 2 * 9.80665, 1e-9);
  EXPECT_NEAR(d.imu.gyroscope_range, 500 * std::numbers::pi / 180, 1e-12);
  EXPECT_NEAR(d.encoder_resolution, 0.1 * std::numbers::pi / 180, 1e-15);
  EXPECT_EQ(d.control_period, 0.01);
}

TEST(NaoV5Description, TotalMassIsNaoMdsWithinTheTablesRounding) {
  // The Nao's total mass, 5.3054 kg; its 25 links (5 decimals each) sum to 5.30535 kg.
  EXPECT_NEAR(totalMass(naoV5()), 5.3054, 1e-4);
  EXPECT_NEAR(totalMass(naoV5()), 5.30535, 1e-9);
}

TEST(NaoV5Description, CentreOfMassStraightLegsArmsForward) {
  // Straight legs, arms forward (every angle 0): the Nao's CoM is about 0.2975 m above the
  // sole and 0.021 m ahead of the torso origin. The model gives 0.29754 m and 0.02118 m.
  const NaoKinematics& k = test::naoV5Kinematics();
  const JointAngles zero{};
  const Eigen::Vector3d com = k.comInTorso(zero);
  const Eigen::Vector3d sole =
      k.soleInTorso(Side::kLeft, legAngles(zero, Side::kLeft)).translation();
  EXPECT_NEAR(com.z() - sole.z(), 0.2975, 5e-4);
  EXPECT_NEAR(com.x(), 0.021, 5e-4);
  EXPECT_NEAR(com.y(), 0, 1e-15);  // symmetric model, symmetric pose
}

// --- validate() on descriptions built in code ----------------------------------------------

TEST(ValidateRobotDescription, NamesTheField) {
  {
    RobotDescription d = naoV5();
    d.legs.joints[index(LegJoint::kHipRoll)].axis = {1, 1, 0};
    const auto e = validate(d);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->parameter, "legs.joints.HipRoll.axis");
  }
  {
    RobotDescription d = naoV5();
    d.legs.thigh_length = 0;
    const auto e = validate(d);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->message(), "legs.thigh_length = 0: must be finite and > 0 (m)");
  }
  {
    RobotDescription d = naoV5();
    d.legs.hip_offset.y() = -0.05;
    const auto e = validate(d);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->parameter, "legs.hip_offset");
  }
  {
    RobotDescription d = naoV5();
    d.feet.fsr[index(Fsr::kFrontLeft)] = {0.2, 0};
    const auto e = validate(d);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->parameter, "feet.fsr.front_left");
  }
  {
    RobotDescription d = naoV5();
    d.legs.joints[index(LegJoint::kKneePitch)].max_speed.reset();
    const auto e = validate(d);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->parameter, "legs.joints.KneePitch.max_speed");
  }
  {
    RobotDescription d = naoV5();
    d.arms.links[index(ArmJoint::kElbowRoll)].com.x() = std::nan("");
    const auto e = validate(d);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->parameter, "arms.links.forearm.com");
  }
  {
    RobotDescription d = naoV5();
    d.head.joints[index(HeadJoint::kHeadPitch)].max = 4;
    const auto e = validate(d);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->parameter, "head.joints.HeadPitch.max");
  }
}

TEST(NaoKinematicsCreate, RefusesAnotherLegLayout) {
  RobotDescription d = naoV5();
  d.legs.joints[index(LegJoint::kHipRoll)].axis = {0, 1, 0};
  const auto k = NaoKinematics::create(d);
  ASSERT_FALSE(k);
  EXPECT_EQ(k.error().parameter, "legs.joints.HipRoll.axis");

  d = naoV5();
  d.legs.joints[index(LegJoint::kHipYawPitch)].axis = {0, 1, 0};  // no yaw component
  const auto k2 = NaoKinematics::create(d);
  ASSERT_FALSE(k2);
  EXPECT_EQ(k2.error().parameter, "legs.joints.HipYawPitch.axis");

  d = naoV5();
  d.torso.mass = -1;
  const auto k3 = NaoKinematics::create(d);
  ASSERT_FALSE(k3);
  EXPECT_EQ(k3.error().parameter, "torso.mass");
}

// --- Mirroring ------------------------------------------------------------------------------

TEST(Mirroring, RightJointsFollowNaoMd) {
  const NaoKinematics& k = test::naoV5Kinematics();
  // The Nao's right HipYawPitch axis (0, 0.7071, 0.7071), same range (one motor).
  const JointDescription& hyp = k.legJoint(Side::kRight, LegJoint::kHipYawPitch);
  EXPECT_NEAR((hyp.axis - Eigen::Vector3d(0, 0.7071, 0.7071)).norm(), 0, 1e-4);
  EXPECT_EQ(hyp.min, -1.14529);
  EXPECT_EQ(hyp.max, 0.740718);
  // The Nao's right roll limits are mirrored, same axis.
  const JointDescription& roll = k.legJoint(Side::kRight, LegJoint::kHipRoll);
  EXPECT_EQ(roll.axis, Eigen::Vector3d::UnitX());
  EXPECT_EQ(roll.min, -0.79046);
  EXPECT_EQ(roll.max, 0.379435);
  const JointDescription& ankle_roll = k.legJoint(Side::kRight, LegJoint::kAnkleRoll);
  EXPECT_EQ(ankle_roll.min, -0.768992);
  EXPECT_EQ(ankle_roll.max, 0.397761);
  // Pitch: unchanged.
  const JointDescription& knee = k.legJoint(Side::kRight, LegJoint::kKneePitch);
  EXPECT_EQ(knee.axis, Eigen::Vector3d::UnitY());
  EXPECT_EQ(knee.min, -0.0923279);
  EXPECT_EQ(k.hipInTorso(Side::kRight), Eigen::Vector3d(0, -0.050, -0.085));
}

TEST(Mirroring, ArmRangesFollowTheNaoConvention) {
  // Yaw/roll about z: the right ShoulderRoll and ElbowRoll ranges change sign.
  const JointDescription left = naoV5().arms.joints[index(ArmJoint::kElbowRoll)];
  const JointDescription right = mirrored(left);
  EXPECT_EQ(right.axis, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(right.min, -left.max);
  EXPECT_EQ(right.max, -left.min);
  EXPECT_EQ(mirrored(naoV5().arms.links[0]).com.y(), -naoV5().arms.links[0].com.y());
}

}  // namespace
}  // namespace rstep
