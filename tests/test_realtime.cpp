// The real-time path never allocates: PreviewController::step/pushReference/reset,
// AxisController::step, the PreviewBuffer operations and StepModifier::decide.
//
// This executable replaces the global operator new/delete (every usual overload) with versions
// that count calls while a flag is on and use std::malloc/std::free underneath (so it works
// under AddressSanitizer, whose malloc then sees every allocation). Eigen allocates dynamic
// matrices with std::malloc directly, not with operator new; so, where it is safe (glibc, no
// sanitizer), malloc/calloc/realloc/free and the aligned variants are interposed as well and
// forwarded to glibc's __libc_* entry points.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <span>
#include <utility>
#include <vector>

#include "rstep/core/axis_controller.hpp"
#include "rstep/core/preview_buffer.hpp"
#include "rstep/core/preview_controller.hpp"
#include "rstep/core/step_modifier.hpp"
#include "test_support.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define RSTEP_TEST_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RSTEP_TEST_SANITIZER 1
#endif
#if defined(__GLIBC__) && !defined(RSTEP_TEST_SANITIZER)
#define RSTEP_TEST_COUNT_MALLOC 1
#endif

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_new{0};     // operator new / new[] while counting
std::atomic<long> g_delete{0};  // operator delete / delete[] of a non-null pointer
std::atomic<long> g_malloc{0};  // malloc family (only with RSTEP_TEST_COUNT_MALLOC)
std::atomic<long> g_free{0};

void noteNew() {
  if (g_counting.load(std::memory_order_relaxed)) g_new.fetch_add(1, std::memory_order_relaxed);
}
void noteDelete(void* p) {
  if (p != nullptr && g_counting.load(std::memory_order_relaxed)) {
    g_delete.fetch_add(1, std::memory_order_relaxed);
  }
}

void* allocate(std::size_t size) noexcept {
  noteNew();
  return std::malloc(size == 0 ? 1 : size);
}
void* allocateAligned(std::size_t size, std::align_val_t align) noexcept {
  noteNew();
  const auto a = static_cast<std::size_t>(align);
  const std::size_t rounded = (size == 0 ? a : (size + a - 1) / a * a);  // aligned_alloc's rule
  return std::aligned_alloc(a, rounded);
}
void* orThrow(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void release(void* p) noexcept {
  noteDelete(p);
  std::free(p);
}

}  // namespace

// ---- Replacement of the global allocation functions -------------------------------------------

void* operator new(std::size_t size) { return orThrow(allocate(size)); }
void* operator new[](std::size_t size) { return orThrow(allocate(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  return orThrow(allocateAligned(size, align));
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return orThrow(allocateAligned(size, align));
}
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return allocateAligned(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return allocateAligned(size, align);
}

void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }

#ifdef RSTEP_TEST_COUNT_MALLOC
// glibc's own entry points, which its malloc/free are aliases of.
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t size) noexcept;
void* __libc_memalign(std::size_t align, std::size_t size) noexcept;
void __libc_free(void* p) noexcept;
}

namespace {
void noteMalloc() {
  if (g_counting.load(std::memory_order_relaxed)) g_malloc.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  noteMalloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  noteMalloc();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  noteMalloc();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) noexcept {
  noteMalloc();
  return __libc_memalign(align, size);
}
void* memalign(std::size_t align, std::size_t size) noexcept {
  noteMalloc();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) noexcept {
  noteMalloc();
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept {
  if (p != nullptr && g_counting.load(std::memory_order_relaxed)) {
    g_free.fetch_add(1, std::memory_order_relaxed);
  }
  __libc_free(p);
}
}
#endif

namespace rstep {
namespace {

// Keeps the optimiser from removing an allocation whose result is otherwise unused.
template <class T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

struct Counts {
  long news = 0, deletes = 0, mallocs = 0, frees = 0;
  [[nodiscard]] long total() const { return news + deletes + mallocs + frees; }
};

void startCounting() {
  g_new = 0;
  g_delete = 0;
  g_malloc = 0;
  g_free = 0;
  g_counting = true;
}
Counts stopCounting() {
  g_counting = false;
  return {g_new.load(), g_delete.load(), g_malloc.load(), g_free.load()};
}

::testing::AssertionResult noAllocation(const Counts& c) {
  if (c.total() == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << c.news << " operator new, " << c.deletes << " operator delete, " << c.mallocs
         << " malloc, " << c.frees << " free";
}

// ---- The counter itself -------------------------------------------------------------------

TEST(NoAlloc, CounterSeesOperatorNew) {
  startCounting();
  {
    std::vector<double> v(100, 1.0);
    escape(v.data());
  }
  auto* aligned = new (std::align_val_t{64}) double[8];
  escape(aligned);
  ::operator delete[](aligned, std::align_val_t{64});
  auto* nothrow = new (std::nothrow) int(3);
  escape(nothrow);
  delete nothrow;
  const Counts c = stopCounting();
  EXPECT_GE(c.news, 3);
  EXPECT_GE(c.deletes, 3);
  EXPECT_FALSE(noAllocation(c));
  // Off: nothing is counted.
  std::vector<double> after(10);
  escape(after.data());
  EXPECT_EQ(g_new.load(), c.news);
}

TEST(NoAlloc, CounterSeesMallocOfEigen) {
#ifdef RSTEP_TEST_COUNT_MALLOC
  startCounting();
  {
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(10, 10);  // Eigen: std::malloc, not new
    escape(m.data());
  }
  void* raw = std::malloc(16);
  escape(raw);
  std::free(raw);
  const Counts c = stopCounting();
  EXPECT_GE(c.mallocs, 2);
  EXPECT_GE(c.frees, 2);
#else
  GTEST_SKIP() << "malloc is not interposed under a sanitizer or without glibc: only operator "
                  "new is counted in this build";
#endif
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
  AxisController c;
  c.initialize(g);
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
  PreviewBuffer b;
  b.initialize(101, 0);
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
