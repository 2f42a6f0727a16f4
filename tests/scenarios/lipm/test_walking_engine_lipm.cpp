// The walking engine in closed loop with the LIPM robot (experiments::runLipmWalk): it walks at
// the requested speed (forward, sideways, turning, in place), never crosses its feet, keeps the
// reference ZMP inside the support polygon and stops; pushes that fell it without reactive
// stepping are survived with it (also with sensor delay and noise, and with the other feedback
// structures and step adjustments); the fall guard trips when the pushed robot falls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <ostream>
#include <vector>

#include "kinematics_test_support.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/experiments/walk.hpp"
#include "rstep/sim/lipm_plant.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace rstep {
namespace {

using experiments::WalkOptions;
using experiments::WalkResult;

WalkResult walk(const Eigen::Vector3d& speed, double duration, double stop_time = -1) {
  WalkOptions options;
  options.speed = speed;
  options.duration = duration;
  options.stop_time = stop_time;
  auto result = experiments::runLipmWalk(test::naoV5(), EngineParameters{}, options);
  EXPECT_TRUE(result) << (result ? "" : result.error().message());
  return result ? *result : WalkResult{};
}

/// The pose of `b` in the frame of `a`.
Pose2 relative(const FootPose& a, const FootPose& b) {
  return relativePose({a.position_world.x(), a.position_world.y(), a.yaw_world},
                      {b.position_world.x(), b.position_world.y(), b.yaw_world});
}

struct SpeedCase {
  const char* name;
  Eigen::Vector3d speed;
};
void PrintTo(const SpeedCase& c, std::ostream* os) { *os << c.name; }

class EngineSpeed : public ::testing::TestWithParam<SpeedCase> {};

TEST_P(EngineSpeed, AverageSpeedEqualsRequestFeetNeverCrossZmpInsidePolygon) {
  const SpeedCase& c = GetParam();
  const WalkResult r = walk(c.speed, 8.0);
  ASSERT_FALSE(r.summary.fell) << "fell at " << r.summary.fall_time;
  EXPECT_GT(r.summary.steps, 20);
  EXPECT_EQ(r.summary.nonfinite_frames, 0);
  EXPECT_EQ(r.summary.ik_clamped_frames, 0);
  // The CoM's average velocity over the walking part equals the request (world frame; the
  // turning case is checked by its yaw rate, the translation there follows the heading).
  if (c.speed.z() == 0) {
    EXPECT_NEAR(r.summary.average_speed.x(), c.speed.x(), 0.01 + 0.05 * std::abs(c.speed.x()));
    EXPECT_NEAR(r.summary.average_speed.y(), c.speed.y(), 0.01 + 0.05 * std::abs(c.speed.y()));
  }
  EXPECT_NEAR(r.summary.average_speed.z(), c.speed.z(), 0.02 + 0.05 * std::abs(c.speed.z()));
  // Undisturbed, the controller follows the reference to a fraction of a millimetre and no
  // step needs a modification.
  EXPECT_LT(r.summary.max_zmp_error, 0.002);
  EXPECT_EQ(r.summary.modified_steps, 0);

  const WalkingParameters walking;
  const double min_lateral = walking.min_lateral_distance;
  for (const experiments::WalkRow& row : r.rows) {
    const EngineSignals& s = row.signals;
    // The left foot stays left of the right one by the minimum lateral distance, in the
    // right foot's frame (turning clearance aside: 1 cm of slack for the heel).
    const Pose2 left_in_right = relative(s.foot[index(Side::kRight)], s.foot[index(Side::kLeft)]);
    ASSERT_GT(left_in_right.y, min_lateral - 0.01) << "t = " << s.time;
    // The reference ZMP inside the support polygon of its frame (the plant's ZMP saturation
    // never engaged: plant ZMP == command).
    EXPECT_LT(row.zmp_outside, 1e-9) << "t = " << s.time;
    ASSERT_EQ(s.flags & kEngineFallen, 0u) << "t = " << s.time;
    for (double q : row.joints) ASSERT_TRUE(std::isfinite(q));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Requests, EngineSpeed,
    ::testing::Values(SpeedCase{"forward", {0.1, 0.0, 0.0}},
                      SpeedCase{"backward", {-0.06, 0.0, 0.0}}, SpeedCase{"left", {0.0, 0.05, 0.0}},
                      SpeedCase{"right", {0.0, -0.05, 0.0}}, SpeedCase{"turning", {0.0, 0.0, 0.3}},
                      SpeedCase{"in_place", {0.0, 0.0, 0.0}}),
    [](const ::testing::TestParamInfo<SpeedCase>& c) { return std::string(c.param.name); });

struct PushCase {
  const char* name;
  double time;
  Eigen::Vector2d force;  // [N] for 0.1 s
  AntiWindup anti_windup = AntiWindup::kFreeze;
  int delay = 0;  // sensor delay of the plant, compensated by the engine [frames]
};
// gtest prints a parameter's name, not its bytes (padding included).
void PrintTo(const PushCase& c, std::ostream* os) { *os << c.name; }

class EnginePush : public ::testing::TestWithParam<PushCase> {};

TEST_P(EnginePush, FallsWithoutReactiveSteppingAndIsSurvivedWithIt) {
  // Walking at 0.1 m/s on the LIPM robot (ZMP saturating at the feet, fall = capture point
  // outside the support polygon for 0.3 s): the same push, once without and once with
  // Algorithm 1.
  const PushCase& c = GetParam();
  EngineParameters parameters;
  parameters.anti_windup = c.anti_windup;
  WalkOptions options;
  options.duration = 8.0;
  options.pushes = {sim::Push{sim::PushKind::kForce, c.time, c.force, 0.1}};
  options.delay_frames = c.delay;
  options.reactive = false;
  auto without = experiments::runLipmWalk(test::naoV5(), parameters, options);
  options.reactive = true;
  auto with = experiments::runLipmWalk(test::naoV5(), parameters, options);
  ASSERT_TRUE(without && with);
  EXPECT_TRUE(without->summary.fell);
  EXPECT_GT(without->summary.fall_time, c.time);
  EXPECT_FALSE(with->summary.fell) << "fell at " << with->summary.fall_time;
  EXPECT_GE(with->summary.modified_steps, 1);
  EXPECT_EQ(without->summary.modified_steps, 0);
  // A few steps absorb the push; the walk goes on at the requested speed.
  EXPECT_LE(with->summary.modified_steps, 5);
  EXPECT_NEAR(with->summary.average_speed.x(), 0.1, 0.03);
}

// With the default anti-windup (freeze) the controller alone absorbs most pushes up to 1.5 N s
// (docs/engine.md, "Anti-windup"); the paper's 2 N s from the front and from the side still need
// a step. Without anti-windup (the paper's equations) much smaller pushes need one.
INSTANTIATE_TEST_SUITE_P(
    Pushes, EnginePush,
    ::testing::Values(PushCase{"backward_2_0Ns", 3.1, {-20.0, 0.0}},
                      PushCase{"left_2_0Ns", 3.0, {0.0, 20.0}},
                      PushCase{
                          "no_anti_windup_backward_0_8Ns", 3.0, {-8.0, 0.0}, AntiWindup::kNone},
                      PushCase{"no_anti_windup_forward_1_0Ns", 3.0, {10.0, 0.0}, AntiWindup::kNone},
                      PushCase{"no_anti_windup_left_0_8Ns", 3.0, {0.0, 8.0}, AntiWindup::kNone},
                      PushCase{"no_anti_windup_right_0_6Ns", 3.2, {0.0, -6.0}, AntiWindup::kNone},
                      // With a sensor delay (before the ZMP hold was left out of the delay
                      // compensation, docs/engine.md "Sensor delay", both fell either way).
                      PushCase{"delay_1_backward_2_0Ns", 3.1, {-20.0, 0.0}, AntiWindup::kFreeze, 1},
                      PushCase{"delay_3_right_2_0Ns", 3.2, {0.0, -20.0}, AntiWindup::kFreeze, 3}),
    [](const ::testing::TestParamInfo<PushCase>& c) { return std::string(c.param.name); });

TEST(WalkingEngine, TheCapturePointBaselineCatchesAPushFromTheFrontThatAlgorithm1DoesNot) {
  // 2.6 N s from the front 0.15 and 0.2 s into the right foot's step (the envelope's cells at
  // 4.15 and 4.2 s: thresholds 2.05 N s without stepping, 2.2 and 2.4 with Algorithm 1, 3.15
  // and 3.65 with the capture-point rule, docs/engine.md).
  for (const double time : {4.15, 4.2}) {
    WalkOptions options;
    options.duration = 7.6;
    options.pushes = {sim::Push{sim::PushKind::kForce, time, {-26.0, 0.0}, 0.1}};
    EngineParameters parameters;
    auto paper = experiments::runLipmWalk(test::naoV5(), parameters, options);
    parameters.step_adjustment = StepAdjustment::kCapturePoint;
    auto capture = experiments::runLipmWalk(test::naoV5(), parameters, options);
    options.reactive = false;
    auto without = experiments::runLipmWalk(test::naoV5(), parameters, options);
    ASSERT_TRUE(paper && capture && without);
    EXPECT_TRUE(without->summary.fell) << time;
    EXPECT_TRUE(paper->summary.fell) << time;
    EXPECT_FALSE(capture->summary.fell) << time << ": fell at " << capture->summary.fall_time;
    EXPECT_GE(capture->summary.modified_steps, 1);
    EXPECT_EQ(without->summary.modified_steps, 0);
    // Moved back after the push (world x), then walking on.
    double moved = 0;
    for (const experiments::WalkRow& row : capture->rows) {
      if (row.signals.time <= time) continue;
      for (int i = 0; i < row.signals.modification_count; ++i) {
        const AppliedModification& m = row.signals.modifications[static_cast<std::size_t>(i)];
        if (m.decided.axis == 0) moved += m.applied;
      }
    }
    EXPECT_LT(moved, -0.02) << time;
    EXPECT_NEAR(capture->summary.average_speed.x(), 0.1, 0.03);
  }
}

TEST(WalkingEngine, FillingAStepToItsBoundCatchesAPushThatDeferringDropsEntirely) {
  // 2.4 N s from the front at 3.15 s (rstep walk --plant lipm --push 3.15:-24,0): Algorithm 1 as
  // published asks the next step for more than mmax's 5 cm in the frames after the push and
  // defers it each time (kmax 1: to no step), so the robot falls; step_modifier.at_bound: fill
  // moves the step to its bound at once and the robot walks on (docs/engine.md).
  WalkOptions options;
  options.duration = 8.0;
  options.pushes = {sim::Push{sim::PushKind::kForce, 3.15, {-24.0, 0.0}, 0.1}};
  EngineParameters parameters;
  auto deferred = experiments::runLipmWalk(test::naoV5(), parameters, options);
  parameters.modifier.at_bound = AtBound::kFill;
  auto filled = experiments::runLipmWalk(test::naoV5(), parameters, options);
  ASSERT_TRUE(deferred && filled);
  EXPECT_TRUE(deferred->summary.fell);
  EXPECT_FALSE(filled->summary.fell) << "fell at " << filled->summary.fall_time;
  // The first step after the push reaches the bound: the sum of its moves is -mmax.
  std::int64_t first = -1;
  double moved = 0;
  for (const experiments::WalkRow& row : filled->rows) {
    if (row.signals.time <= 3.15) continue;
    for (int i = 0; i < row.signals.modification_count; ++i) {
      const AppliedModification& m = row.signals.modifications[static_cast<std::size_t>(i)];
      if (m.decided.axis != 0) continue;
      if (first < 0) first = m.decided.step_id;
      if (m.decided.step_id == first) moved += m.applied;
    }
  }
  EXPECT_NEAR(moved, -parameters.modifier.mmax(0), 1e-9);
  EXPECT_NEAR(filled->summary.average_speed.x(), 0.1, 0.03);
}

TEST(WalkingEngine, WithSensorNoiseReactiveSteppingKeepsTheRobotUp) {
  // data/engine/lipm_noise.yaml with 1 mm CoM and 2 mm ZMP noise and 3 frames of delay: walking
  // in place, the robot falls without reactive stepping (at 8.45 s, seed 3) and not with it; a
  // 1.3 N s push from the front at 4.15 s (envelope thresholds at that phase 0.95 N s without
  // and 2.05 N s with reactive stepping, docs/engine.md "Sensor noise on the LIPM robot").
  auto loaded =
      config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) + "/data/engine/lipm_noise.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  WalkOptions options;
  options.com_noise_std.setConstant(0.001);
  options.zmp_noise_std.setConstant(0.002);
  options.delay_frames = 3;
  const auto run = [&](WalkOptions o, bool reactive) {
    o.reactive = reactive;
    auto result = experiments::runLipmWalk(test::naoV5(), *loaded, o);
    EXPECT_TRUE(result) << (result ? "" : result.error().message());
    return result ? result->summary : experiments::WalkSummary{};
  };
  WalkOptions in_place = options;
  in_place.speed.setZero();
  in_place.duration = 20.0;
  in_place.seed = 3;
  EXPECT_FALSE(run(in_place, true).fell);
  EXPECT_TRUE(run(in_place, false).fell);
  for (const std::uint64_t seed : {1U, 2U}) {
    WalkOptions pushed = options;
    pushed.duration = 8.0;
    pushed.seed = seed;
    pushed.pushes = {sim::Push{sim::PushKind::kForce, 4.15, {-13.0, 0.0}, 0.1}};
    const experiments::WalkSummary with = run(pushed, true);
    EXPECT_FALSE(with.fell) << "seed " << seed << ": fell at " << with.fall_time;
    EXPECT_GE(with.modified_steps, 1);
    EXPECT_TRUE(run(pushed, false).fell) << "seed " << seed;
  }
}

TEST(WalkingEngine, VelocityFeedbackSavesTheNoisyRobotFromPushesThePapersFeedbackDoesNot) {
  // data/engine/lipm_noise.yaml, 1 mm / 2 mm / 0.0035 rad/s of noise, 3 frames of delay:
  // 1.95 N s from the front at three moments of the stride where the envelope's thresholds are
  // 1.75 to 1.8 N s with the paper's feedback and 2.05 to 2.4 N s with the gyro's velocity
  // (docs/engine.md, "A measured CoM velocity"). Without reactive stepping the velocity alone
  // does not save it; walking in place it keeps even that robot up (the paper's falls).
  auto loaded =
      config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) + "/data/engine/lipm_noise.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  EngineParameters velocity = *loaded;
  velocity.feedback = FeedbackStructure::kVelocity;
  WalkOptions options;
  options.com_noise_std.setConstant(0.001);
  options.zmp_noise_std.setConstant(0.002);
  options.gyro_noise_std.setConstant(0.0035);
  options.delay_frames = 3;
  const auto run = [&](const EngineParameters& parameters, WalkOptions o, bool reactive) {
    o.reactive = reactive;
    auto result = experiments::runLipmWalk(test::naoV5(), parameters, o);
    EXPECT_TRUE(result) << (result ? "" : result.error().message());
    return result ? result->summary : experiments::WalkSummary{};
  };
  for (const double time : {4.0, 4.2, 4.45}) {
    WalkOptions pushed = options;
    pushed.duration = 8.0;
    pushed.pushes = {sim::Push{sim::PushKind::kForce, time, {-19.5, 0.0}, 0.1}};
    const experiments::WalkSummary with = run(velocity, pushed, true);
    EXPECT_FALSE(with.fell) << "at " << time << " s: fell at " << with.fall_time;
    EXPECT_GE(with.modified_steps, 1);
    EXPECT_TRUE(run(*loaded, pushed, true).fell) << "the paper's feedback, at " << time << " s";
    EXPECT_TRUE(run(velocity, pushed, false).fell) << "no reactive stepping, at " << time << " s";
  }
  WalkOptions in_place = options;
  in_place.speed.setZero();
  in_place.duration = 20.0;
  in_place.seed = 3;
  EXPECT_FALSE(run(velocity, in_place, false).fell);
}

