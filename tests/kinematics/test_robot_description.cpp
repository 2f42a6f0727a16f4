// The robot description: data/robots/nao_v5.yaml against the Nao's public figures, the mass model's
// totals, the loader's errors for bad files, validate() and the mirroring rule.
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

// --- Loader errors -------------------------------------------------------------------------

/// The Nao V5 text with the first occurrence of `from` replaced by `to` (which must exist).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = test::naoV5Text();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// 1-based line of the first occurrence of `text` in the Nao V5 file.
int lineOf(const std::string& text) {
  const std::string file = test::naoV5Text();
  const std::size_t at = file.find(text);
  EXPECT_NE(at, std::string::npos) << text;
  return 1 + static_cast<int>(std::count(file.begin(), file.begin() + static_cast<long>(at), '\n'));
}

Error errorOf(const std::string& yaml) {
  const auto loaded = config::parseRobotDescription(yaml, "bad.yaml");
  EXPECT_FALSE(loaded);
  return loaded ? Error{} : loaded.error();
}

TEST(RobotLoader, MissingFile) {
  const auto loaded = config::loadRobotDescription("/nonexistent/robot.yaml");
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error().parameter, "file");
  EXPECT_EQ(loaded.error().value, "/nonexistent/robot.yaml");
  EXPECT_NE(loaded.error().allowed.find("No such file"), std::string::npos)
      << loaded.error().message();
}

TEST(RobotLoader, SyntaxErrorGivesTheLine) {
  const std::string line = "  tibia_length: 0.1029";
  const Error e = errorOf(edited(line, line + ": 2"));  // "a: b: c" is illegal
  EXPECT_EQ(e.parameter, "file");
  EXPECT_EQ(e.value.rfind("bad.yaml line " + std::to_string(lineOf(line)) + ", column ", 0), 0U)
      << e.message();
  EXPECT_NE(e.allowed.find("must be valid YAML"), std::string::npos) << e.message();
}

TEST(RobotLoader, MissingKeyIsNamed) {
  const Error e = errorOf(edited("  thigh_length: 0.100", "  thigh_lengt: 0.100"));
  EXPECT_EQ(e.parameter, "legs.thigh_length") << e.message();
  EXPECT_EQ(e.value, "(missing)");
  EXPECT_NE(e.allowed.find("a number (m)"), std::string::npos) << e.message();
}

TEST(RobotLoader, MissingJointIsNamed) {
  const Error e = errorOf(edited("    KneePitch:", "    Knee:"));
  EXPECT_EQ(e.parameter, "legs.joints.KneePitch") << e.message();
  EXPECT_EQ(e.value, "(missing)");
}

TEST(RobotLoader, WrongTypeIsNamedWithItsLine) {
  const Error e = errorOf(edited("  tibia_length: 0.1029", "  tibia_length: long"));
  EXPECT_EQ(e.parameter, "legs.tibia_length") << e.message();
  EXPECT_EQ(e.value, "'long' (bad.yaml line " + std::to_string(lineOf("  tibia_length")) + ")");
  EXPECT_NE(e.allowed.find("must be a number"), std::string::npos) << e.message();
}

TEST(RobotLoader, WrongVectorLengthIsNamed) {
  const Error e = errorOf(edited("com: [-0.00413, 0, 0.04342]", "com: [-0.00413, 0]"));
  EXPECT_EQ(e.parameter, "torso.com") << e.message();
  EXPECT_NE(e.allowed.find("a list of 3 numbers"), std::string::npos) << e.message();
}

TEST(RobotLoader, MapWhereANumberBelongs) {
  const Error e = errorOf(edited("  foot_height: 0.04519", "  foot_height: {value: 0.04519}"));
  EXPECT_EQ(e.parameter, "legs.foot_height") << e.message();
  EXPECT_NE(e.value.find("a map"), std::string::npos) << e.message();
}

TEST(RobotLoader, NegativeMassIsRefusedByName) {
  const Error e = errorOf(edited("thigh:  {mass: 0.38968", "thigh:  {mass: -0.38968"));
  EXPECT_EQ(e.parameter, "legs.links.thigh.mass") << e.message();
  EXPECT_EQ(e.value.rfind("-0.38968 (bad.yaml line ", 0), 0U) << e.message();
  EXPECT_NE(e.allowed.find("> 0 (kg)"), std::string::npos) << e.message();
}

TEST(RobotLoader, MinAboveMaxIsRefusedByName) {
  const Error e = errorOf(edited("min: -0.379435", "min: 0.9"));
  EXPECT_EQ(e.parameter, "legs.joints.HipRoll.min") << e.message();
  EXPECT_EQ(e.value.rfind("0.9 ", 0), 0U) << e.message();
  EXPECT_NE(e.allowed.find("< max = 0.79046"), std::string::npos) << e.message();
}

TEST(RobotLoader, UnknownKeyIsRefused) {
  const Error e = errorOf(edited("  thigh_length: 0.100", "  thigh_length: 0.100\n  shin: 0.1"));
  EXPECT_EQ(e.parameter, "legs.shin") << e.message();
  EXPECT_NE(e.allowed.find("unknown key"), std::string::npos) << e.message();
  EXPECT_NE(e.allowed.find("thigh_length"), std::string::npos) << e.message();
}

TEST(RobotLoader, LegMotorFiguresAreRequired) {
  const Error e = errorOf(edited(", max_torque: 3.023, max_speed: 6.40, stall_torque: 7.78}", "}"));
  EXPECT_EQ(e.parameter, "legs.joints.HipPitch.max_torque") << e.message();
  EXPECT_EQ(e.value.rfind("(missing)", 0), 0U) << e.message();
}

TEST(RobotLoader, StallTorqueIsOptionalButPositive) {
  auto without = config::parseRobotDescription(edited(", stall_torque: 7.78}", "}"), "ok.yaml");
  ASSERT_TRUE(without) << without.error().message();
  EXPECT_FALSE(without->legs.joints[index(LegJoint::kHipPitch)].stall_torque);
  EXPECT_EQ(*without->legs.joints[index(LegJoint::kKneePitch)].stall_torque, 7.78);
  const Error e = errorOf(edited("stall_torque: 7.78}", "stall_torque: -1}"));
  EXPECT_EQ(e.parameter, "legs.joints.HipPitch.stall_torque") << e.message();
}

TEST(RobotLoader, NotAMap) {
  const Error e = errorOf("- 1\n- 2\n");
  EXPECT_EQ(e.parameter, "file") << e.message();
  EXPECT_NE(e.allowed.find("must be a map"), std::string::npos) << e.message();
}

TEST(RobotLoader, NonFiniteNumberIsRefusedByValidate) {
  const Error e = errorOf(edited("  thigh_length: 0.100", "  thigh_length: nan"));
  EXPECT_EQ(e.parameter, "legs.thigh_length") << e.message();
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
