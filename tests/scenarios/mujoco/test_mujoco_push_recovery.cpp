// Push recovery on the MuJoCo Nao with the engine's MuJoCo parameters (data/engine/mujoco.yaml):
// the "a push that fails without reactive stepping is survived with it", and what this
// model does instead of the paper's experiment C. docs/experiments.md ("Push direction and
// phase") has the statistics behind the chosen pushes: from behind, late in single support,
// 2.5 N s fell the robot in 19 of 29 trials without reactive stepping and in 3 of 34 with it
// (4 seeds x 30 trials each way, binned by the phase of the push); from the front it fell either
// way.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mujoco_test_support.hpp"
#include "rstep/experiments/mujoco_experiment.hpp"
#include "rstep/experiments/mujoco_walk.hpp"

namespace rstep::test {
namespace {

namespace ex = rstep::experiments;

struct PushedWalk {
  ex::WalkSummary summary;
  /// Footstep modifications applied from the push on (Algorithm 1's amounts, per frame and
  /// axis); the reactive runs also move steps of the start-up, before any push.
  int moved_after_push = 0;
};

/// `rstep walk --plant mujoco --duration 10 --push T:FX,FY [--no-reactive]`: walking at 0.1 m/s
/// from 0.5 s, a 0.1 s force pulse on the torso at `time`.
PushedWalk pushed(double time, double fx, double fy, bool reactive) {
  ex::MujocoWalkOptions o;
  o.duration = 10.0;
  o.pushes = {{time, {fx, fy, 0.0}, 0.1}};
  o.reactive = reactive;
  auto result = ex::runMujocoWalk(naoV5(), mujocoEngineParameters(), o);
  if (!result) {
    ADD_FAILURE() << result.error().message();
    return {};
  }
  PushedWalk walk{result->summary.walk, 0};
  for (const ex::WalkRow& row : result->rows) {
    if (row.signals.time < time) continue;
    for (int m = 0; m < row.signals.modification_count; ++m) {
      if (row.signals.modifications[static_cast<std::size_t>(m)].applied != 0.0) {
        ++walk.moved_after_push;
      }
    }
  }
  return walk;
}

/// `rstep walk --plant mujoco --profile P --config F --duration 7.5 --speed S [--push ...]
/// [--no-reactive]`, without the log: its summary.
ex::WalkSummary profileWalk(mujoco::RobotProfile profile, const EngineParameters& p,
                            const Eigen::Vector3d& speed, std::vector<mujoco::Push> pushes,
                            bool reactive) {
  ex::MujocoWalkOptions o;
  o.profile = profile;
  o.speed = speed;
  o.duration = 7.5;
  o.pushes = std::move(pushes);
  o.reactive = reactive;
  o.log = false;
  auto result = ex::runMujocoWalk(naoV5(), p, o);
  EXPECT_TRUE(result) << result.error().message();
  return result ? result->summary.walk : ex::WalkSummary{};
}

// The short version of experiment C that this model supports: 2.5 N s from behind (the robot is
// pushed forwards) 0.11 to 0.14 s into single support. The feet absorb the push; the
// controller's answer then carries the CoM behind the reference ZMP while the observer believes
// it moves forwards, and without reactive stepping the robot falls backwards 1.2 to 1.8 s after
// the push. With it, Algorithm 1 moves landings by 1 to 4.4 cm (forwards right after the push,
// or back a second later) and the robot walks on to the end (docs/experiments.md, "Push
// direction and phase").
TEST(PushRecovery, APushFromBehindLateInSingleSupportIsSurvivedOnlyWithReactiveStepping) {
  for (const double time : {6.71, 6.725, 6.74}) {
    const PushedWalk with = pushed(time, 25.0, 0.0, true);
    const PushedWalk without = pushed(time, 25.0, 0.0, false);
    EXPECT_FALSE(with.summary.fell)
        << "push at " << time << " s: fell at " << with.summary.fall_time << " s";
    EXPECT_GT(with.summary.modified_steps, 0) << time;
    EXPECT_GT(with.moved_after_push, 0) << time;  // the push, not the start-up, moved a step
    EXPECT_TRUE(without.summary.fell) << "push at " << time << " s";
    EXPECT_GT(without.summary.fall_time, time) << time;
    EXPECT_LT(without.summary.fall_time, time + 2.0) << time;
    EXPECT_EQ(without.summary.modified_steps, 0) << time;
  }
}

// Pins the finding that the paper's own case does not reproduce here (docs/engine.md, "Why
// reactive stepping does not help from the front"): 2 N s from the front at 6.5 s tips the
// robot over its heels, and it falls with and without reactive stepping. If this starts to
// fail, the engine got better at it: update the docs and turn this into the test above.
TEST(PushRecovery, ThePapersPushFromTheFrontFellsTheRobotEitherWay) {
  for (const bool reactive : {true, false}) {
    const ex::WalkSummary s = pushed(6.5, -20.0, 0.0, reactive).summary;
    EXPECT_TRUE(s.fell) << "reactive " << reactive;
    EXPECT_LT(s.fall_time, 8.0) << "reactive " << reactive;
  }
}

// The real_nao profile (soft fitted servos, 2 frames of command latency, 3 of sensor delay,
// sensor noise) with its own parameter set walks forwards and sideways with reactive stepping
// on, for every seed tried; the stiff profile's set falls on it within 4 s (docs/engine.md, "On
// the real_nao profile").
TEST(PushRecovery, TheRealNaoProfileWalksWithItsParameterSet) {
  auto loaded = config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) +
                                             "/data/engine/mujoco_real_nao.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  for (const Eigen::Vector3d& speed : {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0)}) {
    for (const std::uint64_t seed : {1U, 3U}) {
      ex::MujocoWalkOptions o;
      o.profile = mujoco::RobotProfile::kRealNao;
      o.speed = speed;
      o.duration = 10.0;
      o.seed = seed;
      o.log = false;
      auto result = ex::runMujocoWalk(naoV5(), *loaded, o);
      ASSERT_TRUE(result) << result.error().message();
      EXPECT_FALSE(result->summary.walk.fell) << "speed " << speed.transpose() << " seed " << seed
                                              << " fell at " << result->summary.walk.fall_time;
      EXPECT_GT(result->summary.walk.steps, 25);
    }
  }
}

