// Parameters of the walking engine's planning layer: the pattern generator (footsteps from a
// speed request) and the ZMP generator (the reference ZMP on those footsteps). docs/walking.md
// lists every one with its unit, default, allowed range and meaning.
//
// Defaults: the authors' robot code where the paper is silent, the Nao's foot (docs/robot.md),
// and rstep's own choices where neither says anything (marked "rstep" in docs/walking.md). One
// deliberate deviation: the double-support ratio (see below).
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "rstep/core/robot/robot_description.hpp"

namespace rstep {

/// Everything the pattern and ZMP generators need. Plain data; check with validate().
/// Frames: "robot" = the current support foot's frame (x forward, y left), "foot" = a sole
/// frame (origin below the ankle), "world" = the fixed ground frame.
struct WalkingParameters {
  // --- Timing -------------------------------------------------------------------------------
  double frame_period = 0.01;   ///< control period dt [s]; must equal the controller's dt
  double step_duration = 0.25;  ///< one step (touch-down to touch-down) [s]; 2 steps = 1 cycle
  /// Share of a step spent in double support. The authors' 0.05 is 12.5 ms, one frame at
  /// 100 Hz: the ZMP would have to cross the 0.06 m between the feet in one frame. 0.2 gives
  /// 5 frames (about 1.2 m/s of ZMP speed across the gap) and leaves 0.2 s of swing.
  double double_support_ratio = 0.2;
  double start_duration = 0.25;  ///< ZMP from between the feet to the first support foot [s]
  double stop_duration = 0.25;   ///< ZMP from the last support foot back between the feet [s]

  // --- Geometry (ankle points, support-foot frame) ------------------------------------------
  double lateral_distance = 0.05;  ///< nominal |y| of each ankle from the centre [m]
  /// Smallest lateral distance between the ankles, measured in the support foot's frame
  /// (landing foot's y, outward positive) [m]. Default: the nominal stance (the authors refuse
  /// lateral modifications that bring the feet closer than nominal). >= the two inner foot
  /// half-widths (parallel feet do not touch), <= 2 lateral_distance.
  double min_lateral_distance = 0.10;
  /// Reachable box of the landing ankle in the support foot's frame [m]: x in
  /// [reach_x_min, reach_x_max], lateral (outward) in [min_lateral_distance, reach_y_max].
  double reach_x_min = -0.08;
  double reach_x_max = 0.13;
  double reach_y_max = 0.22;
  /// Largest yaw of the landing foot relative to the support foot, turning outward [rad];
  /// turning inward (toes together) is not planned.
  double reach_yaw_max = 0.5;
  double step_height = 0.02;  ///< swing foot height [m] (used by the swing leg controller)
  /// Sole outline (left foot; the right one is its mirror image). Defaults: the Nao V5's. Copy it
  /// from the robot description with `parameters.foot = description.feet.outline`.
  FootOutline foot{0.104, 0.054, 0.044, 0.044};

  // --- Speed request ------------------------------------------------------------------------
  double max_speed_forward = 0.30;     ///< [m/s]
  double max_speed_backward = 0.12;    ///< [m/s] (a magnitude)
  double max_speed_sideways = 0.20;    ///< [m/s]
  double max_speed_turn = 1.0;         ///< [rad/s]
  double max_accel_forward = 0.4;      ///< [m/s^2], both directions
  double max_accel_sideways = 0.4;     ///< [m/s^2]
  double max_accel_turn = 2.0;         ///< [rad/s^2]
  double request_time_constant = 0.1;  ///< first-order filter on the request [s]; 0 = none

  // --- Reference ZMP (support-foot frame) ---------------------------------------------------
  double zmp_margin = 0.005;  ///< the ZMP keeps this distance from the sole's edges [m]
  double zmp_x_offset = 0.0;  ///< centre of the ZMP's travel in single support, foot x [m]
  /// Longest travel of the ZMP in x during one single support [m]: vx_ss = min(vx,
  /// zmp_x_travel_max / t_ss), as the authors' robot code does; also bounded by the sole's length.
  double zmp_x_travel_max = 0.16;
  /// Inward offset of the ZMP from the ankle at the start and end of single support [m]
  /// (the cubic Bezier's end points in y).
  /// 0.015 keeps it inside the hull of the FSRs (the inner rear FSR is 0.019 inward), so the
  /// measured ZMP can follow it (a CoP outside that hull reads as on its edge).
  double zmp_y_transfer = 0.015;
  /// Inward offset of the Bezier's two inner control points [m] (the ZMP at mid single
  /// support is at 0.25 transfer + 0.75 peak).
  double zmp_y_peak = 0.0;

  // --- Vetoes for the step modifier ---------------------------------------------------------
  /// A step is vetoed on an axis when it cannot move by this much in the probed direction
  /// (or, without a probe, in either direction) [m].
  double veto_margin = 0.001;

