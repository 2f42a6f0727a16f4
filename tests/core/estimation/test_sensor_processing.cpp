// Sensor processing: the FSR centre of pressure, the tilted CoM (paper Fig. 1), the delay
// compensation, and every bad input with its documented fallback; nothing non-finite out.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "engine_parts_support.hpp"
#include "rstep/core/engine/orientation_controller.hpp"
#include "rstep/core/estimation/sensor_processing.hpp"

namespace rstep {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SensorProcessor makeProcessor(const SensorParameters& p = {}) {
  auto created = SensorProcessor::create(p, test::naoFeet());
  EXPECT_TRUE(created.hasValue()) << (created ? "" : created.error().message());
  return std::move(created).value();
}

SensorParameters noDelay() {
  SensorParameters p;
  p.delay_frames = 0;
  return p;
}

FootPose foot(double x, double y, double yaw = 0.0) {
  FootPose f;
  f.position_world = {x, y, 0.0};
  f.yaw_world = yaw;
  return f;
}

SensorContext standing() {
  SensorContext c;
  c.foot_world = {foot(0.0, 0.05), foot(0.0, -0.05)};
  c.loaded = {true, true};
  c.target_com_world = {0.0, 0.0, 0.26};
  c.expected_zmp_world = {0.0, 0.0};
  return c;
}

// Every number of a MeasuredState is finite.
bool allFinite(const MeasuredState& m) {
  bool ok = m.com_world.allFinite() && m.zmp_world.allFinite() && m.com_tilted_world.allFinite() &&
            m.cop_world.allFinite() && m.body_angle.allFinite() && m.gyro_torso.allFinite() &&
            m.accelerometer_torso.allFinite() && std::isfinite(m.timestamp) &&
            m.com_velocity_world.allFinite();
  for (double q : m.joint_angles) ok = ok && std::isfinite(q);
  for (double f : m.foot_load) ok = ok && std::isfinite(f);
  return ok;
}

SensorFrame frameAt(double t) {
  SensorFrame f;
  f.timestamp = t;
  for (auto& side : f.fsr_force) side.fill(5.0);
  return f;
}

TEST(SensorProcessing, CentreOfPressureFromKnownForces) {
  SensorProcessor processor = makeProcessor(noDelay());
  const FootDescription feet = test::naoFeet();
  SensorContext c = standing();
  c.foot_world = {foot(0.10, 0.05, std::numbers::pi / 2), foot(0.0, -0.05)};
  c.loaded = {true, false};
  SensorFrame f = frameAt(0.0);
  f.fsr_force[index(Side::kLeft)] = {1.0, 2.0, 3.0, 4.0};
  f.fsr_force[index(Side::kRight)] = {0.0, 0.0, 0.0, 0.0};
  MeasuredState m;
  processor.process(f, c, m);
  // Weighted mean in the sole frame, then rotated by 90 degrees and placed at the foot.
  Eigen::Vector2d sole = Eigen::Vector2d::Zero();
  const std::array<double, 4> w{1.0, 2.0, 3.0, 4.0};
  for (std::size_t i = 0; i < 4; ++i) sole += w[i] * feet.fsr[i];
  sole /= 10.0;
  const Eigen::Vector2d expected(0.10 - sole.y(), 0.05 + sole.x());
  EXPECT_NEAR((m.cop_world - expected).norm(), 0.0, 1e-15);
  EXPECT_NEAR((m.zmp_world - expected).norm(), 0.0, 1e-15);  // no delay, expected ZMP 0
  EXPECT_TRUE(m.zmp_valid);
  EXPECT_EQ(m.flags & ~kHistoryShort, kSensorsOk);
  EXPECT_DOUBLE_EQ(m.foot_load[0], 10.0);
  // The right foot's FSRs are mirrored: equal forces on both feet of a symmetric stance give a
  // CoP on the centre line, at the mean x of the FSRs.
  SensorProcessor second = makeProcessor(noDelay());
  f = frameAt(0.0);
  second.process(f, standing(), m);
  double mean_x = 0;
  for (const auto& r : feet.fsr) mean_x += r.x() / 4.0;
  EXPECT_NEAR(m.cop_world.x(), mean_x, 1e-15);
  EXPECT_NEAR(m.cop_world.y(), 0.0, 1e-15);
  EXPECT_EQ(second.fsrPosition(Side::kRight, Fsr::kFrontLeft), mirrored(feet.fsr[0]));
}

TEST(SensorProcessing, ComFromAKnownTiltAboutTheSupportFoot) {
  // Fig. 1: the robot tips about its support foot by phi; the CoM rotates with it.
  SensorProcessor processor = makeProcessor(noDelay());
  SensorContext c = standing();
  c.foot_world = {foot(0.03, 0.05), foot(0.0, -0.05)};
  c.loaded = {true, false};
  c.target_com_world = {0.01, 0.0, 0.26};
  SensorFrame f = frameAt(0.0);
  f.body_angle = {0.0, 0.1};  // pitched forward
  MeasuredState m;
  processor.process(f, c, m);
  const Eigen::Vector3d pivot(0.03, 0.05, 0.0);
  const Eigen::Vector3d tilted =
      pivot + Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) * (c.target_com_world - pivot);
  EXPECT_NEAR((m.com_tilted_world - tilted).norm(), 0.0, 1e-15);
  EXPECT_NEAR((m.com_world - tilted.head<2>()).norm(), 0.0, 1e-15);
  EXPECT_TRUE(m.com_valid);
  // Small-angle check: forward by about zc * phi.
  EXPECT_NEAR(m.com_world.x() - 0.01, 0.26 * 0.1, 0.003);
  // Roll to the right moves the CoM to -y. Double support: pivot between the feet.
  SensorProcessor both = makeProcessor(noDelay());
  c = standing();
  f.body_angle = {0.05, 0.0};
  both.process(f, c, m);
  EXPECT_NEAR(m.com_world.y(), -0.26 * std::sin(0.05), 1e-15);
  EXPECT_NEAR(m.com_world.x(), 0.0, 1e-15);
}

