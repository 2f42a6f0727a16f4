#include "rstep/core/estimation/sensor_processing.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <utility>

#include "rstep/core/common/validation.hpp"
#include "rstep/core/engine/orientation_controller.hpp"

namespace rstep {
namespace {

bool finite(const FootPose& pose) noexcept {
  return pose.position_world.allFinite() && std::isfinite(pose.yaw_world);
}

bool withinRange(const Eigen::Vector3d& v, double limit) noexcept {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= limit;
}

}  // namespace

std::optional<Error> validate(const SensorParameters& p) { return checkDeclared(p, "sensors"); }

AxisMeasurement MeasuredState::axisMeasurement(int axis, double observed_com,
                                               double observed_zmp) const noexcept {
  const int a = axis == 0 ? 0 : 1;
  AxisMeasurement m;
  m.com = com_valid ? com_world(a) : observed_com;
  m.zmp = zmp_valid ? zmp_world(a) : observed_zmp;
  return m;
}

Expected<SensorProcessor> SensorProcessor::create(const SensorParameters& parameters,
                                                  const FootDescription& feet) {
  if (auto e = validate(parameters)) return *e;
  for (std::size_t i = 0; i < kFsrCount; ++i) {
    if (!feet.fsr[i].allFinite()) {
      return Error{"feet.fsr." + std::string(kFsrNames[i]), "not finite", "must be finite (m)"};
    }
  }
  return SensorProcessor(parameters, feet);
}

SensorProcessor::SensorProcessor(const SensorParameters& parameters,
                                 const FootDescription& feet) noexcept
    : parameters_(parameters) {
  for (std::size_t i = 0; i < kFsrCount; ++i) {
    fsr_[index(Side::kLeft)][i] = feet.fsr[i];
    fsr_[index(Side::kRight)][i] = mirrored(feet.fsr[i]);
  }
}

Eigen::Vector2d SensorProcessor::filtered(const Eigen::Vector2d& residual, double time_constant,
                                          Eigen::Vector2d& state, bool& have) const noexcept {
  // y[k] = y[k-1] + a (x[k] - y[k-1]), a = dt / (tau + dt); the first value passes through.
  if (time_constant <= 0.0 || !have || !residual.allFinite()) {
    if (residual.allFinite()) {
      state = residual;
      have = true;
    }
    return residual;
  }
  const double a = parameters_.control_period / (time_constant + parameters_.control_period);
  state += a * (residual - state);
  return state;
}

void SensorProcessor::reset() noexcept {
  com_residual_.setZero();
  zmp_residual_.setZero();
  have_com_residual_ = false;
  velocity_residual_.setZero();
  have_velocity_residual_ = false;
  have_zmp_residual_ = false;
  last_leg_residual_.setZero();
  last_leg_sole_ = Side::kLeft;
  have_leg_residual_ = false;
  history_next_ = 0;
  history_count_ = 0;
  last_joints_.fill(0.0);
  last_body_angle_.setZero();
  body_angle_held_ = 0;
  last_gyro_.setZero();
  last_accelerometer_ = {0.0, 0.0, 9.80665};
  last_timestamp_ = 0;
  have_timestamp_ = false;
  last_com_.setZero();
  last_zmp_.setZero();
}

void SensorProcessor::process(const SensorFrame& frame, const SensorContext& context,
                              MeasuredState& out, const LegMeasurement* legs) noexcept {
  std::uint32_t flags = kSensorsOk;
  const bool body_angle_usable = checkInputs(frame, out, flags);
  // The engine's own values: if they are not finite nothing can be measured against them.
  const bool context_ok = finite(context.foot_world[0]) && finite(context.foot_world[1]) &&
                          context.target_com_world.allFinite() &&
                          context.expected_zmp_world.allFinite() &&
                          context.target_com_velocity_world.allFinite();
  if (!context_ok) {
    out.flags = flags | kBadContext | kNoCom | kNoZmp;
    out.com_valid = false;
    out.com_velocity_valid = false;
    out.com_velocity_world.setZero();
    out.zmp_valid = false;
    out.com_world = last_com_;
    out.zmp_world = last_zmp_;
    out.com_tilted_world.setZero();
    out.com_tilted_world.head<2>() = last_com_;
    out.cop_world = last_zmp_;
    out.foot_load = {0.0, 0.0};
    return;
  }
  const Past& past = pushHistory(context, flags);
  measureZmp(frame, context, past, out, flags);
  measureCom(context, past, legs, body_angle_usable, out, flags);
  last_com_ = out.com_world;
  last_zmp_ = out.zmp_world;
  out.flags = flags;
}

bool SensorProcessor::checkInputs(const SensorFrame& frame, MeasuredState& out,
                                  std::uint32_t& flags) noexcept {
  const SensorParameters& p = parameters_;
  // Joint angles, one by one.
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double q = frame.joint_angles[j];
    if (std::isfinite(q) && std::abs(q) <= p.max_joint_angle) {
      last_joints_[j] = q;
    } else {
      flags |= kJointAngleInvalid;
    }
  }
  out.joint_angles = last_joints_;

