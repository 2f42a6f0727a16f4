// The per-frame calls of the planning layer allocate nothing: PatternGenerator::update,
// plannedSteps, vetoFor, applyModification, stanceAt, state, and ZmpGenerator::referenceAt and
// fill, over walks with starts, stops, turns and modifications.
//
// This executable links tests/support/counting_new.cpp, which replaces the global allocation
// functions by counting ones; the tests compare the count around the frames under test.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "counting_new.hpp"
#include "rstep/core/control/step_modifier.hpp"
#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/planning/walking_parameters.hpp"
#include "rstep/core/planning/zmp_generator.hpp"

namespace rstep {
namespace {

TEST(WalkingAllocation, TheCounterSeesAnAllocation) {
  const long before = test::allocationCount();
  auto* p = new int(3);
  asm volatile("" : : "g"(p) : "memory");
  const long after = test::allocationCount();
  delete p;
  EXPECT_EQ(after - before, 1);
}

TEST(WalkingAllocation, NoFrameAllocates) {
  const WalkingParameters parameters;
  auto plan_created = PatternGenerator::create(parameters, 110);
  auto zmp_created = ZmpGenerator::create(parameters);
  ASSERT_TRUE(plan_created.hasValue());
  ASSERT_TRUE(zmp_created.hasValue());
  PatternGenerator& plan = plan_created.value();
  const ZmpGenerator& zmp = zmp_created.value();
  std::array<PlannedStep, 16> planned{};
  std::array<double, 100> window_x{};
  std::array<double, 100> window_y{};
  double checksum = 0;

  const long before = test::allocationCount();
  for (int trial = 0; trial < 2; ++trial) {
    plan.reset(Pose2{0.1 * trial, 0, 0.2 * trial}, 0);
    for (std::int64_t k = 0; k < 4000; ++k) {
      WalkRequest request{0.2, 0.05, 0.4, true};
      if (k < 50 || (k > 1500 && k < 2200) || k > 3500) request.walk = false;
      if (k > 2200) request = {-0.1, -0.1, -0.8, request.walk};
      plan.update(k, request);
      const int n = plan.plannedSteps(planned, Eigen::Vector2d(0.0, k % 2 == 0 ? 0.001 : 0.0));
      if (n > 0 && k % 5 == 0) {
        const auto& first = planned[0];
        checksum += static_cast<double>(plan.vetoFor(first.id, 1, -0.01));
        checksum += plan.applyModification(first.id, static_cast<int>(k % 2), 0.004).amount;
        zmp.fill(plan, k + 1, window_x, window_y);  // regenerate the window after a change
      }
      const Eigen::Vector2d z = zmp.referenceAt(plan, k + 100);
      checksum += z.x() + z.y() + static_cast<double>(plan.state());
      checksum += plan.stanceAt(k).left_world.x;
    }
  }
  EXPECT_EQ(test::allocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace rstep
