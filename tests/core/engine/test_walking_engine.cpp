// The walking engine end to end: on the LIPM robot it walks at the requested speed (forward,
// sideways, turning, in place), never crosses its feet, keeps the reference ZMP inside the
// support polygon, stops; the API refuses bad parameters and survives bad sensors.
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

TEST(WalkingEngine, RefusesBadParametersByName) {
  const auto message = [](const EngineParameters& p) {
    WalkingEngine engine;
    auto e = engine.initialize(test::naoV5(), p);
    EXPECT_FALSE(engine.initialized());
    return e ? e->message() : std::string("accepted");
  };
  EngineParameters p;
  p.preview.zc = -0.1;
  EXPECT_EQ(message(p).rfind("preview.zc = -0.1", 0), 0u) << message(p);
  p = EngineParameters{};
  p.walking.frame_period = 0.02;
  EXPECT_EQ(message(p).rfind("walking.frame_period = 0.02: must equal preview.dt", 0), 0u)
      << message(p);
  p = EngineParameters{};
  p.modifier.kmax = 0;
  EXPECT_EQ(message(p).rfind("step_modifier.kmax = 0", 0), 0u) << message(p);
  p = EngineParameters{};
  p.com_iterations = 0;
  EXPECT_EQ(message(p).rfind("engine.com_iterations = 0", 0), 0u) << message(p);
  p = EngineParameters{};
  p.anti_windup = static_cast<AntiWindup>(7);
  EXPECT_EQ(message(p), "engine.anti_windup = 7: must be one of none, held_error, freeze");
  p = EngineParameters{};
  p.step_adjustment = static_cast<StepAdjustment>(5);
  EXPECT_EQ(message(p), "engine.step_adjustment = 5: must be one of algorithm1, capture_point");
  p = EngineParameters{};
  p.feedback = static_cast<FeedbackStructure>(4);
  EXPECT_EQ(message(p), "engine.feedback = 4: must be one of paper, authors, velocity");
  p = EngineParameters{};
  p.authors_zmp_ratio = 1.5;
  EXPECT_EQ(message(p), "engine.authors_zmp_ratio = 1.5: must be finite and in [0, 1]");
  p = EngineParameters{};
  p.fall.max_tilt = 2.0;
  EXPECT_EQ(message(p),
            "fall.max_tilt = 2: must be finite and in (0, 1.570796327] (rad; upper bound pi/2)");
  p = EngineParameters{};
  p.fall.max_com_distance = 0.0;
  EXPECT_EQ(message(p), "fall.max_com_distance = 0: must be finite and > 0 (m)");
  p = EngineParameters{};
  p.arms.swing_gain = std::nan("");
  EXPECT_EQ(message(p).rfind("arms.swing_gain", 0), 0u) << message(p);
  RobotDescription robot = test::naoV5();
  robot.control_period = 0.02;
  WalkingEngine engine;
  auto e = engine.initialize(robot, EngineParameters{});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->parameter, "robot.control_period");
}

TEST(WalkingEngine, UninitializedReturnsZerosAndAFlag) {
  WalkingEngine engine;
  const JointCommand& c = engine.step(WalkRequest{}, SensorFrame{});
  EXPECT_EQ(c.flags, kEngineNotInitialized);
  for (double q : c.angles) EXPECT_EQ(q, 0.0);
}

/// The engine with the LIPM robot that produces its sensor frames.
struct ClosedLoop {
  WalkingEngine engine;
  sim::LipmRobot robot;

  static ClosedLoop make(EngineParameters parameters = {}) {
    // No sensor delay on either side (with a 3-frame delay the loop is not yet stable on
    // this plant: see the notes of the walking-engine issue).
    parameters.sensors.delay_frames = 0;
    auto engine = WalkingEngine::create(test::naoV5(), parameters);
    EXPECT_TRUE(engine);
    sim::LipmPlantParameters plant;
    plant.mass = totalMass(test::naoV5());
    plant.fall_criterion = sim::FallCriterion::kCapturePoint;
    plant.delay_frames = parameters.sensors.delay_frames;
    auto robot = sim::LipmRobot::create(plant, test::naoV5().feet);
    EXPECT_TRUE(robot);
    ClosedLoop loop{std::move(*engine), std::move(*robot)};
    loop.robot.reset(loop.engine);
    return loop;
  }
  const JointCommand& step(const WalkRequest& request, SensorFrame sensors) {
    const JointCommand& c = engine.step(request, sensors);
    robot.advance(engine);
    return c;
  }
};

