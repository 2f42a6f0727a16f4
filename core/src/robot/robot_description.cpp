#include "rstep/core/robot/robot_description.hpp"

#include <numbers>
#include <string>

#include "rstep/core/common/validation.hpp"

namespace rstep {
namespace {

std::string formatVector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) out += ", ";
    out += formatValue(v[i]);
  }
  return out + ")";
}

std::string join(std::string_view prefix, std::string_view name) {
  std::string out(prefix);
  out += '.';
  out += name;
  return out;
}

std::optional<Error> finite(const std::string& name, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.allFinite()) return std::nullopt;
  return Error{name, formatVector(v), "must be finite (m)"};
}

std::optional<Error> finiteLeftSide(const std::string& name, const Eigen::Vector3d& v) {
  if (v.allFinite() && v.y() > 0) return std::nullopt;
  return Error{name, formatVector(v), "must be finite with y > 0 (m; the left side)"};
}

std::optional<Error> checkJoint(const std::string& name, const JointDescription& j,
                                bool motor_required) {
  constexpr double kPi = std::numbers::pi;
  if (!j.axis.allFinite() || std::abs(j.axis.norm() - 1) > 1e-6) {
    return Error{name + ".axis", formatVector(j.axis),
                 "must be a unit vector (|axis| = 1 +- 1e-6)"};
  }
  if (!std::isfinite(j.min) || j.min < -kPi || j.min > kPi) {
    return Error{name + ".min", formatValue(j.min), "must be finite and in [-pi, pi] (rad)"};
  }
  if (!std::isfinite(j.max) || j.max < -kPi || j.max > kPi) {
    return Error{name + ".max", formatValue(j.max), "must be finite and in [-pi, pi] (rad)"};
  }
  if (!(j.min < j.max)) {
    return Error{name + ".min", formatValue(j.min),
                 "must be < max = " + formatValue(j.max) + " (rad)"};
  }
  const auto motor = [&](const char* field, const std::optional<double>& value,
                         const char* unit) -> std::optional<Error> {
    if (!value) {
      if (!motor_required) return std::nullopt;
      return Error{name + "." + field, "(missing)",
                   std::string("required for a leg joint: finite and > 0 (") + unit + ")"};
    }
    return checkPositive(name + "." + field, *value, unit);
  };
  if (auto e = motor("max_torque", j.max_torque, "N m")) return e;
  if (auto e = motor("max_speed", j.max_speed, "rad/s")) return e;
  if (j.stall_torque) return checkPositive(name + ".stall_torque", *j.stall_torque, "N m");
  return std::nullopt;
}

std::optional<Error> checkLink(const std::string& name, const LinkMass& link) {
  if (auto e = checkPositive(name + ".mass", link.mass, "kg")) return e;
  return finite(name + ".com", link.com);
}

template <std::size_t N>
std::optional<Error> checkJointsAndLinks(std::string_view chain,
                                         const std::array<JointDescription, N>& joints,
                                         const std::array<LinkMass, N>& links,
                                         const std::array<std::string_view, N>& joint_names,
                                         const std::array<std::string_view, N>& link_names,
                                         bool motor_required) {
  const std::string joints_prefix = join(chain, "joints");
  const std::string links_prefix = join(chain, "links");
  for (std::size_t i = 0; i < N; ++i) {
    if (auto e = checkJoint(join(joints_prefix, joint_names[i]), joints[i], motor_required)) {
      return e;
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (auto e = checkLink(join(links_prefix, link_names[i]), links[i])) return e;
  }
  return std::nullopt;
}

}  // namespace

std::optional<Error> validate(const RobotDescription& d) {
  if (auto e = checkPositive("control_period", d.control_period, "s")) return e;
  if (auto e = checkPositive("encoder_resolution", d.encoder_resolution, "rad")) return e;
  if (auto e = checkLink("torso", d.torso)) return e;

  const LegDescription& leg = d.legs;
  if (auto e = finiteLeftSide("legs.hip_offset", leg.hip_offset)) return e;
  if (auto e = checkPositive("legs.thigh_length", leg.thigh_length, "m")) return e;
  if (auto e = checkPositive("legs.tibia_length", leg.tibia_length, "m")) return e;
  if (auto e = checkPositive("legs.foot_height", leg.foot_height, "m")) return e;
  if (auto e =
          checkJointsAndLinks("legs", leg.joints, leg.links, kLegJointNames, kLegLinkNames, true)) {
    return e;
  }

  const ArmDescription& arm = d.arms;
  if (auto e = finiteLeftSide("arms.shoulder_offset", arm.shoulder_offset)) return e;
  if (auto e = checkPositive("arms.upper_arm_length", arm.upper_arm_length, "m")) return e;
  if (!std::isfinite(arm.elbow_offset_y)) {
    return Error{"arms.elbow_offset_y", formatValue(arm.elbow_offset_y), "must be finite (m)"};
  }
  if (auto e = checkPositive("arms.lower_arm_length", arm.lower_arm_length, "m")) return e;
  if (auto e = finite("arms.hand_offset", arm.hand_offset)) return e;
  if (auto e = checkJointsAndLinks("arms", arm.joints, arm.links, kArmJointNames, kArmLinkNames,
                                   false)) {
    return e;
  }

  if (auto e = finite("head.neck_offset", d.head.neck_offset)) return e;
  if (auto e = checkJointsAndLinks("head", d.head.joints, d.head.links, kHeadJointNames,
                                   kHeadLinkNames, false)) {
    return e;
  }

  const FootOutline& outline = d.feet.outline;
  if (auto e = checkPositive("feet.outline.front", outline.front, "m")) return e;
  if (auto e = checkPositive("feet.outline.back", outline.back, "m")) return e;
  if (auto e = checkPositive("feet.outline.inner", outline.inner, "m")) return e;
  if (auto e = checkPositive("feet.outline.outer", outline.outer, "m")) return e;
  for (std::size_t i = 0; i < kFsrCount; ++i) {
    const Eigen::Vector2d& p = d.feet.fsr[i];
    // Left foot: the inner edge is at -y, the outer one at +y.
    const bool inside = p.allFinite() && p.x() <= outline.front && p.x() >= -outline.back &&
                        p.y() <= outline.outer && p.y() >= -outline.inner;
    if (!inside) {
      return Error{join("feet.fsr", kFsrNames[i]), formatVector(p),
                   "must be finite and inside the foot outline: x in [" +
                       formatValue(-outline.back) + ", " + formatValue(outline.front) +
                       "], y in [" + formatValue(-outline.inner) + ", " +
                       formatValue(outline.outer) + "] (m, left sole frame)"};
    }
  }

  if (auto e = finite("imu.position", d.imu.position)) return e;
  if (auto e = checkPositive("imu.accelerometer_range", d.imu.accelerometer_range, "m/s^2"))
    return e;
  if (auto e = checkPositive("imu.gyroscope_range", d.imu.gyroscope_range, "rad/s")) return e;
  return std::nullopt;
}

double totalMass(const RobotDescription& d) {
  double one_side = 0;
  for (const LinkMass& link : d.legs.links) one_side += link.mass;
  for (const LinkMass& link : d.arms.links) one_side += link.mass;
  double total = d.torso.mass + 2 * one_side;
  for (const LinkMass& link : d.head.links) total += link.mass;
  return total;
}

}  // namespace rstep
