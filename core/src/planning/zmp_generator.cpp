#include "rstep/core/planning/zmp_generator.hpp"

#include <algorithm>
#include <cmath>

namespace rstep {

namespace {

Eigen::Vector2d midpoint(const Footstep& step) noexcept {
  return 0.5 * (step.support_world.position() + step.other_world.position());
}

}  // namespace

Expected<ZmpGenerator> ZmpGenerator::create(const WalkingParameters& parameters) {
  if (auto e = validate(parameters)) return *e;
  return ZmpGenerator(parameters);
}

Eigen::Vector2d ZmpGenerator::singleSupportPoint(const Footstep& step, double tau) const noexcept {
  const WalkingParameters& p = parameters_;
  const double m = p.zmp_margin;
  const double x_min = -(p.foot.back - m);
  const double x_max = p.foot.front - m;
  const double t_ss = static_cast<double>(step.end_frame - step.ss_begin_frame) * p.frame_period;
  const double travel_limit = std::min(p.zmp_x_travel_max, x_max - x_min);
  const double travel = std::clamp(step.speed_robot.x() * t_ss, -travel_limit, travel_limit);
  const double half = 0.5 * std::abs(travel);
  const double x_c = std::clamp(p.zmp_x_offset, x_min + half, x_max - half);
  const double x_foot = x_c + travel * (tau - 0.5);
  // Cubic Bezier (y0, y1, y1, y0), inward offsets; inward is -y for the left foot.
  const double u = 1.0 - tau;
  const double bezier =
      p.zmp_y_transfer * (u * u * u + tau * tau * tau) + 3.0 * p.zmp_y_peak * tau * u;
  const double y_foot = -sign(step.side) * bezier;
  const double c = std::cos(step.support_world.yaw);
  const double s = std::sin(step.support_world.yaw);
  return {step.support_world.x + c * x_foot - s * y_foot,
          step.support_world.y + s * x_foot + c * y_foot};
}

Eigen::Vector2d ZmpGenerator::startPoint(const Footstep& step) const noexcept {
  if (step.kind == Footstep::Kind::kStand) return midpoint(step);
  return singleSupportPoint(step, 0.0);
}

Eigen::Vector2d ZmpGenerator::endPoint(const Footstep& step) const noexcept {
  if (step.kind == Footstep::Kind::kStand) return midpoint(step);
  return singleSupportPoint(step, 1.0);
}

Eigen::Vector2d ZmpGenerator::sample(const PatternGenerator& plan, int index,
                                     std::int64_t frame) const noexcept {
  const Footstep& e = plan.step(index);
  if (frame < e.ss_begin_frame) {
    // Double support: from the previous entry's end point to this entry's start point.
    const Eigen::Vector2d to = startPoint(e);
    if (index == 0) return to;  // no predecessor kept (only before the first frame)
    // The entry's own modifications shifted the buffered samples from begin_frame on by the
    // whole amount (Theorem 1), so the segment starts shifted too (Footstep::modification_world).
    const Eigen::Vector2d from = endPoint(plan.step(index - 1)) + e.modification_world;
    const double t = static_cast<double>(frame - e.begin_frame) /
                     static_cast<double>(e.ss_begin_frame - e.begin_frame);
    return from + std::clamp(t, 0.0, 1.0) * (to - from);
  }
  if (e.kind == Footstep::Kind::kStand) return midpoint(e);
  const double tau = static_cast<double>(frame - e.ss_begin_frame) /
                     static_cast<double>(e.end_frame - e.ss_begin_frame);
  return singleSupportPoint(e, std::clamp(tau, 0.0, 1.0));
}

Eigen::Vector2d ZmpGenerator::referenceAt(const PatternGenerator& plan,
                                          std::int64_t frame) const noexcept {
  const int i = plan.indexAt(frame);
  if (i >= 0) return sample(plan, i, frame);
  const int n = plan.stepCount();
  if (n == 0) return Eigen::Vector2d::Zero();
  if (frame < plan.step(0).begin_frame) return sample(plan, 0, plan.step(0).begin_frame);
  return endPoint(plan.step(n - 1));
}

int ZmpGenerator::fill(const PatternGenerator& plan, std::int64_t first_frame,
                       std::span<double> x_world, std::span<double> y_world) const noexcept {
  const int count = static_cast<int>(std::min(x_world.size(), y_world.size()));
  int i = plan.indexAt(first_frame);
  for (int k = 0; k < count; ++k) {
    const std::int64_t frame = first_frame + k;
    Eigen::Vector2d zmp;
    if (i >= 0) {
      while (i + 1 < plan.stepCount() && frame >= plan.step(i).end_frame) ++i;
      zmp = frame < plan.step(i).end_frame ? sample(plan, i, frame) : referenceAt(plan, frame);
    } else {
      zmp = referenceAt(plan, frame);
      i = plan.indexAt(frame + 1);
    }
    x_world[static_cast<std::size_t>(k)] = zmp.x();
    y_world[static_cast<std::size_t>(k)] = zmp.y();
  }
  return count;
}

}  // namespace rstep
