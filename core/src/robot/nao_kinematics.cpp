#include "rstep/core/robot/nao_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace rstep {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d rotX(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Matrix3d rotY(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

Matrix3d rotZ(double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

/// Rotation by `angle` about the unit `axis` (Rodrigues).
Matrix3d rotAxis(const Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

/// To (-pi, pi].
double wrapAngle(double a) {
  constexpr double kPi = std::numbers::pi;
  if (a > kPi) return a - 2 * kPi;
  if (a <= -kPi) return a + 2 * kPi;
  return a;
}

/// Angle of the rotation R^T target, accurate near 0 (atan2 of the sine and cosine parts).
double rotationAngle(const Matrix3d& r, const Matrix3d& target) {
  const Matrix3d e = r.transpose() * target;
  const Vector3d vee(e(2, 1) - e(1, 2), e(0, 2) - e(2, 0), e(1, 0) - e(0, 1));
  return std::atan2(0.5 * vee.norm(), 0.5 * (e.trace() - 1));
}

std::string formatVector(const Vector3d& v) {
  std::string out = "(";
  out += formatValue(v.x());
  out += ", ";
  out += formatValue(v.y());
  out += ", ";
  out += formatValue(v.z());
  out += ")";
  return out;
}

// The closed-form leg inverse kinematics assumes the Nao's layout.
std::optional<Error> checkLegLayout(const LegDescription& leg) {
  constexpr double kTolerance = 1e-9;
  const auto expect = [&](LegJoint j, const Vector3d& axis,
                          const char* text) -> std::optional<Error> {
    const Vector3d a = leg.joints[index(j)].axis.normalized();
    if ((a - axis).norm() <= kTolerance) return std::nullopt;
    return Error{"legs.joints." + std::string(kLegJointNames[index(j)]) + ".axis",
                 formatVector(leg.joints[index(j)].axis),
                 std::string("must be ") + text + " for the closed-form Nao leg kinematics"};
  };
  const Vector3d x = Vector3d::UnitX();
  const Vector3d y = Vector3d::UnitY();
  if (auto e = expect(LegJoint::kHipRoll, x, "(1, 0, 0)")) return e;
  if (auto e = expect(LegJoint::kHipPitch, y, "(0, 1, 0)")) return e;
  if (auto e = expect(LegJoint::kKneePitch, y, "(0, 1, 0)")) return e;
  if (auto e = expect(LegJoint::kAnklePitch, y, "(0, 1, 0)")) return e;
  if (auto e = expect(LegJoint::kAnkleRoll, x, "(1, 0, 0)")) return e;
  const Vector3d a = leg.joints[index(LegJoint::kHipYawPitch)].axis.normalized();
  if (std::abs(a.x()) > kTolerance || std::abs(a.z()) < 0.1) {
    return Error{"legs.joints.HipYawPitch.axis", formatVector(a),
                 "must lie in the y-z plane (x = 0) with |z| >= 0.1 (a yaw component)"};
  }
  return std::nullopt;
}

}  // namespace

LegAngles legAngles(const JointAngles& angles, Side side) noexcept {
  LegAngles leg{};
  for (std::size_t i = 0; i < kLegJointCount; ++i) {
    leg[i] = angles[index(joint(side, static_cast<LegJoint>(i)))];
  }
  return leg;
}

void setLegAngles(JointAngles& angles, Side side, const LegAngles& leg) noexcept {
  for (std::size_t i = 0; i < kLegJointCount; ++i) {
    angles[index(joint(side, static_cast<LegJoint>(i)))] = leg[i];
  }
}

void LegsIkResult::writeTo(JointAngles& angles) const noexcept {
  setLegAngles(angles, Side::kLeft, legs[index(Side::kLeft)].angles);
  setLegAngles(angles, Side::kRight, legs[index(Side::kRight)].angles);
}

Expected<NaoKinematics> NaoKinematics::create(const RobotDescription& description) {
  if (auto e = validate(description)) return *e;
  if (auto e = checkLegLayout(description.legs)) return *e;

  NaoKinematics k;
  k.description_ = description;
  const LegDescription& leg = description.legs;
  k.thigh_ = leg.thigh_length;
  k.tibia_ = leg.tibia_length;
  k.foot_height_ = leg.foot_height;

  for (const Side side : {Side::kLeft, Side::kRight}) {
    const bool right = side == Side::kRight;
    const auto place = [&](const Vector3d& v) { return right ? mirrored(v) : v; };
    const auto joint_of = [&](const JointDescription& left) {
      JointDescription j = left;
      j.axis.normalize();
      return right ? mirrored(j) : j;
    };
    const auto link_of = [&](const LinkMass& left) { return right ? mirrored(left) : left; };

    Leg& l = k.legs_[index(side)];
    l.hip_in_torso = place(leg.hip_offset);
    l.chain.offsets = {l.hip_in_torso,
                       Vector3d::Zero(),
                       Vector3d::Zero(),
                       Vector3d(0, 0, -leg.thigh_length),
                       Vector3d(0, 0, -leg.tibia_length),
                       Vector3d::Zero()};
    for (std::size_t i = 0; i < kLegJointCount; ++i) {
      l.chain.joints[i] = joint_of(leg.joints[i]);
      l.chain.links[i] = link_of(leg.links[i]);
    }
    // Hip frame of the inverse kinematics: Q = Rx(beta) with Q e_z = sign * a, the sign chosen
    // so that |beta| <= 90 degrees (left: beta = +45, right: -45 degrees for the Nao's axes).
    const Vector3d& a = l.chain.joints[index(LegJoint::kHipYawPitch)].axis;
    l.hip_yaw_sign = a.z() < 0 ? -1.0 : 1.0;
    l.hip_frame = rotX(std::atan2(-l.hip_yaw_sign * a.y(), l.hip_yaw_sign * a.z()));

    const ArmDescription& arm = description.arms;
    Chain<kArmJointCount>& c = k.arms_[index(side)];
    c.offsets = {place(arm.shoulder_offset), Vector3d::Zero(),
                 place(Vector3d(arm.upper_arm_length, arm.elbow_offset_y, 0)), Vector3d::Zero(),
                 Vector3d(arm.lower_arm_length, 0, 0)};
    for (std::size_t i = 0; i < kArmJointCount; ++i) {
      c.joints[i] = joint_of(arm.joints[i]);
      c.links[i] = link_of(arm.links[i]);
    }
  }
  k.head_.offsets = {description.head.neck_offset, Vector3d::Zero()};
  for (std::size_t i = 0; i < kHeadJointCount; ++i) {
    k.head_.joints[i] = description.head.joints[i];
    k.head_.joints[i].axis.normalize();
    k.head_.links[i] = description.head.links[i];
  }
  k.total_mass_ = rstep::totalMass(description);
  return k;
}

// --- Forward kinematics ----------------------------------------------------------------------

Eigen::Isometry3d NaoKinematics::ankleInTorso(Side side, const LegAngles& q) const noexcept {
  const Chain<kLegJointCount>& chain = legs_[index(side)].chain;
  Matrix3d r = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  for (std::size_t i = 0; i < kLegJointCount; ++i) {
    p += r * chain.offsets[i];
    r = r * rotAxis(chain.joints[i].axis, q[i]);
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  pose.translation() = p;
  return pose;
}

Eigen::Isometry3d NaoKinematics::soleInTorso(Side side, const LegAngles& q) const noexcept {
  Eigen::Isometry3d pose = ankleInTorso(side, q);
  pose.translation() -= foot_height_ * pose.linear().col(2);
  return pose;
}

template <std::size_t N>
Vector3d NaoKinematics::massMoment(const Chain<N>& chain, const JointAngles& q,
                                   const std::array<Joint, N>& order) noexcept {
  Matrix3d r = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Vector3d moment = Vector3d::Zero();
  for (std::size_t i = 0; i < N; ++i) {
    p += r * chain.offsets[i];
    r = r * rotAxis(chain.joints[i].axis, q[index(order[i])]);
    moment += chain.links[i].mass * (p + r * chain.links[i].com);
  }
  return moment;
}

Vector3d NaoKinematics::comInTorso(const JointAngles& q) const noexcept {
  const LinkMass& torso = description_.torso;
  Vector3d moment = torso.mass * torso.com;
  moment += massMoment(head_, q, {Joint::kHeadYaw, Joint::kHeadPitch});
  for (const Side side : {Side::kLeft, Side::kRight}) {
    std::array<Joint, kLegJointCount> leg_order{};
    for (std::size_t i = 0; i < kLegJointCount; ++i) {
      leg_order[i] = joint(side, static_cast<LegJoint>(i));
    }
    std::array<Joint, kArmJointCount> arm_order{};
    for (std::size_t i = 0; i < kArmJointCount; ++i) {
      arm_order[i] = joint(side, static_cast<ArmJoint>(i));
    }
    moment += massMoment(legs_[index(side)].chain, q, leg_order);
    moment += massMoment(arms_[index(side)], q, arm_order);
  }
  return moment / total_mass_;
}

// --- Inverse kinematics ----------------------------------------------------------------------

LegIkResult NaoKinematics::solveLeg(Side side,
                                    const Eigen::Isometry3d& sole_in_torso) const noexcept {
  LegIkResult result;
  const Matrix3d r = sole_in_torso.linear();
  const Vector3d p = sole_in_torso.translation();
  if (!r.allFinite() || !p.allFinite()) {
    result.invalid_target = true;
    return result;
  }
  const Leg& leg = legs_[index(side)];
  const double l1 = thigh_;
  const double l2 = tibia_;
  const Vector3d ankle = p + foot_height_ * r.col(2);

  // Step 1: the hip seen from the ankle, in the foot frame: v = Rx(-q5) Ry(-q4) w with
  // w = (-l1 sin q3, 0, l1 cos q3 + l2) (the leg in its own plane).
  const Vector3d v = r.transpose() * (leg.hip_in_torso - ankle);
  const double cos_knee = (v.squaredNorm() - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  const double knee = std::acos(std::clamp(cos_knee, -1.0, 1.0));
  const double ankle_roll = std::atan2(v.y(), v.z());
  const double ankle_pitch = wrapAngle(std::atan2(-l1 * std::sin(knee), l1 * std::cos(knee) + l2) -
                                       std::atan2(v.x(), std::hypot(v.y(), v.z())));
  // R = R_hip Ry(q3 + q4) Rx(q5)  =>  R_hip = R Rx(-q5) Ry(-(q3 + q4)); in the rotated hip
  // frame Q^T R_hip = Rz(sign q0) Rx(q1 - beta) Ry(q2): the yaw from column 1.
  const Matrix3d hip =
      leg.hip_frame.transpose() * r * rotX(-ankle_roll) * rotY(-(knee + ankle_pitch));
  const double hip_yaw_pitch = leg.hip_yaw_sign * std::atan2(-hip(0, 1), hip(1, 1));

  // Step 2: the rest for that HipYawPitch, clamped to its range.
  const JointDescription& limits = leg.chain.joints[index(LegJoint::kHipYawPitch)];
  double& q0 = result.angles[index(LegJoint::kHipYawPitch)];
  q0 = hip_yaw_pitch;
  if (q0 < limits.min || q0 > limits.max) {
    q0 = std::clamp(q0, limits.min, limits.max);
    result.clamped |= static_cast<std::uint8_t>(1U << index(LegJoint::kHipYawPitch));
  }
  solveBelowHipYawPitch(leg, r, ankle, result);
  finish(side, sole_in_torso, result);
  return result;
}

LegIkResult NaoKinematics::solveLegWithHipYawPitch(Side side,
                                                   const Eigen::Isometry3d& sole_in_torso,
                                                   double hip_yaw_pitch) const noexcept {
  LegIkResult result;
  result.hip_yaw_pitch_given = true;
  const Matrix3d r = sole_in_torso.linear();
  const Vector3d p = sole_in_torso.translation();
  if (!r.allFinite() || !p.allFinite() || !std::isfinite(hip_yaw_pitch)) {
    result.invalid_target = true;
    return result;
  }
  const Leg& leg = legs_[index(side)];
  const JointDescription& limits = leg.chain.joints[index(LegJoint::kHipYawPitch)];
  double& q0 = result.angles[index(LegJoint::kHipYawPitch)];
  q0 = hip_yaw_pitch;
  if (q0 < limits.min || q0 > limits.max) {
    q0 = std::clamp(q0, limits.min, limits.max);
    result.clamped |= static_cast<std::uint8_t>(1U << index(LegJoint::kHipYawPitch));
  }
  solveBelowHipYawPitch(leg, r, p + foot_height_ * r.col(2), result);
  finish(side, sole_in_torso, result);
  return result;
}

void NaoKinematics::solveBelowHipYawPitch(const Leg& leg, const Matrix3d& sole_rotation,
                                          const Vector3d& ankle_in_torso,
                                          LegIkResult& result) const noexcept {
  const double l1 = thigh_;
  const double l2 = tibia_;
  LegAngles& q = result.angles;
  const double q0 = q[index(LegJoint::kHipYawPitch)];

  // Frame after the HipYawPitch (origin at the hip point): Rot(a, q0) = Q Rz(sign q0) Q^T.
  const Matrix3d hip_yaw_pitch =
      leg.hip_frame * rotZ(leg.hip_yaw_sign * q0) * leg.hip_frame.transpose();
  const Matrix3d target = hip_yaw_pitch.transpose() * sole_rotation;
  const Vector3d ankle = hip_yaw_pitch.transpose() * (ankle_in_torso - leg.hip_in_torso);

  // The ankle = Rx(q1) (bx, 0, bz) with bz < 0: HipRoll turns the leg plane onto the ankle.
  const double roll = std::atan2(ankle.y(), -ankle.z());
  const double bx = ankle.x();
  const double bz = -std::hypot(ankle.y(), ankle.z());
  // Knee by the law of cosines; out of reach: clamped, the leg then points at the ankle.
  const double cos_knee = (bx * bx + bz * bz - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  constexpr double kReachTolerance = 1e-12;
  result.out_of_reach = cos_knee > 1 + kReachTolerance || cos_knee < -1 - kReachTolerance;
  const double knee = std::acos(std::clamp(cos_knee, -1.0, 1.0));
  // (bx, bz) = -Ry(q2) (l2 sin q3, 0, l1 + l2 cos q3): HipPitch from the two directions.
  const double pitch =
      wrapAngle(std::atan2(-bx, -bz) - std::atan2(l2 * std::sin(knee), l1 + l2 * std::cos(knee)));
  // Ry(q4) Rx(q5) e_z = (sin q4 cos q5, -sin q5, cos q4 cos q5) := the target's sole normal
  // seen from the tibia.
  const Vector3d normal = (rotY(-(pitch + knee)) * rotX(-roll) * target).col(2);
  q[index(LegJoint::kHipRoll)] = roll;
  q[index(LegJoint::kHipPitch)] = pitch;
  q[index(LegJoint::kKneePitch)] = knee;
  q[index(LegJoint::kAnklePitch)] = std::atan2(normal.x(), normal.z());
  q[index(LegJoint::kAnkleRoll)] = std::atan2(-normal.y(), std::hypot(normal.x(), normal.z()));

  for (std::size_t i = 1; i < kLegJointCount; ++i) {
    const JointDescription& limits = leg.chain.joints[i];
    if (q[i] < limits.min || q[i] > limits.max) {
      q[i] = std::clamp(q[i], limits.min, limits.max);
      result.clamped |= static_cast<std::uint8_t>(1U << i);
    }
  }
}

void NaoKinematics::finish(Side side, const Eigen::Isometry3d& sole_in_torso,
                           LegIkResult& result) const noexcept {
  const Eigen::Isometry3d achieved = soleInTorso(side, result.angles);
  result.position_error = (achieved.translation() - sole_in_torso.translation()).norm();
  result.orientation_error = rotationAngle(achieved.linear(), sole_in_torso.linear());
}

LegsIkResult NaoKinematics::solveLegs(Side support, const Eigen::Isometry3d& left_sole_in_torso,
                                      const Eigen::Isometry3d& right_sole_in_torso) const noexcept {
  LegsIkResult result;
  result.support = support;
  const Eigen::Isometry3d& support_target =
      support == Side::kLeft ? left_sole_in_torso : right_sole_in_torso;
  const Eigen::Isometry3d& swing_target =
      support == Side::kLeft ? right_sole_in_torso : left_sole_in_torso;
  LegIkResult& first = result.legs[index(support)];
  first = solveLeg(support, support_target);
  result.legs[index(other(support))] = solveLegWithHipYawPitch(
      other(support), swing_target, first.angles[index(LegJoint::kHipYawPitch)]);
  return result;
}

}  // namespace rstep
