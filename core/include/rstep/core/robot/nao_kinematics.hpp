// Kinematics of the Nao: forward kinematics of the legs, the whole-body centre of mass, and
// closed-form inverse kinematics of the legs with the Nao's shared HipYawPitch.
//
// Frames: torso frame and sole frame as in robot_description.hpp (x forward, y left, z up).
// Every function is allocation-free, noexcept and bounded; only create() allocates.
//
// Leg chain (left; the right leg is its mirror image, robot_description.hpp mirrored()):
//
//   T_sole_in_torso = Trans(hip_offset) Rot(a, q0) Rx(q1) Ry(q2) Trans(0, 0, -l1) Ry(q3)
//                     Trans(0, 0, -l2) Ry(q4) Rx(q5) Trans(0, 0, -h)
//
// q0..q5 = HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll; a = the
// HipYawPitch axis (on the Nao (0, 1, -1)/sqrt 2 left, (0, 1, 1)/sqrt 2 right); l1, l2 = thigh and
// tibia length; h = foot height.
//
// Inverse kinematics, closed form (docs/robot.md derives it):
// 1. HipYawPitch: the hip seen from the foot, v = R^T (H - A) (H hip point, A ankle point,
//    R the sole orientation), gives the knee from |v| (law of cosines), the ankle roll and
//    pitch from the direction of v, and with them the hip's rotation R_hip = Rot(a, q0) Rx(q1)
//    Ry(q2). In a hip frame rotated by 45 degrees about x (Q = Rx(beta), Q e_z = +-a) the
//    HipYawPitch is a plain yaw: Q^T R_hip = Rz(+-q0) Rx(q1 - beta) Ry(q2), a Z-X-Y Euler
//    sequence whose yaw is q0. Its singularity (q1 = beta, the HipYawPitch axis on the pitch
//    axis) lies at a hip roll of -+45 degrees, outside the Nao's HipRoll range.
// 2. The other five angles for a given HipYawPitch (clamped to its range first): in the frame
//    after the HipYawPitch the ankle point fixes HipRoll (the leg plane), the knee (distance)
//    and HipPitch (direction in that plane); AnklePitch and AnkleRoll put the sole's normal on
//    the target's normal. Because the sole lies on the foot's z axis, an exact normal makes the
//    sole position exact too. With the HipYawPitch of step 1 the orientation is then exact
//    as well; with a HipYawPitch imposed by the other leg only the yaw about the sole normal
//    can be wrong (5 DoF), which is what is reported as orientation_error.
// The branch is the walking one: knee bent forward (q3 >= 0), the ankle below the hip in the
// leg plane, the hip above the ankle seen from the foot. Precondition: the target's rotation
// is a rotation matrix.
// Out of reach (|H - A| > l1 + l2 or < |l1 - l2|): the knee is clamped, the leg points at the
// target. Then every angle is clamped to its range. The result says what was clamped and how
// far the achieved sole pose (forward kinematics of the returned angles) is from the target.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/side.hpp"
#include "rstep/core/robot/robot_description.hpp"

