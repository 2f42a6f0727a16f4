// Pattern generator: properties of the plan (average speeds, limits, states, no crossing),
// modifications and vetoes, the deferral of a vetoed step by Algorithm 1.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "rstep/core/control/preview_gains.hpp"
#include "rstep/core/control/step_modifier.hpp"
#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/planning/walking_parameters.hpp"
#include "rstep/core/planning/zmp_generator.hpp"
#include "walking_test_support.hpp"

namespace rstep {
namespace {

using test::kFrames20s;
using test::kHorizon;
using test::kModes;
using test::kPreview;
using test::landings;
using test::makeWalker;
using test::Mode;
using test::runWalk;
using test::Walker;
using test::walking;

// ---- Standing, starting, walking, stopping ---------------------------------------------------

TEST(PatternGenerator, StandsUntilAskedToWalkWithTheZmpBetweenTheFeet) {
  auto w = makeWalker();
  const auto run = runWalk(w, 500, [](std::int64_t) { return WalkRequest{0, 0, 0, false}; });
  EXPECT_EQ(w.plan.state(), WalkState::kStanding);
  EXPECT_EQ(w.plan.stepCount(), 1);
  EXPECT_TRUE(w.zmp.referenceAt(w.plan, 600).isZero(1e-15));
  const Stance stance = w.plan.stanceAt(600);
  EXPECT_EQ(stance.phase, Phase::kStanding);
  EXPECT_NEAR(stance.left_world.y, 0.05, 1e-15);
  EXPECT_NEAR(stance.right_world.y, -0.05, 1e-15);
  EXPECT_GT(run.min_zmp_inside, 0.04);
}

TEST(PatternGenerator, GoesThroughStartWalkStopStandInOrder) {
  auto w = makeWalker();
  const auto run = runWalk(w, kFrames20s, [](std::int64_t k) {
    return k < 50 ? WalkRequest{0, 0, 0, false}
                  : (k < 1500 ? walking(0.1, 0, 0) : WalkRequest{0, 0, 0, false});
  });
  std::vector<WalkState> order;
  for (const WalkState s : run.states) {
    if (order.empty() || order.back() != s) order.push_back(s);
  }
  const std::vector<WalkState> expected{WalkState::kStanding, WalkState::kStarting,
                                        WalkState::kWalking, WalkState::kStopping,
                                        WalkState::kStanding};
  EXPECT_EQ(order, expected);
  // Standing at the end with the feet together (parallel, nominal distance) and the ZMP
  // between them.
  const Stance stance = w.plan.stanceAt(w.plan.now());
  EXPECT_EQ(stance.phase, Phase::kStanding);
  const Pose2 rel = relativePose(stance.right_world, stance.left_world);
  EXPECT_NEAR(rel.x, 0, 1e-12);
  EXPECT_NEAR(rel.y, 0.10, 1e-12);
  EXPECT_NEAR(rel.yaw, 0, 1e-12);
  const Eigen::Vector2d mid = 0.5 * (stance.left_world.position() + stance.right_world.position());
  EXPECT_TRUE(w.zmp.referenceAt(w.plan, w.plan.now()).isApprox(mid, 1e-12));
  EXPECT_GT(run.min_zmp_inside, w.plan.parameters().zmp_margin - 1e-9);
  // Started after the horizon: the samples already planned (standing) were not changed.
  EXPECT_EQ(run.states[static_cast<std::size_t>(50 + kHorizon - 1)], WalkState::kStarting);
}

TEST(PatternGenerator, TheLeadingFootStepsFirst) {
  struct Case {
    WalkRequest request;
    Side first_swing;
  };
  for (const Case& c :
       {Case{walking(0, 0.1, 0), Side::kLeft}, Case{walking(0, -0.1, 0), Side::kRight},
        Case{walking(0, 0, 0.5), Side::kLeft}, Case{walking(0, 0, -0.5), Side::kRight}}) {
    auto w = makeWalker();
    const auto run = runWalk(w, 400, [&](std::int64_t) { return c.request; });
    const auto steps = landings(run);
    ASSERT_FALSE(steps.empty());
    EXPECT_EQ(steps.front().side, c.first_swing);
    // The first (opening) step of the leading foot opens: lateral or yaw beyond nominal.
    for (const Footstep& s : steps) {
      const Pose2 rel = relativePose(s.other_world, s.support_world);
      const double lateral = sign(s.side) * rel.y;
      EXPECT_GE(lateral, 0.10 - 1e-12);
      if (s.side != c.first_swing) {
        EXPECT_NEAR(lateral, 0.10, 1e-12);  // the following foot closes
        EXPECT_NEAR(rel.yaw, 0, 1e-12);
      }
    }
  }
}

// ---- Average speeds --------------------------------------------------------------------------

struct SpeedCase {
  const char* name;
  Eigen::Vector3d request;
};

/// Average speed of the footsteps between two same-side landings after the speed has settled,
/// in the frame of the first of them; yaw rate directly.
Eigen::Vector3d averageSpeed(const std::vector<Footstep>& steps, double dt) {
  // Steps of one side, from 5 s on.
  const Footstep* first = nullptr;
  const Footstep* last = nullptr;
  for (const Footstep& s : steps) {
    if (s.side != Side::kLeft || s.kind != Footstep::Kind::kStep || s.begin_frame < 500) continue;
    if (first == nullptr) first = &s;
    last = &s;
  }
  if (first == nullptr || first == last) return Eigen::Vector3d::Constant(std::nan(""));
  const double t = static_cast<double>(last->begin_frame - first->begin_frame) * dt;
  return {(last->support_world.x - first->support_world.x) / t,
          (last->support_world.y - first->support_world.y) / t,
          (last->support_world.yaw - first->support_world.yaw) / t};
}

TEST(PatternGenerator, AverageSpeedOfTheFootstepsEqualsTheRequest) {
  for (const SpeedCase& c :
       {SpeedCase{"forward", {0.1, 0, 0}}, SpeedCase{"backward", {-0.08, 0, 0}},
        SpeedCase{"sideways", {0, 0.05, 0}}, SpeedCase{"sideways right", {0, -0.05, 0}},
        SpeedCase{"in place", {0, 0, 0}}}) {
    SCOPED_TRACE(c.name);
    auto w = makeWalker();
    const auto run = runWalk(w, kFrames20s, [&](std::int64_t) {
      return walking(c.request.x(), c.request.y(), c.request.z());
    });
    const Eigen::Vector3d v = averageSpeed(landings(run), 0.01);
    EXPECT_NEAR(v.x(), c.request.x(), 1e-9);
    EXPECT_NEAR(v.y(), c.request.y(), 1e-9);
    EXPECT_NEAR(v.z(), 0, 1e-12);
  }
}

TEST(PatternGenerator, AverageYawRateEqualsTheRequestWhenTurning) {
  for (const SpeedCase& c : {SpeedCase{"in place", {0, 0, 0.3}}, SpeedCase{"right", {0, 0, -0.3}},
                             SpeedCase{"while walking", {0.1, 0, 0.3}}}) {
    SCOPED_TRACE(c.name);
    auto w = makeWalker();
    const auto run = runWalk(w, kFrames20s, [&](std::int64_t) {
      return walking(c.request.x(), c.request.y(), c.request.z());
    });
    const auto steps = landings(run);
    const Eigen::Vector3d v = averageSpeed(steps, 0.01);
    EXPECT_NEAR(v.z(), c.request.z(), 1e-9);
    // Walking forward while turning: the path is a circle of radius vx / vtheta; the speed
    // along it (chord over time, about 12 s of path) is close to vx.
    if (c.request.x() != 0) {
      // The robot's forward speed in its own frame, step by step, equals vx.
      for (const Footstep& s : steps) {
        if (s.kind != Footstep::Kind::kStep || s.begin_frame < 500 || s.side != Side::kRight)
          continue;
        const Pose2 rel = relativePose(s.other_world, s.support_world);
        EXPECT_NEAR(rel.x, c.request.x() * 0.25, 1e-9);  // the closing step: no yaw term
      }
    } else {
      // In place: the feet stay near where they were (a bounded circle, no drift).
      for (const Footstep& s : steps) {
        EXPECT_LT(s.support_world.position().norm(), 0.3);
      }
    }
  }
}

// ---- Limits ----------------------------------------------------------------------------------

TEST(PatternGenerator, SpeedLimitsAreRespected) {
  const WalkingParameters p;
  for (const SpeedCase& c : {SpeedCase{"forward", {10, 0, 0}}, SpeedCase{"backward", {-10, 0, 0}},
                             SpeedCase{"left", {0, 10, 0}}, SpeedCase{"right", {0, -10, 0}},
                             SpeedCase{"turn", {0, 0, 10}}, SpeedCase{"all", {10, 10, 10}}}) {
    SCOPED_TRACE(c.name);
    auto w = makeWalker(p);
    const auto run = runWalk(w, kFrames20s, [&](std::int64_t) {
      return walking(c.request.x(), c.request.y(), c.request.z());
    });
    for (const Eigen::Vector3d& v : run.commanded) {
      EXPECT_LE(v.x(), p.max_speed_forward + 1e-12);
      EXPECT_GE(v.x(), -p.max_speed_backward - 1e-12);
      EXPECT_LE(std::abs(v.y()), p.max_speed_sideways + 1e-12);
      EXPECT_LE(std::abs(v.z()), p.max_speed_turn + 1e-12);
    }
    const Eigen::Vector3d v = averageSpeed(landings(run), p.frame_period);
    if (c.request.z() == 0) {
      EXPECT_LE(v.x(), p.max_speed_forward + 1e-9);
      EXPECT_GE(v.x(), -p.max_speed_backward - 1e-9);
      EXPECT_LE(std::abs(v.y()), p.max_speed_sideways + 1e-9);
    }
    EXPECT_LE(std::abs(v.z()), p.max_speed_turn + 1e-9);
    // Single limits are reached.
    if (c.request.y() == 0 && c.request.z() == 0) {
      EXPECT_NEAR(v.x(), c.request.x() > 0 ? p.max_speed_forward : -p.max_speed_backward, 1e-9);
    }
  }
}

TEST(PatternGenerator, AccelerationLimitsAreRespected) {
  const WalkingParameters p;
  auto w = makeWalker(p);
  // Jumps of the request, both ways, and a stop.
  const auto run = runWalk(w, kFrames20s, [](std::int64_t k) {
    if (k < 300) return walking(0.3, 0.2, 1.0);
    if (k < 600) return walking(-0.12, -0.2, -1.0);
    if (k < 900) return walking(0.3, 0, 0);
    return WalkRequest{0, 0, 0, false};
  });
  const Eigen::Vector3d a(p.max_accel_forward, p.max_accel_sideways, p.max_accel_turn);
  for (std::size_t k = 1; k < run.commanded.size(); ++k) {
    const Eigen::Vector3d dv = run.commanded[k] - run.commanded[k - 1];
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(dv(i)), a(i) * p.frame_period + 1e-12) << k;
  }
  // From step to step, the planned speed changes by at most a T.
  const auto steps = landings(run);
  const double t = p.stepFrames() * p.frame_period;
  for (std::size_t i = 1; i < steps.size(); ++i) {
    if (steps[i].kind != Footstep::Kind::kStep || steps[i - 1].kind != Footstep::Kind::kStep)
      continue;
    const Eigen::Vector3d dv = steps[i].speed_robot - steps[i - 1].speed_robot;
    for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(dv(j)), a(j) * t + 1e-12);
  }
  EXPECT_EQ(w.plan.state(), WalkState::kStanding);
}

