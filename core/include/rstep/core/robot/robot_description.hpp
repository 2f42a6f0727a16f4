// The robot as plain data: kinematic chain, joints, mass model, feet and sensors.
//
// The figures of a robot live in a configuration file (data/robots/nao_v5.yaml, read by
// rstep::config::loadRobotDescription; docs/robot.md documents every field). The core holds no
// robot's figures: it only defines the layout, the mirroring rule and the check.
//
// Frames (all right-handed, x forward, y left, z up in the zero pose):
// - torso frame: the torso link's origin; everything below is in it
//   unless a name says otherwise.
// - link frames: each joint's frame sits at the joint's point; in the zero pose (all angles 0)
//   every link frame is the torso frame translated (the Nao's joint frames are pure
//   translations there). A link's CoM is given in its own link frame.
// - sole frame: below the AnkleRoll point by foot_height, oriented like the foot link.
//
// Left and right: every figure is given for the left side. The right side is the mirror image
// in the torso's x-z plane (y -> -y), see mirrored() below.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "rstep/core/common/expected.hpp"

namespace rstep {

/// A revolute joint (left side).
struct JointDescription {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit axis in the parent link frame
  double min = 0;                                   ///< lower limit [rad]
  double max = 0;                                   ///< upper limit [rad]
  std::optional<double> max_torque;                 ///< [N m]; required for the leg joints
  std::optional<double> max_speed;                  ///< [rad/s]; required for the leg joints
  /// The motor's stall torque through the gearbox [N m], optional (the simulator's real_nao
  /// profile needs it for the leg joints).
  std::optional<double> stall_torque;
};

/// Mass and centre of mass of one link (left side), the CoM in the link's own frame.
struct LinkMass {
  double mass = 0;                                ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< [m], link frame
};

/// Leg joints in chain order (torso to foot). Index of LegDescription::joints and of the angles
/// of one leg everywhere in rstep.
enum class LegJoint : std::size_t {
  kHipYawPitch,
  kHipRoll,
  kHipPitch,
  kKneePitch,
  kAnklePitch,
  kAnkleRoll,
};
inline constexpr std::size_t kLegJointCount = 6;
inline constexpr std::array<std::string_view, kLegJointCount> kLegJointNames{
    "HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"};
/// Leg links: link i moves with leg joint i (pelvis after HipYawPitch, ..., foot after
/// AnkleRoll).
inline constexpr std::array<std::string_view, kLegJointCount> kLegLinkNames{
    "pelvis", "hip", "thigh", "tibia", "ankle", "foot"};

/// Arm joints in chain order; link i moves with arm joint i.
enum class ArmJoint : std::size_t {
  kShoulderPitch,
  kShoulderRoll,
  kElbowYaw,
  kElbowRoll,
  kWristYaw,
};
inline constexpr std::size_t kArmJointCount = 5;
inline constexpr std::array<std::string_view, kArmJointCount> kArmJointNames{
    "ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll", "WristYaw"};
inline constexpr std::array<std::string_view, kArmJointCount> kArmLinkNames{
    "shoulder", "biceps", "elbow", "forearm", "hand"};

/// Head joints in chain order; link i moves with head joint i.
enum class HeadJoint : std::size_t { kHeadYaw, kHeadPitch };
inline constexpr std::size_t kHeadJointCount = 2;
inline constexpr std::array<std::string_view, kHeadJointCount> kHeadJointNames{"HeadYaw",
                                                                               "HeadPitch"};
inline constexpr std::array<std::string_view, kHeadJointCount> kHeadLinkNames{"neck", "head"};

/// The left leg. Chain: torso -(hip_offset)- HipYawPitch = HipRoll = HipPitch -(0, 0,
/// -thigh_length)- KneePitch -(0, 0, -tibia_length)- AnklePitch = AnkleRoll -(0, 0,
/// -foot_height)- sole.
struct LegDescription {
  Eigen::Vector3d hip_offset = Eigen::Vector3d::Zero();   ///< torso -> HipYawPitch [m], torso frame
  double thigh_length = 0;                                ///< HipPitch -> KneePitch [m]
  double tibia_length = 0;                                ///< KneePitch -> AnklePitch [m]
  double foot_height = 0;                                 ///< AnkleRoll -> sole [m]
  std::array<JointDescription, kLegJointCount> joints{};  ///< by LegJoint
  std::array<LinkMass, kLegJointCount> links{};           ///< by LegJoint (kLegLinkNames)
};

/// The left arm. Chain: torso -(shoulder_offset)- ShoulderPitch = ShoulderRoll -(upper_arm_length,
/// elbow_offset_y, 0)- ElbowYaw = ElbowRoll -(lower_arm_length, 0, 0)- WristYaw -(hand_offset)-
/// hand point.
struct ArmDescription {
  Eigen::Vector3d shoulder_offset = Eigen::Vector3d::Zero();  ///< torso -> ShoulderPitch [m]
  double upper_arm_length = 0;                                ///< ShoulderRoll -> ElbowYaw, x [m]
  double elbow_offset_y = 0;                                  ///< ShoulderRoll -> ElbowYaw, y [m]
  double lower_arm_length = 0;                                ///< ElbowRoll -> WristYaw, x [m]
  Eigen::Vector3d hand_offset = Eigen::Vector3d::Zero();      ///< WristYaw -> hand point [m]
  std::array<JointDescription, kArmJointCount> joints{};      ///< by ArmJoint
  std::array<LinkMass, kArmJointCount> links{};               ///< by ArmJoint (kArmLinkNames)
};

/// Chain: torso -(neck_offset)- HeadYaw = HeadPitch.
struct HeadDescription {
  Eigen::Vector3d neck_offset = Eigen::Vector3d::Zero();   ///< torso -> HeadYaw [m]
  std::array<JointDescription, kHeadJointCount> joints{};  ///< by HeadJoint
  std::array<LinkMass, kHeadJointCount> links{};           ///< by HeadJoint (kHeadLinkNames)
};

/// Sole outline of the left foot, distances from the sole frame's origin (below the ankle).
struct FootOutline {
  double front = 0;  ///< to the toe, +x [m]
  double back = 0;   ///< to the heel, -x [m]
  double inner = 0;  ///< to the inner edge (towards the other foot: -y for the left foot) [m]
  double outer = 0;  ///< to the outer edge (+y for the left foot) [m]
};

/// Force-sensitive resistors of the left foot, (x, y) in the sole frame [m].
enum class Fsr : std::size_t { kFrontLeft, kFrontRight, kRearLeft, kRearRight };
inline constexpr std::size_t kFsrCount = 4;
inline constexpr std::array<std::string_view, kFsrCount> kFsrNames{"front_left", "front_right",
                                                                   "rear_left", "rear_right"};

/// Array index of an enumerator (the enums above number their arrays).
constexpr std::size_t index(LegJoint joint) { return static_cast<std::size_t>(joint); }
constexpr std::size_t index(ArmJoint joint) { return static_cast<std::size_t>(joint); }
constexpr std::size_t index(HeadJoint joint) { return static_cast<std::size_t>(joint); }
constexpr std::size_t index(Fsr fsr) { return static_cast<std::size_t>(fsr); }

struct FootDescription {
  FootOutline outline;
  std::array<Eigen::Vector2d, kFsrCount> fsr{};  ///< by Fsr, left sole frame [m]
};

struct ImuDescription {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m], torso frame
  double accelerometer_range = 0;                      ///< [m/s^2]
  double gyroscope_range = 0;                          ///< [rad/s]
};

