// Walking parameters: the defaults are valid and give whole frames, bad values are refused
// naming the parameter, and the pattern and ZMP generators refuse bad parameters and horizons.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/planning/walking_parameters.hpp"
#include "rstep/core/planning/zmp_generator.hpp"
#include "walking_test_support.hpp"

namespace rstep {
namespace {

using test::kHorizon;

// ---- Parameters ------------------------------------------------------------------------------

TEST(WalkingParameters, DefaultsAreValidAndGiveWholeFrames) {
  const WalkingParameters p;
  EXPECT_FALSE(validate(p).has_value());
  EXPECT_EQ(p.stepFrames(), 25);
  EXPECT_EQ(p.doubleSupportFrames(), 5);
  EXPECT_EQ(p.singleSupportFrames(), 20);
  EXPECT_EQ(p.startFrames(), 25);
}

std::string messageOf(const WalkingParameters& p) {
  const auto e = validate(p);
  return e ? e->message() : std::string("(accepted)");
}

TEST(WalkingParameters, BadValuesNameTheParameter) {
  WalkingParameters p;
  p.step_duration = -1;
  EXPECT_EQ(messageOf(p), "walking.step_duration = -1: must be finite and in [0.05, 2] (s)");
  p = {};
  p.double_support_ratio = 0.01;  // rounds to 0 frames
  EXPECT_EQ(messageOf(p).rfind("walking.double_support_ratio = 0.01: must be in (0, 1)", 0), 0u)
      << messageOf(p);
  p = {};
  p.min_lateral_distance = 0.05;  // the soles would overlap
  EXPECT_EQ(messageOf(p).rfind("walking.min_lateral_distance = 0.05:", 0), 0u) << messageOf(p);
  p = {};
  p.max_speed_forward = std::nan("");
  EXPECT_EQ(messageOf(p).rfind("walking.max_speed_forward = nan: must be finite", 0), 0u);
  p = {};
  p.max_accel_turn = 0;
  EXPECT_EQ(messageOf(p), "walking.max_accel_turn = 0: must be finite and > 0 (rad/s^2)");
  p = {};
  p.zmp_y_transfer = 0.05;  // beyond the inner edge
  EXPECT_EQ(messageOf(p).rfind("walking.zmp_y_transfer = 0.05:", 0), 0u) << messageOf(p);
  p = {};
  p.foot.inner = 0;
  EXPECT_EQ(messageOf(p).rfind("walking.foot.inner = 0:", 0), 0u) << messageOf(p);
  p = {};
  p.reach_y_max = 0.1;
  EXPECT_EQ(messageOf(p).rfind("walking.reach_y_max = 0.1:", 0), 0u) << messageOf(p);
}

TEST(WalkingParameters, CreateRefusesBadParametersAndHorizon) {
  WalkingParameters p;
  p.frame_period = 0;
  const auto plan = PatternGenerator::create(p, kHorizon);
  ASSERT_FALSE(plan.hasValue());
  EXPECT_EQ(plan.error().parameter, "walking.frame_period");
  const auto zmp = ZmpGenerator::create(p);
  ASSERT_FALSE(zmp.hasValue());
  EXPECT_EQ(zmp.error().parameter, "walking.frame_period");
  const auto no_horizon = PatternGenerator::create(WalkingParameters{}, 0);
  ASSERT_FALSE(no_horizon.hasValue());
  EXPECT_EQ(no_horizon.error().message(),
            "walking.horizon = 0: must be in 1..100000 (frames; preview N plus a margin)");
}

}  // namespace
}  // namespace rstep
