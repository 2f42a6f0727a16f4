// ZMP generator: the reference stays inside the support polygon, moves at constant speed in x
// and along the Bezier in y in single support, fill() equals referenceAt() frame by frame, and
// it turns with the foot.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/planning/walking_parameters.hpp"
#include "rstep/core/planning/zmp_generator.hpp"
#include "walking_test_support.hpp"

namespace rstep {
namespace {

using test::kFrames20s;
using test::kModes;
using test::kPreview;
using test::makeWalker;
using test::Mode;
using test::runWalk;
using test::walking;

TEST(ZmpGenerator, ReferenceStaysInsideTheSupportPolygonAtEveryFrame) {
  const WalkingParameters p;
  for (const Mode& mode : kModes) {
    SCOPED_TRACE(mode.name);
    auto w = makeWalker(p);
    const auto run = runWalk(w, kFrames20s, [&](std::int64_t k) {
      if (k < 50 || k >= 1500) return WalkRequest{0, 0, 0, false};
      return walking(mode.request.x(), mode.request.y(), mode.request.z());
    });
    // Every segment's end points keep zmp_margin to their sole's edges, so does every sample.
    EXPECT_GE(run.min_zmp_inside, p.zmp_margin - 1e-9) << "worst frame " << run.worst_frame;
  }
}

TEST(ZmpGenerator, XMovesAtConstantSpeedAndYFollowsTheBezierInSingleSupport) {
  const WalkingParameters p;
  auto w = makeWalker(p);
  runWalk(w, 800, [](std::int64_t) { return walking(0.2, 0, 0); });
  // A step of the steady state.
  const Footstep* s = nullptr;
  for (int i = 0; i < w.plan.stepCount(); ++i) {
    if (w.plan.step(i).kind == Footstep::Kind::kStep && w.plan.step(i).begin_frame > 850) {
      s = &w.plan.step(i);
      break;
    }
  }
  ASSERT_NE(s, nullptr);
  const double t_ss = p.singleSupportFrames() * p.frame_period;
  const double vx_ss = std::min(0.2, p.zmp_x_travel_max / t_ss);
  double previous_x = 0;
  for (std::int64_t f = s->ss_begin_frame; f < s->end_frame; ++f) {
    const Eigen::Vector2d z = w.zmp.referenceAt(w.plan, f);
    if (f > s->ss_begin_frame) {
      EXPECT_NEAR(z.x() - previous_x, vx_ss * p.frame_period, 1e-12);
    }
    previous_x = z.x();
    const double tau = static_cast<double>(f - s->ss_begin_frame) / p.singleSupportFrames();
    const double u = 1 - tau;
    const double inward =
        p.zmp_y_transfer * (u * u * u + tau * tau * tau) + 3 * p.zmp_y_peak * tau * u;
    EXPECT_NEAR(z.y(), s->support_world.y - sign(s->side) * inward, 1e-12);
  }
  // Double support: a straight line across the feet.
  const Eigen::Vector2d a = w.zmp.referenceAt(w.plan, s->begin_frame);  // the previous end
  const Eigen::Vector2d b = w.zmp.referenceAt(w.plan, s->ss_begin_frame);
  for (std::int64_t f = s->begin_frame; f < s->ss_begin_frame; ++f) {
    const Eigen::Vector2d z = w.zmp.referenceAt(w.plan, f);
    EXPECT_NEAR(test::cross(a, b, z), 0, 1e-12);
  }
  EXPECT_LT(sign(s->side) * (a.y() - b.y()), 0);  // it crosses to the landed foot
}

TEST(ZmpGenerator, FillEqualsReferenceAtFrameByFrame) {
  auto w = makeWalker();
  runWalk(w, 700, [](std::int64_t) { return walking(0.1, 0.05, 0.3); });
  std::vector<double> x(kPreview), y(kPreview);
  ASSERT_EQ(w.zmp.fill(w.plan, w.plan.now() + 1, x, y), kPreview);
  for (int j = 0; j < kPreview; ++j) {
    const Eigen::Vector2d z = w.zmp.referenceAt(w.plan, w.plan.now() + 1 + j);
    EXPECT_EQ(x[static_cast<std::size_t>(j)], z.x());
    EXPECT_EQ(y[static_cast<std::size_t>(j)], z.y());
  }
}

TEST(ZmpGenerator, TurningRotatesTheReferenceWithTheFoot) {
  const WalkingParameters p;
  auto w = makeWalker(p);
  runWalk(w, 900, [](std::int64_t) { return walking(0.15, 0, 0.5); });
  for (int i = 0; i < w.plan.stepCount(); ++i) {
    const Footstep& s = w.plan.step(i);
    if (s.kind != Footstep::Kind::kStep || s.begin_frame <= w.plan.now()) continue;
    // In the foot's own frame the single-support ZMP runs along x at constant y offsets.
    const Pose2 start{w.zmp.singleSupportPoint(s, 0).x(), w.zmp.singleSupportPoint(s, 0).y(), 0};
    const Pose2 end{w.zmp.singleSupportPoint(s, 1).x(), w.zmp.singleSupportPoint(s, 1).y(), 0};
    const Pose2 a = relativePose(s.support_world, start);
    const Pose2 b = relativePose(s.support_world, end);
    EXPECT_NEAR(a.y, b.y, 1e-12);
    EXPECT_NEAR(a.y, -sign(s.side) * p.zmp_y_transfer, 1e-12);
    EXPECT_GT(b.x - a.x, 0);
  }
}

}  // namespace
}  // namespace rstep