// On the real_nao profile a push from the front first bends the soft joints: the legs' CoM and
// its rate (sensors.com_source = kinematics, engine.feedback = velocity) see it, the tilt model
// of Fig. 1 does not. Two pushes of the envelope's grid (docs/engine.md, "The CoM from the
// legs"): with mujoco_real_nao_legs.yaml reactive stepping survives both; without it, and with
// the same set measuring the CoM by the tilt (the paper's feedback: the profile's default set),
// the robot falls.
TEST(PushRecovery, OnTheRealNaoTheLegsCoMLetsReactiveSteppingSaveItFromTheFront) {
  auto loaded = config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) +
                                             "/data/engine/mujoco_real_nao_legs.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  ASSERT_EQ(loaded->sensors.com_source, ComSource::kKinematics);
  EngineParameters tilt = *loaded;
  tilt.sensors.com_source = ComSource::kTilt;
  tilt.feedback = FeedbackStructure::kPaper;
  struct Case {
    double time;     // [s]
    double impulse;  // [N s], from the front over 0.1 s
  };
  for (const Case c : {Case{4.0, 1.0}, Case{4.25, 1.3}}) {
    auto walk = [&](const EngineParameters& p, bool reactive) {
      return profileWalk(mujoco::RobotProfile::kRealNao, p, {0.1, 0, 0},
                         {{c.time, {-c.impulse / 0.1, 0.0, 0.0}, 0.1}}, reactive);
    };
    const ex::WalkSummary legs = walk(*loaded, true);
    EXPECT_FALSE(legs.fell) << c.impulse << " N s at " << c.time << " s: fell at "
                            << legs.fall_time;
    EXPECT_TRUE(walk(*loaded, false).fell) << c.impulse << " N s at " << c.time << " s";
    EXPECT_TRUE(walk(tilt, true).fell) << c.impulse << " N s at " << c.time << " s";
  }
}

