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
//
// Every field is declared once, in the visit() functions below (parameter_declaration.hpp): its
// key as the file spells it, unit, allowed values and meaning. The loader, the writer, the
// per-field checks of validate() and the tables of docs/robot.md derive from them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/parameter_declaration.hpp"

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

  friend bool operator==(const JointDescription&, const JointDescription&) = default;
};

/// Mass and centre of mass of one link (left side), the CoM in the link's own frame.
struct LinkMass {
  double mass = 0;                                ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< [m], link frame

  friend bool operator==(const LinkMass&, const LinkMass&) = default;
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

  friend bool operator==(const LegDescription&, const LegDescription&) = default;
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

  friend bool operator==(const ArmDescription&, const ArmDescription&) = default;
};

/// Chain: torso -(neck_offset)- HeadYaw = HeadPitch.
struct HeadDescription {
  Eigen::Vector3d neck_offset = Eigen::Vector3d::Zero();   ///< torso -> HeadYaw [m]
  std::array<JointDescription, kHeadJointCount> joints{};  ///< by HeadJoint
  std::array<LinkMass, kHeadJointCount> links{};           ///< by HeadJoint (kHeadLinkNames)

  friend bool operator==(const HeadDescription&, const HeadDescription&) = default;
};

/// Sole outline of the left foot, distances from the sole frame's origin (below the ankle).
struct FootOutline {
  double front = 0;  ///< to the toe, +x [m]
  double back = 0;   ///< to the heel, -x [m]
  double inner = 0;  ///< to the inner edge (towards the other foot: -y for the left foot) [m]
  double outer = 0;  ///< to the outer edge (+y for the left foot) [m]

  friend bool operator==(const FootOutline&, const FootOutline&) = default;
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

  friend bool operator==(const FootDescription&, const FootDescription&) = default;
};

struct ImuDescription {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m], torso frame
  double accelerometer_range = 0;                      ///< [m/s^2]
  double gyroscope_range = 0;                          ///< [rad/s]

  friend bool operator==(const ImuDescription&, const ImuDescription&) = default;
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

  friend bool operator==(const RobotDescription&, const RobotDescription&) = default;
};

// --- The declaration of every field (parameter_declaration.hpp) ---------------------------

template <class V>
void visit(JointDescription& j, V& v) {
  constexpr double kPi = std::numbers::pi;
  v.point({"axis", "", Range::finite("unit length"), "axis in the parent link frame"},
          numbersOf(j.axis));
  v.number({"min", "rad", Range::closed(-kPi, kPi, "-pi to pi; < max"), "lower limit"}, j.min);
  v.number({"max", "rad", Range::closed(-kPi, kPi, "-pi to pi"), "upper limit"}, j.max);
  v.optionalNumber(
      {"max_torque", "N m", Range::positive(), "torque limit (required on a leg joint)"},
      j.max_torque);
  v.optionalNumber(
      {"max_speed", "rad/s", Range::positive(), "speed limit (required on a leg joint)"},
      j.max_speed);
  v.optionalNumber({"stall_torque", "N m", Range::positive(),
                    "the motor's stall torque through the gearbox (the real_nao profile's servos)"},
                   j.stall_torque);
}

template <class V>
void visit(LinkMass& link, V& v) {
  v.number({"mass", "kg", Range::positive(), "mass of the link"}, link.mass);
  v.point({"com", "m", Range::finite(), "centre of mass in the link's own frame"},
          numbersOf(link.com));
}

/// The joints and links of one chain: a map of joints by joint name, one of links by link name.
template <class V, std::size_t N>
void visitChain(std::array<JointDescription, N>& joints, std::array<LinkMass, N>& links,
                const std::array<std::string_view, N>& joint_names,
                const std::array<std::string_view, N>& link_names, std::string_view joints_meaning,
                V& v) {
  visitEach(v, "joints", joints_meaning, joint_names, "<Joint>",
            [&](std::size_t i) { visit(joints[i], v); });
  visitEach(v, "links", "link i moves with joint i; CoM in the link's frame", link_names, "<link>",
            [&](std::size_t i) { visit(links[i], v); });
}