TEST(WalkingEngine, TheCapturePointBaselineLeavesAnUndisturbedWalkAlone) {
  EngineParameters parameters;
  parameters.step_adjustment = StepAdjustment::kCapturePoint;
  for (const Eigen::Vector3d& speed :
       {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.05, 0), Eigen::Vector3d(0, 0, 0.3)}) {
    WalkOptions options;
    options.duration = 10.0;
    options.speed = speed;
    auto walk = experiments::runLipmWalk(test::naoV5(), parameters, options);
    ASSERT_TRUE(walk);
    EXPECT_FALSE(walk->summary.fell);
    EXPECT_EQ(walk->summary.modified_steps, 0) << speed.transpose();
    EXPECT_LT(walk->summary.max_zmp_error, 0.002);
  }
}

TEST(WalkingEngine, TheAuthorsFeedbackLeavesTheCoMErrorToTheSteps) {
  // Standing (no step can absorb anything), a 0.5 N s push: the paper's observer takes the
  // CoM error and the controller catches the push; with the authors' structure the CoM error
  // only moves steps, the LIPM robot's ZMP error shows nothing of the push, the estimate stays
  // behind and the robot falls.
  WalkOptions options;
  options.duration = 4.0;
  options.stop_time = 0.1;  // never walks
  options.pushes = {sim::Push{sim::PushKind::kForce, 2.0, {5.0, 0.0}, 0.1}};
  EngineParameters parameters;
  auto paper = experiments::runLipmWalk(test::naoV5(), parameters, options);
  parameters.feedback = FeedbackStructure::kAuthors;
  auto authors = experiments::runLipmWalk(test::naoV5(), parameters, options);
  ASSERT_TRUE(paper && authors);
  EXPECT_FALSE(paper->summary.fell);
  EXPECT_LT(paper->summary.max_com_error, 0.002);
  EXPECT_TRUE(authors->summary.fell);
  EXPECT_GT(authors->summary.max_com_error, 0.05);

  // Walking, the CoM error moves steps, and what they absorb enters the observer.
  WalkOptions walk;
  walk.duration = 6.0;
  walk.pushes = {sim::Push{sim::PushKind::kForce, 3.1, {3.0, 0.0}, 0.1}};
  auto pushed = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  ASSERT_TRUE(pushed);
  EXPECT_GE(pushed->summary.modified_steps, 1);
  // The paper's 2 N s from the front: Algorithm 1's bound holds for each step's total over the
  // frames (the engine runs the modifier itself here; its running sums must outlive the frame).
  walk.pushes = {sim::Push{sim::PushKind::kForce, 3.1, {-20.0, 0.0}, 0.1}};
  auto front = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  ASSERT_TRUE(front);
  std::map<std::pair<std::int64_t, int>, double> totals;
  for (const experiments::WalkRow& row : front->rows) {
    for (int i = 0; i < row.signals.modification_count; ++i) {
      const AppliedModification& m = row.signals.modifications[static_cast<std::size_t>(i)];
      totals[{m.decided.step_id, m.decided.axis}] += m.applied;
    }
  }
  double largest = 0;
  for (const auto& [key, total] : totals) {
    EXPECT_LE(std::abs(total), parameters.modifier.mmax(key.second) + 1e-12)
        << "step " << key.first << " axis " << key.second;
    if (key.second == 0) largest = std::max(largest, std::abs(total));
  }
  EXPECT_GT(largest, 0.5 * parameters.modifier.mmax(0)) << "the push reaches the bound";
  walk.pushes.clear();
  auto undisturbed = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  ASSERT_TRUE(undisturbed);
  EXPECT_FALSE(undisturbed->summary.fell);
  EXPECT_EQ(undisturbed->summary.modified_steps, 0);
}