// ---- Feet over 20 s walks in every mode (test::kModes), with start and stop ------------------

TEST(PatternGenerator, FeetNeverCrossNorCollide) {
  const WalkingParameters p;
  for (const Mode& mode : kModes) {
    SCOPED_TRACE(mode.name);
    auto w = makeWalker(p);
    const auto run = runWalk(w, kFrames20s, [&](std::int64_t k) {
      if (k < 50 || k >= 1500) return WalkRequest{0, 0, 0, false};
      return walking(mode.request.x(), mode.request.y(), mode.request.z());
    });
    const auto steps = landings(run);
    EXPECT_GT(steps.size(), 20u);
    for (const Footstep& s : steps) {
      const Pose2 rel = relativePose(s.other_world, s.support_world);
      const double lateral = sign(s.side) * rel.y;  // in the support foot's frame
      EXPECT_GE(lateral, p.min_lateral_distance - 1e-12) << "step " << s.id;
      EXPECT_LE(lateral, p.reach_y_max + 1e-12);
      EXPECT_GE(rel.x, p.reach_x_min - 1e-12);
      EXPECT_LE(rel.x, p.reach_x_max + 1e-12);
      EXPECT_LE(sign(s.side) * rel.yaw, p.reach_yaw_max + 1e-12);
      EXPECT_GE(sign(s.side) * rel.yaw, -1e-12);  // never toes in
      EXPECT_FALSE(test::solesOverlap(test::soleCorners(p.foot, s.support_world, s.side),
                                      test::soleCorners(p.foot, s.other_world, opposite(s.side))))
          << "step " << s.id;
    }
    EXPECT_EQ(w.plan.state(), WalkState::kStanding);
  }
}

