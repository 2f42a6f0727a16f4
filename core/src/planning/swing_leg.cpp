#include "rstep/core/planning/swing_leg.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace rstep {
namespace {

// Clamped uniform knots of a cubic B-spline with 7 control points.
constexpr std::array<double, 11> kKnots{0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
constexpr int kDegree = 3;
constexpr int kPoints = 7;

// The knot span k with kKnots[k] <= u < kKnots[k + 1], degree <= k <= kPoints - 1.
int findSpan(double u) noexcept {
  int k = kDegree;
  while (k < kPoints - 1 && u >= kKnots[static_cast<std::size_t>(k + 1)]) ++k;
  return k;
}

// de Boor's algorithm on `points` (degree p, knots kKnots shifted by `knot_offset`).
template <std::size_t N>
Eigen::Vector2d deBoor(const std::array<Eigen::Vector2d, N>& points, int p, int knot_offset,
                       double u) noexcept {
  // Span in the full knot vector; the derivative spline uses kKnots[1..9] (offset 1).
  const int k = findSpan(u) - knot_offset;
  std::array<Eigen::Vector2d, 4> d;
  for (int j = 0; j <= p; ++j)
    d[static_cast<std::size_t>(j)] = points[static_cast<std::size_t>(j + k - p)];
  auto knot = [knot_offset](int i) { return kKnots[static_cast<std::size_t>(i + knot_offset)]; };
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const double left = knot(j + k - p);
      const double span = knot(j + 1 + k - r) - left;
      const double alpha = span > 0 ? (u - left) / span : 0.0;
      const auto jj = static_cast<std::size_t>(j);
      d[jj] = (1.0 - alpha) * d[jj - 1] + alpha * d[jj];
    }
  }
  return d[static_cast<std::size_t>(p)];
}

// Time warp u = s(tau): constant speed in the middle, smooth ramps of length r at both ends
// whose speed follows the cubic smoothstep, s'(tau) = v (3x^2 - 2x^3), x = tau / r, v = 1/(1-r).
void timeWarp(double tau, double r, double& s, double& ds) noexcept {
  const double v = 1.0 / (1.0 - r);
  const bool mirrored = tau > 0.5;
  const double a = mirrored ? 1.0 - tau : tau;
  double value = 0.0;
  if (a < r) {
    const double x = a / r;
    value = v * r * x * x * x * (1.0 - 0.5 * x);
    ds = v * x * x * (3.0 - 2.0 * x);
  } else {
    value = v * (0.5 * r + (a - r));
    ds = v;
  }
  s = mirrored ? 1.0 - value : value;
}

bool finite(const FootPose& pose) noexcept {
  return pose.position_world.allFinite() && std::isfinite(pose.yaw_world);
}

}  // namespace

double meanYaw(double a, double b) noexcept { return a + 0.5 * wrapAngle(b - a); }

double wrapAngle(double angle) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::remainder(angle, kTwoPi);  // [-pi, pi]
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

std::optional<Error> validate(const SwingParameters& p) {
  if (auto e = checkDeclared(p, "swing")) return e;
  double previous = 0.0;
  bool any_height = false;
  for (std::size_t i = 0; i < p.forward_fractions.size(); ++i) {
    const double f = p.forward_fractions[i];
    std::string index = "[";
    index += std::to_string(i);
    index += ']';
    if (f < previous) {
      return Error{"swing.forward_fractions" + index, formatValue(f),
                   "must be finite, in [0, 1] and not below the previous fraction"};
    }
    previous = f;
    any_height = any_height || p.height_fractions[i] > 0.0;
  }
  if (!any_height) {
    return Error{"swing.height_fractions", "all 0", "at least one must be > 0 (no lift)"};
  }
  return std::nullopt;
}

SwingTrajectory::SwingTrajectory() noexcept : SwingTrajectory(SwingParameters{}) {}

Expected<SwingTrajectory> SwingTrajectory::create(const SwingParameters& parameters) {
  if (auto e = validate(parameters)) return *e;
  return SwingTrajectory(parameters);
}

SwingTrajectory::SwingTrajectory(const SwingParameters& parameters) noexcept {
  control_[0] = {0.0, 0.0};
  for (std::size_t i = 0; i < 5; ++i) {
    control_[i + 1] = {parameters.forward_fractions[i], parameters.height_fractions[i]};
  }
  control_[6] = {1.0, 0.0};
  // d/du of a B-spline: degree 2, points 3 (P_{i+1} - P_i) / (t_{i+4} - t_{i+1}).
  for (std::size_t i = 0; i < 6; ++i) {
    const double span = kKnots[i + 4] - kKnots[i + 1];
    derivative_[i] = 3.0 * (control_[i + 1] - control_[i]) / span;
  }
  // Peak of h(u): dense sampling, then golden-section refinement around the best sample.
  constexpr int kSamples = 400;
  double best_u = 0.0;
  double best_h = -1.0;
  for (int i = 0; i <= kSamples; ++i) {
    const double u = static_cast<double>(i) / kSamples;
    const double h = deBoor(control_, kDegree, 0, u).y();
    if (h > best_h) {
      best_h = h;
      best_u = u;
    }
  }
  double lo = std::max(0.0, best_u - 1.0 / kSamples);
  double hi = std::min(1.0, best_u + 1.0 / kSamples);
  for (int i = 0; i < 60; ++i) {
    const double m1 = lo + (hi - lo) * 0.381966011250105;
    const double m2 = hi - (hi - lo) * 0.381966011250105;
    if (deBoor(control_, kDegree, 0, m1).y() < deBoor(control_, kDegree, 0, m2).y()) {
      lo = m1;
    } else {
      hi = m2;
    }
  }
  peak_fraction_ = std::max(best_h, deBoor(control_, kDegree, 0, 0.5 * (lo + hi)).y());
  height_scale_ = parameters.apex_is_step_height ? 1.0 / peak_fraction_ : 1.0;
  ramp_ = parameters.ramp_fraction;
}