TEST(WalkingEngine, WithAuthorsVelocityTheGyrosVelocityOnlyMovesSteps) {
  // engine.authors_velocity: the steps' correction takes the gyro's CoM velocity error too,
  // the observer still only the scaled ZMP error. Without reactive stepping the walk is the
  // authors' structure's to the last joint angle; with it, a push moves the steps differently.
  WalkOptions walk;
  walk.duration = 6.0;
  walk.pushes = {sim::Push{sim::PushKind::kForce, 3.1, {-10.0, 0.0}, 0.1}};
  EngineParameters parameters;
  parameters.feedback = FeedbackStructure::kAuthors;
  parameters.modifier.enabled = false;
  auto authors = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  parameters.authors_velocity = true;
  auto velocity = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  ASSERT_TRUE(authors && velocity);
  ASSERT_EQ(authors->rows.size(), velocity->rows.size());
  for (std::size_t i = 0; i < authors->rows.size(); ++i) {
    ASSERT_EQ(authors->rows[i].joints, velocity->rows[i].joints) << "frame " << i;
  }
  // The frames of the 0.2 s from the push's start (one row per 10 ms frame).
  const auto push_frame = static_cast<std::size_t>(std::lround(walk.pushes[0].time / 0.01));
  const auto sagittal = [push_frame](const experiments::WalkResult& w) {
    double moved = 0;  // what the steps took on x
    for (std::size_t i = push_frame; i < std::min(push_frame + 20, w.rows.size()); ++i) {
      const EngineSignals& s = w.rows[i].signals;
      for (int m = 0; m < s.modification_count; ++m) {
        const AppliedModification& a = s.modifications[static_cast<std::size_t>(m)];
        if (a.decided.axis == 0) moved += a.applied;
      }
    }
    return moved;
  };
  parameters.modifier.enabled = true;
  parameters.authors_velocity = false;
  auto authors_stepping = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  parameters.authors_velocity = true;
  auto velocity_stepping = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  ASSERT_TRUE(authors_stepping && velocity_stepping);
  EXPECT_LT(sagittal(*authors_stepping), 0.0);  // back, against the push from the front
  EXPECT_LT(sagittal(*velocity_stepping), 0.0);
  EXPECT_GT(std::abs(sagittal(*velocity_stepping) - sagittal(*authors_stepping)), 1e-4);
  walk.pushes.clear();
  auto undisturbed = experiments::runLipmWalk(test::naoV5(), parameters, walk);
  ASSERT_TRUE(undisturbed);
  EXPECT_FALSE(undisturbed->summary.fell);
  EXPECT_EQ(undisturbed->summary.modified_steps, 0);
}

