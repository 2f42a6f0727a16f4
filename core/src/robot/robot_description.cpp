#include "rstep/core/robot/robot_description.hpp"

#include <cmath>
#include <string>

namespace rstep {
namespace {

std::string join(std::string_view prefix, std::string_view name) {
  std::string out(prefix);
  out += '.';
  out += name;
  return out;
}

template <class Point>
std::string pointText(Point p) {  // a copy: Numbers points at mutable data
  return formatPoint(numbersOf(p));
}

/// The left side's points lie at y > 0 (the mirroring rule maps them to the right).
std::optional<Error> checkLeftSide(std::string_view name, Eigen::Vector3d v) {
  if (v.y() > 0) return std::nullopt;
  return Error{std::string(name), pointText(v), "must have y > 0 (m; the left side)"};
}

/// A joint's checks between fields (the per-field ones ran first): a unit axis, min < max and,
/// on a leg, the motor figures present.
std::optional<Error> checkJoint(const std::string& name, const JointDescription& j,
                                bool motor_required) {
  if (std::abs(j.axis.norm() - 1) > 1e-6) {
    return Error{name + ".axis", pointText(j.axis), "must be a unit vector (|axis| = 1 +- 1e-6)"};
  }
  if (!(j.min < j.max)) {
    return Error{name + ".min", formatValue(j.min),
                 "must be < max = " + formatValue(j.max) + " (rad)"};
  }
  if (!motor_required) return std::nullopt;
  if (!j.max_torque) {
    return Error{name + ".max_torque", "(missing)",
                 "required for a leg joint: finite and > 0 (N m)"};
  }
  if (!j.max_speed) {
    return Error{name + ".max_speed", "(missing)",
                 "required for a leg joint: finite and > 0 (rad/s)"};
  }
  return std::nullopt;
}

template <std::size_t N>
std::optional<Error> checkJoints(std::string_view chain,
                                 const std::array<JointDescription, N>& joints,
                                 const std::array<std::string_view, N>& names,
                                 bool motor_required) {
  const std::string prefix = join(chain, "joints");
  for (std::size_t i = 0; i < N; ++i) {
    if (auto e = checkJoint(join(prefix, names[i]), joints[i], motor_required)) return e;
  }
  return std::nullopt;
}

/// Every FSR inside the outline (left foot: the inner edge at -y, the outer one at +y).
std::optional<Error> checkFsrs(const FootDescription& feet) {
  const FootOutline& outline = feet.outline;
  for (std::size_t i = 0; i < kFsrCount; ++i) {
    const Eigen::Vector2d& p = feet.fsr[i];
    const bool inside = p.x() <= outline.front && p.x() >= -outline.back &&
                        p.y() <= outline.outer && p.y() >= -outline.inner;
    if (inside) continue;
    return Error{join("feet.fsr", kFsrNames[i]), pointText(p),
                 "must be finite and inside the foot outline: x in [" + formatValue(-outline.back) +
                     ", " + formatValue(outline.front) + "], y in [" + formatValue(-outline.inner) +
                     ", " + formatValue(outline.outer) + "] (m, left sole frame)"};
  }
  return std::nullopt;
}

}  // namespace

std::optional<Error> validate(const RobotDescription& d) {
  if (auto e = checkDeclared(d, "")) return e;
  if (auto e = checkLeftSide("legs.hip_offset", d.legs.hip_offset)) return e;
  if (auto e = checkJoints("legs", d.legs.joints, kLegJointNames, true)) return e;
  if (auto e = checkLeftSide("arms.shoulder_offset", d.arms.shoulder_offset)) return e;
  if (auto e = checkJoints("arms", d.arms.joints, kArmJointNames, false)) return e;
  if (auto e = checkJoints("head", d.head.joints, kHeadJointNames, false)) return e;
  return checkFsrs(d.feet);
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
