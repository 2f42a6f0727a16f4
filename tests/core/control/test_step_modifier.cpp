// StepModifier (Algorithm 1 with Theorem 1's m = Ge(t0) e) and its use by the 2D
// PreviewController: bounds (kmax, mmax), running sums, the lead window, vetoes, the switch,
// refusal of bad input and parameters, and the shift of the buffered reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "rstep/core/control/preview_controller.hpp"
#include "rstep/core/control/step_modifier.hpp"
#include "test_support.hpp"

namespace rstep {
namespace {

using Errors = std::array<Eigen::Vector3d, 2>;

StepModifier makeModifier(const StepModifierParameters& p) {
  auto m = StepModifier::create(p, test::nao2012Gains());
  EXPECT_TRUE(m) << m.error().message();
  return std::move(m).value();
}

StepModifierParameters wide() {  // bounds out of the way unless a test sets them
  StepModifierParameters p;
  p.kmax = 4;
  p.mmax = Eigen::Vector2d(10.0, 10.0);
  return p;
}

PlannedStep step(std::int64_t id, std::int64_t begin, bool veto_x = false, bool veto_y = false) {
  PlannedStep s;
  s.id = id;
  s.begin_frame = begin;
  s.veto = {veto_x, veto_y};
  return s;
}

// The observer error of a CoM measurement `com_error` off (x) and of `com_error_y` (y).
Errors comErrors(double com_error_x, double com_error_y) {
  const auto& l = test::nao2012Gains().l;
  return {l * Eigen::Vector2d(com_error_x, 0.0), l * Eigen::Vector2d(com_error_y, 0.0)};
}

double ge(int t0, const Eigen::Vector3d& e) { return test::nao2012Gains().ge(t0).dot(e); }

TEST(StepModifier, DecidesGeOfLeadTimesErrorExactly) {
  StepModifier sm = makeModifier(wide());
  const Errors e = comErrors(0.004, -0.002);
  const std::vector<PlannedStep> steps{step(11, 1020), step(12, 1045)};
  const Decision d = sm.decide(1000, e, steps);
  EXPECT_EQ(d.status, 0u);
  ASSERT_EQ(d.count, 2);
  for (int axis = 0; axis < 2; ++axis) {
    const Modification& m = d.items[static_cast<std::size_t>(axis)];
    EXPECT_EQ(m.axis, axis);
    EXPECT_EQ(m.step_id, 11);
    EXPECT_EQ(m.step_index, 0);
    EXPECT_EQ(m.t0, 20);
    EXPECT_EQ(m.from_frame, 1020);
    EXPECT_EQ(m.amount, ge(20, e[static_cast<std::size_t>(axis)])) << "m = Ge(t0) e, bit for bit";
    EXPECT_EQ(sm.sum(11, axis), m.amount);
    EXPECT_EQ(sm.sum(12, axis), 0.0);
  }
}

TEST(StepModifier, DeadBandLeavesSmallAmountsToTheControllerAndAppliesLargeOnesWhole) {
  StepModifierParameters p = wide();
  const Errors e = comErrors(0.004, -0.002);
  const double mx = ge(20, e[0]);
  const double my = ge(20, e[1]);
  ASSERT_GT(std::abs(mx), std::abs(my));
  // Between the two amounts: x (the larger) is applied in full, y is not applied at all.
  p.dead_band = 0.5 * (std::abs(mx) + std::abs(my));
  StepModifier sm = makeModifier(p);
  const std::vector<PlannedStep> steps{step(11, 1020), step(12, 1045)};
  const Decision d = sm.decide(1000, e, steps);
  ASSERT_EQ(d.count, 1);
  EXPECT_EQ(d.items[0].axis, 0);
  EXPECT_EQ(d.items[0].amount, mx);
  EXPECT_EQ(sm.sum(11, 1), 0.0);
  EXPECT_EQ(sm.sum(12, 1), 0.0);  // not deferred to a later step either
  // At the dead band exactly: not applied.
  p.dead_band = std::abs(mx);
  StepModifier at = makeModifier(p);
  EXPECT_EQ(at.decide(1000, e, steps).count, 0);
}

TEST(StepModifier, ZeroErrorDecidesNothing) {
  StepModifier sm = makeModifier(wide());
  const Decision d = sm.decide(0, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                               std::vector<PlannedStep>{step(1, 20)});
  EXPECT_EQ(d.count, 0);
  EXPECT_EQ(d.status, 0u);
}

TEST(StepModifier, NoStepsDecidesNothing) {
  StepModifier sm = makeModifier(wide());
  const Decision d = sm.decide(0, comErrors(0.004, 0.004), {});
  EXPECT_EQ(d.count, 0);
  EXPECT_EQ(d.status, 0u);
}

// Too close (t0 < min_lead): defer to the next step; beyond kmax: never.
TEST(StepModifier, TooCloseDefersToNextStepWithinKmax) {
  const Errors e = comErrors(0.004, 0.0);
  const std::vector<PlannedStep> steps{step(1, 103), step(2, 130), step(3, 160)};  // now = 100
  {
    StepModifierParameters p = wide();
    p.kmax = 1;
    StepModifier sm = makeModifier(p);
    EXPECT_EQ(sm.decide(100, e, steps).count, 0) << "step 1 is too close, step 2 beyond kmax";
  }
  {
    StepModifierParameters p = wide();
    p.kmax = 2;
    StepModifier sm = makeModifier(p);
    const Decision d = sm.decide(100, e, steps);
    ASSERT_EQ(d.count, 1);
    EXPECT_EQ(d.items[0].step_id, 2);
    EXPECT_EQ(d.items[0].step_index, 1);
    EXPECT_EQ(d.items[0].t0, 30);
    EXPECT_EQ(d.items[0].amount, ge(30, e[0]));
  }
  {  // t0 = min_lead exactly is allowed
    StepModifierParameters p = wide();
    p.min_lead = 3;
    StepModifier sm = makeModifier(p);
    const Decision d = sm.decide(100, e, steps);
    ASSERT_EQ(d.count, 1);
    EXPECT_EQ(d.items[0].step_id, 1);
    EXPECT_EQ(d.items[0].t0, 3);
  }
}

TEST(StepModifier, BeyondKmaxNeverModified) {
  const Errors e = comErrors(0.004, 0.003);
  StepModifierParameters p = wide();
  p.kmax = 2;
  StepModifier sm = makeModifier(p);
  // Steps 0 and 1 vetoed on both axes; step 2 would fit but is beyond kmax.
  const std::vector<PlannedStep> steps{step(1, 110, true, true), step(2, 130, true, true),
                                       step(3, 150)};
  const Decision d = sm.decide(100, e, steps);
  EXPECT_EQ(d.count, 0);
  EXPECT_EQ(sm.sum(3, 0), 0.0);
}

// Too far (t0 > max_lead): stop, also for every later step.
TEST(StepModifier, TooFarStops) {
  const Errors e = comErrors(0.004, 0.0);
  StepModifierParameters p = wide();
  p.max_lead = 40;
  StepModifier sm = makeModifier(p);
  EXPECT_EQ(sm.decide(100, e, std::vector<PlannedStep>{step(1, 141), step(2, 170)}).count, 0);
  // Step 0 too close, step 1 beyond max_lead: nothing either.
  EXPECT_EQ(sm.decide(100, e, std::vector<PlannedStep>{step(1, 102), step(2, 141)}).count, 0);
  // t0 = max_lead exactly is allowed.
  const Decision d = sm.decide(100, e, std::vector<PlannedStep>{step(1, 140)});
  ASSERT_EQ(d.count, 1);
  EXPECT_EQ(d.items[0].t0, 40);
}

// Default max_lead = 0 means N - 1 (the example's t0 < N); the full window 2..N+1 works.
TEST(StepModifier, LeadWindowDefaultAndExtremes) {
  const Errors e = comErrors(0.001, 0.0);
  StepModifierParameters p = wide();
  StepModifier sm = makeModifier(p);
  EXPECT_EQ(sm.decide(0, e, std::vector<PlannedStep>{step(1, 99)}).count, 1);
  EXPECT_EQ(sm.decide(0, e, std::vector<PlannedStep>{step(2, 100)}).count, 0);
  p.min_lead = 2;
  p.max_lead = 101;  // N + 1
  StepModifier full = makeModifier(p);
  for (int t0 : {2, 101}) {
    const Decision d = full.decide(0, e, std::vector<PlannedStep>{step(t0, t0)});
    ASSERT_EQ(d.count, 1) << "t0 = " << t0;
    EXPECT_EQ(d.items[0].amount, ge(t0, e[0]));
  }
  EXPECT_EQ(full.decide(0, e, std::vector<PlannedStep>{step(9, 1)}).count, 0) << "t0 = 1";
  EXPECT_EQ(full.decide(0, e, std::vector<PlannedStep>{step(9, -5)}).count, 0) << "past step";
}

// A veto is per step and per axis: the vetoed axis defers to the next step, the other does not.
TEST(StepModifier, VetoDefersThatAxisToNextStep) {
  const Errors e = comErrors(0.004, 0.003);
  StepModifier sm = makeModifier(wide());
  const std::vector<PlannedStep> steps{step(1, 120, false, true), step(2, 145)};
  const Decision d = sm.decide(100, e, steps);
  ASSERT_EQ(d.count, 2);
  EXPECT_EQ(d.items[0].axis, 0);
  EXPECT_EQ(d.items[0].step_id, 1);
  EXPECT_EQ(d.items[0].amount, ge(20, e[0]));
  EXPECT_EQ(d.items[1].axis, 1);
  EXPECT_EQ(d.items[1].step_id, 2);
  EXPECT_EQ(d.items[1].amount, ge(45, e[1]));
  EXPECT_EQ(sm.sum(1, 1), 0.0);
  EXPECT_EQ(sm.sum(2, 1), ge(45, e[1]));
}

// |s_k + m| > mmax defers to step k + 1; the sums carry over frames; |s_k| <= mmax always.
TEST(StepModifier, MmaxBoundsTheRunningSumAndDefers) {
  StepModifierParameters p = wide();
  p.kmax = 2;
  p.mmax = Eigen::Vector2d(0.005, 0.003);
  StepModifier sm = makeModifier(p);
  // About 1 mm (x) and 0.5 mm (y) per frame on step 1, 4 mm and 1.7 mm on step 2.
  const Errors e = comErrors(0.0005, -0.0002);
  const std::vector<PlannedStep> steps{step(1, 120), step(2, 145)};
  std::array<double, 2> s0{0, 0}, s1{0, 0};
  std::array<int, 2> deferred{0, 0};
  for (std::int64_t now = 100; now <= 116; ++now) {  // step 1 stays within the lead window
    const Decision d = sm.decide(now, e, steps);
    std::array<bool, 2> seen{false, false};
    for (int i = 0; i < d.count; ++i) {
      const Modification& m = d.items[static_cast<std::size_t>(i)];
      const auto a = static_cast<std::size_t>(m.axis);
      EXPECT_FALSE(seen[a]) << "at most one modification per axis";
      seen[a] = true;
      if (m.step_id == 1) {
        s0[a] += m.amount;
      } else {
        ASSERT_EQ(m.step_id, 2);
        // Step 1 could not take it: the bound, not the window.
        EXPECT_GT(std::abs(s0[a] + ge(static_cast<int>(120 - now), e[a])), p.mmax(m.axis));
        s1[a] += m.amount;
        ++deferred[a];
      }
    }
    for (int a = 0; a < 2; ++a) {
      const auto ax = static_cast<std::size_t>(a);
      if (!seen[ax]) {  // neither could: both bounds would be exceeded
        EXPECT_GT(std::abs(s0[ax] + ge(static_cast<int>(120 - now), e[ax])), p.mmax(a));
        EXPECT_GT(std::abs(s1[ax] + ge(static_cast<int>(145 - now), e[ax])), p.mmax(a));
      }
      EXPECT_EQ(sm.sum(1, a), s0[ax]) << "frame " << now;
      EXPECT_EQ(sm.sum(2, a), s1[ax]);
      EXPECT_LE(std::abs(sm.sum(1, a)), p.mmax(a));
      EXPECT_LE(std::abs(sm.sum(2, a)), p.mmax(a));
    }
  }
  EXPECT_GT(deferred[0], 0);
  EXPECT_GT(deferred[1], 0);
  EXPECT_GT(std::abs(s0[0]), 0.5 * p.mmax(0)) << "step 1 took several frames first";
  EXPECT_GT(std::abs(s0[1]), 0.5 * p.mmax(1));
}

// at_bound: fill (rstep): an amount beyond the bound moves the step to its bound at once, with
// the wanted amount reported for the share; a full step defers to the next, which fills too.
TEST(StepModifier, FillTakesStepsToTheirBoundWhereDeferTakesNothing) {
  StepModifierParameters p = wide();
  p.kmax = 2;
  p.mmax = Eigen::Vector2d(0.005, 0.003);
  const Errors e = comErrors(-0.004, 0.003);  // a push: Ge(t0) e is centimetres
  const std::vector<PlannedStep> steps{step(1, 120), step(2, 145)};
  for (int a = 0; a < 2; ++a) {
    ASSERT_GT(std::abs(ge(20, e[static_cast<std::size_t>(a)])), p.mmax(a));
  }
  StepModifier defer = makeModifier(p);
  EXPECT_EQ(defer.decide(100, e, steps).count, 0) << "the paper: too large for both steps";

  p.at_bound = AtBound::kFill;
  StepModifier fill = makeModifier(p);
  for (int frame = 0; frame < 3; ++frame) {
    const std::int64_t now = 100 + frame;
    const Decision d = fill.decide(now, e, steps);
    ASSERT_EQ(d.count, frame < 2 ? 2 : 0) << "frame " << frame << ": both steps are full";
    for (int i = 0; i < d.count; ++i) {
      const Modification& m = d.items[static_cast<std::size_t>(i)];
      const auto a = static_cast<std::size_t>(m.axis);
      EXPECT_EQ(m.step_id, frame + 1) << "step 1 first, then step 2";
      EXPECT_DOUBLE_EQ(m.amount, std::copysign(p.mmax(m.axis), m.wanted)) << "to the bound";
      EXPECT_EQ(m.wanted, ge(static_cast<int>(m.from_frame - now), e[a])) << "Ge(t0) e";
      EXPECT_EQ(std::abs(fill.sum(m.step_id, m.axis)), p.mmax(m.axis));
    }
  }
  // An amount within the bound is applied whole, as the paper's.
  StepModifier small = makeModifier(p);
  const Errors tiny = comErrors(-0.0001, 0.0);
  const Decision d = small.decide(100, tiny, steps);
  ASSERT_EQ(d.count, 1);
  EXPECT_EQ(d.items[0].amount, ge(20, tiny[0]));
  EXPECT_EQ(d.items[0].wanted, d.items[0].amount);
}

// mmax = 0: nothing is ever modified.
TEST(StepModifier, ZeroMmaxModifiesNothing) {
  StepModifierParameters p = wide();
  p.mmax = Eigen::Vector2d(0.0, 0.0);
  StepModifier sm = makeModifier(p);
  EXPECT_EQ(
      sm.decide(0, comErrors(0.004, 0.004), std::vector<PlannedStep>{step(1, 20), step(2, 40)})
          .count,
      0);
}

// s_k follows the step id while it is planned and is forgotten when it leaves the timeline.
TEST(StepModifier, SumsFollowStepsAndResetWhenTheyLeave) {
  StepModifier sm = makeModifier(wide());
  const Errors e = comErrors(0.001, 0.0);
  std::vector<PlannedStep> steps{step(1, 130), step(2, 155)};
  double s = 0;
  for (std::int64_t now = 100; now < 110; ++now) {
    const Decision d = sm.decide(now, e, steps);
    ASSERT_EQ(d.count, 1);
    s += d.items[0].amount;
    EXPECT_EQ(sm.sum(1, 0), s);
  }
  // The index of a step may change (an earlier one landed): the sum stays with the id.
  steps = {step(0, 120, true, true), step(1, 130), step(2, 155)};
  EXPECT_EQ(sm.decide(110, e, steps).items[0].step_id, 1);
  s += ge(20, e[0]);
  EXPECT_EQ(sm.sum(1, 0), s);
  // Step 1 lands: its sum is forgotten; if the id came back it would start from 0.
  steps = {step(2, 155)};
  sm.decide(131, e, steps);
  EXPECT_EQ(sm.sum(1, 0), 0.0);
  EXPECT_NE(sm.sum(2, 0), 0.0);
  steps = {step(1, 200), step(2, 225)};
  const Decision d = sm.decide(132, e, steps);
  EXPECT_EQ(sm.sum(1, 0), d.items[0].amount);
  // reset() forgets everything.
  sm.reset();
  EXPECT_EQ(sm.sum(1, 0), 0.0);
  EXPECT_EQ(sm.sum(2, 0), 0.0);
}

TEST(StepModifier, DisabledModifiesNothing) {
  StepModifierParameters p = wide();
  p.enabled = false;
  StepModifier sm = makeModifier(p);
  const std::vector<PlannedStep> steps{step(1, 120)};
  const Decision off = sm.decide(100, comErrors(0.004, 0.004), steps);
  EXPECT_EQ(off.count, 0);
  EXPECT_EQ(off.status, 0u);
  EXPECT_EQ(sm.sum(1, 0), 0.0);
  sm.setEnabled(true);
  EXPECT_EQ(sm.decide(101, comErrors(0.004, 0.004), steps).count, 2);
  sm.setEnabled(false);
  const double s = sm.sum(1, 0);
  EXPECT_EQ(sm.decide(102, comErrors(0.004, 0.004), steps).count, 0);
  EXPECT_EQ(sm.sum(1, 0), s) << "switching off keeps the sums of planned steps";
}

TEST(StepModifier, BadTimelineDecidesNothingAndKeepsSums) {
  StepModifier sm = makeModifier(wide());
  const Errors e = comErrors(0.002, 0.002);
  ASSERT_EQ(sm.decide(100, e, std::vector<PlannedStep>{step(1, 120), step(2, 145)}).count, 2);
  const double s = sm.sum(1, 0);
  const std::vector<std::vector<PlannedStep>> bad{
      {step(1, 145), step(2, 120)},                // not ordered
      {step(1, 120), step(1, 145)},                // repeated id
      {step(1, 120), step(2, 145), step(1, 170)},  // repeated id, not adjacent
      {step(3, 120), step(4, 150), step(5, 140)},  // unordered later in the window
  };
  for (const auto& steps : bad) {
    const Decision d = sm.decide(101, e, steps);
    EXPECT_EQ(d.status, kBadTimeline);
    EXPECT_EQ(d.count, 0);
    EXPECT_EQ(sm.sum(1, 0), s) << "a refused timeline changes no sum";
  }
  // Two steps may begin at the same frame.
  EXPECT_EQ(sm.decide(101, e, std::vector<PlannedStep>{step(1, 120), step(2, 120)}).status, 0u);
}

TEST(StepModifier, NonFiniteErrorDecidesNothing) {
  StepModifier sm = makeModifier(wide());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<PlannedStep> steps{step(1, 120)};
  for (const Errors& e : {Errors{Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::Zero()},
                          Errors{Eigen::Vector3d(0.001, 0, 0), Eigen::Vector3d(0, 0, nan)},
                          Errors{Eigen::Vector3d(0, inf, 0), Eigen::Vector3d::Zero()}}) {
    const Decision d = sm.decide(100, e, steps);
    EXPECT_EQ(d.status, kBadError);
    EXPECT_EQ(d.count, 0);
    EXPECT_EQ(sm.sum(1, 0), 0.0);
    EXPECT_EQ(sm.sum(1, 1), 0.0);
  }
}

// ---- Parameters -----------------------------------------------------------------------------

TEST(StepModifier, InvalidParametersAreRefusedByName) {
  const int n = test::nao2012Gains().preview();
  struct Case {
    std::function<void(StepModifierParameters&)> mutate;
    std::string parameter, value;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases{
      {[](auto& p) { p.kmax = 0; }, "step_modifier.kmax", "0"},
      {[](auto& p) { p.dead_band = -0.001; }, "step_modifier.dead_band", "-0.001"},
      {[nan](auto& p) { p.dead_band = nan; }, "step_modifier.dead_band", "nan"},
      {[](auto& p) { p.kmax = 17; }, "step_modifier.kmax", "17"},
      {[](auto& p) { p.kmax = -1; }, "step_modifier.kmax", "-1"},
      {[](auto& p) { p.mmax(0) = -0.01; }, "step_modifier.mmax[0]", "-0.01"},
      {[](auto& p) { p.mmax(1) = -0.02; }, "step_modifier.mmax[1]", "-0.02"},
      {[nan](auto& p) { p.mmax(0) = nan; }, "step_modifier.mmax[0]", "nan"},
      {[](auto& p) { p.mmax(1) = std::numeric_limits<double>::infinity(); },
       "step_modifier.mmax[1]", "inf"},
      {[](auto& p) { p.min_lead = 1; }, "step_modifier.min_lead", "1"},
      {[](auto& p) { p.min_lead = 0; }, "step_modifier.min_lead", "0"},
      {[n](auto& p) { p.min_lead = n + 2; }, "step_modifier.min_lead", std::to_string(n + 2)},
      {[n](auto& p) { p.max_lead = n + 2; }, "step_modifier.max_lead", std::to_string(n + 2)},
      {[](auto& p) { p.max_lead = -3; }, "step_modifier.max_lead", "-3"},
      {[](auto& p) {
         p.min_lead = 30;
         p.max_lead = 20;
       },
       "step_modifier.max_lead", "20"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.parameter + " = " + c.value);
    StepModifierParameters p;
    c.mutate(p);
    const std::optional<Error> v = validate(p, n);
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(v->parameter, c.parameter);
    EXPECT_EQ(v->value, c.value);
    EXPECT_FALSE(v->allowed.empty());
    auto sm = StepModifier::create(p, test::nao2012Gains());
    ASSERT_FALSE(sm);
    EXPECT_EQ(sm.error().parameter, c.parameter);
    auto pc = PreviewController::create(test::nao2012(), p);
    ASSERT_FALSE(pc);
    EXPECT_EQ(pc.error().parameter, c.parameter);
  }
}

TEST(StepModifier, ValidParameterBoundaries) {
  const int n = test::nao2012Gains().preview();
  StepModifierParameters p;
  EXPECT_FALSE(validate(p, n).has_value()) << "defaults";
  p.kmax = StepModifierParameters::kMaxSteps;
  p.mmax = Eigen::Vector2d(0.0, 0.0);
  p.min_lead = 2;
  p.max_lead = n + 1;
  EXPECT_FALSE(validate(p, n).has_value());
  p.min_lead = p.max_lead = n + 1;
  EXPECT_FALSE(validate(p, n).has_value());
  // The default max_lead (N - 1) must still be >= min_lead: refused for a short preview.
  StepModifierParameters d;
  const std::optional<Error> e = validate(d, 4);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->parameter, "step_modifier.max_lead");
}

// ---- Against a transcription of Algorithm 1 (step_modifier.hpp) on a long walking scenario ---

class Algorithm1Model {
 public:
  explicit Algorithm1Model(const StepModifierParameters& p) : p_(p) {}