TEST(WalkingEngine, AntiWindupKeepsTheIntegralWhileTheZmpIsHeldAndCatchesAPush) {
  // 1.5 N s from the front at 3 s, reactive stepping on: with the paper's equations the
  // integral winds up while the ZMP sits at the heels and the robot falls; frozen, it walks on.
  WalkOptions options;
  options.duration = 8.0;
  options.pushes = {sim::Push{sim::PushKind::kForce, 3.0, {-15.0, 0.0}, 0.1}};
  EngineParameters none;
  none.anti_windup = AntiWindup::kNone;
  auto wound = experiments::runLipmWalk(test::naoV5(), none, options);
  auto frozen = experiments::runLipmWalk(test::naoV5(), EngineParameters{}, options);
  ASSERT_TRUE(wound && frozen);
  EXPECT_TRUE(wound->summary.fell);
  EXPECT_FALSE(frozen->summary.fell) << "fell at " << frozen->summary.fall_time;
  // Freeze: in every frame in which an axis' ZMP was held, that axis' v did not change.
  int held = 0;
  for (std::size_t i = 1; i < frozen->rows.size(); ++i) {
    const EngineSignals& s = frozen->rows[i].signals;
    for (std::size_t axis = 0; axis < 2; ++axis) {
      if (!s.zmp_held[axis]) continue;
      ++held;
      EXPECT_NEAR(s.integrated_error(static_cast<Eigen::Index>(axis)),
                  frozen->rows[i - 1].signals.integrated_error(static_cast<Eigen::Index>(axis)),
                  1e-12)
          << "t = " << s.time;
    }
  }
  EXPECT_GT(held, 5);  // the push did saturate the ZMP
}

