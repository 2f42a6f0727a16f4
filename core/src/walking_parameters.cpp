#include "rstep/core/walking_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "rstep/core/validation.hpp"

namespace rstep {

namespace {

int framesOf(double duration, double dt) noexcept {
  return static_cast<int>(std::lround(duration / dt));
}

/// The shared checks with the "walking." prefix of this part's names.
std::optional<Error> inRange(const char* name, double value, double lo, double hi,
                             const char* unit) {
  return checkInRange(std::string("walking.") + name, value, lo, hi, unit);
}

std::optional<Error> positive(const char* name, double value, const char* unit) {
  return checkPositive(std::string("walking.") + name, value, unit);
}

}  // namespace

int WalkingParameters::stepFrames() const noexcept { return framesOf(step_duration, frame_period); }
int WalkingParameters::doubleSupportFrames() const noexcept {
  return static_cast<int>(std::lround(double_support_ratio * stepFrames()));
}
int WalkingParameters::startFrames() const noexcept {
  return framesOf(start_duration, frame_period);
}
int WalkingParameters::stopFrames() const noexcept { return framesOf(stop_duration, frame_period); }

std::optional<Error> validate(const WalkingParameters& p) {
  // Timing.
  if (auto e = inRange("frame_period", p.frame_period, 1e-4, 0.1, "s")) return e;
  const double dt = p.frame_period;
  if (auto e = inRange("step_duration", p.step_duration, 0.05, 2.0, "s")) return e;
  if (p.stepFrames() < 3) {
    return Error{"walking.step_duration", formatValue(p.step_duration),
                 "must last at least 3 frames (>= " + formatValue(2.5 * dt) + " s)"};
  }
  if (!std::isfinite(p.double_support_ratio) || p.double_support_ratio <= 0 ||
      p.double_support_ratio >= 1 || p.doubleSupportFrames() < 1 || p.singleSupportFrames() < 2) {
    return Error{"walking.double_support_ratio", formatValue(p.double_support_ratio),
                 "must be in (0, 1) with at least 1 frame of double support and 2 of single "
                 "support (" +
                     std::to_string(p.stepFrames()) + " frames per step)"};
  }
  if (auto e = inRange("start_duration", p.start_duration, dt, 5.0, "s")) return e;
  if (auto e = inRange("stop_duration", p.stop_duration, dt, 5.0, "s")) return e;

  // Foot and geometry.
  if (auto e = inRange("foot.front", p.foot.front, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("foot.back", p.foot.back, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("foot.inner", p.foot.inner, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("foot.outer", p.foot.outer, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("lateral_distance", p.lateral_distance, 1e-3, 0.5, "m")) return e;
  if (auto e = inRange("min_lateral_distance", p.min_lateral_distance, 2 * p.foot.inner,
                       2 * p.lateral_distance, "m; >= 2 foot.inner, <= 2 lateral_distance")) {
    return e;
  }
  if (auto e = inRange("reach_x_min", p.reach_x_min, -1.0, -1e-3, "m")) return e;
  if (auto e = inRange("reach_x_max", p.reach_x_max, 1e-3, 1.0, "m")) return e;
  if (auto e = inRange("reach_y_max", p.reach_y_max, 2 * p.lateral_distance + 1e-3, 1.0,
                       "m; > 2 lateral_distance")) {
    return e;
  }
  if (auto e = inRange("reach_yaw_max", p.reach_yaw_max, 0.0, 1.5, "rad")) return e;
  if (auto e = inRange("step_height", p.step_height, 1e-3, 0.2, "m")) return e;

  // Speed request.
  if (auto e = inRange("max_speed_forward", p.max_speed_forward, 0.0, 2.0, "m/s")) return e;
  if (auto e = inRange("max_speed_backward", p.max_speed_backward, 0.0, 2.0, "m/s")) return e;
  if (auto e = inRange("max_speed_sideways", p.max_speed_sideways, 0.0, 2.0, "m/s")) return e;
  if (auto e = inRange("max_speed_turn", p.max_speed_turn, 0.0, 2 * std::numbers::pi, "rad/s")) {
    return e;
  }
  if (auto e = positive("max_accel_forward", p.max_accel_forward, "m/s^2")) return e;
  if (auto e = positive("max_accel_sideways", p.max_accel_sideways, "m/s^2")) return e;
  if (auto e = positive("max_accel_turn", p.max_accel_turn, "rad/s^2")) return e;
  if (auto e = inRange("request_time_constant", p.request_time_constant, 0.0, 10.0, "s")) {
    return e;
  }

  // Reference ZMP.
  const double half_min =
      std::min(std::min(p.foot.front, p.foot.back), std::min(p.foot.inner, p.foot.outer));
  if (auto e = inRange("zmp_margin", p.zmp_margin, 0.0, 0.9 * half_min,
                       "m; below the smallest sole distance")) {
    return e;
  }
  const double m = p.zmp_margin;
  if (auto e = inRange("zmp_x_offset", p.zmp_x_offset, -(p.foot.back - m), p.foot.front - m,
                       "m; inside the sole minus zmp_margin")) {
    return e;
  }
  if (auto e = inRange("zmp_x_travel_max", p.zmp_x_travel_max, 0.0, 1.0, "m")) return e;
  if (auto e = inRange("zmp_y_transfer", p.zmp_y_transfer, -(p.foot.outer - m), p.foot.inner - m,
                       "m, inward; inside the sole minus zmp_margin")) {
    return e;
  }
  if (auto e = inRange("zmp_y_peak", p.zmp_y_peak, -(p.foot.outer - m), p.foot.inner - m,
                       "m, inward; inside the sole minus zmp_margin")) {
    return e;
  }
  if (auto e = inRange("veto_margin", p.veto_margin, 0.0, 0.1, "m")) return e;
  return std::nullopt;
}

}  // namespace rstep