TEST(SensorProcessing, ResidualFiltersRespondToAStepAsAFirstOrderLowPass) {
  SensorParameters p = noDelay();
  p.com_filter_time = 0.03;
  p.zmp_filter_time = 0.05;
  SensorProcessor processor = makeProcessor(p);
  SensorProcessor unfiltered = makeProcessor(noDelay());
  const SensorContext c = standing();
  MeasuredState m;
  MeasuredState raw;
  // First frame: no tilt, the CoP at the FSRs' mean: passes through (the filter starts there).
  processor.process(frameAt(0.0), c, m);
  unfiltered.process(frameAt(0.0), c, raw);
  const Eigen::Vector2d zmp0 = raw.zmp_world;
  EXPECT_TRUE((m.zmp_world - zmp0).norm() < 1e-15);
  // Then a step: tilted by 0.1 rad and all the weight on the front FSRs.
  const double a_com = 0.01 / (0.03 + 0.01);
  const double a_zmp = 0.01 / (0.05 + 0.01);
  Eigen::Vector2d com_filtered = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_filtered = zmp0;
  for (int k = 1; k <= 30; ++k) {
    SensorFrame f = frameAt(0.01 * k);
    f.body_angle = {0.0, 0.1};
    for (auto& side : f.fsr_force) side = {10.0, 10.0, 0.0, 0.0};
    processor.process(f, c, m);
    unfiltered.process(f, c, raw);
    com_filtered += a_com * (raw.com_world - com_filtered);
    zmp_filtered += a_zmp * (raw.zmp_world - zmp_filtered);
    ASSERT_NEAR((m.com_world - com_filtered).norm(), 0.0, 1e-12) << k;
    ASSERT_NEAR((m.zmp_world - zmp_filtered).norm(), 0.0, 1e-12) << k;
  }
  // After 10 time constants the filtered values have reached the raw ones.
  EXPECT_NEAR((m.com_world - raw.com_world).norm(), 0.0, 1e-4);
  EXPECT_GT(raw.com_world.x(), 0.02);  // the step was a real one
  // Refused: a negative or non-finite time constant, named.
  p.zmp_filter_time = -0.01;
  auto bad = SensorProcessor::create(p, test::naoFeet());
  ASSERT_FALSE(bad.hasValue());
  EXPECT_NE(bad.error().message().find("sensors.zmp_filter_time"), std::string::npos);
  p.zmp_filter_time = 0.0;
  p.com_filter_time = std::nan("");
  bad = SensorProcessor::create(p, test::naoFeet());
  ASSERT_FALSE(bad.hasValue());
  EXPECT_NE(bad.error().message().find("sensors.com_filter_time"), std::string::npos);
}

