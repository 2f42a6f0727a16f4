// The per-frame calls of the engine parts allocate nothing after creation: swing trajectory
// (start, evaluate, replan), orientation controller, sensor processing (with bad inputs) and
// the LIPM plant (pushes, noise, delay, fall test), under a replaced global operator new.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "counting_new.hpp"
#include "engine_parts_support.hpp"
#include "rstep/core/engine/orientation_controller.hpp"
#include "rstep/core/estimation/sensor_processing.hpp"
#include "rstep/core/planning/swing_leg.hpp"
#include "rstep/sim/lipm_plant.hpp"

namespace rstep {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(EnginePartsAllocations, NoneAfterCreate) {
  auto swing_created = SwingTrajectory::create({});
  auto orientation_created = OrientationController::create({});
  auto sensors_created = SensorProcessor::create({}, test::naoFeet());
  sim::LipmPlantParameters plant_parameters;
  plant_parameters.com_noise_std = {0.001, 0.001};
  plant_parameters.zmp_noise_std = {0.002, 0.002};
  plant_parameters.delay_frames = 3;
  const std::vector<sim::Push> pushes{{sim::PushKind::kImpulse, 0.5, {-2.0, 0.0}, 0.0},
                                      {sim::PushKind::kForce, 1.0, {0.0, 10.0}, 0.1},
                                      {sim::PushKind::kVelocityChange, 1.5, {0.1, 0.0}, 0.0}};
  auto plant_created = sim::LipmPlant::create(plant_parameters, pushes);
  ASSERT_TRUE(swing_created && orientation_created && sensors_created && plant_created);
  SwingTrajectory swing = std::move(swing_created).value();
  OrientationController orientation = std::move(orientation_created).value();
  SensorProcessor sensors = std::move(sensors_created).value();
  sim::LipmPlant plant = std::move(plant_created).value();
  const std::array<Eigen::Vector2d, 4> polygon{
      Eigen::Vector2d(0.1, 0.05), {-0.06, 0.05}, {-0.06, -0.05}, {0.1, -0.05}};
  std::array<Eigen::Vector2d, 9> hull;
  MeasuredState measured;
  double sink = 0;

  const long before = test::allocationCount();
  ASSERT_TRUE(plant.setSupportPolygon(polygon));
  sink += rstep::convexHull(polygon, hull);
  for (int k = 0; k < 3000; ++k) {
    const double t = 0.01 * (k % 25);
    FootPose from;
    FootPose to;
    to.position_world = {0.05, 0.1, 0.0};
    if (k % 25 == 0) swing.start(from, to, 0.02, 0.25);
    if (k % 25 == 10) {
      to.position_world.x() += 0.01;
      swing.replan(t, to);
    }
    const SwingSample s = swing.evaluate(t);
    OrientationInput in;
    in.foot_in_air = k % 25 < 20;
    in.body_angle = {0.01 * std::sin(0.1 * k), 0.02};
    in.swing_target_world = s.position_world;
    const OrientationOutput o = orientation.update(in);
    SensorFrame frame;
    frame.timestamp = k % 7 == 0 ? kNan : 0.01 * k;
    frame.body_angle = k % 11 == 0 ? Eigen::Vector2d(kNan, 0.0) : in.body_angle;
    for (auto& side : frame.fsr_force) side.fill(k % 13 == 0 ? -1.0 : 4.0);
    frame.joint_angles[3] = k % 5 == 0 ? kNan : 0.1;
    SensorContext context;
    context.loaded = {k % 2 == 0, true};
    context.target_com_world = {plant.com().x(), plant.com().y(), o.com_height};
    sensors.process(frame, context, measured);
    if (k % 3 == 0) {
      plant.advanceToCom(plant.com() + Eigen::Vector2d(1e-5, 0.0));
    } else {
      plant.advance({0.0, 0.0}, {0.001 * std::sin(0.05 * k), 0.0});
    }
    if (plant.fell()) plant.reset({0, 0}, {0, 0}, {0, 0});
    sink += s.position_world.z() + measured.com_world.x() + plant.measurement().zmp_world.x() +
            rstep::distanceOutside(polygon, plant.capturePoint());
  }
  const long after = test::allocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(EnginePartsAllocations, TheCounterCounts) {
  const long before = test::allocationCount();
  int* volatile p = new int(3);  // volatile: the allocation cannot be elided
  delete p;
  EXPECT_EQ(test::allocationCount() - before, 1);
}

}  // namespace
}  // namespace rstep