// ---- Modifications and vetoes ----------------------------------------------------------------

/// The first future landing (a step, not a start) of the plan.
int nextLanding(const PatternGenerator& plan) {
  for (int i = 0; i < plan.stepCount(); ++i) {
    const Footstep& s = plan.step(i);
    if (s.landing && s.begin_frame > plan.now()) return i;
  }
  return -1;
}

TEST(PatternGenerator, ModificationMovesThatStepAndEveryLaterOneAndTheZmpFollows) {
  auto w = makeWalker();
  runWalk(w, 700, [](std::int64_t) { return walking(0.1, 0, 0); });
  const int k = nextLanding(w.plan);
  ASSERT_GE(k, 1);
  std::vector<Footstep> before;
  for (int i = 0; i < w.plan.stepCount(); ++i) before.push_back(w.plan.step(i));
  const std::int64_t last = w.plan.now() + kHorizon;
  std::vector<Eigen::Vector2d> zmp_before;
  for (std::int64_t f = w.plan.now(); f <= last; ++f)
    zmp_before.push_back(w.zmp.referenceAt(w.plan, f));

  const Footstep& target = w.plan.step(k);
  const auto result = w.plan.applyModification(target.id, 0, 0.01);
  ASSERT_TRUE(result);
  EXPECT_EQ(result.amount, 0.01);
  EXPECT_EQ(result.veto, kVetoNone);
  for (int i = 0; i < w.plan.stepCount(); ++i) {
    const Footstep& now = w.plan.step(i);
    const Footstep& old = before[static_cast<std::size_t>(i)];
    EXPECT_EQ(now.id, old.id);
    EXPECT_NEAR(now.support_world.x - old.support_world.x, i >= k ? 0.01 : 0.0, 1e-15);
    EXPECT_EQ(now.support_world.y, old.support_world.y);
    EXPECT_NEAR(now.other_world.x - old.other_world.x, i > k ? 0.01 : 0.0, 1e-15);
  }
  // The ZMP: unchanged before the landing, shifted by the whole amount from the landing on
  // (its double support too: the preview buffer's Theorem-1 shift, Footstep::modification_world).
  const Footstep& moved = w.plan.step(k);
  EXPECT_NEAR(moved.modification_world.x(), 0.01, 1e-15);
  EXPECT_EQ(moved.modification_world.y(), 0.0);
  for (std::int64_t f = w.plan.now(); f <= last; ++f) {
    const Eigen::Vector2d dz =
        w.zmp.referenceAt(w.plan, f) - zmp_before[static_cast<std::size_t>(f - w.plan.now())];
    EXPECT_NEAR(dz.y(), 0, 1e-15);
    EXPECT_NEAR(dz.x(), f < moved.begin_frame ? 0.0 : 0.01, 1e-12) << f;
  }
  // Later planning continues from the moved steps.
  const Footstep last_before = w.plan.step(w.plan.stepCount() - 1);
  const std::int64_t resume = w.plan.now() + 1;
  for (std::int64_t f = resume; f < resume + 100; ++f) w.plan.update(f, walking(0.1, 0, 0));
  const Footstep& newest = w.plan.step(w.plan.stepCount() - 1);
  EXPECT_GT(newest.id, last_before.id);
  const Pose2 rel = relativePose(newest.other_world, newest.support_world);
  EXPECT_NEAR(rel.x, 0.025, 1e-12);
}