namespace rstep {

/// All joints of the Nao H25, in the order of the robot's own software (NAOqi's body joint
/// list). This is the joint order of rstep: JointAngles, logs and commands use it.
/// 26 names for 25 degrees of freedom: RHipYawPitch is driven by the same motor as
/// LHipYawPitch and always has the same angle. LHand/RHand (opening of the hand) move no mass
/// in this model; the angles of the other joints are in rad, right joints in the Nao's
/// convention (mirrored ranges for roll and yaw, see mirrored()).
enum class Joint : std::size_t {
  kHeadYaw,
  kHeadPitch,
  kLShoulderPitch,
  kLShoulderRoll,
  kLElbowYaw,
  kLElbowRoll,
  kLWristYaw,
  kLHand,
  kLHipYawPitch,
  kLHipRoll,
  kLHipPitch,
  kLKneePitch,
  kLAnklePitch,
  kLAnkleRoll,
  kRHipYawPitch,
  kRHipRoll,
  kRHipPitch,
  kRKneePitch,
  kRAnklePitch,
  kRAnkleRoll,
  kRShoulderPitch,
  kRShoulderRoll,
  kRElbowYaw,
  kRElbowRoll,
  kRWristYaw,
  kRHand,
};
inline constexpr std::size_t kJointCount = 26;
inline constexpr std::array<std::string_view, kJointCount> kJointNames{
    "HeadYaw",     "HeadPitch",  "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
    "LWristYaw",   "LHand",      "LHipYawPitch",   "LHipRoll",      "LHipPitch", "LKneePitch",
    "LAnklePitch", "LAnkleRoll", "RHipYawPitch",   "RHipRoll",      "RHipPitch", "RKneePitch",
    "RAnklePitch", "RAnkleRoll", "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll",
    "RWristYaw",   "RHand"};

/// Angles of all joints by Joint [rad] (hands: opening, unused by the kinematics).
using JointAngles = std::array<double, kJointCount>;
/// Angles of one leg by LegJoint [rad].
using LegAngles = std::array<double, kLegJointCount>;

constexpr std::size_t index(Joint joint) { return static_cast<std::size_t>(joint); }

/// The Joint of a leg joint on one side, e.g. (kRight, kKneePitch) -> kRKneePitch.
constexpr Joint joint(Side side, LegJoint leg_joint) {
  return static_cast<Joint>(
      (side == Side::kLeft ? index(Joint::kLHipYawPitch) : index(Joint::kRHipYawPitch)) +
      index(leg_joint));
}
/// The Joint of an arm joint on one side, e.g. (kLeft, kElbowRoll) -> kLElbowRoll.
constexpr Joint joint(Side side, ArmJoint arm_joint) {
  return static_cast<Joint>(
      (side == Side::kLeft ? index(Joint::kLShoulderPitch) : index(Joint::kRShoulderPitch)) +
      index(arm_joint));
}
constexpr Joint joint(HeadJoint head_joint) {
  return static_cast<Joint>(index(Joint::kHeadYaw) + index(head_joint));
}

/// The six angles of one leg out of all joint angles.
LegAngles legAngles(const JointAngles& angles, Side side) noexcept;
/// Writes the six angles of one leg into all joint angles.
void setLegAngles(JointAngles& angles, Side side, const LegAngles& leg) noexcept;

/// Inverse kinematics of one leg.
struct LegIkResult {
  LegAngles angles{};                ///< by LegJoint, within the joint ranges, never NaN [rad]
  std::uint8_t clamped = 0;          ///< bit i set: LegJoint i was clamped to its range
  bool out_of_reach = false;         ///< hip-ankle distance outside [|l1 - l2|, l1 + l2]
  bool invalid_target = false;       ///< the target (or the given HipYawPitch) was not finite;
                                     ///< angles are then all 0 (the caller keeps its last command)
  bool hip_yaw_pitch_given = false;  ///< solved with an imposed HipYawPitch (5 DoF)
  double position_error = 0;         ///< |achieved sole position - target| [m], torso frame
  double orientation_error = 0;      ///< angle of R_achieved^T R_target [rad]

  [[nodiscard]] bool isClamped(LegJoint j) const { return (clamped >> index(j)) & 1U; }
  /// The angles put the sole exactly at the target position (and, unless
  /// hip_yaw_pitch_given, at the target orientation; else the sole normal is exact and only
  /// the yaw about it may differ, by orientation_error).
  [[nodiscard]] bool reachable() const { return !invalid_target && !out_of_reach && clamped == 0; }
};

/// Inverse kinematics of both legs with one shared HipYawPitch.
struct LegsIkResult {
  std::array<LegIkResult, kSideCount> legs{};  ///< by Side
  Side support = Side::kLeft;  ///< solved first (6 DoF); the other leg reuses its HipYawPitch

  [[nodiscard]] const LegIkResult& operator[](Side side) const { return legs[index(side)]; }
  /// Writes the twelve leg angles (LHipYawPitch == RHipYawPitch) into all joint angles.
  void writeTo(JointAngles& angles) const noexcept;
};

/// Forward and inverse kinematics and the mass model of a Nao (RobotDescription of the Nao's
/// layout: roll joints about x, pitch joints about y, HipYawPitch in the y-z plane).
class NaoKinematics {
 public:
  /// Checks the description (validate()) and that its leg has the Nao's layout that the
  /// closed-form inverse kinematics needs. Allocates (copies the description).
  [[nodiscard]] static Expected<NaoKinematics> create(const RobotDescription& description);

  // --- Forward kinematics --------------------------------------------------------------------

