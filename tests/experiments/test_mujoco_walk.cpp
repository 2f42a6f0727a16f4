// The closed-loop walk on the MuJoCo Nao (runMujocoWalk): the loop's wiring, its log and
// summary, pushes and the pendulum as the simulation reports them, reproducibility, bad options.
// The tests do not depend on how well the engine is tuned for this plant: they check what the
// runner records, not whether the robot keeps its balance (except for a 10 N s push, which no
// configuration survives).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "kinematics_test_support.hpp"
#include "rstep/experiments/mujoco_walk.hpp"
#include "temp_dir.hpp"

namespace rstep::test {
namespace {

namespace ex = rstep::experiments;

/// Open loop (no observer feedback, no orientation control): the engine's most stable
/// configuration on this plant so far (docs/simulation.md).
EngineParameters openLoop() {
  EngineParameters p;
  p.observer_feedback = false;
  p.orientation_control = false;
  return p;
}

ex::MujocoWalkResult walk(const EngineParameters& parameters, const ex::MujocoWalkOptions& o) {
  auto result = ex::runMujocoWalk(naoV5(), parameters, o);
  if (!result) {
    ADD_FAILURE() << result.error().message();
    return {};
  }
  return std::move(result).value();
}

ex::MujocoWalkOptions pushedWalk(std::uint64_t seed) {
  ex::MujocoWalkOptions o;
  o.duration = 2.0;
  o.pushes = {{1.0, {-20.0, 0.0, 0.0}, 0.1}};  // 2 N s from the front
  o.seed = seed;
  o.noise.joint = 0.002;
  o.noise.fsr = 0.5;
  o.noise.gyro = 0.01;
  return o;
}

TEST(MujocoWalk, ASeededPushTrialReproducesItsLogExactly) {
  const TempDir dir;
  const auto write = [&](const ex::MujocoWalkResult& r, const std::string& name) {
    auto written = ex::writeMujocoWalkOutputs(r, dir / name, std::nullopt);
    EXPECT_TRUE(written) << (written ? "" : written.error().message());
    return readTextFile(dir / name / "log.csv");
  };
  const std::string a = write(walk(openLoop(), pushedWalk(7)), "a");
  const std::string b = write(walk(openLoop(), pushedWalk(7)), "b");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(readTextFile(dir / "a" / "summary.json"), readTextFile(dir / "b" / "summary.json"));
  // The noise comes from the seed: another seed, another log.
  EXPECT_NE(write(walk(openLoop(), pushedWalk(8)), "c"), a);
}

TEST(MujocoWalk, TheStepRealisationComparesTheCommandedStepsWithTheTrueOnes) {
  ex::MujocoWalkOptions o;
  o.duration = 4.0;
  const ex::MujocoWalkResult r = walk(openLoop(), o);
  ASSERT_FALSE(r.summary.walk.fell);
  const ex::StepRealisation& s = r.summary.step_realisation;
  // Every change of support is read: as many as the engine counts steps, give or take the
  // start and the last one (read 5 frames late).
  EXPECT_GE(s.steps, 8);
  EXPECT_NEAR(s.steps, r.summary.walk.steps, 2);
  // Undisturbed on the stiff servos the feet land within a centimetre of their command; a step
  // spans the feet's lateral distance (0.1 m) and a few centimetres forward.
  EXPECT_LT(s.shortfall_mean, 0.01);
  EXPECT_GE(s.shortfall_max, s.shortfall_mean);
  EXPECT_GT(s.commanded_max, 0.09);
  EXPECT_LT(s.commanded_max, 0.13);
  // The swing load, recounted from the log's single-support frames.
  double load = 0;
  int loaded = 0;
  int frames = 0;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const EngineSignals& signals = r.rows[k].signals;
    if (signals.phase != Phase::kSingleSupport) continue;
    const double f = r.frames[k].sole_force[index(other(signals.support))];
    load += f;
    loaded += f > ex::StepRealisation::kLoadedForce ? 1 : 0;
    ++frames;
  }
  ASSERT_GT(frames, 0);
  EXPECT_NEAR(s.swing_load_mean, load / frames, 1e-9);
  EXPECT_NEAR(s.swing_loaded_fraction, static_cast<double>(loaded) / frames, 1e-12);
  EXPECT_NE(ex::mujocoWalkSummaryJson(r).find("\"step_realisation\": {"), std::string::npos);
}

TEST(MujocoWalk, TheLogFollowsTheLoopFrameByFrame) {
  ex::MujocoWalkOptions o;
  o.duration = 1.0;
  o.speed = Eigen::Vector3d::Zero();
  const EngineParameters parameters = openLoop();
  const ex::MujocoWalkResult r = walk(parameters, o);
  ASSERT_EQ(r.rows.size(), 100u);
  ASSERT_EQ(r.frames.size(), 100u);
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    EXPECT_EQ(r.rows[k].signals.frame, static_cast<std::int64_t>(k));
    EXPECT_NEAR(r.rows[k].signals.time, 0.01 * static_cast<double>(k), 1e-12);
  }
  // Frame 0 is the reset state: the standing pose's CoM above the soles' midpoint, at rest.
  EXPECT_NEAR(r.rows[0].com_true.y(), 0.0, 0.01);
  EXPECT_LT(r.rows[0].com_velocity_true.norm(), 1e-9);
  EXPECT_GT(r.frames[0].com_z, 0.2);
  // Standing (walking in place starts at 0.5 s): both soles carry the weight, the contact CoP
  // lies between them.
  const ex::MujocoFrame& f = r.frames[30];
  EXPECT_TRUE(f.cop_valid);
  EXPECT_NEAR(f.sole_force[0] + f.sole_force[1], totalMass(naoV5()) * 9.80665, 3.0);
  EXPECT_NEAR(r.rows[30].zmp_true.y(), 0.0, 0.02);
  EXPECT_NEAR(r.frames[30].torso_tilt, 0.0, 0.05);
  // The soles' truth: standing flat where they were commanded (the world and plan frames
  // coincide at the start), the left one on the left.
  for (Side side : {Side::kLeft, Side::kRight}) {
    const Eigen::Vector3d& sole = f.sole_true[index(side)];
    const FootPose& commanded = r.rows[30].signals.foot[index(side)];
    EXPECT_NEAR(sole.x(), commanded.position_world.x(), 0.005);
    EXPECT_NEAR(sole.y(), commanded.position_world.y(), 0.005);
    EXPECT_NEAR(sole.z(), 0.0, 0.02);  // pitch [rad]
  }
  EXPECT_GT(f.sole_true[index(Side::kLeft)].y(), 0.03);
  // The log's joint columns: the command, and the simulation's angles near it.
  EXPECT_NEAR(r.frames.back().joints_true[static_cast<std::size_t>(Joint::kLKneePitch)],
              r.rows.back().joints[static_cast<std::size_t>(Joint::kLKneePitch)], 0.05);
  // The simulation's sensor delay is the one the engine compensates.
  auto so = ex::simulationOptions(o);
  ASSERT_TRUE(so);
  EXPECT_EQ(so->delay_frames, parameters.sensors.delay_frames);
  // The summary says what ran.
  const std::string json = ex::mujocoWalkSummaryJson(r);
  EXPECT_NE(json.find("\"plant\": \"mujoco\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"observer\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"reactive\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"pendulum\": null"), std::string::npos) << json;
}