TEST(WalkingEngine, HoldingTheWholeStateKeepsTheObservedVelocityOnTheTrueOnesSide) {
  // 2.5 N s from the front at 3.1 s: the ZMP sits at the heels while the controller asks for
  // more. Holding only the observer's ZMP keeps the acceleration of the ZMP asked for beyond
  // the heel in its CoM velocity, which then points forwards while the robot moves backwards;
  // holding the whole state (engine.zmp_hold: state) it follows the true velocity.
  WalkOptions options;
  options.duration = 3.45;
  options.pushes = {sim::Push{sim::PushKind::kForce, 3.1, {-25.0, 0.0}, 0.1}};
  EngineParameters whole;
  whole.zmp_hold = ZmpHold::kState;
  auto zmp = experiments::runLipmWalk(test::naoV5(), EngineParameters{}, options);
  auto state = experiments::runLipmWalk(test::naoV5(), whole, options);
  ASSERT_TRUE(zmp && state);
  // From 0.15 s after the push began, the largest gap to the true velocity (x).
  const auto worst = [](const experiments::WalkResult& r) {
    double gap = 0;
    for (const experiments::WalkRow& row : r.rows) {
      if (row.signals.time < 3.25) continue;
      EXPECT_LT(row.com_velocity_true.x(), -0.15) << "t = " << row.signals.time;
      gap = std::max(gap,
                     std::abs(row.signals.com_velocity_observed.x() - row.com_velocity_true.x()));
    }
    return gap;
  };
  EXPECT_GT(worst(*zmp), 0.3);  // the wrong sign: about +0.1 to +0.3 m/s against -0.28
  EXPECT_LT(worst(*state), 0.05);
}