TEST(PatternGenerator, ModificationsOfUnknownOrLandedStepsAreRefused) {
  auto w = makeWalker();
  runWalk(w, 700, [](std::int64_t) { return walking(0.1, 0, 0); });
  const auto unknown = w.plan.applyModification(123456, 0, 0.01);
  EXPECT_FALSE(unknown);
  EXPECT_EQ(unknown.veto, kVetoNotPlanned);
  const int current = w.plan.indexAt(w.plan.now());
  ASSERT_GE(current, 0);
  const auto landed = w.plan.applyModification(w.plan.step(current).id, 0, 0.01);
  EXPECT_FALSE(landed);
  EXPECT_EQ(landed.veto, kVetoNotPlanned);
  const int k = nextLanding(w.plan);
  EXPECT_EQ(w.plan.applyModification(w.plan.step(k).id, 2, 0.01).veto, kVetoBadAmount);
  EXPECT_EQ(w.plan.applyModification(w.plan.step(k).id, 0, std::nan("")).veto, kVetoBadAmount);
  // A start is no landing: the foot is already on the ground.
  auto s = makeWalker();
  s.plan.reset(Pose2{}, 0);
  s.plan.update(0, walking(0.1, 0, 0));
  ASSERT_EQ(s.plan.step(1).kind, Footstep::Kind::kStart);
  EXPECT_FALSE(s.plan.applyModification(s.plan.step(1).id, 0, 0.01));
}