TEST(WalkingEngine, TheGyrosCoMVelocityIsTheLipmRobotsVelocity) {
  // The LIPM robot's gyro reports the body rotation that moves its CoM relative to the target;
  // the engine turns it back into a CoM velocity (MeasuredState::com_velocity_world). Walking
  // and pushed (1 N s from the front at 2 s, the CoM velocity changing by 0.19 m/s), the
  // measured velocity follows the LIPM's within 2 mm/s, before and after the push.
  EngineParameters parameters;
  parameters.feedback = FeedbackStructure::kVelocity;
  ClosedLoop loop = ClosedLoop::make(parameters);
  ASSERT_TRUE(loop.robot.plant().addPush(sim::Push{sim::PushKind::kImpulse, 2.0, {-1.0, 0.0}}));
  const WalkRequest request{0.1, 0.0, 0.0, true};
  double worst = 0.0;
  double largest_change = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector2d before = loop.robot.plant().comVelocity();
    loop.step(request, loop.robot.sensors());
    const EngineSignals& s = loop.engine.signals();
    ASSERT_FALSE(loop.robot.plant().fell()) << k;
    // Signals of frame k measure the state the sensors showed: the plant before this advance.
    worst = std::max(worst, (s.com_velocity_measured - before).cwiseAbs().maxCoeff());
    largest_change = std::max(largest_change, (before - Eigen::Vector2d(0.1, 0.0)).norm());
  }
  EXPECT_LT(worst, 0.002);
  EXPECT_GT(largest_change, 0.1);
}

TEST(WalkingEngine, BadSensorsNeverReachTheJoints) {
  ClosedLoop loop = ClosedLoop::make();
  WalkingEngine* engine = &loop.engine;
  const NaoKinematics& kin = engine->kinematics();
  WalkRequest request{0.1, 0.0, 0.0, true};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 600; ++k) {
    SensorFrame s = loop.robot.sensors();
    switch (k % 6) {
      case 0:
        s.body_angle = {nan, 0.3};
        break;
      case 1:
        s.fsr_force[0] = {nan, -1.0, inf, 2.0};
        break;
      case 2:
        s.joint_angles.fill(nan);
        break;
      case 3:
        s.timestamp = nan;
        s.gyro_torso.setConstant(inf);
        break;
      case 4:
        for (auto& foot : s.fsr_force) foot.fill(0.0);
        break;  // no load at all
      default:
        s.accelerometer_torso.setConstant(nan);
        break;
    }
    const JointCommand& c = loop.step(request, s);
    ASSERT_EQ(c.flags & kEngineNonFinite, 0u) << k;
    for (std::size_t j = 0; j < kJointCount; ++j) ASSERT_TRUE(std::isfinite(c.angles[j])) << k;
    for (Side side : {Side::kLeft, Side::kRight}) {
      for (std::size_t j = 0; j < kLegJointCount; ++j) {
        const JointDescription& d = kin.legJoint(side, static_cast<LegJoint>(j));
        const double q = c.angles[index(joint(side, static_cast<LegJoint>(j)))];
        ASSERT_GE(q, d.min - 1e-12);
        ASSERT_LE(q, d.max + 1e-12);
      }
    }
    ASSERT_TRUE(engine->signals().com_target.allFinite());
  }
  EXPECT_NE(engine->signals().sensor_flags, 0u);
}

