// Orientation controller (paper section V-C, Fig. 4): rotation of the swing foot about the
// support foot, the sole parallel to the ground, phi_df = phi_f gamma1^ts, zc' = zc - gamma2|phi|.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

#include "rstep/core/engine/orientation_controller.hpp"

namespace rstep {
namespace {

OrientationController makeController(const OrientationParameters& p = {}) {
  auto created = OrientationController::create(p);
  EXPECT_TRUE(created.hasValue());
  return std::move(created).value();
}

TEST(OrientationController, BodyRotationIsPitchAfterRoll) {
  const Eigen::Vector2d phi(0.1, 0.2);
  const Eigen::Matrix3d r = bodyRotation(phi);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_NEAR((r - expected).norm(), 0.0, 1e-15);
  // Positive pitch tips the body's z axis forward (+x), positive roll to the right (-y).
  EXPECT_GT((bodyRotation({0.0, 0.1}) * Eigen::Vector3d::UnitZ()).x(), 0.0);
  EXPECT_LT((bodyRotation({0.1, 0.0}) * Eigen::Vector3d::UnitZ()).y(), 0.0);
}

TEST(OrientationController, TiltCompensationKeepsTheSoleParallelAndTheTargetInPlace) {
  const Eigen::Vector3d support(0.02, -0.05, 0.0);
  const Eigen::Vector3d target(0.10, 0.05, 0.015);
  const double yaw = 0.3;
  for (const Eigen::Vector2d& phi :
       {Eigen::Vector2d(0.0, -0.15), Eigen::Vector2d(0.08, 0.0), Eigen::Vector2d(-0.05, 0.12)}) {
    const SwingFootCommand command = compensateTilt(support, target, yaw, phi);
    // The command is the target rotated about the support foot (distance to it kept).
    EXPECT_NEAR((command.position_world - support).norm(), (target - support).norm(), 1e-15);
    // The tilted body carries the command by R(phi) about the support foot: it lands on the
    // planned target with its sole parallel to the ground (a pure yaw).
    const Eigen::Matrix3d r = bodyRotation(phi);
    const Eigen::Vector3d achieved = support + r * (command.position_world - support);
    const Eigen::Matrix3d sole = r * command.rotation_world;
    EXPECT_NEAR((achieved - target).norm(), 0.0, 1e-15);
    EXPECT_NEAR((sole * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
    EXPECT_NEAR(std::atan2(sole(1, 0), sole(0, 0)), yaw, 1e-15);
    // Tilted backwards (pitch < 0, over the heel): the body lifts a foot in front of the
    // support foot, so the command lowers it (and one behind would be carried into the ground,
    // so it is lifted).
    if (phi.y() < 0 && phi.x() == 0) {
      EXPECT_LT(command.position_world.z(), target.z());
      const Eigen::Vector3d behind(-0.08, 0.05, 0.015);
      EXPECT_GT(compensateTilt(support, behind, yaw, phi).position_world.z(), behind.z());
    }
  }
}

TEST(OrientationController, ErectionDecaysWithGamma1PowerTs) {
  const Eigen::Vector2d phi_f(0.1, -0.2);
  EXPECT_EQ(erectedFootAngle(phi_f, 0.7, 0), phi_f);
  EXPECT_EQ(erectedFootAngle(phi_f, 0.7, -3), phi_f);
  for (int ts = 1; ts < 40; ++ts) {
    EXPECT_NEAR((erectedFootAngle(phi_f, 0.7, ts) - phi_f * std::pow(0.7, ts)).norm(), 0.0, 1e-15);
    // Ratio of consecutive frames is gamma1.
    EXPECT_NEAR(erectedFootAngle(phi_f, 0.7, ts).x() / erectedFootAngle(phi_f, 0.7, ts - 1).x(),
                0.7, 1e-12);
  }
}

TEST(OrientationController, ComLowering) {
  EXPECT_DOUBLE_EQ(loweredComHeight(0.26, 0.1, {0.0, 0.0}), 0.26);
  EXPECT_DOUBLE_EQ(loweredComHeight(0.26, 0.1, {0.0, 0.2}), 0.24);
  EXPECT_DOUBLE_EQ(loweredComHeight(0.26, 0.1, {0.0, -0.2}), 0.24);
  EXPECT_DOUBLE_EQ(loweredComHeight(0.26, 0.1, {0.3, 0.4}), 0.26 - 0.1 * 0.5);
  EXPECT_DOUBLE_EQ(loweredComHeight(0.26, 0.0, {0.3, 0.4}), 0.26);
}

TEST(OrientationController, PhasesOverASwingAndTouchdown) {
  OrientationController controller = makeController();
  OrientationInput in;
  in.support_world = {0, -0.05, 0};
  in.swing_target_world = {0.05, 0.05, 0.01};
  in.com_height = 0.26;
  // Standing: nothing landed yet.
  OrientationOutput out = controller.update(in);
  EXPECT_EQ(out.ts, -1);
  EXPECT_EQ(out.landed_foot_angle, Eigen::Vector2d::Zero());
  EXPECT_EQ(out.swing.position_world, in.swing_target_world);
  // In the air with a growing backward tilt: compensated, CoM lowered at all times.
  in.foot_in_air = true;
  for (int k = 1; k <= 5; ++k) {
    in.body_angle = {0.0, -0.02 * k};
    out = controller.update(in);
    EXPECT_NEAR(out.com_height, 0.26 - 0.1 * 0.02 * k, 1e-15);
    const SwingFootCommand expected =
        compensateTilt(in.support_world, in.swing_target_world, 0.0, in.body_angle);
    EXPECT_EQ(out.swing.position_world, expected.position_world);
  }
  // Touchdown: phi_f is the last angle measured in the air (-0.1), not the one of this frame.
  in.foot_in_air = false;
  in.body_angle = {0.0, -0.09};
  out = controller.update(in);
  EXPECT_EQ(out.ts, 0);
  EXPECT_NEAR(out.landed_foot_angle.y(), -0.1, 1e-15);
  EXPECT_NEAR(out.com_height, 0.26 - 0.009, 1e-15);
  EXPECT_EQ(out.swing.position_world, in.swing_target_world);  // on the ground: the plan
  for (int ts = 1; ts <= 10; ++ts) {
    out = controller.update(in);
    EXPECT_EQ(out.ts, ts);
    EXPECT_NEAR(out.landed_foot_angle.y(), -0.1 * std::pow(0.7, ts), 1e-15);
  }
  // The next swing: the landed foot keeps erecting, counting on.
  in.foot_in_air = true;
  out = controller.update(in);
  EXPECT_EQ(out.ts, 11);
  controller.reset();
  in.foot_in_air = false;
  EXPECT_EQ(controller.update(in).ts, -1);
}

TEST(OrientationController, NonFiniteAngleCountsAsUpright) {
  OrientationController controller = makeController();
  OrientationInput in;
  in.foot_in_air = true;
  in.body_angle = {std::nan(""), 0.1};
  const OrientationOutput out = controller.update(in);
  EXPECT_TRUE(out.swing.position_world.allFinite());
  EXPECT_TRUE(out.swing.rotation_world.allFinite());
  EXPECT_DOUBLE_EQ(out.com_height, 0.26);
}

TEST(OrientationController, ParametersAreValidatedByName) {
  for (double bad : {0.0, 1.0, -0.5, 1.5, std::nan("")}) {
    auto created = OrientationController::create({bad, 0.1});
    ASSERT_FALSE(created.hasValue()) << bad;
    EXPECT_EQ(created.error().parameter, "orientation.gamma1");
  }
  for (double bad : {-0.1, std::numeric_limits<double>::infinity(), std::nan("")}) {
    auto created = OrientationController::create({0.7, bad});
    ASSERT_FALSE(created.hasValue()) << bad;
    EXPECT_EQ(created.error().parameter, "orientation.gamma2");
  }
  EXPECT_TRUE(OrientationController::create({0.7, 0.0}).hasValue());
  EXPECT_TRUE(OrientationController::create({}).hasValue());
}

}  // namespace
}  // namespace rstep

namespace rstep {
namespace {

TEST(OrientationController, TiltAboutTheTorsosAxesTurnsWithTheHeading) {
  const Eigen::Vector2d tilt{0.03, 0.1};  // roll, pitch about the torso's axes
  // Heading 0: unchanged, bit for bit.
  EXPECT_EQ(tiltInWorld(tilt, 0.0), tilt);
  // The vertical tilted about the torso's axes, the torso turned by the heading: the same as the
  // world-axes tilt found.
  for (double yaw : {0.4, std::numbers::pi / 2, -2.5}) {
    const Eigen::Vector3d expected = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                     (bodyRotation(tilt) * Eigen::Vector3d::UnitZ());
    const Eigen::Vector2d world = tiltInWorld(tilt, yaw);
    EXPECT_LT((bodyRotation(world) * Eigen::Vector3d::UnitZ() - expected).norm(), 1e-15) << yaw;
    EXPECT_LT((tiltInHeading(world, yaw) - tilt).norm(), 1e-15) << yaw;
  }
  // Facing +y (yaw 90 deg), leaning forward (pitch) leans towards +y: about the world's x axis,
  // a negative roll.
  const Eigen::Vector2d forward = tiltInWorld({0.0, 0.1}, std::numbers::pi / 2);
  EXPECT_NEAR(forward.x(), -0.1, 1e-15);
  EXPECT_NEAR(forward.y(), 0.0, 1e-15);
}

}  // namespace
}  // namespace rstep