TEST(PatternGenerator, VetoesFromKinematicLimits) {
  const WalkingParameters p;
  auto w = makeWalker(p);
  runWalk(w, 700, [](std::int64_t) { return walking(0.1, 0, 0); });
  const int k = nextLanding(w.plan);
  const Footstep s = w.plan.step(k);
  const double out = sign(s.side);  // world y outward for that foot (yaw 0 here)
  // At the nominal (= minimum) lateral distance: inward too close, far inward crossing,
  // outward allowed up to the reach.
  EXPECT_EQ(w.plan.vetoFor(s.id, 1, -out * 0.01), kVetoTooClose);
  EXPECT_EQ(w.plan.vetoFor(s.id, 1, -out * 0.2), kVetoTooClose | kVetoCrossing);
  EXPECT_EQ(w.plan.vetoFor(s.id, 1, out * 0.02), kVetoNone);
  EXPECT_EQ(w.plan.vetoFor(s.id, 1, out * 0.2), kVetoOutsideReach);
  // x: the step is 0.025 ahead of its support; the box is [-0.08, 0.13].
  EXPECT_EQ(w.plan.vetoFor(s.id, 0, 0.05), kVetoNone);
  EXPECT_EQ(w.plan.vetoFor(s.id, 0, 0.2), kVetoOutsideReach);
  EXPECT_EQ(w.plan.vetoFor(s.id, 0, -0.2), kVetoOutsideReach);
  const auto range_y = w.plan.modificationRange(s.id, 1);
  EXPECT_NEAR(out > 0 ? range_y[0] : -range_y[1], 0, 1e-12);  // no room inward
  EXPECT_NEAR(out > 0 ? range_y[1] : -range_y[0], p.reach_y_max - 0.10, 1e-12);
  const auto range_x = w.plan.modificationRange(s.id, 0);
  EXPECT_NEAR(range_x[0], p.reach_x_min - 0.025, 1e-12);
  EXPECT_NEAR(range_x[1], p.reach_x_max - 0.025, 1e-12);

  // The step modifier's list: without a probe, y is vetoed (at its inward limit), x is not;
  // a probe outward lifts the y veto, inward keeps it.
  std::array<PlannedStep, 16> planned{};
  const int n = w.plan.plannedSteps(planned);
  ASSERT_GE(n, 3);
  for (int i = 0; i < n; ++i) {
    const auto& ps = planned[static_cast<std::size_t>(i)];
    const Footstep& st = w.plan.step(w.plan.indexOf(ps.id));
    EXPECT_EQ(ps.begin_frame, st.begin_frame);
    EXPECT_GT(ps.begin_frame, w.plan.now());
    if (i > 0) {
      EXPECT_GT(ps.begin_frame, planned[static_cast<std::size_t>(i - 1)].begin_frame);
    }
    EXPECT_FALSE(ps.veto[0]);
    EXPECT_TRUE(ps.veto[1]);
  }
  EXPECT_EQ(planned[0].id, s.id);
  w.plan.plannedSteps(planned, Eigen::Vector2d(0.0, out * 0.01));
  EXPECT_FALSE(planned[0].veto[1]);
  w.plan.plannedSteps(planned, Eigen::Vector2d(0.3, -out * 0.01));
  EXPECT_TRUE(planned[0].veto[0]);
  EXPECT_TRUE(planned[0].veto[1]);

  // applyModification clamps to the limits and says which.
  const auto inward = w.plan.applyModification(s.id, 1, -out * 0.01);
  EXPECT_TRUE(inward);
  EXPECT_NEAR(inward.amount, 0, 1e-12);
  EXPECT_EQ(inward.veto, kVetoTooClose);
  const auto far = w.plan.applyModification(s.id, 0, 0.5);
  EXPECT_TRUE(far);
  EXPECT_NEAR(far.amount, p.reach_x_max - 0.025, 1e-12);
  EXPECT_EQ(far.veto, kVetoOutsideReach);
}