/// Everything rstep knows of a robot's body. Plain data: build it in code or load it with
/// rstep::config::loadRobotDescription; check it with validate().
struct RobotDescription {
  std::string name;
  double control_period = 0;      ///< sensing and command period [s]
  double encoder_resolution = 0;  ///< joint angle resolution [rad]
  LinkMass torso;                 ///< CoM in the torso frame
  LegDescription legs;            ///< the left leg (the right one is its mirror image)
  ArmDescription arms;            ///< the left arm (the right one is its mirror image)
  HeadDescription head;
  FootDescription feet;  ///< the left foot (the right one is its mirror image)
  ImuDescription imu;
};

/// Refuses a description that no kinematics can use: the first problem found, naming the field
/// as in docs/robot.md (e.g. "legs.thigh_length"), its value and the allowed range.
/// Checks: every value finite; masses, lengths, ranges and periods > 0; unit joint axes;
/// min < max within [-pi, pi]; motor figures present and > 0 for the leg joints; the left side
/// at y > 0 (hip and shoulder); the FSRs inside the foot outline.
std::optional<Error> validate(const RobotDescription& description);

/// The total mass of the model (torso, head, both arms, both legs) [kg].
double totalMass(const RobotDescription& description);

// --- Mirroring (left -> right) -------------------------------------------------------------

/// A point or offset of the left side, mirrored to the right: (x, -y, z).
inline Eigen::Vector3d mirrored(const Eigen::Vector3d& left) {
  return {left.x(), -left.y(), left.z()};
}
inline Eigen::Vector2d mirrored(const Eigen::Vector2d& left) { return {left.x(), -left.y()}; }

/// Whether the right joint measures its angle with the opposite sign of its mirror image.
/// Joints whose axis lies (mostly) in the x-z plane (roll about x, yaw about z) do: the Nao keeps
/// the same axis on both sides, so the right angle and range change sign (the Nao's right roll
/// limits are mirrored). Pitch joints and HipYawPitch (axis with |y| >= 1/2) keep the angle.
inline bool negatedOnRight(const JointDescription& left) { return std::abs(left.axis.y()) < 0.5; }

/// The right joint of a left joint description. The geometry is the mirror image; the angle
/// convention follows negatedOnRight():
/// - negated: axis (ax, -ay, az) (= the left axis for a pure roll or yaw), range [-max, -min];
/// - kept:    axis (-ax, ay, -az) (the mirrored pseudo-vector; HipYawPitch (0, a, -a) becomes
///            (0, a, a), the Nao's right axis), range unchanged.
inline JointDescription mirrored(const JointDescription& left) {
  JointDescription right = left;
  if (negatedOnRight(left)) {
    right.axis = {left.axis.x(), -left.axis.y(), left.axis.z()};
    right.min = -left.max;
    right.max = -left.min;
  } else {
    right.axis = {-left.axis.x(), left.axis.y(), -left.axis.z()};
  }
  return right;
}

/// The right link of a left link: same mass, CoM mirrored.
inline LinkMass mirrored(const LinkMass& left) { return {left.mass, mirrored(left.com)}; }

}  // namespace rstep