TEST(WalkingEngine, FallGuardStopsOnATiltAndHoldsTheCommandUntilReset) {
  ClosedLoop loop = ClosedLoop::make();
  WalkingEngine& engine = loop.engine;
  const WalkRequest request{0.1, 0.0, 0.0, true};
  for (int k = 0; k < 200; ++k) loop.step(request, loop.robot.sensors());
  ASSERT_EQ(engine.signals().flags & kEngineFallen, 0u);
  ASSERT_EQ(engine.signals().fall, FallCause::kNone);
  EXPECT_EQ(engine.signals().fall_time, -1.0);
  // The IMU reads 0.9 rad of pitch (beyond fall.max_tilt = 0.8): the guard trips at once.
  SensorFrame s = loop.robot.sensors();
  s.body_angle = {0.0, 0.9};
  const JointCommand first = loop.step(request, s);
  EXPECT_NE(first.flags & kEngineFallen, 0u);
  EXPECT_EQ(engine.signals().fall, FallCause::kTilt);
  EXPECT_NEAR(engine.signals().fall_time, 2.0, 1e-9);
  // Latched: whatever the sensors say afterwards, the command of the frame before stands.
  for (int k = 0; k < 100; ++k) {
    const JointCommand& held = loop.step(request, loop.robot.sensors());
    ASSERT_NE(held.flags & kEngineFallen, 0u) << k;
    ASSERT_EQ(held.angles, first.angles) << k;
    ASSERT_EQ(engine.signals().fall, FallCause::kTilt);
  }
  engine.reset();
  loop.robot.reset(engine);
  const JointCommand& after = loop.step(request, loop.robot.sensors());
  EXPECT_EQ(after.flags & kEngineFallen, 0u);
  EXPECT_EQ(engine.signals().fall, FallCause::kNone);

  // Switched off, the same reading only tilts the swing foot's target.
  EngineParameters off;
  off.fall.enabled = false;
  ClosedLoop unguarded = ClosedLoop::make(off);
  for (int k = 0; k < 200; ++k) unguarded.step(request, unguarded.robot.sensors());
  SensorFrame tilted = unguarded.robot.sensors();
  tilted.body_angle = {0.0, 0.9};
  EXPECT_EQ(unguarded.step(request, tilted).flags & kEngineFallen, 0u);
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

TEST(WalkingEngine, OccasionalBadSensorsAreBridgedByTheFallbacks) {
  // One bad channel every 10th frame: the documented fallbacks (last valid value, channel left
  // out) keep the walk going on the LIPM robot.
  ClosedLoop loop = ClosedLoop::make();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 50; ++k) loop.step(WalkRequest{0, 0, 0, false}, loop.robot.sensors());
  for (int k = 0; k < 600; ++k) {
    SensorFrame s = loop.robot.sensors();
    if (k % 10 == 0) s.body_angle.x() = nan;
    if (k % 10 == 5) s.fsr_force[static_cast<std::size_t>(k % 2)].fill(nan);
    loop.step(WalkRequest{0.1, 0.0, 0.0, true}, s);
  }
  EXPECT_FALSE(loop.robot.plant().fell());
}

TEST(WalkingEngine, StageTimingMeasuresEveryStageOnlyWhenOn) {
  ClosedLoop loop = ClosedLoop::make();
  const WalkRequest request{0.1, 0.0, 0.0, true};
  for (int k = 0; k < 50; ++k) loop.step(request, loop.robot.sensors());
  for (std::int64_t ns : loop.engine.stageNanoseconds()) EXPECT_EQ(ns, 0);
  loop.engine.setStageTiming(true);
  std::array<std::int64_t, kEngineStageCount> total{};
  for (int k = 0; k < 50; ++k) {
    loop.step(request, loop.robot.sensors());
    for (std::size_t j = 0; j < total.size(); ++j) total[j] += loop.engine.stageNanoseconds()[j];
  }
  for (std::size_t j = 0; j < total.size(); ++j) {
    EXPECT_GE(total[j], 0) << kEngineStageNames[j];
  }
  // The stages that do real work take measurable time over 50 frames.
  EXPECT_GT(total[static_cast<std::size_t>(EngineStage::kControl)], 0);
  EXPECT_GT(total[static_cast<std::size_t>(EngineStage::kSolveJoints)], 0);
  loop.engine.setStageTiming(false);
  for (std::int64_t ns : loop.engine.stageNanoseconds()) EXPECT_EQ(ns, 0);
}