  // Returns (step id, axis, t0, amount) tuples as a Decision would list them.
  std::vector<Modification> decide(std::int64_t now, const Errors& e,
                                   const std::vector<PlannedStep>& steps) {
    const std::size_t considered = std::min(steps.size(), static_cast<std::size_t>(p_.kmax));
    for (std::size_t k = 1; k < considered; ++k) {
      if (steps[k].begin_frame < steps[k - 1].begin_frame) return {};
      for (std::size_t j = 0; j < k; ++j)
        if (steps[j].id == steps[k].id) return {};
    }
    std::map<std::int64_t, std::array<double, 2>> kept;
    for (std::size_t k = 0; k < considered; ++k) kept[steps[k].id] = sums_[steps[k].id];
    sums_ = kept;
    std::vector<Modification> out;
    if (!p_.enabled) return out;
    const int max_lead = p_.max_lead == 0 ? test::nao2012Gains().preview() - 1 : p_.max_lead;
    for (int axis = 0; axis < 2; ++axis) {
      const auto a = static_cast<std::size_t>(axis);
      if (e[a].isZero(0.0)) continue;
      for (std::size_t k = 0; k < considered; ++k) {
        const std::int64_t t0 = steps[k].begin_frame - now;
        if (t0 > max_lead) break;
        if (t0 < p_.min_lead || steps[k].veto[a]) continue;
        const double m = ge(static_cast<int>(t0), e[a]);
        double& s = sums_[steps[k].id][a];
        if (std::abs(s + m) > p_.mmax(axis)) continue;
        s += m;
        out.push_back(Modification{steps[k].id, static_cast<int>(k), axis, static_cast<int>(t0),
                                   steps[k].begin_frame, m, m});
        break;
      }
    }
    return out;
  }
  double sum(std::int64_t id, int axis) const {
    const auto it = sums_.find(id);
    return it == sums_.end() ? 0.0 : it->second[static_cast<std::size_t>(axis)];
  }