  // Body angles: last valid ones for a while, then no CoM.
  bool body_angle_usable = true;
  if (frame.body_angle.allFinite() && frame.body_angle.cwiseAbs().maxCoeff() <= p.max_body_angle) {
    last_body_angle_ = frame.body_angle;
    body_angle_held_ = 0;
  } else {
    flags |= kBodyAngleInvalid;
    if (body_angle_held_ < p.max_hold_frames) {
      ++body_angle_held_;
    } else {
      flags |= kBodyAngleStale;
      body_angle_usable = false;
    }
  }
  out.body_angle = last_body_angle_;

  if (withinRange(frame.gyro_torso, p.max_angular_velocity)) {
    last_gyro_ = frame.gyro_torso;
  } else {
    flags |= kGyroInvalid;
  }
  out.gyro_torso = last_gyro_;
  if (withinRange(frame.accelerometer_torso, p.max_acceleration)) {
    last_accelerometer_ = frame.accelerometer_torso;
  } else {
    flags |= kAccelerometerInvalid;
  }
  out.accelerometer_torso = last_accelerometer_;

  if (std::isfinite(frame.timestamp) && (!have_timestamp_ || frame.timestamp > last_timestamp_)) {
    last_timestamp_ = frame.timestamp;
  } else {
    flags |= kBadTimestamp;
    last_timestamp_ = have_timestamp_ ? last_timestamp_ + p.control_period : 0.0;
  }
  have_timestamp_ = true;
  out.timestamp = last_timestamp_;
  return body_angle_usable;
}

const SensorProcessor::Past& SensorProcessor::pushHistory(const SensorContext& context,
                                                          std::uint32_t& flags) noexcept {
  // Push this frame's targets, read the ones d frames ago.
  constexpr int kCapacity = SensorParameters::kMaxDelay + 1;
  Past& slot = history_[static_cast<std::size_t>(history_next_)];
  slot.foot_world = context.foot_world;
  slot.loaded = context.loaded;
  slot.target_com_world = context.target_com_world;
  slot.expected_zmp_world = context.expected_zmp_world;
  history_next_ = (history_next_ + 1) % kCapacity;
  if (history_count_ < kCapacity) ++history_count_;
  int back = parameters_.delay_frames;  // 0 = this frame
  if (back > history_count_ - 1) {
    back = history_count_ - 1;
    flags |= kHistoryShort;
  }
  return history_[static_cast<std::size_t>((history_next_ - 1 - back + 2 * kCapacity) % kCapacity)];
}

void SensorProcessor::measureZmp(const SensorFrame& frame, const SensorContext& context,
                                 const Past& past, MeasuredState& out,
                                 std::uint32_t& flags) noexcept {
  // Centre of pressure of the FSRs at the commanded foot poses of frame k-d.
  const SensorParameters& p = parameters_;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  double total = 0.0;
  bool missing_loaded_foot = false;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    const Side side = static_cast<Side>(s);
    const auto& forces = frame.fsr_force[s];
    bool valid = true;
    double load = 0.0;
    for (double f : forces) {
      if (!std::isfinite(f) || f < 0.0 || f > p.max_fsr_force) valid = false;
      load += valid ? f : 0.0;
    }
    if (!valid) {
      flags |= fsrInvalidFlag(side);
      load = 0.0;
    }
    out.foot_load[s] = load;
    const bool usable = valid && load >= p.min_foot_load && load > 0.0;
    if (valid && !usable && past.loaded[s]) flags |= footUnloadedFlag(side);
    if (!usable) {
      missing_loaded_foot = missing_loaded_foot || past.loaded[s];
      continue;
    }
    const FootPose& foot = past.foot_world[s];
    const double c = std::cos(foot.yaw_world);
    const double sn = std::sin(foot.yaw_world);
    for (std::size_t i = 0; i < kFsrCount; ++i) {
      const Eigen::Vector2d& r = fsr_[s][i];
      const Eigen::Vector2d world{foot.position_world.x() + c * r.x() - sn * r.y(),
                                  foot.position_world.y() + sn * r.x() + c * r.y()};
      moment += forces[i] * world;
      total += forces[i];
    }
  }
  out.zmp_valid = false;
  if (total > 0.0) {
    out.cop_world = moment / total;
    out.zmp_world =
        context.expected_zmp_world + filtered(out.cop_world - past.expected_zmp_world,
                                              p.zmp_filter_time, zmp_residual_, have_zmp_residual_);
    out.zmp_valid = out.zmp_world.allFinite();
    if (missing_loaded_foot) flags |= kZmpPartial;
  }
  if (!out.zmp_valid) {
    flags |= kNoZmp;
    out.cop_world = last_zmp_;
    out.zmp_world = last_zmp_;
  }
}