TEST(SensorProcessing, ComVelocityFromTheGyroAboutTheSupportFoot) {
  // Pitching forward at w about the support foot moves the CoM forward at h w; rolling right
  // (positive roll) moves it to -y; added to this frame's target velocity. A gyro out of range
  // leaves the channel invalid (the target velocity, no residual).
  SensorProcessor processor = makeProcessor(noDelay());
  SensorContext c = standing();
  c.loaded = {true, false};
  c.target_com_world = {0.02, 0.05, 0.26};
  c.target_com_velocity_world = {0.1, -0.02};
  SensorFrame f = frameAt(0.0);
  f.gyro_torso = {0.0, 0.4, 0.0};
  MeasuredState m;
  processor.process(f, c, m);
  ASSERT_TRUE(m.com_velocity_valid);
  EXPECT_NEAR(m.com_velocity_world.x(), 0.1 + 0.26 * 0.4, 1e-12);
  EXPECT_NEAR(m.com_velocity_world.y(), -0.02, 1e-12);
  f.gyro_torso = {0.3, 0.0, 5.0};  // the yaw rate is the plan's: no effect
  processor.process(f, c, m);
  EXPECT_NEAR(m.com_velocity_world.x(), 0.1, 1e-12);
  EXPECT_NEAR(m.com_velocity_world.y(), -0.02 - 0.26 * 0.3, 1e-12);
  f.gyro_torso = {kNan, 0.0, 0.0};
  processor.process(f, c, m);
  EXPECT_FALSE(m.com_velocity_valid);
  EXPECT_EQ(m.com_velocity_world, c.target_com_velocity_world);
  // A bad target velocity is a bad context: nothing measured.
  f = frameAt(0.01);
  c.target_com_velocity_world = {kInf, 0.0};
  processor.process(f, c, m);
  EXPECT_TRUE(m.has(kBadContext));
  EXPECT_FALSE(m.com_velocity_valid);
  EXPECT_TRUE(m.com_velocity_world.allFinite());
}

