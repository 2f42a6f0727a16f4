// The LIPM plant with synthesized sensors (lipm_robot.hpp).
#include "rstep/sim/lipm_robot.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "rstep/core/engine/orientation_controller.hpp"
#include "rstep/core/planning/swing_leg.hpp"

namespace rstep::sim {

LipmPlantParameters plantFor(const EngineParameters& parameters,
                             const RobotDescription& description) {
  LipmPlantParameters plant;
  plant.g = parameters.preview.g;
  plant.zc = parameters.preview.zc;
  plant.dt = parameters.preview.dt;
  plant.mass = totalMass(description);
  plant.delay_frames = parameters.sensors.delay_frames;
  plant.fall_criterion = FallCriterion::kCapturePoint;
  return plant;
}
namespace {

/// The angle a with rho cos(a - beta) = value nearest to 0 (value clamped to [-rho, rho]).
double nearestAngle(double rho, double beta, double value) noexcept {
  if (!(rho > 0)) return 0;
  const double c = std::acos(std::clamp(value / rho, -1.0, 1.0));
  const double a1 = wrapAngle(beta + c);
  const double a2 = wrapAngle(beta - c);
  return std::abs(a1) <= std::abs(a2) ? a1 : a2;
}

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) noexcept {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

}  // namespace

Eigen::Vector2d bodyAngleFor(const Eigen::Vector3d& pivot, const Eigen::Vector3d& target,
                             const Eigen::Vector2d& com_xy) noexcept {
  const Eigen::Vector3d r = target - pivot;
  const Eigen::Vector2d t = com_xy - pivot.head<2>();
  // y after Rx(roll): r_y cos(roll) - r_z sin(roll) = rho cos(roll + atan2(r_z, r_y)).
  const double roll = nearestAngle(std::hypot(r.y(), r.z()), -std::atan2(r.z(), r.y()), t.y());
  // x after Ry(pitch): v_x cos(p) + v_z sin(p) = rho cos(p - atan2(v_z, v_x)).
  const double vx = r.x();
  const double vz = r.y() * std::sin(roll) + r.z() * std::cos(roll);
  const double pitch = nearestAngle(std::hypot(vx, vz), std::atan2(vz, vx), t.x());
  return {roll, pitch};
}

Eigen::Vector2d fsrForces(const std::array<Eigen::Vector2d, kFsrCount>& positions,
                          const Eigen::Vector2d& cop, double total,
                          std::array<double, kFsrCount>& forces) noexcept {
  Eigen::Matrix<double, 3, 4> a;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < kFsrCount; ++i) {
    a.col(static_cast<Eigen::Index>(i)) << positions[i], 1.0;
    centroid += 0.25 * positions[i];
  }
  const Eigen::Vector4d equal = Eigen::Vector4d::Constant(0.25);
  const Eigen::Matrix3d normal = a * a.transpose();
  // Null space of a (four weights, three conditions): n_i = (-1)^i det(a without column i).
  Eigen::Vector4d null;
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d minor;
    int col = 0;
    for (int j = 0; j < 4; ++j) {
      if (j != i) minor.col(col++) = a.col(j);
    }
    null(i) = ((i % 2) == 0 ? 1.0 : -1.0) * minor.determinant();
  }
  // The least-norm weights, then moved along the null space into w >= 0 where possible (the
  // middle of the feasible interval): every cop inside the FSRs' hull is met exactly.
  const auto weights = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector3d b{p.x(), p.y(), 1.0};
    Eigen::Vector4d w = equal + a.transpose() * normal.ldlt().solve(b - a * equal);
    double lo = -1e300;
    double hi = 1e300;
    for (int i = 0; i < 4; ++i) {
      if (null(i) > 0) lo = std::max(lo, -w(i) / null(i));
      if (null(i) < 0) hi = std::min(hi, -w(i) / null(i));
    }
    if (lo <= hi && w.minCoeff() < 0) w += (0.5 * (lo + hi)) * null;
    return w;
  };
  Eigen::Vector4d w = weights(cop);
  Eigen::Vector2d achieved = cop;
  if (w.minCoeff() < -1e-12) {
    // Outside the FSRs' hull: the farthest point towards cop with non-negative weights.
    double lo = 0;
    double hi = 1;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (weights(centroid + mid * (cop - centroid)).minCoeff() >= -1e-12 ? lo : hi) = mid;
    }
    achieved = centroid + lo * (cop - centroid);
    w = weights(achieved).cwiseMax(0.0);
    w /= w.sum();
  }
  for (std::size_t i = 0; i < kFsrCount; ++i) forces[i] = total * w(static_cast<Eigen::Index>(i));
  return achieved;
}