TEST(WalkingEngine, AVetoedModificationIsDeferredToALaterStep) {
  // A push to the left: the lateral shift that would bring the right foot inward (below the
  // minimum lateral distance) is vetoed for that step and goes to the next one (kmax = 2), which
  // lands on the left and can move outward. The feet never come closer than allowed. (Without
  // anti-windup: the push was chosen for the paper's equations.)
  EngineParameters parameters;
  parameters.anti_windup = AntiWindup::kNone;
  parameters.modifier.kmax = 2;
  WalkOptions options;
  options.duration = 6.0;
  options.pushes = {sim::Push{sim::PushKind::kForce, 3.0, {0.0, 8.0}, 0.1}};
  auto r = experiments::runLipmWalk(test::naoV5(), parameters, options);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->summary.fell);
  // Decisions on step 1 in y while step 0 was inside the lead window (so skipped for a veto or
  // its bound), and the lateral sums per step id.
  const int step_frames = WalkingParameters{}.stepFrames();
  std::vector<std::int64_t> passed_over;
  std::map<std::int64_t, double> lateral;
  for (const experiments::WalkRow& row : r->rows) {
    const EngineSignals& s = row.signals;
    for (int i = 0; i < s.modification_count; ++i) {
      const AppliedModification& m = s.modifications[static_cast<std::size_t>(i)];
      if (m.decided.axis != 1) continue;
      lateral[m.decided.step_id] += m.applied;
      if (m.decided.step_index == 1 && m.applied != 0 &&
          m.decided.t0 - step_frames >= EngineParameters{}.modifier.min_lead) {
        passed_over.push_back(m.decided.step_id - 1);
      }
    }
    const Pose2 left_in_right = relative(s.foot[index(Side::kRight)], s.foot[index(Side::kLeft)]);
    ASSERT_GT(left_in_right.y, WalkingParameters{}.min_lateral_distance - 1e-9) << s.time;
  }
  ASSERT_FALSE(passed_over.empty());
  for (std::int64_t id : passed_over) {
    // The step passed over is a right-foot landing, for which a shift to the left is inward
    // (vetoed at the minimum lateral distance): it was never moved left, only outward.
    const auto landing = std::find_if(r->footsteps.begin(), r->footsteps.end(),
                                      [id](const Footstep& f) { return f.id == id; });
    ASSERT_NE(landing, r->footsteps.end()) << id;
    EXPECT_EQ(landing->side, Side::kRight) << id;
    EXPECT_LE(lateral[id], 0.0) << id;
  }
}

