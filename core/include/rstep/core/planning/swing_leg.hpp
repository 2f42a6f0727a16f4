// The swing foot's trajectory over one step (paper section V-B), and its replanning when the
// landing point is modified during the swing (Algorithm 1 moves the step in flight).
//
// Shape (the authors' robot code, docs/sensors.md): a clamped cubic B-spline through 7
// control points in the plane (forward fraction, height fraction). The five given pairs
//
//   forward fractions (0, .25, .5, .75, 1),  height fractions (.25, .5, 1, .5, .35)
//
// are the interior control points P1..P5; P0 = (0, 0) is the lift-off point and P6 = (1, 0) the
// landing point. That is the reading for which the published "peak about 0.83 of the step
// height" holds: with uniform clamped knots (0,0,0,0, .25, .5, .75, 1,1,1,1) the height spline
// peaks at exactly 5/6 = 0.8333 at u = 0.5 (a test checks it). P0 -> P1 is vertical (the foot
// lifts off without moving forward), P5 -> P6 too (it arrives above the landing point at 0.35 of
// the height and comes straight down): the foot stays high as long as possible. All control
// points have height >= 0, so the curve (inside their convex hull) never goes below the line
// from lift-off to landing.
//
// Time: the spline parameter is u = s(tau), tau = t / T (t since lift-off, T the swing
// duration). s runs at constant speed v = 1 / (1 - r) in the middle and ramps up (and down) over
// a fraction r of the swing at both ends, with speed v (3x^2 - 2x^3), x = tau / r: s'(0) = s'(1)
// = 0 and s''(0) = s''(1) = 0 give zero velocity and acceleration at lift-off and touchdown, and
// a slow lift-off (height ~ t^3), while the middle keeps the spline's timing, so the foot stays
// near its apex for about as long as with the authors' linear timing (a global smoothstep would
// rush through the top and halve the time spent high).
//
// Pose in the world frame, with f(u) the forward fraction and h(u) the height fraction:
//
//   xy(t)  = xy0 + f(u) (xy1 - xy0)
//   z(t)   = z0 + f(u) (z1 - z0) + H h(u) / h_peak    (H: step height; see apex_is_step_height)
//   yaw(t) = yaw0 + f(u) wrap(yaw1 - yaw0)            (the short way round)
//
// Replanning: a new landing pose at time t_r gives the trajectory base(t) + d(t), where base is
// the original spline and d a cubic Hermite correction per coordinate (x, y, z, yaw) on
// [t_r, T] with d(t_r), d'(t_r) such that the pose and the velocity at t_r are the current ones,
// d(T) = landing_new - landing_base and d'(T) = 0. So the foot is continuous in position and
// velocity at t_r, keeps the lift profile of the base, and lands at the new pose at the same
// time T with zero velocity (base'(T) = 0). Any number of replans compose (each one replaces
// the correction, starting from the current state). This replaces the authors' linear ramp,
// which has a velocity jump at t_r and lands with the ramp's velocity.
//
// evaluate(), start() and replan() are noexcept, allocate nothing and run in bounded time.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/foot_pose.hpp"
#include "rstep/core/common/parameter_declaration.hpp"

namespace rstep {

/// The swing foot at one instant.
struct SwingSample {
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();  ///< [m/s]
  double yaw_world = 0;       ///< [rad], continuous (not wrapped) over the swing
  double yaw_rate_world = 0;  ///< [rad/s]
  double phase = 0;           ///< tau = t / T in [0, 1]
};

/// Shape of the swing; docs in the header comment. Defaults: the authors' robot code.
struct SwingParameters {
  /// Forward fractions of P1..P5: finite, in [0, 1], non-decreasing (so the foot never moves
  /// backwards along the step).
  std::array<double, 5> forward_fractions{0.0, 0.25, 0.5, 0.75, 1.0};
  /// Height fractions of P1..P5: finite, >= 0, at least one > 0.
  std::array<double, 5> height_fractions{0.25, 0.5, 1.0, 0.5, 0.35};
  /// true: the apex of the swing is exactly the step height (the height spline is divided by
  /// its peak, 0.8333 with the defaults). false: the authors' convention, the apex is
  /// h_peak * step height (0.83 of it).
  bool apex_is_step_height = true;
  /// r: share of the swing at each end over which the speed ramps up (down), in (0, 0.5].
  double ramp_fraction = 0.2;
};

/// The declaration of every field (parameter_declaration.hpp); validate() adds that the forward
/// fractions do not decrease and that one height fraction is > 0.
template <class V>
void visit(SwingParameters& p, V& v) {
  v.numbers({"forward_fractions", "", Range::closed(0, 1, "in [0, 1], non-decreasing"),
             "forward fractions of the spline's points P1..P5"},
            numbersOf(p.forward_fractions));
  v.numbers({"height_fractions", "", Range::nonNegative(">= 0, one > 0"),
             "height fractions of P1..P5 (of the step height)"},
            numbersOf(p.height_fractions));
  v.flag("apex_is_step_height",
         "the swing's apex is the step height (false: the authors' h_peak x step height)",
         p.apex_is_step_height);
  v.number({"ramp_fraction", "", Range::leftOpen(0, 0.5),
            "share of the swing at each end over which the speed ramps"},
           p.ramp_fraction);
}

/// Refuses a shape that could go backwards or below the ground; names the parameter
/// ("swing.forward_fractions[i]", "swing.height_fractions[i]", "swing.ramp_fraction").
std::optional<Error> validate(const SwingParameters& parameters);

/// One step's swing trajectory. Default-constructed: the default shape, standing at the origin.
class SwingTrajectory {
 public:
  SwingTrajectory() noexcept;
  /// Validates the shape and computes the spline's peak.
  [[nodiscard]] static Expected<SwingTrajectory> create(const SwingParameters& parameters);