Expected<LipmRobot> LipmRobot::create(const LipmPlantParameters& parameters,
                                      const FootDescription& feet, std::span<const Push> pushes,
                                      ComPivot pivot, bool saturate_zmp) {
  auto plant = LipmPlant::create(parameters, pushes);
  if (!plant) return plant.error();
  for (std::size_t i = 0; i < kFsrCount; ++i) {
    if (!feet.fsr[i].allFinite()) {
      return Error{"feet.fsr[" + std::to_string(i) + "]", "not finite", "must be finite (m)"};
    }
  }
  return LipmRobot(std::move(*plant), feet, pivot, saturate_zmp);
}

LipmRobot::LipmRobot(LipmPlant plant, const FootDescription& feet, ComPivot pivot,
                     bool saturate_zmp) noexcept
    : plant_(std::move(plant)), feet_(feet), pivot_(pivot), saturate_(saturate_zmp) {}

void LipmRobot::record(const WalkingEngine& engine) noexcept {
  const EngineSignals& s = engine.signals();
  Commanded c;
  c.foot = s.foot;
  const bool single = s.phase == Phase::kSingleSupport;
  c.loaded = {!single || s.support == Side::kLeft, !single || s.support == Side::kRight};
  c.com_target = s.com_target;
  c.com_target_velocity = s.com_target_velocity;
  history_[static_cast<std::size_t>(history_next_)] = c;
  history_next_ = (history_next_ + 1) % static_cast<int>(history_.size());
  history_count_ = std::min(history_count_ + 1, static_cast<int>(history_.size()));
}

const LipmRobot::Commanded& LipmRobot::delayed() const noexcept {
  const int size = static_cast<int>(history_.size());
  const int back = std::min(plant_.parameters().delay_frames, history_count_ - 1);
  return history_[static_cast<std::size_t>((history_next_ - 1 - back + 2 * size) % size)];
}

void LipmRobot::reset(const WalkingEngine& engine) noexcept {
  const EngineSignals& s = engine.signals();
  history_count_ = 0;
  history_next_ = 0;
  plant_.reset(s.com_observed, Eigen::Vector2d::Zero(), s.zmp_observed);
  record(engine);
  polygon_count_ = 0;
  synthesize(engine.command().angles);
}

void LipmRobot::advance(const WalkingEngine& engine) noexcept {
  const EngineSignals& s = engine.signals();
  // Support polygon: the soles loaded now or at the end of the period (both around a touchdown).
  const Commanded& before = history_[static_cast<std::size_t>(
      (history_next_ - 1 + static_cast<int>(history_.size())) % static_cast<int>(history_.size()))];
  record(engine);
  const Commanded& after = history_[static_cast<std::size_t>(
      (history_next_ - 1 + static_cast<int>(history_.size())) % static_cast<int>(history_.size()))];
  std::array<Eigen::Vector2d, 16> corners{};
  int n = 0;
  for (const Commanded* c : {&before, &after}) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      if (!c->loaded[index(side)]) continue;
      const FootPose& f = c->foot[index(side)];
      for (const Eigen::Vector2d& corner :
           soleCorners(feet_.outline, side, f.position_world.head<2>(), f.yaw_world)) {
        corners[static_cast<std::size_t>(n++)] = corner;
      }
    }
  }
  polygon_count_ = convexHull(
      std::span<const Eigen::Vector2d>(corners.data(), static_cast<std::size_t>(n)), polygon_);
  if (polygon_count_ >= 3) {
    plant_.setSupportPolygon(std::span<const Eigen::Vector2d>(
        polygon_.data(), static_cast<std::size_t>(polygon_count_)));
  }
  // The plant realizes the engine's input, the ZMP rate u of eq. (5): the LIPM is then the
  // controller's model (plus pushes), and the observer sees what the pushes did.
  // The ZMP cannot leave the support polygon: beyond its edge the feet would tip, so the
  // realized ZMP stops at the edge (saturation) and the CoM accelerates; the fall test is then
  // the capture point's (docs/plant.md).
  const std::span<const Eigen::Vector2d> polygon(polygon_.data(),
                                                 static_cast<std::size_t>(polygon_count_));
  const Eigen::Vector2d zmp_begin =
      saturate_ ? projectIntoPolygon(polygon, plant_.zmp()) : plant_.zmp();
  Eigen::Vector2d zmp_end = zmp_begin + plant_.parameters().dt * s.zmp_rate;
  if (saturate_) zmp_end = projectIntoPolygon(polygon, zmp_end);
  plant_.advance(zmp_begin, zmp_end);
  synthesize(engine.command().angles);
}