TEST(WalkingEngine, CompensatesASensorDelayOfThreeFrames) {
  // The LIPM robot's sensors describe the robot 3 frames ago (the Nao's delay); the engine
  // compares them with its corrected estimate of that frame (docs/engine.md).
  for (int delay : {1, 3}) {
    WalkOptions options;
    options.duration = 8.0;
    options.delay_frames = delay;
    auto r = experiments::runLipmWalk(test::naoV5(), EngineParameters{}, options);
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->summary.fell) << "delay " << delay << ": fell at " << r->summary.fall_time;
    EXPECT_EQ(r->summary.modified_steps, 0) << delay;
    EXPECT_NEAR(r->summary.average_speed.x(), 0.1, 0.01) << delay;
    EXPECT_LT(r->summary.max_zmp_error, 0.002) << delay;
  }
}

TEST(WalkingEngine, StopsAndStandsWithFeetTogether) {
  const WalkResult r = walk({0.1, 0.0, 0.0}, 6.0, 3.0);
  ASSERT_FALSE(r.summary.fell);
  const EngineSignals& last = r.rows.back().signals;
  EXPECT_EQ(last.state, WalkState::kStanding);
  const Pose2 left_in_right = relative(last.foot[1], last.foot[0]);
  EXPECT_NEAR(left_in_right.x, 0.0, 1e-9);
  EXPECT_NEAR(left_in_right.y, 2 * WalkingParameters{}.lateral_distance, 1e-9);
  // At rest: the CoM above the midpoint of the feet.
  const Eigen::Vector2d mid =
      0.5 * (last.foot[0].position_world + last.foot[1].position_world).head<2>();
  EXPECT_LT((r.rows.back().com_true - mid).norm(), 0.002);
}
TEST(WalkingEngine, FallGuardTripsWhenThePushedLipmRobotFallsAndNotBefore) {
  // 4 N s from the front at 3 s: beyond what any step absorbs. The guard trips when the
  // observed CoM is 0.2 m outside the feet: within 0.3 s of the plant's fall (its capture point
  // outside the feet for 0.3 s), never during the walk before; from then on the joints stand
  // still.
  WalkOptions options;
  options.duration = 6.0;
  options.pushes = {sim::Push{sim::PushKind::kForce, 3.0, {-40.0, 0.0}, 0.1}};
  auto r = experiments::runLipmWalk(test::naoV5(), EngineParameters{}, options);
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->summary.fell);
  const experiments::WalkRow* tripped = nullptr;
  for (const experiments::WalkRow& row : r->rows) {
    if (tripped == nullptr && (row.signals.flags & kEngineFallen) != 0) tripped = &row;
    if (tripped != nullptr) {
      ASSERT_NE(row.signals.flags & kEngineFallen, 0u) << row.signals.time;
      ASSERT_EQ(row.joints, tripped->joints) << row.signals.time;
    }
  }
  ASSERT_NE(tripped, nullptr);
  EXPECT_EQ(tripped->signals.fall, FallCause::kComOutside);
  // Measured: the guard at 3.38 s, the plant's fall at 3.37 s.
  EXPECT_GT(tripped->signals.fall_time, r->summary.fall_time - 0.3);
  EXPECT_LT(tripped->signals.fall_time, r->summary.fall_time + 0.5);
}