  /// Begins a swing of `duration` [s] from `lift_off` to `landing` with apex clearance
  /// `step_height` [m] above the line between them. Refused (false, trajectory unchanged) if a
  /// value is not finite, duration <= 0 or step_height < 0.
  bool start(const FootPose& lift_off, const FootPose& landing, double step_height,
             double duration) noexcept;

  /// Moves the landing pose at time t [s since lift-off], continuing from the trajectory's own
  /// pose and velocity at t. Refused (false, unchanged) if the pose is not finite or t is not in
  /// [0, T) (no time left to go anywhere).
  bool replan(double t, const FootPose& new_landing) noexcept;
  /// The same from a given current pose and velocity (e.g. where the foot really is).
  bool replan(double t, const FootPose& new_landing, const SwingSample& current) noexcept;

  /// The foot at time t [s since lift-off]; t is clamped to [0, T] (NaN counts as 0).
  [[nodiscard]] SwingSample evaluate(double t) const noexcept;

  [[nodiscard]] const FootPose& liftOff() const noexcept { return lift_off_; }
  /// The landing pose after the latest replan.
  [[nodiscard]] const FootPose& landing() const noexcept { return landing_; }
  [[nodiscard]] double duration() const noexcept { return duration_; }
  [[nodiscard]] double stepHeight() const noexcept { return step_height_; }
  /// Whether a replan is active (since the last start()).
  [[nodiscard]] bool replanned() const noexcept { return replanned_; }
  /// Peak of the height spline h(u) over u in [0, 1] (0.8333 for the defaults).
  [[nodiscard]] double peakHeightFraction() const noexcept { return peak_fraction_; }
  /// The shape fractions (f(u), h(u)) and their derivatives d/du at a spline parameter u.
  void shape(double u, double& forward, double& height, double& d_forward,
             double& d_height) const noexcept;

 private:
  explicit SwingTrajectory(const SwingParameters& parameters) noexcept;
  using Vector4 = Eigen::Vector4d;  // (x, y, z, yaw)
  void evaluateBase(double t, Vector4& value, Vector4& rate) const noexcept;

  std::array<Eigen::Vector2d, 7> control_{};     // (forward, height) per control point
  std::array<Eigen::Vector2d, 6> derivative_{};  // control points of d/du (degree 2)
  double peak_fraction_ = 1;
  double height_scale_ = 1;  // 1 / peak, or 1
  double ramp_ = 0.2;

  FootPose lift_off_;
  FootPose landing_;
  FootPose base_landing_;
  double base_yaw_change_ = 0;  // wrap(yaw1 - yaw0) of the base
  double step_height_ = 0;
  double duration_ = 1;

  bool replanned_ = false;
  double replan_time_ = 0;
  Vector4 correction_start_ = Vector4::Zero();       // d(t_r)
  Vector4 correction_rate_start_ = Vector4::Zero();  // d'(t_r)
  Vector4 correction_end_ = Vector4::Zero();         // d(T)
};

/// An angle wrapped to (-pi, pi].
double wrapAngle(double angle) noexcept;

/// The yaw halfway between a and b, the shorter way round: a + wrapAngle(b - a) / 2 [rad] (the
/// heading between two feet, for the torso and for the IMU's axes).
double meanYaw(double a, double b) noexcept;

}  // namespace rstep