  // --- Derived (valid after validate() succeeds) --------------------------------------------
  [[nodiscard]] int stepFrames() const noexcept;            ///< round(step_duration / dt)
  [[nodiscard]] int doubleSupportFrames() const noexcept;   ///< round(ratio * stepFrames())
  [[nodiscard]] int singleSupportFrames() const noexcept {  ///< the rest of the step
    return stepFrames() - doubleSupportFrames();
  }
  [[nodiscard]] int startFrames() const noexcept;  ///< round(start_duration / dt)
  [[nodiscard]] int stopFrames() const noexcept;   ///< round(stop_duration / dt)
};

/// The declaration of every field read from a file (parameter_declaration.hpp); the foot
/// outline comes from the robot description. Some bounds follow other fields.
template <class V>
void visit(WalkingParameters& p, V& v) {
  const double dt = p.frame_period;
  const FootOutline& f = p.foot;
  const double margin = p.zmp_margin;
  v.number({"frame_period", "s", Range::closed(1e-4, 0.1), "control period; equals preview.dt"},
           p.frame_period);
  v.number({"step_duration", "s", Range::closed(0.05, 2.0),
            "one step, touch-down to touch-down, at least 3 frames (two steps: one cycle)"},
           p.step_duration);
  v.number({"double_support_ratio", "",
            Range::open(0, 1, ">= 1 frame of double and 2 of single support"),
            "share of a step in double support (rstep: 0.2; the authors' 0.05 is one frame)"},
           p.double_support_ratio);
  v.number({"start_duration", "s", Range::closed(dt, 5, "[frame_period, 5]"),
            "the ZMP from between the feet to the first support foot"},
           p.start_duration);
  v.number({"stop_duration", "s", Range::closed(dt, 5, "[frame_period, 5]"),
            "the ZMP from the last support foot back between the feet"},
           p.stop_duration);
  v.number({"lateral_distance", "m", Range::closed(1e-3, 0.5),
            "nominal lateral distance of each ankle from the centre"},
           p.lateral_distance);
  v.number(
      {"min_lateral_distance", "m",
       Range::closed(2 * f.inner, 2 * p.lateral_distance, "[2 foot.inner, 2 lateral_distance]"),
       "smallest lateral distance of the ankles in the support foot's frame"},
      p.min_lateral_distance);
  v.number({"reach_x_min", "m", Range::closed(-1, -1e-3),
            "reachable box of the landing ankle, support-foot frame: backward x"},
           p.reach_x_min);
  v.number({"reach_x_max", "m", Range::closed(1e-3, 1), "reachable box: forward x"}, p.reach_x_max);
  v.number(
      {"reach_y_max", "m", Range::closed(2 * p.lateral_distance + 1e-3, 1, "> 2 lateral_distance"),
       "reachable box: outward lateral distance"},
      p.reach_y_max);
  v.number({"reach_yaw_max", "rad", Range::closed(0, 1.5),
            "largest outward yaw of the landing foot relative to the support foot"},
           p.reach_yaw_max);
  v.number({"step_height", "m", Range::closed(1e-3, 0.2), "swing foot height"}, p.step_height);
  v.number({"max_speed_forward", "m/s", Range::closed(0, 2), "largest forward speed"},
           p.max_speed_forward);
  v.number({"max_speed_backward", "m/s", Range::closed(0, 2), "largest backward speed"},
           p.max_speed_backward);
  v.number({"max_speed_sideways", "m/s", Range::closed(0, 2), "largest sideways speed"},
           p.max_speed_sideways);
  v.number({"max_speed_turn", "rad/s", Range::closed(0, 6.283185307179586, "upper bound 2 pi"),
            "largest turning speed"},
           p.max_speed_turn);
  v.number({"max_accel_forward", "m/s^2", Range::positive(), "rate limit of the requested vx"},
           p.max_accel_forward);
  v.number({"max_accel_sideways", "m/s^2", Range::positive(), "rate limit of vy"},
           p.max_accel_sideways);
  v.number({"max_accel_turn", "rad/s^2", Range::positive(), "rate limit of vtheta"},
           p.max_accel_turn);
  v.number({"request_time_constant", "s", Range::closed(0, 10),
            "first-order filter on the request; 0: none"},
           p.request_time_constant);
  const double half_min = std::min(std::min(f.front, f.back), std::min(f.inner, f.outer));
  v.number({"zmp_margin", "m", Range::closed(0, 0.9 * half_min, "below the smallest sole distance"),
            "the reference ZMP keeps this distance from the sole's edges"},
           p.zmp_margin);
  v.number({"zmp_x_offset", "m",
            Range::closed(-(f.back - margin), f.front - margin, "inside the sole minus zmp_margin"),
            "centre of the ZMP's x travel in single support, foot frame"},
           p.zmp_x_offset);
  v.number({"zmp_x_travel_max", "m", Range::closed(0, 1),
            "longest x travel of the ZMP in one single support (vx_ss = min(vx, travel / t_ss))"},
           p.zmp_x_travel_max);
  v.number({"zmp_y_transfer", "m",
            Range::closed(-(f.outer - margin), f.inner - margin,
                          "inward; inside the sole minus zmp_margin"),
            "inward offset of the ZMP from the ankle at the start and end of single support"},
           p.zmp_y_transfer);
  v.number({"zmp_y_peak", "m",
            Range::closed(-(f.outer - margin), f.inner - margin,
                          "inward; inside the sole minus zmp_margin"),
            "inward offset of the Bezier's inner control points"},
           p.zmp_y_peak);
  v.number({"veto_margin", "m", Range::closed(0, 0.1),
            "a step is vetoed on an axis that cannot move by this much"},
           p.veto_margin);
}

/// The first refused parameter, named "walking.<field>" with its value and the allowed range,
/// e.g. "walking.step_duration = -1: must be finite and in [0.05, 2] (s)".
std::optional<Error> validate(const WalkingParameters& parameters);

}  // namespace rstep