TEST(SensorProcessing, ComFromTheLegsIsTheLoadedSoleOfFrameKMinusDPlusTheLegsVector) {
  // com_source = kinematics: c = f_sole[k-d] + r (LegMeasurement), compared with the target of
  // k-d and applied to this frame's; the velocity is the rate of that residual, not across a
  // change of the sole; without a valid leg measurement the tilt model measures.
  SensorParameters p;
  p.delay_frames = 1;
  p.com_source = ComSource::kKinematics;
  SensorProcessor processor = makeProcessor(p);
  SensorContext c = standing();
  c.foot_world = {foot(0.10, 0.05), foot(0.0, -0.05)};
  c.target_com_world = {0.05, 0.0, 0.26};
  c.target_com_velocity_world = {0.1, 0.0};
  LegMeasurement legs;
  legs.sole = Side::kLeft;
  legs.com_from_sole_world = {-0.04, -0.04, 0.25};
  legs.valid = true;
  SensorFrame f = frameAt(0.0);
  MeasuredState m;
  processor.process(f, c, m, &legs);  // the history is short: frame 0 is its own k-d
  EXPECT_TRUE(m.com_tilted_world.isApprox(Eigen::Vector3d(0.06, 0.01, 0.25), 1e-12));
  EXPECT_FALSE(m.com_velocity_valid);  // no rate yet

  // Frame 1: the feet and targets have moved on; the sensors describe frame 0.
  SensorContext c1 = c;
  c1.foot_world = {foot(0.12, 0.05), foot(0.0, -0.05)};
  c1.target_com_world = {0.06, 0.0, 0.26};
  legs.com_from_sole_world = {-0.038, -0.04, 0.25};
  f = frameAt(0.01);
  processor.process(f, c1, m, &legs);
  ASSERT_TRUE(m.com_valid);
  // Residual against frame 0: (0.10 - 0.038 - 0.05, 0.05 - 0.04 - 0) = (0.012, 0.01).
  EXPECT_TRUE(m.com_world.isApprox(Eigen::Vector2d(0.06 + 0.012, 0.01), 1e-12));
  ASSERT_TRUE(m.com_velocity_valid);
  // Residual rate (0.012 - 0.01) / 0.01 = 0.2 m/s on x, on top of the target velocity.
  EXPECT_NEAR(m.com_velocity_world.x(), 0.1 + 0.2, 1e-9);
  EXPECT_NEAR(m.com_velocity_world.y(), 0.0, 1e-9);

  // The weight moves to the right sole: a new residual, but no rate across the change.
  legs.sole = Side::kRight;
  legs.com_from_sole_world = {0.07, 0.06, 0.25};
  processor.process(frameAt(0.02), c1, m, &legs);
  EXPECT_TRUE(m.com_tilted_world.isApprox(Eigen::Vector3d(0.07, 0.01, 0.25), 1e-12));
  EXPECT_FALSE(m.com_velocity_valid);
  EXPECT_EQ(m.com_velocity_world, c1.target_com_velocity_world);

  // No valid leg measurement: Fig. 1's tilt model (zero tilt: the target of k-d).
  legs.valid = false;
  processor.process(frameAt(0.03), c1, m, &legs);
  EXPECT_TRUE(m.com_tilted_world.isApprox(c1.target_com_world, 1e-12));
  processor.process(frameAt(0.04), c1, m, nullptr);
  EXPECT_TRUE(m.com_world.isApprox(c1.target_com_world.head<2>(), 1e-12));
  EXPECT_TRUE(allFinite(m));
}

TEST(SensorProcessing, ComAboutTheGroundUnderTheCom) {
  SensorParameters p = noDelay();
  p.pivot = ComPivot::kUnderCom;
  SensorProcessor processor = makeProcessor(p);
  SensorContext c = standing();
  c.target_com_world = {0.02, 0.01, 0.26};
  SensorFrame f = frameAt(0.0);
  f.body_angle = {0.0, -0.2};
  MeasuredState m;
  processor.process(f, c, m);
  EXPECT_NEAR(m.com_world.x(), 0.02 - 0.26 * std::sin(0.2), 1e-15);
  EXPECT_NEAR(m.com_world.y(), 0.01, 1e-15);
}

