// The walking engine's API on the LIPM robot's sensor frames: it refuses bad parameters by
// name, returns zeros once moved from, keeps bad sensors from the joints and bridges
// occasional ones, stops on a tilt (fall guard), times its stages, runs independent instances,
// converts coordinates, and measures the CoM from the legs and the tilt from the support sole.
// Its walks in closed loop with the LIPM robot are scenarios (tests/scenarios/lipm).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "kinematics_test_support.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/sim/lipm_plant.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace rstep {
namespace {

TEST(WalkingEngine, RefusesBadParametersByName) {
  const auto message = [](const EngineParameters& p) {
    auto e = WalkingEngine::create(test::naoV5(), p);
    return e ? std::string("accepted") : e.error().message();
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
  auto e = WalkingEngine::create(robot, EngineParameters{});
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().parameter, "robot.control_period");
}

TEST(WalkingEngine, AMovedFromEngineReturnsZerosAndAFlag) {
  auto created = WalkingEngine::create(test::naoV5(), EngineParameters{});
  ASSERT_TRUE(created);
  ASSERT_TRUE(created->initialized());
  WalkingEngine engine = std::move(*created);
  EXPECT_TRUE(engine.initialized());
  EXPECT_FALSE(created->initialized());  // NOLINT(bugprone-use-after-move): what is tested
  created->reset(Pose2{});               // NOLINT(bugprone-use-after-move)
  const JointCommand& c = created->step(WalkRequest{}, SensorFrame{});
  EXPECT_EQ(c.flags, kEngineNotInitialized);
  for (double q : c.angles) EXPECT_EQ(q, 0.0);
  EXPECT_EQ(engine.step(WalkRequest{}, SensorFrame{}).flags & kEngineNotInitialized, 0u);
}

/// The engine with the LIPM robot that produces its sensor frames.
struct ClosedLoop {
  WalkingEngine engine;
  sim::LipmRobot robot;

  static ClosedLoop make(EngineParameters parameters = {}) {
    // No sensor delay on either side: these tests are of the loop without one (the delayed
    // loop has tests of its own).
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