template <class V>
void visit(LegDescription& leg, V& v) {
  v.point(
      {"hip_offset", "m", Range::finite("y > 0"), "torso origin -> HipYawPitch point, torso frame"},
      numbersOf(leg.hip_offset));
  v.number({"thigh_length", "m", Range::positive(), "HipPitch -> KneePitch, along -z"},
           leg.thigh_length);
  v.number({"tibia_length", "m", Range::positive(), "KneePitch -> AnklePitch, along -z"},
           leg.tibia_length);
  v.number({"foot_height", "m", Range::positive(), "AnkleRoll -> sole, along -z"}, leg.foot_height);
  visitChain(leg.joints, leg.links, kLegJointNames, kLegLinkNames,
             "the leg joints, torso to foot (motor figures required)", v);
}

template <class V>
void visit(ArmDescription& arm, V& v) {
  v.point({"shoulder_offset", "m", Range::finite("y > 0"),
           "torso origin -> ShoulderPitch point, torso frame"},
          numbersOf(arm.shoulder_offset));
  v.number({"upper_arm_length", "m", Range::positive(), "ShoulderRoll -> ElbowYaw, along x"},
           arm.upper_arm_length);
  v.number({"elbow_offset_y", "m", Range::finite(), "ShoulderRoll -> ElbowYaw, along y"},
           arm.elbow_offset_y);
  v.number({"lower_arm_length", "m", Range::positive(), "ElbowRoll -> WristYaw, along x"},
           arm.lower_arm_length);
  v.point({"hand_offset", "m", Range::finite(), "WristYaw -> hand point"},
          numbersOf(arm.hand_offset));
  visitChain(arm.joints, arm.links, kArmJointNames, kArmLinkNames,
             "the arm joints, shoulder to wrist (motor figures optional)", v);
}

template <class V>
void visit(HeadDescription& head, V& v) {
  v.point({"neck_offset", "m", Range::finite(), "torso origin -> HeadYaw point, torso frame"},
          numbersOf(head.neck_offset));
  visitChain(head.joints, head.links, kHeadJointNames, kHeadLinkNames,
             "the head joints (motor figures optional)", v);
}

template <class V>
void visit(FootDescription& foot, V& v) {
  FootOutline& o = foot.outline;
  v.section("outline", "the sole's outline around the sole frame's origin", [&] {
    v.number({"front", "m", Range::positive(), "to the toe, +x"}, o.front);
    v.number({"back", "m", Range::positive(), "to the heel, -x"}, o.back);
    v.number({"inner", "m", Range::positive(), "to the inner edge, -y on the left foot"}, o.inner);
    v.number({"outer", "m", Range::positive(), "to the outer edge, +y on the left foot"}, o.outer);
  });
  v.section("fsr", "the force-sensitive resistors, (x, y) in the left sole frame", [&] {
    for (std::size_t i = 0; i < kFsrCount; ++i) {
      v.point({kFsrNames[i], "m", Range::finite("inside the outline"), "FSR position"},
              numbersOf(foot.fsr[i]));
    }
  });
}

template <class V>
void visit(ImuDescription& imu, V& v) {
  v.point({"position", "m", Range::finite(), "IMU point, torso frame"}, numbersOf(imu.position));
  v.number({"accelerometer_range", "m/s^2", Range::positive(), "accelerometer range"},
           imu.accelerometer_range);
  v.number({"gyroscope_range", "rad/s", Range::positive(), "gyroscope range"}, imu.gyroscope_range);
}

/// The whole file: every key required but the motor figures of JointDescription.
template <class V>
void visit(RobotDescription& d, V& v) {
  v.text("name", "shown in reports", d.name);
  v.number({"control_period", "s", Range::positive(), "sensing and command period"},
           d.control_period);
  v.number({"encoder_resolution", "rad", Range::positive(), "joint angle resolution"},
           d.encoder_resolution);
  v.section("torso", "the torso link, CoM in the torso frame", [&] { visit(d.torso, v); });
  v.section("legs", "the left leg (the right one is its mirror image)", [&] { visit(d.legs, v); });
  v.section("arms", "the left arm (the right one is its mirror image)", [&] { visit(d.arms, v); });
  v.section("head", "the head", [&] { visit(d.head, v); });
  v.section("feet", "the left foot, sole frame (the right one is its mirror image)",
            [&] { visit(d.feet, v); });
  v.section("imu", "the inertial measurement unit", [&] { visit(d.imu, v); });
}

/// Refuses a description that no kinematics can use: the first problem found, naming the field
/// by its key in the file (e.g. "legs.thigh_length"), its value and the allowed range.
/// First every declared field against its range (visit() above), then the checks between
/// fields: unit joint axes; min < max; motor figures present for the leg joints; the left side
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
