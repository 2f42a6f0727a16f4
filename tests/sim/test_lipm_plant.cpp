// The 3D-LIPM plant: closed-form integration, pushes, seeded noise, delay, the fall criterion.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "rstep/sim/lipm_plant.hpp"

namespace rstep::sim {
namespace {

LipmPlant makePlant(const LipmPlantParameters& p = {}, std::span<const Push> pushes = {}) {
  auto created = LipmPlant::create(p, pushes);
  EXPECT_TRUE(created.hasValue()) << (created ? "" : created.error().message());
  return std::move(created).value();
}

// A foot-sized square around the origin (0.16 x 0.09 m).
std::vector<Eigen::Vector2d> footPolygon(double cx = 0.0, double cy = 0.0) {
  return {{cx + 0.10, cy + 0.045},
          {cx - 0.06, cy + 0.045},
          {cx - 0.06, cy - 0.045},
          {cx + 0.10, cy - 0.045}};
}

// Fine fixed-step RK4 of c'' = omega^2 (c - p(t)) + F/M, F constant over [t0, t1].
struct Fine {
  double omega, mass;
  Eigen::Vector2d c, v;
  template <class Zmp>
  void run(double t0, double t1, Zmp zmp, const Eigen::Vector2d& force, int steps) {
    const double h = (t1 - t0) / steps;
    auto acc = [&](double t, const Eigen::Vector2d& x) {
      return Eigen::Vector2d(omega * omega * (x - zmp(t)) + force / mass);
    };
    for (int i = 0; i < steps; ++i) {
      const double t = t0 + i * h;
      const Eigen::Vector2d k1c = v, k1v = acc(t, c);
      const Eigen::Vector2d k2c = v + 0.5 * h * k1v, k2v = acc(t + 0.5 * h, c + 0.5 * h * k1c);
      const Eigen::Vector2d k3c = v + 0.5 * h * k2v, k3v = acc(t + 0.5 * h, c + 0.5 * h * k2c);
      const Eigen::Vector2d k4c = v + h * k3v, k4v = acc(t + h, c + h * k3c);
      c += h / 6 * (k1c + 2 * k2c + 2 * k3c + k4c);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
};

TEST(LipmPlant, ClosedFormMatchesAFineIntegration) {
  LipmPlantParameters p;
  // A force of 3 N from 0.123 s to 0.2015 s (inside periods, not at their boundaries).
  const std::vector<Push> pushes{{PushKind::kForce, 0.123, {3.0, -1.5}, 0.0785}};
  LipmPlant plant = makePlant(p, pushes);
  plant.reset({0.01, -0.02}, {0.1, 0.05}, {0.0, 0.0});
  Fine fine{plant.omega(), p.mass, {0.01, -0.02}, {0.1, 0.05}};
  Eigen::Vector2d zmp(0.0, 0.0);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector2d next(0.02 * std::sin(0.2 * k), 0.03 * std::cos(0.15 * k) - 0.03);
    plant.advance(zmp, next);
    const double t0 = k * p.dt;
    const double t1 = (k + 1) * p.dt;
    // The fine integration is split at the force's jumps too.
    std::vector<double> cuts{t0};
    for (double jump : {0.123, 0.2015}) {
      if (jump > t0 && jump < t1) cuts.push_back(jump);
    }
    cuts.push_back(t1);
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double mid = 0.5 * (cuts[i] + cuts[i + 1]);
      const Eigen::Vector2d force =
          (mid >= 0.123 && mid < 0.2015) ? Eigen::Vector2d(3.0, -1.5) : Eigen::Vector2d(0, 0);
      fine.run(
          cuts[i], cuts[i + 1],
          [&](double t) { return Eigen::Vector2d(zmp + (next - zmp) * (t - t0) / p.dt); }, force,
          500);
    }
    zmp = next;
    ASSERT_NEAR((plant.com() - fine.c).norm(), 0.0, 1e-12) << k;
    ASSERT_NEAR((plant.comVelocity() - fine.v).norm(), 0.0, 1e-11) << k;
  }
  EXPECT_EQ(plant.zmp(), zmp);
  EXPECT_NEAR(plant.time(), 0.4, 1e-12);
}

TEST(LipmPlant, DrivenByTheCommandedComItNeedsTheZmpThatProducedIt) {
  // Plant a follows a ZMP sequence; plant b is given a's CoM as the command: it must find the
  // same ZMP (the ZMP the LIPM needs to follow that CoM), pushes included.
  const std::vector<Push> pushes{{PushKind::kImpulse, 0.155, {1.0, -0.5}, 0.0},
                                 {PushKind::kForce, 0.2, {2.0, 1.0}, 0.05}};
  LipmPlant a = makePlant({}, pushes);
  LipmPlant b = makePlant({}, pushes);
  a.reset({0.0, 0.01}, {0.05, 0.0}, {0.0, 0.0});
  b.reset({0.0, 0.01}, {0.05, 0.0}, {0.0, 0.0});
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d zmp(0.01 * std::sin(0.3 * k), 0.02 * std::cos(0.1 * k));
    a.advance(zmp);
    const Eigen::Vector2d needed = b.advanceToCom(a.com());
    ASSERT_NEAR((needed - zmp).norm(), 0.0, 1e-9) << k;
    ASSERT_NEAR((b.com() - a.com()).norm(), 0.0, 1e-12) << k;
    ASSERT_NEAR((b.comVelocity() - a.comVelocity()).norm(), 0.0, 1e-10) << k;
  }
  EXPECT_EQ(b.badCommands(), 0);
  b.advanceToCom({std::nan(""), 0.0});
  EXPECT_EQ(b.badCommands(), 1);
  EXPECT_TRUE(b.com().allFinite());
}

TEST(LipmPlant, AnImpulseChangesTheVelocityByJOverM) {
  LipmPlantParameters p;
  const double tp = 0.1234;
  const Eigen::Vector2d j(2.0, -1.0);  // N s
  const std::vector<Push> pushes{{PushKind::kImpulse, tp, j, 0.0}};
  LipmPlant pushed = makePlant(p, pushes);
  LipmPlant calm = makePlant(p);
  for (int k = 0; k < 13; ++k) {
    pushed.advance({0.0, 0.0});
    calm.advance({0.0, 0.0});
  }
  // Both start at rest over the ZMP: the difference is the impulse's response, dv cosh(w dt).
  const double after = pushed.time() - tp;
  const Eigen::Vector2d dv = j / p.mass;
  EXPECT_NEAR(
      (pushed.comVelocity() - calm.comVelocity() - dv * std::cosh(pushed.omega() * after)).norm(),
      0.0, 1e-14);
  EXPECT_NEAR(
      (pushed.com() - calm.com() - dv * std::sinh(pushed.omega() * after) / pushed.omega()).norm(),
      0.0, 1e-14);
  EXPECT_NEAR(dv.x(), 0.377, 0.001);  // 2 N s on the Nao's 5.3054 kg
  // A velocity change at a frame boundary acts at once and exactly.
  const std::vector<Push> at_start{{PushKind::kVelocityChange, 0.0, {0.2, 0.1}, 0.0}};
  LipmPlant kicked = makePlant(p, at_start);
  kicked.advance({0.0, 0.0});
  const double w = kicked.omega();
  EXPECT_NEAR(kicked.comVelocity().x(), 0.2 * std::cosh(w * p.dt), 1e-15);
  EXPECT_NEAR(kicked.com().y(), 0.1 * std::sinh(w * p.dt) / w, 1e-15);
  // It is applied exactly once.
  kicked.advance({0.0, 0.0});
  EXPECT_NEAR(kicked.comVelocity().x(), 0.2 * std::cosh(w * 2 * p.dt), 1e-15);
}

TEST(LipmPlant, AShortForceActsLikeItsImpulse) {
  LipmPlantParameters p;
  const std::vector<Push> force{{PushKind::kForce, 0.09, {100.0, 0.0}, 0.02}};  // 2 N s
  const std::vector<Push> impulse{{PushKind::kImpulse, 0.1, {2.0, 0.0}, 0.0}};  // mid-push
  LipmPlant a = makePlant(p, force);
  LipmPlant b = makePlant(p, impulse);
  for (int k = 0; k < 20; ++k) {
    a.advance({0.0, 0.0});
    b.advance({0.0, 0.0});
  }
  EXPECT_NEAR(a.comVelocity().x(), b.comVelocity().x(), 0.001 * b.comVelocity().x());
}

TEST(LipmPlant, NoiseIsReproducibleWithASeedAndDiffersWithAnother) {
  LipmPlantParameters p;
  p.com_noise_std = {0.002, 0.001};
  p.zmp_noise_std = {0.005, 0.004};
  p.seed = 42;
  LipmPlant a = makePlant(p);
  LipmPlant b = makePlant(p);
  p.seed = 43;
  LipmPlant c = makePlant(p);
  double sum2 = 0;
  int differ = 0;
  constexpr int kFrames = 4000;
  for (int k = 0; k < kFrames; ++k) {
    a.advance({0.0, 0.0});
    b.advance({0.0, 0.0});
    c.advance({0.0, 0.0});
    ASSERT_EQ(a.measurement().com_world, b.measurement().com_world);
    ASSERT_EQ(a.measurement().zmp_world, b.measurement().zmp_world);
    if (a.measurement().zmp_world != c.measurement().zmp_world) ++differ;
    sum2 += std::pow(a.measurement().zmp_world.x() - a.zmp().x(), 2);
  }
  EXPECT_EQ(differ, kFrames);
  EXPECT_NEAR(std::sqrt(sum2 / kFrames), 0.005, 0.0003);
  EXPECT_EQ(a.com(), Eigen::Vector2d::Zero());  // noise is on the sensors, not the state
  // reset() restarts the stream.
  a.reset({0, 0}, {0, 0}, {0, 0});
  LipmPlant d = makePlant(p);  // seed 43
  p.seed = 42;
  LipmPlant e = makePlant(p);
  a.advance({0.0, 0.0});
  e.advance({0.0, 0.0});
  d.advance({0.0, 0.0});
  EXPECT_EQ(a.measurement().com_world, e.measurement().com_world);
  EXPECT_NE(a.measurement().com_world, d.measurement().com_world);
}

TEST(LipmPlant, DelayShiftsTheMeasurementsByDFrames) {
  LipmPlantParameters p;
  LipmPlant now = makePlant(p);
  p.delay_frames = 3;
  LipmPlant late = makePlant(p);
  now.reset({0.0, 0.01}, {0.05, 0.0}, {0.0, 0.0});
  late.reset({0.0, 0.01}, {0.05, 0.0}, {0.0, 0.0});
  std::vector<PlantMeasurement> truth{now.measurement()};
  for (int k = 0; k < 30; ++k) {
    const Eigen::Vector2d zmp(0.01 * k, -0.002 * k);
    now.advance(zmp);
    late.advance(zmp);
    truth.push_back(now.measurement());
    EXPECT_EQ(now.measurement().com_world, now.com());
    const std::size_t i = truth.size() - 1;
    const std::size_t j = i >= 3 ? i - 3 : 0;
    EXPECT_EQ(late.measurement().com_world, truth[j].com_world) << k;
    EXPECT_EQ(late.measurement().zmp_world, truth[j].zmp_world) << k;
  }
}

TEST(LipmPlant, AStandingPendulumDoesNotFall) {
  LipmPlant plant = makePlant();
  const auto polygon = footPolygon();
  ASSERT_TRUE(plant.setSupportPolygon(polygon));
  plant.reset({0.01, 0.0}, {0.0, 0.0}, {0.01, 0.0});
  for (int k = 0; k < 1000; ++k) plant.advance({0.01, 0.0});
  EXPECT_FALSE(plant.fell());
  EXPECT_EQ(plant.fallReason(), FallReason::kNone);
  EXPECT_LT(plant.fallTime(), 0.0);
  EXPECT_NEAR(plant.com().x(), 0.01, 1e-12);
}

TEST(LipmPlant, AnUncontrolledPendulumFalls) {
  // Pushed (2 N s from the front) with the ZMP held: the capture point leaves the foot.
  const std::vector<Push> pushes{{PushKind::kImpulse, 0.1, {-2.0, 0.0}, 0.0}};
  LipmPlantParameters p;
  LipmPlant plant = makePlant(p, pushes);
  ASSERT_TRUE(plant.setSupportPolygon(footPolygon()));
  double first_outside = -1;
  for (int k = 0; k < 200 && !plant.fell(); ++k) {
    plant.advance({0.0, 0.0});
    if (first_outside < 0 && plant.capturePointOutside() > p.capture_margin) {
      first_outside = plant.time();
    }
  }
  ASSERT_TRUE(plant.fell());
  EXPECT_EQ(plant.fallReason(), FallReason::kCapturePointOutside);
  EXPECT_NEAR(plant.fallTime() - first_outside, p.capture_time - p.dt, 1e-9);
  // The same with the ZMP criterion only: the held ZMP never leaves the foot.
  p.fall_criterion = FallCriterion::kZmp;
  LipmPlant zmp_only = makePlant(p, pushes);
  ASSERT_TRUE(zmp_only.setSupportPolygon(footPolygon()));
  for (int k = 0; k < 200; ++k) zmp_only.advance({0.0, 0.0});
  EXPECT_FALSE(zmp_only.fell());
}

TEST(LipmPlant, AZmpOutsideTheSupportPolygonIsAFall) {
  LipmPlantParameters p;
  p.fall_criterion = FallCriterion::kZmp;
  LipmPlant plant = makePlant(p);
  ASSERT_TRUE(plant.setSupportPolygon(footPolygon()));
  plant.advance({0.10 + 0.004, 0.0});  // within the tolerance
  EXPECT_FALSE(plant.fell());
  EXPECT_NEAR(plant.zmpOutside(), 0.004, 1e-12);
  plant.advance({0.10 + 0.004, 0.0}, {0.10 + 0.006, 0.0});
  EXPECT_TRUE(plant.fell());
  EXPECT_EQ(plant.fallReason(), FallReason::kZmpOutside);
  EXPECT_NEAR(plant.fallTime(), 0.02, 1e-12);
  plant.advance({0.0, 0.0});  // latched
  EXPECT_TRUE(plant.fell());
  EXPECT_NEAR(plant.fallTime(), 0.02, 1e-12);
  plant.reset({0, 0}, {0, 0}, {0, 0});
  EXPECT_FALSE(plant.fell());
}

TEST(LipmPlant, NoPolygonNoFallTestAndBadCommandsAreHeld) {
  LipmPlant plant = makePlant();
  plant.advance({1.0, 1.0});
  EXPECT_FALSE(plant.fell());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  plant.advance({nan, 0.0});
  EXPECT_EQ(plant.badCommands(), 1);
  EXPECT_EQ(plant.zmp(), Eigen::Vector2d(1.0, 1.0));
  EXPECT_TRUE(plant.com().allFinite());
  const std::vector<Eigen::Vector2d> two{{0, 0}, {1, 0}};
  EXPECT_FALSE(plant.setSupportPolygon(two));
  const std::vector<Eigen::Vector2d> bad{{0, 0}, {1, 0}, {0, nan}};
  EXPECT_FALSE(plant.setSupportPolygon(bad));
  EXPECT_FALSE(plant.addPush({PushKind::kImpulse, 0.0, {1, 0}, 0}));  // in the past
  EXPECT_TRUE(plant.addPush({PushKind::kImpulse, 1.0, {1, 0}, 0}));
  EXPECT_FALSE(plant.addPush({PushKind::kForce, 2.0, {1, 0}, 0}));  // no duration
}

TEST(LipmPlant, PolygonGeometry) {
  const auto square = footPolygon();
  EXPECT_EQ(distanceOutside(square, {0.0, 0.0}), 0.0);
  EXPECT_EQ(distanceOutside(square, {0.10, 0.045}), 0.0);  // on a corner
  EXPECT_NEAR(distanceOutside(square, {0.13, 0.0}), 0.03, 1e-15);
  EXPECT_NEAR(distanceOutside(square, {0.13, 0.085}), 0.05, 1e-15);  // from the corner (3-4-5)
  std::vector<Eigen::Vector2d> clockwise(square.rbegin(), square.rend());
  EXPECT_NEAR(distanceOutside(clockwise, {0.0, -0.065}), 0.02, 1e-15);
  EXPECT_EQ(distanceOutside(clockwise, {0.0, 0.0}), 0.0);
  // Hull of two feet (double support): 8 corners, 6 on the hull.
  std::vector<Eigen::Vector2d> corners = footPolygon(0.0, 0.05);
  const auto right = footPolygon(0.05, -0.05);
  corners.insert(corners.end(), right.begin(), right.end());
  std::array<Eigen::Vector2d, 9> hull;
  const int n = convexHull(corners, hull);
  EXPECT_EQ(n, 6);
  const std::span<const Eigen::Vector2d> h(hull.data(), static_cast<std::size_t>(n));
  for (const auto& corner : corners) EXPECT_EQ(distanceOutside(h, corner), 0.0);
  EXPECT_EQ(distanceOutside(h, {0.02, 0.0}), 0.0);  // between the feet
  EXPECT_GT(distanceOutside(h, {-0.06, -0.09}), 0.0);
}

TEST(LipmPlant, ParametersAndPushesAreValidatedByName) {
  auto check = [](const LipmPlantParameters& p, std::span<const Push> pushes, const char* name) {
    auto created = LipmPlant::create(p, pushes);
    ASSERT_FALSE(created.hasValue()) << name;
    EXPECT_EQ(created.error().parameter, name);
  };
  LipmPlantParameters p;
  p.zc = 0;
  check(p, {}, "plant.zc");
  p = {};
  p.mass = -1;
  check(p, {}, "plant.mass");
  p = {};
  p.dt = std::numeric_limits<double>::infinity();
  check(p, {}, "plant.dt");
  p = {};
  p.zmp_noise_std.y() = -0.1;
  check(p, {}, "plant.zmp_noise_std_y");
  p = {};
  p.delay_frames = LipmPlantParameters::kMaxDelay + 1;
  check(p, {}, "plant.delay_frames");
  p = {};
  p.capture_time = -1;
  check(p, {}, "plant.capture_time");
  const std::vector<Push> no_duration{{PushKind::kImpulse, 1.0, {1, 0}, 0},
                                      {PushKind::kForce, 1.0, {1, 0}, 0.0}};
  check({}, no_duration, "plant.pushes[1].duration");
  const std::vector<Push> negative{{PushKind::kImpulse, -1.0, {1, 0}, 0}};
  check({}, negative, "plant.pushes[0].time");
  const std::vector<Push> many(LipmPlantParameters::kMaxPushes + 1,
                               Push{PushKind::kImpulse, 1.0, {1, 0}, 0});
  check({}, many, "plant.pushes");
}

TEST(LipmPlant, FallReasonsHaveTheNamesOfTheWalkSummary) {
  EXPECT_EQ(name(FallReason::kZmpOutside), "zmp_outside");
  EXPECT_EQ(name(FallReason::kCapturePointOutside), "capture_point_outside");
  EXPECT_EQ(name(FallReason::kNone), "");
}

}  // namespace
}  // namespace rstep::sim