void SwingTrajectory::shape(double u, double& forward, double& height, double& d_forward,
                            double& d_height) const noexcept {
  u = u > 0.0 ? std::min(u, 1.0) : 0.0;
  const Eigen::Vector2d value = deBoor(control_, kDegree, 0, u);
  const Eigen::Vector2d rate = deBoor(derivative_, kDegree - 1, 1, u);
  forward = value.x();
  height = value.y();
  d_forward = rate.x();
  d_height = rate.y();
}

bool SwingTrajectory::start(const FootPose& lift_off, const FootPose& landing, double step_height,
                            double duration) noexcept {
  if (!finite(lift_off) || !finite(landing) || !std::isfinite(step_height) || step_height < 0.0 ||
      !std::isfinite(duration) || duration <= 0.0) {
    return false;
  }
  lift_off_ = lift_off;
  landing_ = landing;
  base_landing_ = landing;
  base_yaw_change_ = wrapAngle(landing.yaw_world - lift_off.yaw_world);
  step_height_ = step_height;
  duration_ = duration;
  replanned_ = false;
  replan_time_ = 0.0;
  correction_start_.setZero();
  correction_rate_start_.setZero();
  correction_end_.setZero();
  return true;
}

void SwingTrajectory::evaluateBase(double t, Vector4& value, Vector4& rate) const noexcept {
  const double tau = t / duration_;
  double s = 0.0;
  double ds = 0.0;
  timeWarp(tau, ramp_, s, ds);
  double f = 0.0;
  double h = 0.0;
  double df = 0.0;
  double dh = 0.0;
  shape(s, f, h, df, dh);
  const double du_dt = ds / duration_;
  const Eigen::Vector3d delta = base_landing_.position_world - lift_off_.position_world;
  const double lift = step_height_ * height_scale_;
  value.head<3>() = lift_off_.position_world + f * delta;
  value.z() += lift * h;
  value.w() = lift_off_.yaw_world + f * base_yaw_change_;
  rate.head<3>() = df * du_dt * delta;
  rate.z() += lift * dh * du_dt;
  rate.w() = df * du_dt * base_yaw_change_;
}

SwingSample SwingTrajectory::evaluate(double t) const noexcept {
  t = t > 0.0 ? std::min(t, duration_) : 0.0;
  Vector4 value;
  Vector4 rate;
  evaluateBase(t, value, rate);
  if (replanned_ && t > replan_time_) {
    // Cubic Hermite on [t_r, T]: d(t_r) = d0, d'(t_r) = v0, d(T) = d1, d'(T) = 0.
    const double length = duration_ - replan_time_;
    const double sigma = (t - replan_time_) / length;
    const double s2 = sigma * sigma;
    const double s3 = s2 * sigma;
    const double h00 = 2 * s3 - 3 * s2 + 1;
    const double h10 = s3 - 2 * s2 + sigma;
    const double h01 = -2 * s3 + 3 * s2;
    const double dh00 = (6 * s2 - 6 * sigma) / length;
    const double dh10 = (3 * s2 - 4 * sigma + 1);  // times length / length
    const double dh01 = (-6 * s2 + 6 * sigma) / length;
    value +=
        h00 * correction_start_ + h10 * length * correction_rate_start_ + h01 * correction_end_;
    rate += dh00 * correction_start_ + dh10 * correction_rate_start_ + dh01 * correction_end_;
  } else if (replanned_) {
    value += correction_start_;
    rate += correction_rate_start_;
  }
  SwingSample sample;
  sample.position_world = value.head<3>();
  sample.velocity_world = rate.head<3>();
  sample.yaw_world = value.w();
  sample.yaw_rate_world = rate.w();
  sample.phase = t / duration_;
  return sample;
}

bool SwingTrajectory::replan(double t, const FootPose& new_landing) noexcept {
  if (!(t >= 0.0) || t >= duration_) return false;
  return replan(t, new_landing, evaluate(t));
}

bool SwingTrajectory::replan(double t, const FootPose& new_landing,
                             const SwingSample& current) noexcept {
  if (!(t >= 0.0) || t >= duration_ || !finite(new_landing) ||
      !current.position_world.allFinite() || !current.velocity_world.allFinite() ||
      !std::isfinite(current.yaw_world) || !std::isfinite(current.yaw_rate_world)) {
    return false;
  }
  Vector4 value;
  Vector4 rate;
  evaluateBase(t, value, rate);
  correction_start_.head<3>() = current.position_world - value.head<3>();
  correction_start_.w() = current.yaw_world - value.w();
  correction_rate_start_.head<3>() = current.velocity_world - rate.head<3>();
  correction_rate_start_.w() = current.yaw_rate_world - rate.w();
  const double base_end_yaw = lift_off_.yaw_world + base_yaw_change_;
  correction_end_.head<3>() = new_landing.position_world - base_landing_.position_world;
  correction_end_.w() = wrapAngle(new_landing.yaw_world - base_end_yaw);
  replan_time_ = t;
  replanned_ = true;
  landing_ = new_landing;
  return true;
}

}  // namespace rstep