TEST(WalkingEngine, TwoEnginesAreIndependentAndResetReturnsToStanding) {
  ClosedLoop a = ClosedLoop::make();
  ClosedLoop b = ClosedLoop::make();
  const JointAngles standing = a.engine.standingPose();
  EXPECT_EQ(a.engine.command().angles, standing);
  WalkRequest request{0.1, 0.0, 0.2, true};
  // a walks alone for a while; then a, b and a fresh c run: b must match c exactly.
  for (int k = 0; k < 150; ++k) a.step(request, a.robot.sensors());
  ClosedLoop c = ClosedLoop::make();
  for (int k = 0; k < 300; ++k) {
    a.step(request, a.robot.sensors());
    const JointCommand& cb = b.step(request, b.robot.sensors());
    const JointCommand& cc = c.step(request, c.robot.sensors());
    ASSERT_EQ(cb.angles, cc.angles) << k;
  }
  a.engine.reset();
  EXPECT_EQ(a.engine.command().angles, standing);
  EXPECT_EQ(a.engine.signals().frame, 0);
  EXPECT_EQ(a.engine.plan().state(), WalkState::kStanding);
}

TEST(WalkingEngine, CoordinateConversionPutsTheCommandedCoMOnTarget) {
  // f_R = ch_R - c + f_W: the CoM of the commanded posture (forward kinematics and mass model),
  // placed by the commanded support sole, is the target CoM.
  ClosedLoop loop = ClosedLoop::make();
  WalkingEngine* engine = &loop.engine;
  WalkRequest request{0.1, 0.0, 0.0, true};
  double worst = 0;
  for (int k = 0; k < 50; ++k) loop.step(WalkRequest{0, 0, 0, false}, loop.robot.sensors());
  for (int k = 0; k < 400; ++k) {
    const JointCommand& c = loop.step(request, loop.robot.sensors());
    const EngineSignals& s = engine->signals();
    const NaoKinematics& kin = engine->kinematics();
    const Side support = s.support;
    const Eigen::Isometry3d sole_in_torso = kin.soleInTorso(support, legAngles(c.angles, support));
    const Eigen::Vector3d com_in_torso = kin.comInTorso(c.angles);
    // Torso upright with the feet's heading (straight walk: yaw 0): sole_world = torso +
    // sole_in_torso.
    const Eigen::Vector3d torso_world =
        s.foot[index(support)].position_world - sole_in_torso.translation();
    worst = std::max(worst, (torso_world + com_in_torso - s.com_target).norm());
  }
  EXPECT_LT(worst, 2e-3);
}

}  // namespace
}  // namespace rstep