TEST(MujocoWalk, ATenNewtonSecondPushIsAFallWithItsTimeReasonAndImpulse) {
  ex::MujocoWalkOptions o;
  o.duration = 4.0;
  o.start_time = o.duration;  // standing
  o.pushes = {{1.0, {-50.0, 0.0, 0.0}, 0.2}};
  o.after_fall = 0.5;
  const ex::MujocoWalkResult r = walk(openLoop(), o);
  const ex::MujocoWalkSummary& s = r.summary;
  ASSERT_TRUE(s.walk.fell);
  EXPECT_GT(s.walk.fall_time, 1.0);
  EXPECT_LT(s.walk.fall_time, 3.0);
  EXPECT_TRUE(s.walk.fall_reason == "tilt" || s.walk.fall_reason == "body_contact")
      << s.walk.fall_reason;
  // The run ends after_fall after the fall (to the frame).
  EXPECT_LE(s.walk.duration, s.walk.fall_time + o.after_fall + 0.02);
  EXPECT_NEAR(s.applied_impulse_world.x(), -10.0, 1e-9);
  EXPECT_NEAR(s.applied_impulse_world.y(), 0.0, 1e-12);
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_NE(s.pushes[0].find("from the front"), std::string::npos) << s.pushes[0];
  EXPECT_NE(s.pushes[0].find("impulse 10 N s"), std::string::npos) << s.pushes[0];
  // The log's fall flag switches on at the fall and stays on.
  bool seen = false;
  for (const ex::WalkRow& row : r.rows) {
    if (seen) {
      EXPECT_TRUE(row.fell);
    }
    seen = seen || row.fell;
  }
  EXPECT_TRUE(seen);
  const std::string json = ex::mujocoWalkSummaryJson(r);
  EXPECT_NE(json.find("\"applied_impulse_azimuth_deg\": 180"), std::string::npos) << json;
  EXPECT_NE(json.find("\"fell\": true"), std::string::npos) << json;
}

