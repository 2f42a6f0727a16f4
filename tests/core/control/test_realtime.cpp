// The real-time path never allocates: PreviewController::step/pushReference/reset,
// AxisController::step, the PreviewBuffer operations and StepModifier::decide. Counted by
// tests/support/counting_new.cpp (operator new and delete, and with glibc without a sanitizer
// the malloc family, which Eigen uses).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "counting_new.hpp"
#include "rstep/core/control/axis_controller.hpp"
#include "rstep/core/control/preview_buffer.hpp"
#include "rstep/core/control/preview_controller.hpp"
#include "rstep/core/control/step_modifier.hpp"
#include "test_support.hpp"

namespace rstep {
namespace {

// Allocations and releases between startCounting() and stopCounting().
struct Counts {
  long allocations = 0, releases = 0;
  [[nodiscard]] long total() const { return allocations + releases; }
};

Counts g_start;

void startCounting() { g_start = {rstep::test::allocationCount(), rstep::test::releaseCount()}; }
Counts stopCounting() {
  return {rstep::test::allocationCount() - g_start.allocations,
          rstep::test::releaseCount() - g_start.releases};
}

::testing::AssertionResult noAllocation(const Counts& c) {
  if (c.total() == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << c.allocations << " allocations, " << c.releases << " releases";
}

// ---- The real-time path -------------------------------------------------------------------

// A 4-step timeline (a step every 25 frames) ahead of `now`, written in place.
void timeline(std::int64_t now, std::array<PlannedStep, 4>& steps) {
  const std::int64_t next = now / 25 + 1;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto id = next + static_cast<std::int64_t>(i);
    steps[i].id = id;
    steps[i].begin_frame = 25 * id;
    steps[i].veto = {id % 5 == 0, id % 3 == 0};
  }
}

TEST(Realtime, PreviewControllerDoesNotAllocate) {
  StepModifierParameters modifier;
  modifier.kmax = 2;
  auto created = PreviewController::create(test::nao2012(), modifier);
  ASSERT_TRUE(created) << created.error().message();
  PreviewController c = std::move(created).value();  // allocations allowed up to here
  const int n = c.gains().preview();

  std::array<double, 2> plan_shift{0.0, 0.0};  // the plan folds decided shifts into new samples
  const auto pushNext = [&] {
    const std::int64_t f = c.axis(0).reference().endFrame();
    return c.pushReference(test::walkingZmpX(f) + plan_shift[0],
                           test::walkingZmpY(f) + plan_shift[1]);
  };
  constexpr int kFrames = 2000;
  std::vector<unsigned> statuses(kFrames, 0);
  std::vector<int> decided(kFrames, 0);
  std::vector<unsigned char> finite(kFrames, 0);
  std::array<PlannedStep, 4> steps{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ControllerFrame out;

  startCounting();
  c.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  for (int j = 0; j < n; ++j) pushNext();
  for (int i = 0; i < kFrames; ++i) {
    const std::int64_t now = c.axis(0).frame();
    timeline(now, steps);
    std::array<AxisMeasurement, 2> y{};
    for (int a = 0; a < 2; ++a) {
      const Eigen::Vector3d& xh = c.axis(a).observedState();
      y[static_cast<std::size_t>(a)] = {xh(0), xh(2)};
    }
    // Sensor noise and pushes, so that modifications are decided, and broken measurements.
    y[0].com += 0.0005 * std::sin(0.37 * i) + (i % 200 == 50 ? 0.004 : 0.0);
    y[1].com += 0.0003 * std::cos(0.23 * i) - (i % 300 == 120 ? 0.003 : 0.0);
    if (i % 97 == 13) y[static_cast<std::size_t>(i % 2)].zmp = nan;
    const bool open_loop = i % 151 == 7;
    std::span<const PlannedStep> planned(steps.data(), steps.size());
    if (i % 211 == 5) planned = planned.first(0);                             // no steps
    if (i % 401 == 9) std::swap(steps[0].begin_frame, steps[1].begin_frame);  // bad timeline
    statuses[static_cast<std::size_t>(i)] = c.step(open_loop ? nullptr : &y, planned, out);
    for (int d = 0; d < out.decision.count; ++d) {
      const Modification& m = out.decision.items[static_cast<std::size_t>(d)];
      plan_shift[static_cast<std::size_t>(m.axis)] += m.amount;
    }
    decided[static_cast<std::size_t>(i)] = out.decision.count;
    finite[static_cast<std::size_t>(i)] =
        out.axes[0].next.allFinite() && out.axes[1].next.allFinite() ? 1 : 0;
    // Top up to N samples; once in a while the caller forgets: the next frame is incomplete.
    if (i % 500 != 250) {
      while (c.axis(0).reference().size() < n) pushNext();
    }
  }
  c.modifier().reset();
  c.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
  const Counts counts = stopCounting();

  EXPECT_TRUE(noAllocation(counts));
  int modifications = 0, rejected = 0, incomplete = 0, bad_timeline = 0;
  for (int i = 0; i < kFrames; ++i) {
    const auto k = static_cast<std::size_t>(i);
    modifications += decided[k];
    rejected += (statuses[k] & kMeasurementRejected) ? 1 : 0;
    incomplete += (statuses[k] & kPreviewIncomplete) ? 1 : 0;
    bad_timeline += (statuses[k] & kBadTimeline) ? 1 : 0;
    EXPECT_TRUE(finite[k]) << "frame " << i;
  }
  // The run must have exercised what it claims to.
  EXPECT_GT(modifications, 100);
  EXPECT_GT(rejected, 15);
  EXPECT_GE(incomplete, 3);
  EXPECT_GE(bad_timeline, 3);
}

TEST(Realtime, AxisControllerStepDoesNotAllocate) {
  const PreviewGains& g = test::nao2012Gains();
  AxisController c = AxisController::create(g).value();
  const int n = g.preview();
  constexpr int kFrames = 2000;
  std::vector<unsigned> statuses(kFrames, 0);
  AxisFrame out;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  startCounting();
  c.reset(Eigen::Vector3d(0.01, 0.0, 0.0), 0);
  for (int j = 1; j <= n; ++j) c.reference().push(test::walkingZmpY(j));
  for (int i = 0; i < kFrames; ++i) {
    const Eigen::Vector3d& xh = c.observedState();
    AxisMeasurement y{xh(0) + 0.001 * std::sin(0.1 * i), xh(2)};
    if (i % 50 == 3) y.com = nan;
    statuses[static_cast<std::size_t>(i)] = c.step(i % 70 == 1 ? nullptr : &y, out);
    if (i % 300 != 100) {  // top up, except when the caller forgets
      while (c.reference().size() < n)
        c.reference().push(test::walkingZmpY(c.reference().endFrame()));
    }
    c.reference().add(c.frame() + 30, 1e-4 * std::cos(0.05 * i));
  }
  const Counts counts = stopCounting();

  EXPECT_TRUE(noAllocation(counts));
  int rejected = 0, incomplete = 0;
  for (unsigned s : statuses) {
    rejected += (s & kMeasurementRejected) ? 1 : 0;
    incomplete += (s & kPreviewIncomplete) ? 1 : 0;
  }
  EXPECT_GT(rejected, 30);
  EXPECT_GT(incomplete, 3);
  EXPECT_TRUE(c.observedState().allFinite());
}

TEST(Realtime, PreviewBufferOperationsDoNotAllocate) {
  PreviewBuffer b = PreviewBuffer::create(101, 0).value();
  double checksum = 0;
  long refused = 0;

  startCounting();
  for (int cycle = 0; cycle < 2000; ++cycle) {
    for (int i = 0; i < 1 + cycle % 5; ++i) refused += b.push(0.001 * cycle) ? 0 : 1;
    checksum += b.add(b.frontFrame() + cycle % 120, 1e-5);
    if (b.size() > 0) checksum += b.at(b.frontFrame()) + b.data()[b.size() - 1];
    for (int i = 0; i < 1 + cycle % 4; ++i) b.pop();
    if (cycle % 777 == 0) b.clear(b.endFrame());
  }
  const Counts counts = stopCounting();

  EXPECT_TRUE(noAllocation(counts));
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_GT(refused, 0) << "the buffer must have been full at times";
}

TEST(Realtime, StepModifierDecideDoesNotAllocate) {
  const PreviewGains& g = test::nao2012Gains();
  StepModifierParameters p;
  p.kmax = StepModifierParameters::kMaxSteps;
  auto created = StepModifier::create(p, g);
  ASSERT_TRUE(created) << created.error().message();
  StepModifier sm = std::move(created).value();
  std::array<PlannedStep, 20> steps{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr int kFrames = 2000;
  int decided = 0;
  unsigned flags = 0;

  startCounting();
  for (int now = 0; now < kFrames; ++now) {
    const std::int64_t next = now / 10 + 1;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const auto id = next + static_cast<std::int64_t>(i);
      steps[i] = PlannedStep{id, 10 * id, {id % 4 == 0, id % 3 == 0}};
    }
    if (now % 50 == 7) steps[3].id = steps[1].id;  // repeated id: refused
    std::array<Eigen::Vector3d, 2> e{g.l * Eigen::Vector2d(0.002 * std::sin(0.2 * now), 0.0),
                                     g.l * Eigen::Vector2d(0.001 * std::cos(0.3 * now), 0.0005)};
    if (now % 64 == 5) e[1](1) = nan;
    sm.setEnabled(now % 333 != 0);
    const Decision d = sm.decide(now, e, steps);
    decided += d.count;
    flags |= d.status;
    if (now % 999 == 998) sm.reset();
  }
  const Counts counts = stopCounting();

  EXPECT_TRUE(noAllocation(counts));
  EXPECT_GT(decided, 1000);
  EXPECT_EQ(flags, kBadTimeline | kBadError);
}

}  // namespace
}  // namespace rstep