TEST(SensorProcessing, DelayIsCompensatedWithTheTargetsOfDFramesEarlier) {
  SensorParameters p;
  p.delay_frames = 3;
  SensorProcessor processor = makeProcessor(p);
  const FootDescription feet = test::naoFeet();
  // The CoM walks forward; the sensors see the robot of 3 frames ago, tilted by a constant
  // 0.05 rad about the support foot; the FSRs show the expected ZMP of 3 frames ago.
  std::vector<SensorContext> contexts;
  for (int k = 0; k < 30; ++k) {
    SensorContext c = standing();
    c.loaded = {true, false};
    c.foot_world[0] = foot(0.0, 0.05);
    c.target_com_world = {0.003 * k, 0.0, 0.26};
    c.expected_zmp_world = {0.0, 0.05};  // on the left foot's origin
    contexts.push_back(c);
  }
  MeasuredState m;
  for (int k = 0; k < 30; ++k) {
    SensorFrame f = frameAt(0.01 * k);
    f.body_angle = {0.0, 0.05};
    // FSR forces whose CoP is the left foot's origin (the expected ZMP): solve for the two
    // front/rear pairs by moments is overkill; use equal forces and subtract the known offset.
    f.fsr_force[index(Side::kRight)].fill(0.0);
    processor.process(f, contexts[static_cast<std::size_t>(k)], m);
    EXPECT_EQ(m.has(kHistoryShort), k < 3) << k;
    const int past = std::max(0, k - 3);
    const SensorContext& then = contexts[static_cast<std::size_t>(past)];
    const Eigen::Vector3d pivot = then.foot_world[0].position_world;
    const Eigen::Vector3d tilted =
        pivot + bodyRotation({0.0, 0.05}) * (then.target_com_world - pivot);
    const Eigen::Vector2d expected_com =
        contexts[static_cast<std::size_t>(k)].target_com_world.head<2>() +
        (tilted - then.target_com_world).head<2>();
    EXPECT_NEAR((m.com_world - expected_com).norm(), 0.0, 1e-15) << k;
    // Comparing with the target of 3 frames earlier: the error is the tilt alone, not the
    // 3 frames of motion (0.009 m) a naive comparison with this frame's target would add.
    EXPECT_NEAR(m.com_world.x() - contexts[static_cast<std::size_t>(k)].target_com_world.x(),
                tilted.x() - then.target_com_world.x(), 1e-15);
    double mean_x = 0, mean_y = 0;
    for (const auto& r : feet.fsr) {
      mean_x += r.x() / 4.0;
      mean_y += r.y() / 4.0;
    }
    // zmp = expected[k] + (cop - expected[k-3]); expected constant here.
    EXPECT_NEAR(m.zmp_world.x(), mean_x, 1e-15);
    EXPECT_NEAR(m.zmp_world.y(), 0.05 + mean_y, 1e-15);
  }
}

TEST(SensorProcessing, ZeroTiltAndExactFsrsMeasureTheTargetDespiteTheDelay) {
  SensorParameters p;
  p.delay_frames = 5;
  SensorProcessor processor = makeProcessor(p);
  MeasuredState m;
  std::vector<Eigen::Vector2d> zmp_history;
  for (int k = 0; k < 40; ++k) {
    SensorContext c = standing();
    c.loaded = {true, false};
    c.target_com_world = {0.01 * std::sin(0.3 * k), 0.02 * std::cos(0.2 * k), 0.26};
    // Expected ZMP = the CoP of equal forces on the left foot, moved along with the foot.
    c.foot_world[0] = foot(0.002 * k, 0.05);
    SensorFrame f = frameAt(0.01 * k);  // equal forces on the left foot: CoP at the FSRs' mean
    f.fsr_force[index(Side::kRight)].fill(0.0);
    processor.process(f, c, m);
    zmp_history.push_back(m.cop_world);
    EXPECT_NEAR((m.com_world - c.target_com_world.head<2>()).norm(), 0.0, 1e-15) << k;
  }
  // The CoP is computed at the foot pose of 5 frames ago.
  EXPECT_NEAR(zmp_history[30].x() - zmp_history[29].x(), 0.002, 1e-15);
  EXPECT_NEAR(zmp_history[3].x(), zmp_history[0].x(), 1e-15);  // history short: oldest frame
}

TEST(SensorProcessing, BadJointAnglesKeepTheirLastValue) {
  SensorProcessor processor = makeProcessor(noDelay());
  SensorFrame f = frameAt(0.0);
  f.joint_angles[index(Joint::kLKneePitch)] = 1.0;
  MeasuredState m;
  processor.process(f, standing(), m);
  EXPECT_FALSE(m.has(kJointAngleInvalid));
  for (double bad : {kNan, kInf, 3.5, -3.5}) {
    f.timestamp += 0.01;
    f.joint_angles[index(Joint::kLKneePitch)] = bad;
    f.joint_angles[index(Joint::kHeadYaw)] = 0.2;
    processor.process(f, standing(), m);
    EXPECT_TRUE(m.has(kJointAngleInvalid)) << bad;
    EXPECT_EQ(m.joint_angles[index(Joint::kLKneePitch)], 1.0);
    EXPECT_EQ(m.joint_angles[index(Joint::kHeadYaw)], 0.2);  // the others pass
    EXPECT_TRUE(m.com_valid && m.zmp_valid);
  }
}