TEST(MujocoWalk, ThePendulumHitsAndTheSummarySaysWithWhat) {
  ex::MujocoWalkOptions o;
  o.duration = 1.2;
  o.start_time = o.duration;  // standing
  mujoco::PendulumRelease release;
  release.time = 0.3;
  o.pendulum = release;
  const ex::MujocoWalkResult r = walk(openLoop(), o);
  const mujoco::PendulumReport& p = r.summary.pendulum;
  ASSERT_TRUE(p.hit_time.has_value());
  EXPECT_GT(*p.hit_time, release.time);
  EXPECT_NEAR(p.momentum_at_hit, 1.13, 0.05);
  EXPECT_GT(p.impulse_on_robot, 0.5);
  const std::string json = ex::mujocoWalkSummaryJson(r);
  EXPECT_NE(json.find("\"momentum_at_hit\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"beam\": null"), std::string::npos) << json;
}

TEST(MujocoWalk, TheBeamIsInTheModelAndInTheSummary) {
  ex::MujocoWalkOptions o;
  o.duration = 0.2;
  o.beam = mujoco::BeamOptions{};
  o.beam->center_world = {0.3, 0.05};
  o.beam->length = 0.06;
  auto so = ex::simulationOptions(o);
  ASSERT_TRUE(so);
  ASSERT_TRUE(so->model.beam.has_value());
  EXPECT_EQ(so->model.beam->length, 0.06);
  const std::string json = ex::mujocoWalkSummaryJson(walk(openLoop(), o));
  EXPECT_NE(json.find("\"length\": 0.059999999999999998"), std::string::npos) << json;
}

TEST(MujocoWalk, TheSwitchesOfTheOptionsOverrideTheParameters) {
  const ex::MujocoWalkOptions o = [] {
    ex::MujocoWalkOptions w;
    w.reactive = false;
    w.observer = false;
    return w;
  }();
  const EngineParameters p = ex::walkParameters(EngineParameters{}, o);
  EXPECT_FALSE(p.modifier.enabled);
  EXPECT_FALSE(p.observer_feedback);
  const EngineParameters q = ex::walkParameters(EngineParameters{}, ex::MujocoWalkOptions{});
  EXPECT_EQ(q.modifier.enabled, EngineParameters{}.modifier.enabled);
  EXPECT_EQ(q.observer_feedback, EngineParameters{}.observer_feedback);
}

TEST(MujocoWalk, BadOptionsNameTheFlagTheValueAndTheRange) {
  const auto error = [](const ex::MujocoWalkOptions& o) -> std::string {
    auto so = ex::simulationOptions(o);
    return so ? "" : so.error().message();
  };
  const auto with = [](auto change) {
    ex::MujocoWalkOptions o;
    change(o);
    return o;
  };
  struct Case {
    ex::MujocoWalkOptions options;
    const char* named;
  };
  const std::vector<Case> cases{
      {with([](auto& o) { o.duration = -1; }), "--duration = -1"},
      {with([](auto& o) { o.speed.x() = NAN; }), "--speed[0]"},
      {with([](auto& o) {
         o.pushes = {{20.0, {1.0, 0.0, 0.0}, 0.1}};
       }),
       "--push[0].time = 20"},
      {with([](auto& o) {
         o.pushes = {{1.0, {1.0, 0.0, 0.0}, 0.0}};
       }),
       "--push[0].duration"},
      {with([](auto& o) {
         o.pushes = {{1.0, {2000.0, 0.0, 0.0}, 0.1}};
       }),
       "--push[0].force"},
      {with([](auto& o) {
         o.pendulum = mujoco::PendulumRelease{11.0, 1.13};
       }),
       "--pendulum.time"},
      {with([](auto& o) {
         o.pendulum = mujoco::PendulumRelease{1.0, 50.0};
       }),
       "mujoco.pendulum_release.momentum = 50"},
      {with([](auto& o) {
         o.beam = mujoco::BeamOptions{{20.0, 0.0}};
       }),
       "--beam.x = 20"},
      {with([](auto& o) { o.noise.fsr = 9; }), "--fsr-noise = 9: must be in [0, 5] (N)"},
      {with([](auto& o) { o.noise.joint = -1; }), "--joint-noise"}};
  for (const Case& c : cases) {
    const std::string message = error(c.options);
    EXPECT_NE(message.find(c.named), std::string::npos) << c.named << ": " << message;
    auto run = ex::runMujocoWalk(naoV5(), openLoop(), c.options);
    EXPECT_FALSE(run) << c.named;
  }
  EXPECT_EQ(error(ex::MujocoWalkOptions{}), "");
}

}  // namespace
}  // namespace rstep::test