// With the legs' set, reactive stepping makes the pendulum of experiment D worse: its steps act
// on the slow observer's late, small errors. The same set with engine.step_observer_ql
// (mujoco_real_nao_steps.yaml) offers the steps a faster correction: the falls drop to what the
// robot without reactive stepping has (docs/engine.md, "Steps that take a faster correction").
TEST(PushRecovery, OnTheRealNaoStepsThatTakeAFasterCorrectionNoLongerWorsenThePendulum) {
  const auto falls = [](const char* file) {
    auto loaded = config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) + file);
    EXPECT_TRUE(loaded) << loaded.error().message();
    ex::TrialExperimentOptions o;
    o.experiment = ex::TrialExperiment::kPendulum;
    o.pendulum_momentum = 0.9;
    o.trials = 10;
    o.jobs = 2;
    o.profile = mujoco::RobotProfile::kRealNao;
    o.configurations = ex::parseConfigurations("reactive", "configurations").value();
    auto result = ex::runTrialExperiment(naoV5(), *loaded, o);
    EXPECT_TRUE(result) << result.error().message();
    return result ? result->outcomes[0].falls : -1;
  };
  const int legs = falls("/data/engine/mujoco_real_nao_legs.yaml");
  const int steps = falls("/data/engine/mujoco_real_nao_steps.yaml");
  EXPECT_GE(legs, 6);
  EXPECT_LE(steps, 4);
}

// The simrobot2016 profile (the paper's simulator: velocity servos, no FSR data, exact sensors)
// with its parameter set (the authors' feedback structure): it walks, and 1.5 N s from the front
// at two moments of the envelope's grid is survived with reactive stepping and fells the robot
// without it, and with the paper's feedback (mujoco.yaml) with reactive stepping too
// (docs/experiments.md, "The paper's simulator").
TEST(PushRecovery, OnThePapersSimulatorReactiveSteppingSavesTheRobotFromTheFront) {
  auto loaded = config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) +
                                             "/data/engine/mujoco_simrobot2016.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  ASSERT_EQ(loaded->feedback, FeedbackStructure::kAuthors);
  const auto walk = [](const EngineParameters& p, const Eigen::Vector3d& speed,
                       std::vector<mujoco::Push> pushes, bool reactive) {
    return profileWalk(mujoco::RobotProfile::kSimRobot2016, p, speed, std::move(pushes), reactive);
  };
  for (const Eigen::Vector3d& speed : {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.05, 0)}) {
    const ex::WalkSummary s = walk(*loaded, speed, {}, true);
    EXPECT_FALSE(s.fell) << "speed " << speed.transpose() << " fell at " << s.fall_time;
    EXPECT_GT(s.steps, 20);
  }
  for (const double time : {4.0, 4.25}) {
    const std::vector<mujoco::Push> push{{time, {-15.0, 0.0, 0.0}, 0.1}};
    const ex::WalkSummary with = walk(*loaded, {0.1, 0, 0}, push, true);
    EXPECT_FALSE(with.fell) << "push at " << time << " s: fell at " << with.fall_time;
    EXPECT_GT(with.modified_steps, 0) << time;
    EXPECT_TRUE(walk(*loaded, {0.1, 0, 0}, push, false).fell) << time;
    EXPECT_TRUE(walk(mujocoEngineParameters(), {0.1, 0, 0}, push, true).fell) << time;
  }
}