TEST(SensorProcessing, BadBodyAnglesAreHeldThenTheComIsDropped) {
  SensorParameters p = noDelay();
  p.max_hold_frames = 3;
  SensorProcessor processor = makeProcessor(p);
  SensorFrame f = frameAt(0.0);
  f.body_angle = {0.0, 0.1};
  MeasuredState m;
  processor.process(f, standing(), m);
  const Eigen::Vector2d good_com = m.com_world;
  for (int k = 1; k <= 6; ++k) {
    f.timestamp += 0.01;
    f.body_angle = k % 2 ? Eigen::Vector2d(kNan, 0.0) : Eigen::Vector2d(0.0, 2.0);  // > pi/2
    processor.process(f, standing(), m);
    EXPECT_TRUE(m.has(kBodyAngleInvalid));
    EXPECT_EQ(m.body_angle, Eigen::Vector2d(0.0, 0.1));
    EXPECT_EQ(m.has(kBodyAngleStale), k > 3) << k;
    EXPECT_EQ(m.com_valid, k <= 3) << k;
    EXPECT_EQ(m.has(kNoCom), k > 3);
    EXPECT_NEAR((m.com_world - good_com).norm(), 0.0, 1e-15);  // finite, last value
    EXPECT_TRUE(m.zmp_valid);                                  // the ZMP channel is independent
  }
  f.body_angle = {0.0, 0.0};
  f.timestamp += 0.01;
  processor.process(f, standing(), m);
  EXPECT_TRUE(m.com_valid);
  EXPECT_EQ(m.flags, kSensorsOk);
}

TEST(SensorProcessing, BadGyroAndAccelerometerKeepTheirLastValue) {
  SensorProcessor processor = makeProcessor(noDelay());
  SensorFrame f = frameAt(0.0);
  f.gyro_torso = {0.1, 0.2, 0.3};
  f.accelerometer_torso = {0.5, 0.0, 9.8};
  MeasuredState m;
  processor.process(f, standing(), m);
  EXPECT_EQ(m.flags, kSensorsOk);
  const double over_gyro = 501.0 * std::numbers::pi / 180.0;
  const std::array<Eigen::Vector3d, 3> bad_gyro{
      Eigen::Vector3d(kNan, 0, 0), Eigen::Vector3d(0, over_gyro, 0), Eigen::Vector3d(0, 0, -kInf)};
  for (const Eigen::Vector3d& g : bad_gyro) {
    f.timestamp += 0.01;
    f.gyro_torso = g;
    f.accelerometer_torso = {0.0, 0.0, 2.1 * 9.80665};
    processor.process(f, standing(), m);
    EXPECT_TRUE(m.has(kGyroInvalid));
    EXPECT_TRUE(m.has(kAccelerometerInvalid));
    EXPECT_EQ(m.gyro_torso, Eigen::Vector3d(0.1, 0.2, 0.3));
    EXPECT_EQ(m.accelerometer_torso, Eigen::Vector3d(0.5, 0.0, 9.8));
    EXPECT_TRUE(m.com_valid && m.zmp_valid);
  }
}