Eigen::Vector3d SensorProcessor::pivotOf(const Past& past) const noexcept {
  const bool left = past.loaded[0];
  const bool right = past.loaded[1];
  if (parameters_.pivot == ComPivot::kSupportFoot) {
    if (left && !right) return past.foot_world[0].position_world;
    if (right && !left) return past.foot_world[1].position_world;
    return 0.5 * (past.foot_world[0].position_world + past.foot_world[1].position_world);
  }
  double ground =
      0.5 * (past.foot_world[0].position_world.z() + past.foot_world[1].position_world.z());
  if (left && !right) ground = past.foot_world[0].position_world.z();
  if (right && !left) ground = past.foot_world[1].position_world.z();
  return {past.target_com_world.x(), past.target_com_world.y(), ground};
}

void SensorProcessor::measureCom(const SensorContext& context, const Past& past,
                                 const LegMeasurement* legs, bool body_angle_usable,
                                 MeasuredState& out, std::uint32_t& flags) noexcept {
  const SensorParameters& p = parameters_;
  // The CoM of frame k-d: from the legs, or tilted about the pivot by the body angles (Fig. 1).
  const bool from_legs = p.com_source == ComSource::kKinematics && legs != nullptr && legs->valid &&
                         legs->com_from_sole_world.allFinite();
  const Eigen::Vector3d pivot = pivotOf(past);
  out.com_tilted_world = from_legs
                             ? Eigen::Vector3d(past.foot_world[index(legs->sole)].position_world +
                                               legs->com_from_sole_world)
                             : Eigen::Vector3d(pivot + bodyRotation(last_body_angle_) *
                                                           (past.target_com_world - pivot));
  const Eigen::Vector2d residual = (out.com_tilted_world - past.target_com_world).head<2>();
  out.com_valid = false;
  if (body_angle_usable) {
    out.com_world = context.target_com_world.head<2>() +
                    filtered(residual, p.com_filter_time, com_residual_, have_com_residual_);
    out.com_valid = out.com_world.allFinite();
  }
  // Its rate: of the legs' residual (not across a change of the sole: the landing error of
  // the new one is a step, not a speed), or from the gyro, d/dt R(phi) (c - q) =
  // R(phi) (w x (c - q)) with roll and pitch only.
  Eigen::Vector2d rate = Eigen::Vector2d::Zero();
  bool rate_valid = (flags & kGyroInvalid) == 0;
  if (p.com_source == ComSource::kKinematics) {
    rate_valid = from_legs && have_leg_residual_ && legs->sole == last_leg_sole_;
    if (rate_valid) rate = (residual - last_leg_residual_) / p.control_period;
    have_leg_residual_ = from_legs;
    if (from_legs) {
      last_leg_residual_ = residual;
      last_leg_sole_ = legs->sole;
    }
  } else {
    const Eigen::Vector3d tilt_rate{last_gyro_.x(), last_gyro_.y(), 0.0};
    rate =
        (bodyRotation(last_body_angle_) * tilt_rate.cross(past.target_com_world - pivot)).head<2>();
  }
  // The gyro's filter runs every frame; the legs' only on the frames that have a rate.
  if (p.com_source == ComSource::kTilt || rate_valid) {
    out.com_velocity_world =
        context.target_com_velocity_world +
        filtered(rate, p.velocity_filter_time, velocity_residual_, have_velocity_residual_);
  }
  out.com_velocity_valid = rate_valid && body_angle_usable && out.com_velocity_world.allFinite();
  if (!out.com_velocity_valid) out.com_velocity_world = context.target_com_velocity_world;
  if (!out.com_valid) {
    flags |= kNoCom;
    out.com_world = last_com_;
    if (!out.com_tilted_world.allFinite()) out.com_tilted_world = past.target_com_world;
  }
}

}  // namespace rstep