 private:
  StepModifierParameters p_;
  std::map<std::int64_t, std::array<double, 2>> sums_;
};

TEST(StepModifier, MatchesAlgorithm1TranscriptionOnLongScenario) {
  StepModifierParameters p;
  p.kmax = 3;
  p.mmax = Eigen::Vector2d(0.02, 0.008);
  p.min_lead = 4;
  StepModifier sm = makeModifier(p);
  Algorithm1Model model(p);
  int decided = 0, deferred = 0;
  for (std::int64_t now = 0; now < 3000; ++now) {
    // Steps every 25 frames; the next five are planned. Pseudo-random vetoes.
    std::vector<PlannedStep> steps;
    for (std::int64_t id = now / 25 + 1; id <= now / 25 + 5; ++id) {
      steps.push_back(step(id, 25 * id, (id * 7 + now / 10) % 5 == 0, (id * 3 + now / 7) % 4 == 0));
    }
    const double t = static_cast<double>(now);
    Errors e = comErrors(0.003 * std::sin(0.05 * t) * (now % 3 == 0),
                         0.002 * std::cos(0.031 * t) * (now % 2 == 0));
    if (now % 401 == 0) e[0].setZero();
    const Decision d = sm.decide(now, e, steps);
    const std::vector<Modification> expected = model.decide(now, e, steps);
    ASSERT_EQ(d.status, 0u);
    ASSERT_EQ(d.count, static_cast<int>(expected.size())) << "frame " << now;
    for (int i = 0; i < d.count; ++i) {
      const Modification& a = d.items[static_cast<std::size_t>(i)];
      const Modification& b = expected[static_cast<std::size_t>(i)];
      ASSERT_EQ(a.step_id, b.step_id) << "frame " << now;
      ASSERT_EQ(a.step_index, b.step_index);
      ASSERT_EQ(a.axis, b.axis);
      ASSERT_EQ(a.t0, b.t0);
      ASSERT_EQ(a.from_frame, b.from_frame);
      ASSERT_EQ(a.amount, b.amount);
      ASSERT_LT(a.step_index, p.kmax);
      ++decided;
      if (a.step_index > 0) ++deferred;
    }
    for (const PlannedStep& s : steps) {
      for (int axis = 0; axis < 2; ++axis) {
        ASSERT_EQ(sm.sum(s.id, axis), model.sum(s.id, axis)) << "frame " << now;
        ASSERT_LE(std::abs(sm.sum(s.id, axis)), p.mmax(axis));
      }
    }
  }
  EXPECT_GT(decided, 500);
  EXPECT_GT(deferred, 50) << "the scenario must exercise the deferrals";
}

// ---- PreviewController: the decisions are applied to the buffered reference ---------------

PreviewController makeController(const StepModifierParameters& modifier) {
  auto c = PreviewController::create(test::nao2012(), modifier);
  EXPECT_TRUE(c) << c.error().message();
  return std::move(c).value();
}

std::vector<double> snapshot(const AxisController& axis) {
  const PreviewBuffer& b = axis.reference();
  return std::vector<double>(b.data(), b.data() + b.size());
}

TEST(StepModifierPreviewController, AppliesDecidedShiftsFromTheStepOn) {
  PreviewController c = makeController(StepModifierParameters{});
  c.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  const int n = c.gains().preview();
  for (int f = 1; f <= n; ++f) ASSERT_TRUE(c.pushReference(0.001 * f, 0.05));
  ASSERT_TRUE(c.previewReady());
  const std::vector<double> before_x = snapshot(c.axis(0)), before_y = snapshot(c.axis(1));
  const std::int64_t front = c.axis(0).reference().frontFrame();  // frame 1

  const std::array<AxisMeasurement, 2> y{AxisMeasurement{0.004, 0.0}, AxisMeasurement{-0.003, 0.0}};
  const std::vector<PlannedStep> steps{step(5, 30)};
  ControllerFrame out;
  const unsigned status = c.step(&y, steps, out);
  EXPECT_EQ(status, kFrameOk);
  ASSERT_EQ(out.decision.count, 2);
  const Errors e = comErrors(0.004, -0.003);
  for (int axis = 0; axis < 2; ++axis) {
    const Modification& m = out.decision.items[static_cast<std::size_t>(axis)];
    EXPECT_EQ(m.axis, axis);
    EXPECT_EQ(m.t0, 30) << "now is the frame just run (0)";
    EXPECT_EQ(m.from_frame, 30);
    EXPECT_NEAR(m.amount, ge(30, e[static_cast<std::size_t>(axis)]), 1e-15);
    const std::vector<double>& before = axis == 0 ? before_x : before_y;
    const PreviewBuffer& b = c.axis(axis).reference();
    ASSERT_EQ(b.frontFrame(), 2);
    ASSERT_EQ(b.size(), n - 1);
    for (std::int64_t f = b.frontFrame(); f < b.endFrame(); ++f) {
      const double old = before[static_cast<std::size_t>(f - front)];
      if (f < 30) {
        EXPECT_EQ(b.at(f), old) << "frame " << f;
      } else {
        EXPECT_EQ(b.at(f), old + m.amount) << "frame " << f;
      }
    }
  }
  EXPECT_EQ(c.modifier().sum(5, 0), out.decision.items[0].amount);
}

TEST(StepModifierPreviewController, NoDecisionWithoutErrorOrWhenFrameDidNotRun) {
  PreviewController c = makeController(StepModifierParameters{});
  c.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  const std::vector<PlannedStep> steps{step(1, 30)};
  ControllerFrame out;
  const int n = c.gains().preview();
  for (int f = 1; f < n; ++f) ASSERT_TRUE(c.pushReference(0.0, 0.0));
  const std::array<AxisMeasurement, 2> disturbed{AxisMeasurement{0.004, 0.0},
                                                 AxisMeasurement{0.004, 0.0}};
  EXPECT_EQ(c.step(&disturbed, steps, out), kPreviewIncomplete);
  EXPECT_EQ(out.decision.count, 0);
  EXPECT_EQ(c.modifier().sum(1, 0), 0.0);
  ASSERT_TRUE(c.pushReference(0.0, 0.0));
  ASSERT_TRUE(c.previewReady());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::array<AxisMeasurement, 2> broken{AxisMeasurement{nan, 0.0}, AxisMeasurement{0.0, nan}};
  EXPECT_EQ(c.step(&broken, steps, out), kMeasurementRejected);
  EXPECT_EQ(out.decision.count, 0) << "open loop: e = 0";
  ASSERT_TRUE(c.pushReference(0.0, 0.0));
  EXPECT_EQ(c.step(nullptr, steps, out), kFrameOk);
  EXPECT_EQ(out.decision.count, 0);
  ASSERT_TRUE(c.pushReference(0.0, 0.0));
  const std::vector<PlannedStep> unordered{step(1, 40), step(2, 30)};
  StepModifierParameters two;
  two.kmax = 2;
  PreviewController c2 = makeController(two);
  c2.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  for (int f = 1; f <= n; ++f) ASSERT_TRUE(c2.pushReference(0.0, 0.0));
  EXPECT_EQ(c2.step(&disturbed, unordered, out), kBadTimeline);
  EXPECT_EQ(out.decision.count, 0);
}

// End to end: an impulse CoM error at frame T, one step at T + t0, the plan folding the decided
// shift into the samples it pushes later. Theorem 1 then holds through the 2D controller: the
// observed ZMP at T+2 equals the undisturbed run's, on both axes.
TEST(StepModifierPreviewController, Theorem1HoldsEndToEnd) {
  constexpr std::int64_t kT = 150;
  const auto run = [&](bool disturb, int t0) {
    StepModifierParameters p;
    p.mmax = Eigen::Vector2d(100.0, 100.0);  // Ge(99) e is metres here
    PreviewController c = makeController(p);
    c.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
    const int n = c.gains().preview();
    std::array<double, 2> shift{0, 0};
    std::array<std::int64_t, 2> shift_from{0, 0};
    const auto sample = [&](std::int64_t f, int axis) {
      const double base = axis == 0 ? test::walkingZmpX(f) : test::walkingZmpY(f);
      const auto a = static_cast<std::size_t>(axis);
      return base + (shift[a] != 0 && f >= shift_from[a] ? shift[a] : 0.0);
    };
    for (int f = 1; f <= n; ++f) EXPECT_TRUE(c.pushReference(sample(f, 0), sample(f, 1)));
    std::vector<ControllerFrame> frames;
    ControllerFrame out;
    for (std::int64_t k = 0; k <= kT + 3; ++k) {
      std::array<AxisMeasurement, 2> y{};
      for (int a = 0; a < 2; ++a) {
        const Eigen::Vector3d& xh = c.axis(a).observedState();
        y[static_cast<std::size_t>(a)] = {xh(0), xh(2)};
      }
      if (disturb && k == kT) {
        y[0].com += 0.004;
        y[1].com -= 0.002;
      }
      const std::vector<PlannedStep> steps{step(1, kT + t0)};
      c.step(&y, steps, out);
      for (int i = 0; i < out.decision.count; ++i) {
        const Modification& m = out.decision.items[static_cast<std::size_t>(i)];
        shift[static_cast<std::size_t>(m.axis)] += m.amount;
        shift_from[static_cast<std::size_t>(m.axis)] = m.from_frame;
      }
      EXPECT_TRUE(c.pushReference(sample(k + n + 1, 0), sample(k + n + 1, 1)));
      frames.push_back(out);
    }
    return frames;
  };
  for (int t0 : {4, 10, 30, 99}) {
    SCOPED_TRACE("t0 = " + std::to_string(t0));
    const auto clean = run(false, t0);
    const auto modified = run(true, t0);
    const ControllerFrame& decided = modified[kT];
    ASSERT_EQ(decided.decision.count, 2);
    for (int a = 0; a < 2; ++a) {
      const auto ax = static_cast<std::size_t>(a);
      EXPECT_NEAR(modified[kT + 2].axes[ax].observed(2), clean[kT + 2].axes[ax].observed(2), 1e-12)
          << "axis " << a;
    }
  }
}

}  // namespace
}  // namespace rstep