TEST(SensorProcessing, BadFsrsLeaveTheirFootOut) {
  const FootDescription feet = test::naoFeet();
  double mean_x = 0, mean_y = 0;
  for (const auto& r : feet.fsr) {
    mean_x += r.x() / 4.0;
    mean_y += r.y() / 4.0;
  }
  for (double bad : {kNan, kInf, -0.5, 50.5}) {
    SensorProcessor processor = makeProcessor(noDelay());
    SensorFrame f = frameAt(0.0);
    f.fsr_force[index(Side::kRight)][index(Fsr::kRearLeft)] = bad;
    MeasuredState m;
    // Double support: the ZMP comes from the left foot alone.
    processor.process(f, standing(), m);
    EXPECT_TRUE(m.has(kFsrInvalidRight)) << bad;
    EXPECT_FALSE(m.has(kFsrInvalidLeft));
    EXPECT_TRUE(m.has(kZmpPartial));
    EXPECT_TRUE(m.zmp_valid);
    EXPECT_NEAR(m.zmp_world.x(), mean_x, 1e-15);
    EXPECT_NEAR(m.zmp_world.y(), 0.05 + mean_y, 1e-15);
    EXPECT_EQ(m.foot_load[index(Side::kRight)], 0.0);
    // Single support on the bad foot: no ZMP (observer open loop on that channel).
    SensorContext c = standing();
    c.loaded = {false, true};
    f.fsr_force[index(Side::kLeft)].fill(0.0);
    f.timestamp = 0.01;
    processor.process(f, c, m);
    EXPECT_TRUE(m.has(kNoZmp));
    EXPECT_FALSE(m.zmp_valid);
    EXPECT_TRUE(m.com_valid);
    EXPECT_TRUE(allFinite(m));
  }
}

TEST(SensorProcessing, ALoadedFootReadingZeroIsASensorFault) {
  SensorProcessor processor = makeProcessor(noDelay());
  SensorFrame f = frameAt(0.0);
  f.fsr_force[index(Side::kLeft)] = {0.1, 0.1, 0.2, 0.0};  // 0.4 N < min_foot_load
  MeasuredState m;
  processor.process(f, standing(), m);
  EXPECT_TRUE(m.has(kFootUnloadedLeft));
  EXPECT_FALSE(m.has(kFsrInvalidLeft));
  EXPECT_TRUE(m.has(kZmpPartial));
  EXPECT_TRUE(m.zmp_valid);
  EXPECT_LT(m.zmp_world.y(), 0.0);  // from the right foot
  // A foot in the air that reads zero is normal.
  SensorContext c = standing();
  c.loaded = {false, true};
  f.timestamp = 0.01;
  processor.process(f, c, m);
  EXPECT_EQ(m.flags, kSensorsOk);
  // Both feet zero in double support: no ZMP.
  f.fsr_force[index(Side::kRight)].fill(0.0);
  f.timestamp = 0.02;
  processor.process(f, standing(), m);
  EXPECT_TRUE(m.has(kFootUnloadedLeft) && m.has(kFootUnloadedRight) && m.has(kNoZmp));
  EXPECT_FALSE(m.zmp_valid);
  EXPECT_TRUE(allFinite(m));
}

TEST(SensorProcessing, BadTimestampsAreReplaced) {
  SensorProcessor processor = makeProcessor(noDelay());
  MeasuredState m;
  processor.process(frameAt(1.0), standing(), m);
  EXPECT_EQ(m.timestamp, 1.0);
  processor.process(frameAt(kNan), standing(), m);
  EXPECT_TRUE(m.has(kBadTimestamp));
  EXPECT_DOUBLE_EQ(m.timestamp, 1.01);
  processor.process(frameAt(0.5), standing(), m);  // backwards
  EXPECT_TRUE(m.has(kBadTimestamp));
  EXPECT_DOUBLE_EQ(m.timestamp, 1.02);
  processor.process(frameAt(1.03), standing(), m);
  EXPECT_FALSE(m.has(kBadTimestamp));
}

TEST(SensorProcessing, BadContextGivesNoMeasurementAndNoNan) {
  SensorProcessor processor = makeProcessor();
  MeasuredState m;
  processor.process(frameAt(0.0), standing(), m);
  ASSERT_TRUE(m.com_valid);
  SensorContext c = standing();
  c.target_com_world.x() = kNan;
  processor.process(frameAt(0.01), c, m);
  EXPECT_TRUE(m.has(kBadContext) && m.has(kNoCom) && m.has(kNoZmp));
  EXPECT_FALSE(m.com_valid || m.zmp_valid);
  EXPECT_TRUE(allFinite(m));
  c = standing();
  c.foot_world[1].yaw_world = kInf;
  processor.process(frameAt(0.02), c, m);
  EXPECT_TRUE(m.has(kBadContext));
  EXPECT_TRUE(allFinite(m));
}

