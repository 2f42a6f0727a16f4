// Swing foot trajectory: the B-spline of the authors' robot code (section V-B), boundary
// conditions, clearance, and the replan that is continuous in position and velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "rstep/core/planning/swing_leg.hpp"

namespace rstep {
namespace {

FootPose pose(double x, double y, double z, double yaw) {
  FootPose p;
  p.position_world = {x, y, z};
  p.yaw_world = yaw;
  return p;
}

constexpr double kDuration = 0.25;
constexpr double kHeight = 0.02;

SwingTrajectory makeSwing(const FootPose& from, const FootPose& to,
                          const SwingParameters& parameters = {}) {
  auto created = SwingTrajectory::create(parameters);
  EXPECT_TRUE(created.hasValue());
  SwingTrajectory swing = std::move(created).value();
  EXPECT_TRUE(swing.start(from, to, kHeight, kDuration));
  return swing;
}

TEST(SwingLeg, TheAuthorsSplinePeaksAtFiveSixths) {
  // The reading of "7 control points": (0,0), the five given pairs, (1,0).
  const SwingTrajectory swing;
  EXPECT_NEAR(swing.peakHeightFraction(), 5.0 / 6.0, 1e-12);
  double f = 0, h = 0, df = 0, dh = 0;
  swing.shape(0.5, f, h, df, dh);
  EXPECT_NEAR(f, 0.5, 1e-12);
  EXPECT_NEAR(h, 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(dh, 0.0, 1e-12);
  swing.shape(0.0, f, h, df, dh);
  EXPECT_EQ(f, 0.0);
  EXPECT_EQ(h, 0.0);
  EXPECT_NEAR(df, 0.0, 1e-12);  // P0 -> P1 is vertical: the foot lifts straight up
  EXPECT_GT(dh, 0.0);
  swing.shape(1.0, f, h, df, dh);
  EXPECT_NEAR(f, 1.0, 1e-12);
  EXPECT_NEAR(h, 0.0, 1e-12);
  EXPECT_NEAR(df, 0.0, 1e-12);  // P5 -> P6 is vertical: it comes straight down
}

TEST(SwingLeg, ShapeDerivativeMatchesFiniteDifferences) {
  const SwingTrajectory swing;
  for (double u = 0.01; u < 0.99; u += 0.0371) {
    double f0 = 0, h0 = 0, f1 = 0, h1 = 0, df = 0, dh = 0, a = 0, b = 0;
    constexpr double kStep = 1e-6;
    swing.shape(u - kStep, f0, h0, a, b);
    swing.shape(u + kStep, f1, h1, a, b);
    swing.shape(u, a, b, df, dh);
    EXPECT_NEAR((f1 - f0) / (2 * kStep), df, 1e-6) << u;
    EXPECT_NEAR((h1 - h0) / (2 * kStep), dh, 1e-6) << u;
  }
}

TEST(SwingLeg, StartsAndEndsAtThePosesWithZeroVelocity) {
  const FootPose from = pose(0.1, 0.05, 0.0, 0.1);
  const FootPose to = pose(0.2, 0.07, 0.01, 0.4);
  const SwingTrajectory swing = makeSwing(from, to);
  const SwingSample a = swing.evaluate(0.0);
  const SwingSample b = swing.evaluate(kDuration);
  EXPECT_NEAR((a.position_world - from.position_world).norm(), 0.0, 1e-15);
  EXPECT_NEAR((b.position_world - to.position_world).norm(), 0.0, 1e-15);
  EXPECT_NEAR(a.yaw_world, 0.1, 1e-15);
  EXPECT_NEAR(b.yaw_world, 0.4, 1e-15);
  EXPECT_EQ(a.velocity_world.norm(), 0.0);
  EXPECT_EQ(b.velocity_world.norm(), 0.0);
  EXPECT_EQ(a.yaw_rate_world, 0.0);
  EXPECT_EQ(b.yaw_rate_world, 0.0);
  // Clamped outside [0, T]; NaN counts as 0.
  EXPECT_EQ(swing.evaluate(-1.0).position_world, a.position_world);
  EXPECT_EQ(swing.evaluate(2.0).position_world, b.position_world);
  EXPECT_EQ(swing.evaluate(std::nan("")).position_world, a.position_world);
}

TEST(SwingLeg, ReachesTheStepHeightAndStaysAboveTheGround) {
  const FootPose from = pose(0.0, 0.05, 0.0, 0.0);
  const FootPose to = pose(0.08, 0.05, 0.0, 0.0);
  const SwingTrajectory swing = makeSwing(from, to);
  double apex = 0;
  double forward_previous = 0;
  for (int i = 0; i <= 1000; ++i) {
    const SwingSample s = swing.evaluate(kDuration * i / 1000.0);
    EXPECT_GE(s.position_world.z(), 0.0);
    EXPECT_GE(s.position_world.x(), forward_previous - 1e-15);  // never backwards
    forward_previous = s.position_world.x();
    apex = std::max(apex, s.position_world.z());
  }
  EXPECT_NEAR(apex, kHeight, 1e-6);
  // The foot stays high: above 80 % of the apex for 27 % of the swing (33.8 % with the
  // authors' linear timing, 18 % with a quintic smoothstep over the whole swing).
  int high = 0;
  for (int i = 0; i <= 1000; ++i) {
    if (swing.evaluate(kDuration * i / 1000.0).position_world.z() > 0.8 * kHeight) ++high;
  }
  EXPECT_GT(high, 250);
  // The authors' convention: the apex is 0.83 of the step height.
  SwingParameters authors;
  authors.apex_is_step_height = false;
  const SwingTrajectory plain = makeSwing(from, to, authors);
  EXPECT_NEAR(plain.evaluate(0.5 * kDuration).position_world.z(), kHeight * 5.0 / 6.0, 1e-12);
}

TEST(SwingLeg, LiftsOffSlowly) {
  const SwingTrajectory swing = makeSwing(pose(0, 0, 0, 0), pose(0.1, 0, 0, 0));
  // Speed ramp: height ~ t^3 near lift-off.
  const double z1 = swing.evaluate(0.01 * kDuration).position_world.z();
  const double z2 = swing.evaluate(0.02 * kDuration).position_world.z();
  EXPECT_GT(z2 / z1, 6.0);
  EXPECT_LT(swing.evaluate(0.01 * kDuration).velocity_world.norm(), 0.01);  // m/s, apex speed ~0.2
}

TEST(SwingLeg, VelocityIsTheDerivativeOfPosition) {
  const SwingTrajectory swing = makeSwing(pose(0, 0.05, 0, -0.2), pose(0.1, 0.02, 0.0, 0.3));
  constexpr double kStep = 1e-7;
  for (double t = 0.002; t < kDuration; t += 0.0137) {
    const Eigen::Vector3d fd =
        (swing.evaluate(t + kStep).position_world - swing.evaluate(t - kStep).position_world) /
        (2 * kStep);
    EXPECT_NEAR((fd - swing.evaluate(t).velocity_world).norm(), 0.0, 1e-6) << t;
    const double yaw_fd =
        (swing.evaluate(t + kStep).yaw_world - swing.evaluate(t - kStep).yaw_world) / (2 * kStep);
    EXPECT_NEAR(yaw_fd, swing.evaluate(t).yaw_rate_world, 1e-6);
  }
}

TEST(SwingLeg, YawTakesTheShortWayRound) {
  const SwingTrajectory swing = makeSwing(pose(0, 0, 0, 3.0), pose(0.05, 0, 0, -3.0));
  const double end = swing.evaluate(kDuration).yaw_world;
  EXPECT_NEAR(end, 3.0 + (2 * std::numbers::pi - 6.0), 1e-12);  // +0.283, not -6
  EXPECT_NEAR(wrapAngle(end), -3.0, 1e-12);
  EXPECT_NEAR(wrapAngle(std::numbers::pi), std::numbers::pi, 1e-15);
  EXPECT_NEAR(wrapAngle(-std::numbers::pi), std::numbers::pi, 1e-15);
}

TEST(SwingLeg, ReplanMidSwingIsContinuousAndLandsOnTime) {
  const FootPose from = pose(0.0, 0.05, 0.0, 0.0);
  const FootPose to = pose(0.08, 0.05, 0.0, 0.0);
  SwingTrajectory swing = makeSwing(from, to);
  const FootPose moved = pose(0.06, 0.09, 0.0, 0.2);  // x back by 2 cm, y out by 4 cm, turned
  const double t_replan = 0.4 * kDuration;
  const SwingSample before = swing.evaluate(t_replan);
  ASSERT_TRUE(swing.replan(t_replan, moved));
  EXPECT_TRUE(swing.replanned());
  const SwingSample after = swing.evaluate(t_replan);
  EXPECT_NEAR((after.position_world - before.position_world).norm(), 0.0, 1e-15);
  EXPECT_NEAR((after.velocity_world - before.velocity_world).norm(), 0.0, 1e-15);
  // One-sided finite differences on either side of t_r agree (no velocity jump).
  constexpr double kStep = 1e-6;
  const Eigen::Vector3d left =
      (swing.evaluate(t_replan).position_world - swing.evaluate(t_replan - kStep).position_world) /
      kStep;
  const Eigen::Vector3d right =
      (swing.evaluate(t_replan + kStep).position_world - swing.evaluate(t_replan).position_world) /
      kStep;
  EXPECT_NEAR((left - right).norm(), 0.0, 1e-3);
  EXPECT_NEAR((left - before.velocity_world).norm(), 0.0, 1e-3);
  // The replanned part: velocity = derivative, lands at the new pose on time at rest.
  for (double t = t_replan + 0.001; t < kDuration; t += 0.0071) {
    const Eigen::Vector3d fd =
        (swing.evaluate(t + 1e-7).position_world - swing.evaluate(t - 1e-7).position_world) / 2e-7;
    EXPECT_NEAR((fd - swing.evaluate(t).velocity_world).norm(), 0.0, 1e-6) << t;
    EXPECT_GE(swing.evaluate(t).position_world.z(), 0.0);
  }
  const SwingSample end = swing.evaluate(kDuration);
  EXPECT_NEAR((end.position_world - moved.position_world).norm(), 0.0, 1e-15);
  EXPECT_NEAR(end.yaw_world, 0.2, 1e-15);
  EXPECT_NEAR(end.velocity_world.norm(), 0.0, 1e-15);
  EXPECT_NEAR(end.yaw_rate_world, 0.0, 1e-15);
  EXPECT_EQ(swing.landing().position_world, moved.position_world);
}

TEST(SwingLeg, RepeatedReplansEveryFrameStayContinuous) {
  // Algorithm 1 may move the landing a little in every frame: a ramp of targets.
  SwingTrajectory swing = makeSwing(pose(0, 0.05, 0, 0), pose(0.08, 0.05, 0, 0));
  constexpr double kDt = 0.01;
  Eigen::Vector3d target(0.08, 0.05, 0);
  SwingSample previous = swing.evaluate(0.0);
  double max_acceleration = 0;
  for (int k = 1; k * kDt < kDuration - 0.03; ++k) {
    const double t = k * kDt;
    const SwingSample before = swing.evaluate(t);
    target.x() -= 0.002;
    ASSERT_TRUE(swing.replan(t, pose(target.x(), target.y(), 0, 0)));
    const SwingSample after = swing.evaluate(t);
    EXPECT_NEAR((after.position_world - before.position_world).norm(), 0.0, 1e-15);
    EXPECT_NEAR((after.velocity_world - before.velocity_world).norm(), 0.0, 1e-15);
    max_acceleration =
        std::max(max_acceleration, (after.velocity_world - previous.velocity_world).norm() / kDt);
    previous = after;
  }
  const SwingSample end = swing.evaluate(kDuration);
  EXPECT_NEAR((end.position_world - target).norm(), 0.0, 1e-15);
  EXPECT_NEAR(end.velocity_world.norm(), 0.0, 1e-15);
  EXPECT_LT(max_acceleration, 50.0);  // bounded (m/s^2), no spikes
}

TEST(SwingLeg, ReplanFromAGivenState) {
  SwingTrajectory swing = makeSwing(pose(0, 0, 0, 0), pose(0.1, 0, 0, 0));
  SwingSample measured = swing.evaluate(0.1);
  measured.position_world += Eigen::Vector3d(0.003, -0.002, 0.001);
  measured.velocity_world += Eigen::Vector3d(0.05, 0.0, 0.0);
  ASSERT_TRUE(swing.replan(0.1, pose(0.12, 0.0, 0.0, 0.0), measured));
  EXPECT_NEAR((swing.evaluate(0.1).position_world - measured.position_world).norm(), 0, 1e-15);
  EXPECT_NEAR((swing.evaluate(0.1).velocity_world - measured.velocity_world).norm(), 0, 1e-15);
  EXPECT_NEAR((swing.evaluate(kDuration).position_world - Eigen::Vector3d(0.12, 0, 0)).norm(), 0,
              1e-15);
}

TEST(SwingLeg, RefusesBadInputAndKeepsItsTrajectory) {
  SwingTrajectory swing = makeSwing(pose(0, 0, 0, 0), pose(0.1, 0, 0, 0));
  const double nan = std::nan("");
  EXPECT_FALSE(swing.start(pose(nan, 0, 0, 0), pose(0.1, 0, 0, 0), kHeight, kDuration));
  EXPECT_FALSE(swing.start(pose(0, 0, 0, 0), pose(0.1, 0, 0, 0), -0.01, kDuration));
  EXPECT_FALSE(swing.start(pose(0, 0, 0, 0), pose(0.1, 0, 0, 0), kHeight, 0.0));
  EXPECT_FALSE(swing.start(pose(0, 0, 0, 0), pose(0.1, 0, 0, 0), kHeight,
                           std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(swing.replan(kDuration, pose(0.2, 0, 0, 0)));  // no time left
  EXPECT_FALSE(swing.replan(-0.1, pose(0.2, 0, 0, 0)));
  EXPECT_FALSE(swing.replan(nan, pose(0.2, 0, 0, 0)));
  EXPECT_FALSE(swing.replan(0.1, pose(0.2, 0, 0, nan)));
  EXPECT_FALSE(swing.replanned());
  EXPECT_NEAR(swing.evaluate(kDuration).position_world.x(), 0.1, 1e-15);
}

TEST(SwingLeg, ParametersAreValidatedByName) {
  SwingParameters p;
  p.forward_fractions[2] = 0.1;  // goes backwards after 0.25
  auto a = SwingTrajectory::create(p);
  ASSERT_FALSE(a.hasValue());
  EXPECT_EQ(a.error().parameter, "swing.forward_fractions[2]");
  p = SwingParameters{};
  p.height_fractions[4] = -0.1;
  auto b = SwingTrajectory::create(p);
  ASSERT_FALSE(b.hasValue());
  EXPECT_EQ(b.error().parameter, "swing.height_fractions[4]");
  p = SwingParameters{};
  p.height_fractions.fill(0.0);
  EXPECT_FALSE(SwingTrajectory::create(p).hasValue());
  p = SwingParameters{};
  p.forward_fractions[0] = std::nan("");
  EXPECT_FALSE(SwingTrajectory::create(p).hasValue());
  p = SwingParameters{};
  p.ramp_fraction = 0.6;
  auto c = SwingTrajectory::create(p);
  ASSERT_FALSE(c.hasValue());
  EXPECT_EQ(c.error().parameter, "swing.ramp_fraction");
}

}  // namespace
}  // namespace rstep