  /// Pose of the AnkleRoll link frame (at the ankle point) in the torso frame.
  [[nodiscard]] Eigen::Isometry3d ankleInTorso(Side side, const LegAngles& q) const noexcept;
  /// Pose of the sole frame in the torso frame.
  [[nodiscard]] Eigen::Isometry3d soleInTorso(Side side, const LegAngles& q) const noexcept;
  /// Whole-body centre of mass in the torso frame [m]: torso, head, both arms and both legs at
  /// the given angles (hands' opening ignored).
  [[nodiscard]] Eigen::Vector3d comInTorso(const JointAngles& q) const noexcept;
  /// Total mass of the model [kg].
  [[nodiscard]] double totalMass() const noexcept { return total_mass_; }

  // --- Inverse kinematics --------------------------------------------------------------------

  /// All six angles of one leg for a sole pose in the torso frame (steps 1 and 2 above).
  [[nodiscard]] LegIkResult solveLeg(Side side,
                                     const Eigen::Isometry3d& sole_in_torso) const noexcept;
  /// The five other angles of one leg for an imposed HipYawPitch (clamped to its range first):
  /// position exact when reachable, sole normal exact, the remaining yaw error reported.
  [[nodiscard]] LegIkResult solveLegWithHipYawPitch(Side side,
                                                    const Eigen::Isometry3d& sole_in_torso,
                                                    double hip_yaw_pitch) const noexcept;
  /// Both legs, the support leg first (6 DoF), the other with the support leg's HipYawPitch
  /// (as the authors' robot code does; docs/robot.md). In double support the caller picks
  /// the leg whose orientation must be exact (e.g. the one that carries the weight).
  [[nodiscard]] LegsIkResult solveLegs(Side support, const Eigen::Isometry3d& left_sole_in_torso,
                                       const Eigen::Isometry3d& right_sole_in_torso) const noexcept;

  // --- The model -----------------------------------------------------------------------------

  /// A leg joint of one side as the kinematics uses it (right side mirrored, Nao convention).
  [[nodiscard]] const JointDescription& legJoint(Side side, LegJoint j) const noexcept {
    return legs_[index(side)].chain.joints[index(j)];
  }
  /// Hip point (HipYawPitch) of one side in the torso frame [m].
  [[nodiscard]] const Eigen::Vector3d& hipInTorso(Side side) const noexcept {
    return legs_[index(side)].hip_in_torso;
  }
  [[nodiscard]] const RobotDescription& description() const noexcept { return description_; }

 private:
  /// A serial chain from the torso: joint i sits at offsets[i] in link i-1's frame (the torso
  /// frame for i = 0), turns about joints[i].axis, and carries links[i].
  template <std::size_t N>
  struct Chain {
    std::array<Eigen::Vector3d, N> offsets{};
    std::array<JointDescription, N> joints{};
    std::array<LinkMass, N> links{};
  };
  struct Leg {
    Chain<kLegJointCount> chain;
    Eigen::Vector3d hip_in_torso = Eigen::Vector3d::Zero();
    Eigen::Matrix3d hip_frame = Eigen::Matrix3d::Identity();  ///< Q = Rx(beta), Q e_z = sign a
    double hip_yaw_sign = 1;  ///< Rot(a, q) = Q Rz(hip_yaw_sign q) Q^T
  };

  NaoKinematics() = default;

  template <std::size_t N>
  static Eigen::Vector3d massMoment(const Chain<N>& chain, const JointAngles& q,
                                    const std::array<Joint, N>& order) noexcept;
  void solveBelowHipYawPitch(const Leg& leg, const Eigen::Matrix3d& sole_rotation,
                             const Eigen::Vector3d& ankle_in_torso,
                             LegIkResult& result) const noexcept;
  void finish(Side side, const Eigen::Isometry3d& sole_in_torso,
              LegIkResult& result) const noexcept;

  RobotDescription description_;
  std::array<Leg, kSideCount> legs_{};
  std::array<Chain<kArmJointCount>, kSideCount> arms_{};
  Chain<kHeadJointCount> head_{};
  double thigh_ = 0;        ///< l1 [m]
  double tibia_ = 0;        ///< l2 [m]
  double foot_height_ = 0;  ///< h [m]
  double total_mass_ = 0;   ///< [kg]
};

}  // namespace rstep