TEST(PatternGenerator, RandomModificationsKeepFeetAndZmpValid) {
  const WalkingParameters p;
  for (const Mode& mode : kModes) {
    SCOPED_TRACE(mode.name);
    auto w = makeWalker(p);
    std::uint64_t seed = 12345;
    const auto next = [&] {  // a small LCG in [-1, 1]
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(seed >> 11) / static_cast<double>(1ULL << 52) - 1.0;
    };
    int applied = 0;
    const auto run = runWalk(
        w, kFrames20s,
        [&](std::int64_t k) {
          if (k < 50 || k >= 1500) return WalkRequest{0, 0, 0, false};
          return walking(mode.request.x(), mode.request.y(), mode.request.z());
        },
        [&](Walker& wk, std::int64_t k) {
          if (k % 7 != 0) return;
          std::array<PlannedStep, 4> planned{};
          const int n = wk.plan.plannedSteps(planned);
          if (n == 0) return;
          const auto& ps = planned[0];
          const int axis = static_cast<int>(k / 7 % 2);
          if (wk.plan.applyModification(ps.id, axis, 0.02 * next())) ++applied;
        });
    EXPECT_GT(applied, 50);
    EXPECT_GE(run.min_zmp_inside, p.zmp_margin - 1e-9) << "worst frame " << run.worst_frame;
    for (const Footstep& s : landings(run)) {
      const Pose2 rel = relativePose(s.other_world, s.support_world);
      EXPECT_GE(sign(s.side) * rel.y, p.min_lateral_distance - 1e-12);
      EXPECT_FALSE(test::solesOverlap(test::soleCorners(p.foot, s.support_world, s.side),
                                      test::soleCorners(p.foot, s.other_world, opposite(s.side))));
    }
  }
}