void LipmRobot::synthesize(const JointAngles& joints) noexcept {
  const Commanded& c = delayed();
  const PlantMeasurement& m = plant_.measurement();
  const double g = plant_.parameters().g;
  const double total = plant_.parameters().mass * g;

  // Pivot as SensorProcessor models it.
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  if (pivot_ == ComPivot::kUnderCom) {
    pivot = {c.com_target.x(), c.com_target.y(), 0.0};
  } else {
    int loaded = 0;
    for (Side side : {Side::kLeft, Side::kRight}) {
      if (!c.loaded[index(side)]) continue;
      pivot += c.foot[index(side)].position_world;
      ++loaded;
    }
    if (loaded > 0) pivot /= loaded;
  }
  // The tilt about the world's axes, then as an IMU on the torso reports it: about the torso's
  // axes, the torso turned by the heading between the commanded feet.
  const double heading = meanYaw(c.foot[0].yaw_world, c.foot[1].yaw_world);
  const Eigen::Vector2d phi =
      tiltInHeading(bodyAngleFor(pivot, c.com_target, m.com_world), heading);
  sensors_.body_angle = phi;
  // The gyro sees the body's rotation about the pivot, not the CoM measurement's noise nor the
  // change of pivot at a support exchange: the rate w that moves the CoM relative to the
  // target by the LIPM's velocity residual, w x (c_target - q) = c' - c_target' (small angles),
  // plus its own noise.
  const double height = std::max(c.com_target.z() - pivot.z(), 1e-3);
  const Eigen::Vector2d residual_rate = m.com_velocity_world - c.com_target_velocity;
  const Eigen::Vector2d rate =
      Eigen::Rotation2Dd(-heading) *
          Eigen::Vector2d(-residual_rate.y() / height, residual_rate.x() / height) +
      m.gyro_noise;
  sensors_.gyro_torso = {rate.x(), rate.y(), 0.0};
  sensors_.accelerometer_torso = bodyRotation(phi).transpose() * Eigen::Vector3d{0.0, 0.0, g};
  sensors_.joint_angles = joints;
  sensors_.timestamp = plant_.time();

  // FSRs: the LIPM's ZMP, split over the loaded feet, then over each foot's FSRs.
  const Eigen::Vector2d cop = m.zmp_world;
  const Eigen::Vector2d pl = c.foot[0].position_world.head<2>();
  const Eigen::Vector2d pr = c.foot[1].position_world.head<2>();
  double share_left = c.loaded[0] ? 1.0 : 0.0;
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();
  if (c.loaded[0] && c.loaded[1]) {
    const Eigen::Vector2d d = pl - pr;
    share_left =
        d.squaredNorm() > 0 ? std::clamp((cop - pr).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.5;
    residual = cop - (share_left * pl + (1.0 - share_left) * pr);
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    auto& forces = sensors_.fsr_force[index(side)];
    const double share = side == Side::kLeft ? share_left : 1.0 - share_left;
    if (!c.loaded[index(side)] || share <= 0) {
      forces.fill(0.0);
      continue;
    }
    const FootPose& f = c.foot[index(side)];
    const Eigen::Vector2d target =
        (c.loaded[0] && c.loaded[1]) ? Eigen::Vector2d(f.position_world.head<2>() + residual) : cop;
    const Eigen::Vector2d local = rotate(-f.yaw_world, target - f.position_world.head<2>());
    std::array<Eigen::Vector2d, kFsrCount> positions{};
    for (std::size_t i = 0; i < kFsrCount; ++i) {
      positions[i] = side == Side::kLeft ? feet_.fsr[i] : mirrored(feet_.fsr[i]);
    }
    fsrForces(positions, local, share * total, forces);
  }
}

}  // namespace rstep::sim