namespace rstep {
namespace {

/// The tilt the engine used this frame, for a standing robot whose sensors read `angles`
/// (equal loads on both feet) and the IMU angles `imu`.
Eigen::Vector2d tiltUsed(TiltSource source, const JointAngles& angles, const Eigen::Vector2d& imu) {
  EngineParameters parameters;
  parameters.sensors.tilt_source = source;
  auto engine = WalkingEngine::create(test::naoV5(), parameters);
  EXPECT_TRUE(engine.hasValue());
  SensorFrame frame;
  frame.joint_angles = angles;
  frame.body_angle = imu;
  for (auto& foot : frame.fsr_force) foot.fill(6.5);
  engine->step(WalkRequest{}, frame);
  return engine->signals().body_angle;
}

TEST(LipmRobot, ThePlantForAnEngineHasItsModelTheRobotsMassAndTheCompensatedDelay) {
  EngineParameters parameters;
  parameters.preview.zc = 0.25;
  parameters.sensors.delay_frames = 4;
  const sim::LipmPlantParameters plant = sim::plantFor(parameters, test::naoV5());
  EXPECT_EQ(plant.g, parameters.preview.g);
  EXPECT_EQ(plant.zc, 0.25);
  EXPECT_EQ(plant.dt, parameters.preview.dt);
  EXPECT_EQ(plant.mass, totalMass(test::naoV5()));
  EXPECT_EQ(plant.delay_frames, 4);
  EXPECT_EQ(plant.fall_criterion, sim::FallCriterion::kCapturePoint);
  EXPECT_TRUE(plant.com_noise_std.isZero());
}

TEST(WalkingEngine, TheLegsMeasureTheTargetCoMWhenTheJointsFollowTheCommand) {
  // sensors.com_source = kinematics with the engine's own command as the measured angles and an
  // upright torso: the legs' CoM is the target CoM of the frame the command was for (within
  // the coordinate conversion's accuracy), walking and turning. Joints that yield (knees
  // bent further than commanded) move the measured CoM; the tilt model cannot see them.
  EngineParameters parameters;
  parameters.sensors.delay_frames = 0;
  parameters.sensors.com_source = ComSource::kKinematics;
  auto engine = WalkingEngine::create(test::naoV5(), parameters);
  ASSERT_TRUE(engine.hasValue());
  SensorFrame frame;
  JointAngles command = engine->standingPose();
  Eigen::Vector3d target = engine->signals().com_target;
  double worst = 0;
  for (int k = 0; k < 400; ++k) {
    frame.joint_angles = command;
    frame.timestamp = 0.01 * k;
    const Side support = engine->signals().support;
    for (std::size_t side = 0; side < kSideCount; ++side) {
      const bool loaded =
          engine->signals().phase != Phase::kSingleSupport || side == index(support);
      frame.fsr_force[side].fill(loaded ? 6.5 : 0.0);
    }
    const WalkRequest request{0.1, 0.0, k < 200 ? 0.0 : 0.3, true};
    command = engine->step(request, frame).angles;
    if (k > 10) worst = std::max(worst, (engine->signals().com_measured - target.head<2>()).norm());
    target = engine->signals().com_target;
  }
  EXPECT_GT(target.norm(), 0.15);  // it walked
  EXPECT_LT(worst, 2e-3);
  // Both knees 0.05 rad more bent than commanded: the measured CoM moves.
  frame.joint_angles = command;
  for (Joint j : {Joint::kLKneePitch, Joint::kRKneePitch}) frame.joint_angles[index(j)] += 0.05;
  frame.timestamp += 0.01;
  engine->step(WalkRequest{}, frame);
  EXPECT_GT((engine->signals().com_measured - target.head<2>()).norm(), 3e-3);
}

TEST(WalkingEngine, SupportSoleTiltSeesTheRobotTippingNotTheTorsoBendingOverItsLegs) {
  auto engine = WalkingEngine::create(test::naoV5(), EngineParameters{});
  ASSERT_TRUE(engine.hasValue());
  const JointAngles standing = engine->standingPose();
  const Eigen::Vector2d imu{0.04, -0.03};
  // The paper's source: the IMU's angles as they are.
  EXPECT_TRUE(tiltUsed(TiltSource::kTorso, standing, imu).isApprox(imu, 1e-12));
  // Soles parallel to the torso's horizontal (the standing pose): the sole's tilt is the IMU's.
  EXPECT_LT((tiltUsed(TiltSource::kSupportSole, standing, imu) - imu).norm(), 1e-3);
  // Ankles bent by 0.03 rad with the torso upright: the soles are tilted by 0.03 rad.
  JointAngles bent = standing;
  for (Joint j : {Joint::kLAnklePitch, Joint::kRAnklePitch}) bent[index(j)] += 0.03;
  const Eigen::Vector2d sole = tiltUsed(TiltSource::kSupportSole, bent, Eigen::Vector2d::Zero());
  EXPECT_NEAR(std::abs(sole.y()), 0.03, 1e-4);
  EXPECT_NEAR(sole.x(), 0.0, 1e-4);
  // The torso tilted by exactly that against flat feet (servo compliance, not tipping): no tilt.
  EXPECT_LT(tiltUsed(TiltSource::kSupportSole, bent, -sole).norm(), 1e-3);
  // A non-finite joint angle keeps the IMU's angles.
  JointAngles broken = standing;
  broken[index(Joint::kLKneePitch)] = std::nan("");
  broken[index(Joint::kRKneePitch)] = std::nan("");
  EXPECT_TRUE(tiltUsed(TiltSource::kSupportSole, broken, imu).allFinite());
}

}  // namespace
}  // namespace rstep

namespace rstep {
namespace {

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
