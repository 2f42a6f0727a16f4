// The MPC walking the LIPM plant (mpc/src/mpc_walk.cpp): the requested speed reached within its
// support, both size policies planning the same walk, footsteps moved by a push, fine sampling,
// and turning with the yaw request (feet take the heading, soles never overlap, the ZMP stays in
// the rotated soles).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include "rstep/core/common/polygon.hpp"
#include "rstep/mpc/herdt_mpc.hpp"
#include "rstep/mpc/mpc_walk.hpp"
#include "sanitizer.hpp"

namespace rstep::mpc {
namespace {

MpcWalkOptions walkOptions() {
  MpcWalkOptions o;
  o.velocity = {0.1, 0.0};
  o.duration = 6.0;
  return o;
}

TEST(MpcWalk, ReachesTheRequestedSpeedWithinItsSupport) {
  for (const SizePolicy policy : {SizePolicy::kFixed, SizePolicy::kVarying}) {
    MpcWalkOptions o = walkOptions();
    o.mpc.size_policy = policy;
    const auto r = runMpcWalk(o);
    ASSERT_TRUE(r.hasValue()) << r.error().message();
    const MpcWalkSummary& s = r->summary;
    EXPECT_FALSE(s.fell) << toString(policy);
    EXPECT_EQ(s.failed_solves, 0);
    EXPECT_NEAR(s.mean_velocity_world.x(), 0.1, 0.005);
    EXPECT_NEAR(s.mean_velocity_world.y(), 0.0, 0.005);
    // The commanded ZMP stays in the support region (the feet, their hull in double support)
    // at every plant period, also between the MPC's samples.
    EXPECT_LT(s.max_zmp_violation, 1e-9);
    EXPECT_EQ(s.steps, 6);
    // Footsteps alternate sides and respect the reachable region's lateral bounds.
    for (std::size_t k = 1; k < r->footsteps.size(); ++k) {
      const double dy = r->footsteps[k].ankle_world.y() - r->footsteps[k - 1].ankle_world.y();
      const bool left = r->footsteps[k].phase % 2 == 1;
      EXPECT_GE((left ? dy : -dy), 0.09 - 1e-9);
      EXPECT_LE((left ? dy : -dy), 0.22 + 1e-9);
    }
  }
}

TEST(MpcWalk, FixedAndVaryingPoliciesPlanTheSameWalk) {
  MpcWalkOptions fixed = walkOptions();
  MpcWalkOptions varying = walkOptions();
  varying.mpc.size_policy = SizePolicy::kVarying;
  const auto a = runMpcWalk(fixed);
  const auto b = runMpcWalk(varying);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->frames.size(), b->frames.size());
  for (std::size_t k = 0; k < a->frames.size(); ++k) {
    EXPECT_LT((a->frames[k].com_world - b->frames[k].com_world).norm(), 1e-7) << k;
  }
  // The varying problem changes size, the fixed one does not.
  int fixed_sizes = 0;
  int varying_sizes = 0;
  int last_a = -1;
  int last_b = -1;
  for (std::size_t k = 0; k < a->frames.size(); ++k) {
    if (!a->frames[k].solved) continue;
    fixed_sizes += a->frames[k].variables != last_a;
    varying_sizes += b->frames[k].variables != last_b;
    last_a = a->frames[k].variables;
    last_b = b->frames[k].variables;
  }
  EXPECT_EQ(fixed_sizes, 1);
  EXPECT_GT(varying_sizes, 4);
}

TEST(MpcWalk, MovesTheFootstepsAfterAPush) {
  MpcWalkOptions calm = walkOptions();
  MpcWalkOptions pushed = walkOptions();
  // A forward impulse of 1 N s (dv = 0.19 m/s on 5.3 kg) at the second landing.
  pushed.pushes.push_back({sim::PushKind::kImpulse, 1.6, {1.0, 0.0}, 0.0});
  const auto a = runMpcWalk(calm);
  const auto b = runMpcWalk(pushed);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(b->summary.fell);
  ASSERT_GE(b->footsteps.size(), 3u);
  // The steps after the push land further forward, by themselves.
  EXPECT_GT(b->footsteps[1].ankle_world.x(), a->footsteps[1].ankle_world.x() + 0.01);
  EXPECT_GT(b->footsteps[2].ankle_world.x(), a->footsteps[2].ankle_world.x() + 0.01);
  // ...and the walk returns to the requested speed.
  EXPECT_NEAR(b->summary.mean_velocity_world.x(), 0.1, 0.01);
}

TEST(MpcWalk, FineSamplingWalksToo) {
  // "MPC at 100 Hz" with the 1.6 s horizon sampled at 0.01 s (160 jerks per axis).
  MpcWalkOptions o = walkOptions();
  o.duration = 1.0;  // past the first stance change (0.8 s); 100 solves of 324 variables
  o.mpc.sampling_period = 0.01;
  o.mpc.horizon = 160;
  o.solve_period = 0.01;
  if (test::kSanitized) {  // 8x cheaper under ASan: the same horizon at 0.02 s (164 variables)
    o.mpc.sampling_period = 0.02;
    o.mpc.horizon = 80;
    o.solve_period = 0.02;
  }
  const auto r = runMpcWalk(o);
  ASSERT_TRUE(r.hasValue()) << r.error().message();
  EXPECT_FALSE(r->summary.fell);
  EXPECT_EQ(r->summary.failed_solves, 0);
  EXPECT_LT(r->summary.max_zmp_violation, 1e-9);
}

// The sole of a footstep (left for odd phases) around its ankle, rotated by its yaw [m, world].
std::array<Eigen::Vector2d, 4> sole(const FootRectangle& f, int phase, const Eigen::Vector2d& ankle,
                                    double yaw) {
  const bool left = phase % 2 == 1;
  Rectangle r{ankle.x() - f.back,
              ankle.x() + f.front,
              ankle.y() - (left ? f.inner : f.outer),
              ankle.y() + (left ? f.outer : f.inner),
              yaw,
              ankle};
  return r.corners();
}

// Separating axis test of two rectangles: true if their interiors overlap.
bool overlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  for (const auto* poly : {&a, &b}) {
    for (int e = 0; e < 2; ++e) {
      const Eigen::Vector2d edge = (*poly)[e + 1] - (*poly)[e];
      const Eigen::Vector2d n(-edge.y(), edge.x());
      double a_lo = 1e9, a_hi = -1e9, b_lo = 1e9, b_hi = -1e9;
      for (const Eigen::Vector2d& p : a) {
        a_lo = std::min(a_lo, n.dot(p));
        a_hi = std::max(a_hi, n.dot(p));
      }
      for (const Eigen::Vector2d& p : b) {
        b_lo = std::min(b_lo, n.dot(p));
        b_hi = std::max(b_hi, n.dot(p));
      }
      if (a_hi <= b_lo || b_hi <= a_lo) return false;
    }
  }
  return true;
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Turning (M7): the requests of the preview engine's turning walks, forward and in place, both
// solvers. The feet take the reference heading at their landings, the walk's direction follows
// the heading, the soles of consecutive feet never overlap, and the commanded ZMP stays in the
// rotated soles (their hull in double support), checked here from the footsteps themselves.
TEST(MpcWalk, TurnsWithTheYawRequest) {
  struct Request {
    Eigen::Vector2d v;
    double yaw_rate;
  };
  for (const Request& q :
       {Request{{0.05, 0.0}, 0.3}, Request{{0.0, 0.0}, 0.3}, Request{{0.05, 0.0}, -0.3}}) {
    for (const MpcSolver solver : {MpcSolver::kDense, MpcSolver::kRiccati}) {
      MpcWalkOptions o;
      o.velocity = q.v;
      o.yaw_rate = q.yaw_rate;
      o.duration = 8.0;
      o.mpc.solver = solver;
      const std::string what = std::string(toString(solver)) + " v " + std::to_string(q.v.x()) +
                               " yaw rate " + std::to_string(q.yaw_rate);
      const auto r = runMpcWalk(o);
      ASSERT_TRUE(r.hasValue()) << r.error().message();
      const MpcWalkSummary& s = r->summary;
      EXPECT_FALSE(s.fell) << what;
      EXPECT_EQ(s.failed_solves, 0) << what;
      EXPECT_LT(s.max_zmp_violation, 1e-9) << what;
      ASSERT_EQ(s.steps, 8) << what;
      const FootRectangle& f = o.mpc.foot;
      // Heading: each foot lands with the reference heading at its landing, yaw rate x time
      // (0.24 rad per step, below max_step_yaw, so never clamped); after 7.2 s that is 2.16 rad.
      for (const MpcFootstep& step : r->footsteps) {
        EXPECT_NEAR(step.yaw, q.yaw_rate * step.time, 1e-9) << what << " step " << step.phase;
      }
      const MpcFootstep& last = r->footsteps.back();
      EXPECT_NEAR(last.yaw, q.yaw_rate * 7.2, 1e-9) << what;
      for (std::size_t k = 1; k < r->footsteps.size(); ++k) {
        const MpcFootstep& a = r->footsteps[k - 1];
        const MpcFootstep& b = r->footsteps[k];
        EXPECT_FALSE(
            overlap(sole(f, a.phase, a.ankle_world, a.yaw), sole(f, b.phase, b.ankle_world, b.yaw)))
            << what << " steps " << a.phase << ", " << b.phase;
        // In the frame of the support foot the new one lands on its own side.
        const Eigen::Vector2d d = b.ankle_world - a.ankle_world;
        const double lateral = -std::sin(a.yaw) * d.x() + std::cos(a.yaw) * d.y();
        EXPECT_GE((b.phase % 2 == 1 ? lateral : -lateral), 0.09 - 1e-9) << what;
      }
      // The walk's direction: over the last gait cycle (two steps, 6.39-7.99 s) the mean
      // velocity of an arc points along the heading at its middle, 7.19 s, and its chord is
      // shorter than the arc (0.0496 m/s at 0.05 m/s). The walk lags the heading by less than
      // one step's yaw (0.24 rad): a foot keeps the heading of its landing for its whole step
      // and the next one's reachable polygon is in its frame.
      if (q.v.norm() > 0) {
        const Eigen::Vector2d v = s.mean_velocity_world;
        EXPECT_NEAR(v.norm(), q.v.norm(), 0.01) << what;
        const double lag =
            wrap(q.yaw_rate * 7.19 - std::atan2(v.y(), v.x())) * (q.yaw_rate > 0 ? 1.0 : -1.0);
        EXPECT_GE(lag, 0.0) << what;
        EXPECT_LE(lag, std::abs(q.yaw_rate) * o.mpc.step_period) << what;
      } else {
        EXPECT_LT(s.mean_velocity_world.norm(), 0.01) << what;
        EXPECT_LT(r->frames.back().com_world.norm(), 0.1) << what;  // turns on the spot
      }
      // The ZMP in the rotated soles of the footsteps (the support foot, and the one before it
      // during the double support after a landing), independently of the MPC's own region.
      double outside = 0;
      for (const MpcWalkFrame& frame : r->frames) {
        const int phase = static_cast<int>(std::floor(frame.time / o.mpc.step_period + 1e-9));
        std::array<Eigen::Vector2d, 12> corners;  // up to three soles
        int count = 0;
        const bool double_support =
            phase >= 1 && frame.time - phase * o.mpc.step_period < o.mpc.double_support - 1e-9;
        if (phase == 0 || (phase == 1 && double_support)) {  // standing: both initial feet
          const Eigen::Vector2d left(0.0, o.mpc.lateral_distance);
          for (const auto& c : sole(f, 1, left, 0.0))
            corners[static_cast<std::size_t>(count++)] = c;
          for (const auto& c : sole(f, 2, -left, 0.0))
            corners[static_cast<std::size_t>(count++)] = c;
        }
        // Phase 1's foot is the initial left one.
        const auto footstep = [&](int ph) {
          return ph == 1 ? MpcFootstep{0.0, 1, {0.0, o.mpc.lateral_distance}, 0.0}
                         : r->footsteps[static_cast<std::size_t>(ph - 2)];
        };
        const MpcFootstep now = footstep(std::max(phase, 1));
        for (const Eigen::Vector2d& c : sole(f, now.phase, now.ankle_world, now.yaw)) {
          if (phase > 0) corners[static_cast<std::size_t>(count++)] = c;
        }
        if (phase >= 2 && double_support) {
          const MpcFootstep before = footstep(phase - 1);
          for (const Eigen::Vector2d& c : sole(f, before.phase, before.ankle_world, before.yaw)) {
            corners[static_cast<std::size_t>(count++)] = c;
          }
        }
        std::array<Eigen::Vector2d, 13> hull;
        const int n = convexHull(std::span<const Eigen::Vector2d>(corners.data(), count), hull);
        const double d =
            distanceOutside(std::span<const Eigen::Vector2d>(hull.data(), n), frame.zmp_world);
        outside = std::max(outside, d);
      }
      EXPECT_LT(outside, 1e-9) << what;
      std::cout << what << ": mean velocity " << s.mean_velocity_world.transpose() << ", last yaw "
                << last.yaw << ", ZMP outside " << outside << "\n";
    }
  }
}

}  // namespace
}  // namespace rstep::mpc
