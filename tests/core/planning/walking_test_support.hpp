// Helpers of the walking tests: a plan and its ZMP generator built in code, runs over many
// frames that record every footstep, and the geometry of the soles (independent of core/src).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/planning/walking_parameters.hpp"
#include "rstep/core/planning/zmp_generator.hpp"

namespace rstep::test {

inline constexpr int kPreview = 100;            // N of the default controller
inline constexpr int kHorizon = kPreview + 10;  // what the engine asks for

struct Walker {
  PatternGenerator plan;
  ZmpGenerator zmp;
};

inline Walker makeWalker(const WalkingParameters& p = {}, int horizon = kHorizon) {
  auto plan = PatternGenerator::create(p, horizon);
  auto zmp = ZmpGenerator::create(p);
  EXPECT_TRUE(plan.hasValue());
  EXPECT_TRUE(zmp.hasValue());
  return {std::move(plan).value(), std::move(zmp).value()};
}

/// The corners of a sole, world frame, counter-clockwise.
inline std::array<Eigen::Vector2d, 4> soleCorners(const FootOutline& foot, const Pose2& pose,
                                                  Side side) {
  const double y_left = side == Side::kLeft ? foot.outer : foot.inner;     // +y edge
  const double y_right = side == Side::kLeft ? -foot.inner : -foot.outer;  // -y edge
  const std::array<Eigen::Vector2d, 4> local{
      Eigen::Vector2d(-foot.back, y_right), Eigen::Vector2d(foot.front, y_right),
      Eigen::Vector2d(foot.front, y_left), Eigen::Vector2d(-foot.back, y_left)};
  std::array<Eigen::Vector2d, 4> world;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (std::size_t i = 0; i < 4; ++i) {
    world[i] = Eigen::Vector2d(pose.x + c * local[i].x() - s * local[i].y(),
                               pose.y + s * local[i].x() + c * local[i].y());
  }
  return world;
}

inline double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

/// Convex hull (Andrew's monotone chain), counter-clockwise.
inline std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

/// Signed distance of p inside a counter-clockwise convex polygon (> 0 inside).
inline double insideDistance(const std::vector<Eigen::Vector2d>& polygon,
                             const Eigen::Vector2d& p) {
  double d = 1e9;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const Eigen::Vector2d edge = (b - a).normalized();
    d = std::min(d, edge.x() * (p - a).y() - edge.y() * (p - a).x());
  }
  return d;
}

/// The support polygon at a frame: the support sole in single support, the hull of both
/// soles otherwise.
inline std::vector<Eigen::Vector2d> supportPolygon(const FootOutline& foot, const Stance& stance) {
  std::vector<Eigen::Vector2d> points;
  const auto add = [&](const Pose2& pose, Side side) {
    for (const auto& c : soleCorners(foot, pose, side)) points.push_back(c);
  };
  if (stance.phase == Phase::kSingleSupport) {
    add(stance.support == Side::kLeft ? stance.left_world : stance.right_world, stance.support);
  } else {
    add(stance.left_world, Side::kLeft);
    add(stance.right_world, Side::kRight);
  }
  return convexHull(points);
}

/// Separating-axis test: do two soles overlap?
inline bool solesOverlap(const std::array<Eigen::Vector2d, 4>& a,
                         const std::array<Eigen::Vector2d, 4>& b) {
  for (const auto* poly : {&a, &b}) {
    for (std::size_t i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % 4] - (*poly)[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
      for (const auto& p : a) amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b) bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      if (amax <= bmin || bmax <= amin) return false;
    }
  }
  return true;
}

/// Everything a run saw.
struct Run {
  std::map<std::int64_t, Footstep> steps;  // every entry, by id, as last seen
  std::vector<WalkState> states;           // per frame
  std::vector<Eigen::Vector3d> commanded;  // per frame
  double min_zmp_inside = 1e9;             // smallest distance of the ZMP inside the polygon
  std::int64_t worst_frame = -1;
};

/// Runs `frames` frames from frame 0 with the request of each frame; checks, at each frame k,
/// the ZMP of frame k + N (what goes to the controller) against the polygon of that frame.
inline Run runWalk(Walker& w, int frames, const std::function<WalkRequest(std::int64_t)>& request,
                   const std::function<void(Walker&, std::int64_t)>& each = {}) {
  Run run;
  w.plan.reset(Pose2{}, 0);
  for (std::int64_t k = 0; k < frames; ++k) {
    w.plan.update(k, request(k));
    if (each) each(w, k);
    for (int i = 0; i < w.plan.stepCount(); ++i) run.steps[w.plan.step(i).id] = w.plan.step(i);
    run.states.push_back(w.plan.state());
    run.commanded.push_back(w.plan.commandedSpeed());
    for (const std::int64_t f : {k, k + kPreview}) {
      const Stance stance = w.plan.stanceAt(f);
      EXPECT_NE(stance.step, nullptr) << "frame " << f << " not in the timeline at " << k;
      if (stance.step == nullptr) continue;
      const double inside = insideDistance(supportPolygon(w.plan.parameters().foot, stance),
                                           w.zmp.referenceAt(w.plan, f));
      if (inside < run.min_zmp_inside) {
        run.min_zmp_inside = inside;
        run.worst_frame = f;
      }
    }
  }
  return run;
}

/// The landings of a run, in order.
inline std::vector<Footstep> landings(const Run& run) {
  std::vector<Footstep> out;
  for (const auto& [id, step] : run.steps) {
    if (step.landing) out.push_back(step);
  }
  return out;
}

/// 20 s of frames at the default frame period (10 ms).
inline constexpr int kFrames20s = 2000;

/// A request to walk at (vx, vy, vt).
inline WalkRequest walking(double vx, double vy, double vt) { return {vx, vy, vt, true}; }

/// The requests of the 20 s walks, with start and stop, over which the feet and the ZMP are
/// checked (the pattern generator's and the ZMP generator's tests).
struct Mode {
  const char* name;
  Eigen::Vector3d request;
};
inline const Mode kModes[] = {
    {"forward", {0.1, 0, 0}},
    {"forward max", {0.3, 0, 0}},
    {"backward max", {-0.12, 0, 0}},
    {"sideways left", {0, 0.05, 0}},
    {"sideways right max", {0, -0.2, 0}},
    {"turn left", {0, 0, 0.3}},
    {"turn right max", {0, 0, -1.0}},
    {"in place", {0, 0, 0}},
    {"curve", {0.15, 0.05, 0.4}},
    {"everything", {0.3, -0.2, 1.0}},
    {"opposite leads", {0.1, 0.1, -0.6}},
};

}  // namespace rstep::test
