#include "rstep/core/engine/orientation_controller.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace rstep {

std::optional<Error> validate(const OrientationParameters& p) {
  return checkDeclared(p, "orientation");
}

Eigen::Matrix3d bodyRotation(const Eigen::Vector2d& body_angle) noexcept {
  return (Eigen::AngleAxisd(body_angle.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(body_angle.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector2d tiltOf(const Eigen::Vector3d& z) noexcept {
  // bodyRotation(r, p) e_z = (cos r sin p, -sin r, cos r cos p).
  return {std::atan2(-z.y(), std::hypot(z.x(), z.z())), std::atan2(z.x(), z.z())};
}

Eigen::Vector2d tiltInWorld(const Eigen::Vector2d& tilt, double yaw) noexcept {
  if (yaw == 0.0 || !tilt.allFinite() || !std::isfinite(yaw)) return tilt;
  return tiltOf(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                (bodyRotation(tilt) * Eigen::Vector3d::UnitZ()));
}

SwingFootCommand compensateTilt(const Eigen::Vector3d& support_world,
                                const Eigen::Vector3d& target_world, double yaw_world,
                                const Eigen::Vector2d& body_angle) noexcept {
  const Eigen::Matrix3d inverse = bodyRotation(body_angle).transpose();
  SwingFootCommand command;
  command.position_world = support_world + inverse * (target_world - support_world);
  command.rotation_world =
      inverse * Eigen::AngleAxisd(yaw_world, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return command;
}

Eigen::Vector2d erectedFootAngle(const Eigen::Vector2d& phi_f, double gamma1,
                                 std::int64_t ts) noexcept {
  if (ts <= 0) return phi_f;
  return phi_f * std::pow(gamma1, static_cast<double>(ts));
}

double loweredComHeight(double zc, double gamma2, const Eigen::Vector2d& body_angle) noexcept {
  return zc - gamma2 * body_angle.norm();
}

Expected<OrientationController> OrientationController::create(
    const OrientationParameters& parameters) {
  if (auto e = validate(parameters)) return *e;
  return OrientationController(parameters);
}

void OrientationController::reset() noexcept {
  was_in_air_ = false;
  last_air_angle_.setZero();
  phi_f_.setZero();
  ts_ = -1;
}

OrientationOutput OrientationController::update(const OrientationInput& input) noexcept {
  const Eigen::Vector2d phi =
      input.body_angle.allFinite() ? input.body_angle : Eigen::Vector2d::Zero();
  OrientationOutput out;
  if (input.foot_in_air) {
    last_air_angle_ = phi;
    out.swing =
        compensateTilt(input.support_world, input.swing_target_world, input.swing_yaw_world, phi);
    if (ts_ >= 0) ++ts_;  // the landed foot keeps erecting while the other one swings
  } else {
    if (was_in_air_) {  // touchdown
      phi_f_ = last_air_angle_;
      ts_ = 0;
    } else if (ts_ >= 0) {
      ++ts_;
    }
    out.swing.position_world = input.swing_target_world;
    out.swing.rotation_world =
        Eigen::AngleAxisd(input.swing_yaw_world, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  was_in_air_ = input.foot_in_air;
  out.ts = ts_;
  out.landed_foot_angle =
      ts_ >= 0 ? erectedFootAngle(phi_f_, parameters_.gamma1, ts_) : Eigen::Vector2d::Zero();
  out.com_height = loweredComHeight(input.com_height, parameters_.gamma2, phi);
  return out;
}

}  // namespace rstep