TEST(PushRecovery, TheStiffProfilesSetSavesTheRobotFromTheFrontWhereThePapersFeedbackDoesNot) {
  // data/engine/mujoco_stiff.yaml, the authors' feedback structure: 1.75 N s from the front
  // (envelope medians 1.88 N s with it, 1.55 without reactive stepping, 1.65 with mujoco.yaml's
  // eq. 8; docs/engine.md, "The authors' feedback structure").
  auto loaded = config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) +
                                             "/data/engine/mujoco_stiff.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  ASSERT_EQ(loaded->feedback, FeedbackStructure::kAuthors);
  const auto walk = [](const EngineParameters& p, const Eigen::Vector3d& speed,
                       std::vector<mujoco::Push> pushes, bool reactive) {
    return profileWalk(mujoco::RobotProfile::kStiff, p, speed, std::move(pushes), reactive);
  };
  for (const Eigen::Vector3d& speed : {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.05, 0)}) {
    const ex::WalkSummary s = walk(*loaded, speed, {}, true);
    EXPECT_FALSE(s.fell) << "speed " << speed.transpose() << " fell at " << s.fall_time;
    EXPECT_LE(s.modified_steps, 1) << speed.transpose();
  }
  for (const double time : {4.0, 4.15}) {
    const std::vector<mujoco::Push> push{{time, {-17.5, 0.0, 0.0}, 0.1}};
    const ex::WalkSummary with = walk(*loaded, {0.1, 0, 0}, push, true);
    EXPECT_FALSE(with.fell) << "push at " << time << " s: fell at " << with.fall_time;
    EXPECT_GT(with.modified_steps, 0) << time;
    EXPECT_TRUE(walk(*loaded, {0.1, 0, 0}, push, false).fell) << time;
    EXPECT_TRUE(walk(mujocoEngineParameters(), {0.1, 0, 0}, push, true).fell) << time;
  }
}

TEST(PushRecovery, WithTheGyrosVelocityTheStiffProfilesStepsCatchAPushForwards) {
  // engine.authors_velocity on mujoco_stiff.yaml: 3.2 N s from behind at two moments of the
  // envelope's grid (thresholds 3.6 N s with it, 2.15 and 2.2 without; docs/engine.md, "The
  // gyro's velocity in the steps' correction") is survived with it, and fells the robot with
  // the set as it is and without reactive stepping. (Survival is not monotone in the impulse
  // there: 2.4 to 2.8 N s fell the robot either way.)
  auto loaded = config::loadEngineParameters(std::string(RSTEP_SOURCE_DIR) +
                                             "/data/engine/mujoco_stiff.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message();
  ASSERT_FALSE(loaded->authors_velocity);
  EngineParameters velocity = *loaded;
  velocity.authors_velocity = true;
  for (const double time : {4.1, 4.35}) {
    const std::vector<mujoco::Push> push{{time, {32.0, 0.0, 0.0}, 0.1}};
    const ex::WalkSummary with =
        profileWalk(mujoco::RobotProfile::kStiff, velocity, {0.1, 0, 0}, push, true);
    EXPECT_FALSE(with.fell) << "push at " << time << " s: fell at " << with.fall_time;
    EXPECT_GT(with.modified_steps, 0) << time;
    EXPECT_TRUE(profileWalk(mujoco::RobotProfile::kStiff, *loaded, {0.1, 0, 0}, push, true).fell)
        << time;
    EXPECT_TRUE(profileWalk(mujoco::RobotProfile::kStiff, velocity, {0.1, 0, 0}, push, false).fell)
        << time;
  }
  // Undisturbed, forwards and sideways, it walks and moves at most one step.
  for (const Eigen::Vector3d& speed : {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.05, 0)}) {
    const ex::WalkSummary s = profileWalk(mujoco::RobotProfile::kStiff, velocity, speed, {}, true);
    EXPECT_FALSE(s.fell) << "speed " << speed.transpose() << " fell at " << s.fall_time;
    EXPECT_LE(s.modified_steps, 1) << speed.transpose();
  }
}

}  // namespace
}  // namespace rstep::test