TEST(SensorProcessing, MissingChannelsBecomeTheObserversOwnEstimate) {
  MeasuredState m;
  m.com_world = {0.1, 0.2};
  m.zmp_world = {0.3, 0.4};
  m.com_valid = true;
  m.zmp_valid = false;
  const AxisMeasurement y = m.axisMeasurement(1, 7.0, 8.0);
  EXPECT_EQ(y.com, 0.2);
  EXPECT_EQ(y.zmp, 8.0);
  m.com_valid = false;
  m.zmp_valid = true;
  const AxisMeasurement x = m.axisMeasurement(0, 7.0, 8.0);
  EXPECT_EQ(x.com, 7.0);
  EXPECT_EQ(x.zmp, 0.3);
}

TEST(SensorProcessing, GarbageInNeverGivesANanOut) {
  SensorParameters p;
  p.delay_frames = 3;
  SensorProcessor processor = makeProcessor(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 9);
  auto garbage = [&](double scale) {
    switch (pick(rng)) {
      case 0:
        return kNan;
      case 1:
        return kInf;
      case 2:
        return -kInf;
      case 3:
        return 1e300;
      default:
        return scale * uniform(rng);
    }
  };
  MeasuredState m;
  for (int k = 0; k < 5000; ++k) {
    SensorFrame f;
    for (double& q : f.joint_angles) q = garbage(4.0);
    f.body_angle = {garbage(2.0), garbage(2.0)};
    f.gyro_torso = {garbage(10.0), garbage(10.0), garbage(10.0)};
    f.accelerometer_torso = {garbage(30.0), garbage(30.0), garbage(30.0)};
    for (auto& side : f.fsr_force) {
      for (double& force : side) force = garbage(30.0) + 20.0;
    }
    f.timestamp = garbage(100.0);
    SensorContext c = standing();
    if (pick(rng) == 0) c.target_com_world.y() = garbage(1.0);
    if (pick(rng) == 0) c.expected_zmp_world.x() = garbage(1.0);
    c.loaded = {pick(rng) < 5, pick(rng) < 5};
    processor.process(f, c, m);
    ASSERT_TRUE(allFinite(m)) << k;
  }
}

TEST(SensorProcessing, ParametersAreValidatedByName) {
  auto check = [](SensorParameters p, const char* name) {
    auto created = SensorProcessor::create(p, test::naoFeet());
    ASSERT_FALSE(created.hasValue()) << name;
    EXPECT_EQ(created.error().parameter, name);
  };
  SensorParameters p;
  p.delay_frames = -1;
  check(p, "sensors.delay_frames");
  p = {};
  p.delay_frames = SensorParameters::kMaxDelay + 1;
  check(p, "sensors.delay_frames");
  p = {};
  p.control_period = 0;
  check(p, "sensors.control_period");
  p = {};
  p.max_body_angle = 4.0;
  check(p, "sensors.max_body_angle");
  p = {};
  p.max_hold_frames = -2;
  check(p, "sensors.max_hold_frames");
  p = {};
  p.max_angular_velocity = kNan;
  check(p, "sensors.max_angular_velocity");
  p = {};
  p.max_acceleration = -1;
  check(p, "sensors.max_acceleration");
  p = {};
  p.max_fsr_force = 0;
  check(p, "sensors.max_fsr_force");
  p = {};
  p.min_foot_load = -0.1;
  check(p, "sensors.min_foot_load");
  FootDescription feet = test::naoFeet();
  feet.fsr[2].x() = kNan;
  auto created = SensorProcessor::create({}, feet);
  ASSERT_FALSE(created.hasValue());
  EXPECT_EQ(created.error().parameter, "feet.fsr.rear_left");
}

}  // namespace
}  // namespace rstep