TEST(PatternGenerator, AVetoedStepIsDeferredByAlgorithm1) {
  // Sidestepping left: the left steps open the stance (room both ways in y), the right ones
  // close it to the minimum (vetoed in y without a probe). Algorithm 1, fed with the
  // timeline, gives a lateral error to the next open step and skips the closing ones.
  auto gains = computePreviewGains(PreviewParameters{});
  ASSERT_TRUE(gains.hasValue());
  StepModifierParameters mp;
  mp.kmax = 4;
  auto modifier = StepModifier::create(mp, gains.value());
  ASSERT_TRUE(modifier.hasValue());
  auto w = makeWalker();
  runWalk(w, 700, [](std::int64_t) { return walking(0, 0.1, 0); });
  std::array<PlannedStep, 8> planned{};
  const int n = w.plan.plannedSteps(planned);
  ASSERT_GE(n, 4);
  int first_open = -1;
  for (int i = 0; i < n; ++i) {
    const auto& ps = planned[static_cast<std::size_t>(i)];
    const Footstep& st = w.plan.step(w.plan.indexOf(ps.id));
    EXPECT_EQ(ps.veto[1], st.side == Side::kRight) << i;
    if (first_open < 0 && !ps.veto[1] && ps.begin_frame - w.plan.now() >= mp.min_lead) {
      first_open = i;
    }
  }
  ASSERT_GE(first_open, 0);
  const std::array<Eigen::Vector3d, 2> e{Eigen::Vector3d::Zero(), Eigen::Vector3d(1e-4, 1e-4, 0)};
  const Decision d =
      modifier.value().decide(w.plan.now(), e, {planned.data(), static_cast<std::size_t>(n)});
  ASSERT_EQ(d.count, 1);
  EXPECT_EQ(d.items[0].axis, 1);
  EXPECT_EQ(d.items[0].step_id, planned[static_cast<std::size_t>(first_open)].id);
  const auto applied = w.plan.applyModification(d.items[0].step_id, 1, d.items[0].amount);
  ASSERT_TRUE(applied);
  EXPECT_NEAR(applied.amount, d.items[0].amount, 1e-15);
}

TEST(PatternGenerator, ResetReturnsToStandingAndInstancesAreIndependent) {
  auto a = makeWalker();
  auto b = makeWalker();
  runWalk(a, 600, [](std::int64_t) { return walking(0.2, 0, 0); });
  EXPECT_EQ(b.plan.stepCount(), 1);
  EXPECT_EQ(a.plan.state(), WalkState::kWalking);
  a.plan.reset(Pose2{1.0, 2.0, std::numbers::pi / 2}, 1000);
  EXPECT_EQ(a.plan.stepCount(), 1);
  EXPECT_EQ(a.plan.state(), WalkState::kStanding);
  EXPECT_TRUE(a.plan.commandedSpeed().isZero(0.0));
  const Stance st = a.plan.stanceAt(1000);
  EXPECT_NEAR(st.left_world.x, 0.95, 1e-12);  // heading +y: left is -x
  EXPECT_NEAR(st.right_world.x, 1.05, 1e-12);
  EXPECT_TRUE(a.zmp.referenceAt(a.plan, 1000).isApprox(Eigen::Vector2d(1.0, 2.0), 1e-12));
}

}  // namespace
}  // namespace rstep