TEST(WalkingEngine, TheStepObserverMovesStepsByTheFasterCorrectionAndLeavesAnUndisturbedWalk) {
  // The slow observer of the MuJoCo sets (Ql = I) learns a push late; with
  // engine.step_observer_ql the steps take the faster correction's extra part at once.
  using experiments::WalkOptions;
  EngineParameters slow;
  slow.preview.ql = Eigen::Matrix3d::Identity();
  EngineParameters fast = slow;
  fast.step_observer_ql = {1.0, 1000.0, 1.0};
  WalkOptions pushed;
  pushed.duration = 6.0;
  pushed.pushes = {sim::Push{sim::PushKind::kForce, 3.1, {-15.0, 0.0}, 0.1}};
  // When the steps have moved back by 2 cm in all, after the push.
  const auto moved_back_at = [&](const EngineParameters& parameters) {
    auto walk = experiments::runLipmWalk(test::naoV5(), parameters, pushed);
    EXPECT_TRUE(walk);
    double sum = 0;
    for (const auto& row : walk->rows) {
      const EngineSignals& s = row.signals;
      if (s.time < 3.1) continue;
      for (int i = 0; i < s.modification_count; ++i) {
        const AppliedModification& m = s.modifications[static_cast<std::size_t>(i)];
        if (m.decided.axis == 0) sum += m.applied;
      }
      if (sum <= -0.02) return s.time;
    }
    return 1e9;
  };
  const double slow_time = moved_back_at(slow);
  const double fast_time = moved_back_at(fast);
  EXPECT_LT(fast_time, slow_time - 0.02)
      << "slow " << slow_time << " s, fast " << fast_time << " s";
  EXPECT_LT(fast_time, 3.2);

  WalkOptions undisturbed;
  undisturbed.duration = 10.0;
  auto walk = experiments::runLipmWalk(test::naoV5(), fast, undisturbed);
  ASSERT_TRUE(walk);
  EXPECT_FALSE(walk->summary.fell);
  EXPECT_EQ(walk->summary.modified_steps, 0);

  EngineParameters refused = slow;
  refused.step_observer_ql = {0.0, 1000.0, 1.0};
  auto engine = WalkingEngine::create(test::naoV5(), refused);
  ASSERT_FALSE(engine);
  EXPECT_EQ(engine.error().parameter, "engine.step_observer_ql");
}

}  // namespace
}  // namespace rstep
