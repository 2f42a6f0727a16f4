// Benchmarks of rstep's per-frame control path and of its initialisation.
// docs/performance.md has the figures, the commands and how to reduce timing noise.
//
//   BM_ComputeGains/N            computePreviewGains: two DAREs, Gd_1..N, Ge(2..N+1). Target
//                                < 1 ms for N = 100 (the Nao2012 set).
//   BM_Floor/N                   the floor of a frame: the two bare N-term dot products
//                                Gd . p_ref (x and y), the same Eigen dot the controller runs,
//                                on a sliding window of contiguous doubles.
//   BM_AxisStep/N                AxisController::step of one axis (eqs. 5 and 8) with the push
//                                of the next reference sample.
//   BM_Decide/N/kmax             StepModifier::decide (Algorithm 1) alone.
//   BM_Frame/N/kmax              one frame of PreviewController: pushReference of the next
//                                sample + step(measurement, timeline); automatic timing, one
//                                frame per iteration, the caller's work per frame included.
//   BM_FrameBatches/N/kmax       the same frames timed in batches of 100 (1 s of walking at
//                                100 Hz; manual timing, Time column = one batch), with a batch
//                                of the floor interleaved after each: counters frame_med_ns,
//                                frame_p99_ns (median and p99 over batches of the mean frame
//                                time in a batch), floor_med_ns and ratio = frame_med / floor_med.
//                                Target: frame_med_ns < 500.
//   BM_FrameSingle/N/kmax        every frame timed on its own (controller work only): median,
//                                p99, p99.9 and max of single frames, raw (they include one
//                                clock read, timer_ns) and split into frames with and without a
//                                decided modification.
//
// The walking scenario (all frame benchmarks): 0.25 s steps of 5 cm with alternating feet at
// +-5 cm, the reference ZMP at the foot centre with a linear shift over two double-support
// frames; a timeline of the next 3 PlannedSteps, replanned whenever a step lands; a measurement
// = observed state + sensor error from a table made once from a fixed seed (CoM: white 1 mm
// plus a drift of 2 mm correlated over ~20 frames plus pushes of 4..8 mm in 2 % of the frames;
// ZMP: white 3 mm; standard deviations), so that the observer error is never zero and
// Algorithm 1 decides, defers and hits mmax. The decided shifts are folded into the plan as a
// walking engine does (samples pushed later contain them). The counters say what ran: decided
// (fraction of frames with a modification), mods_per_frame, deferred (fraction of the
// modifications given to a later step than the next one), bad_status (frames with a status
// flag: must be 0) and allocs_per_frame (heap allocations in the timed region; glibc builds
// without sanitizers).
//
// `rstep_bench --rstep_frames=K [--rstep_kmax=k]` runs K frames of the scenario for N = 100
// without Google Benchmark, `--rstep_frames=K --rstep_floor=1` K floors (for instruction counts
// with valgrind --tool=callgrind; docs/performance.md has the commands).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "rstep/core/control/axis_controller.hpp"
#include "rstep/core/control/preview_controller.hpp"
#include "rstep/core/control/preview_gains.hpp"
#include "rstep/core/control/step_modifier.hpp"

// ---------------------------------------------------------------------------------------------
// Heap allocation counter: every malloc-family call of the process (operator new and Eigen's
// aligned_malloc end there) increments a counter; the frame benchmarks read it around their
// timed region. glibc lets a program define malloc and friends; these forward to glibc's own
// allocator. Off under sanitizers, which own malloc themselves.
// ---------------------------------------------------------------------------------------------
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define RSTEP_BENCH_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RSTEP_BENCH_SANITIZED 1
#endif

namespace {
std::atomic<std::uint64_t> g_allocations{0};
// A plain load and store, not a locked read-modify-write: the benchmarks are single-threaded
// and this must not slow down allocation-heavy code outside the timed regions.
inline void countAllocation() noexcept {
  g_allocations.store(g_allocations.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}
std::uint64_t allocations() noexcept { return g_allocations.load(std::memory_order_relaxed); }
bool g_counting_works = false;  // set by main() after a self-check
}  // namespace

#if defined(__GLIBC__) && !defined(RSTEP_BENCH_SANITIZED)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) noexcept {
  countAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  countAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  countAllocation();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  countAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  countAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  countAllocation();
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}  // extern "C"
#endif

namespace {

using rstep::AxisController;
using rstep::AxisFrame;
using rstep::AxisMeasurement;
using rstep::ControllerFrame;
using rstep::PlannedStep;
using rstep::PreviewController;
using rstep::PreviewGains;
using rstep::PreviewParameters;
using rstep::StepModifier;
using rstep::StepModifierParameters;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// Scenario
// ---------------------------------------------------------------------------------------------

constexpr int kStepFrames = 25;            // 0.25 s per step at dt = 0.01 (0.5 s per cycle)
constexpr int kDoubleSupportFrames = 2;    // ZMP moves to the new foot over these frames
constexpr double kStepLength = 0.05;       // m per step (0.2 m/s forward)
constexpr double kFootY = 0.05;            // m, lateral foot offset from the path
constexpr int kTimelineSteps = 3;          // PlannedSteps handed to Algorithm 1
constexpr int kNoiseFrames = 1024;         // length of the sensor noise table (power of 2)
constexpr double kComNoise = 0.001;        // m, standard deviation of the white part
constexpr double kComDrift = 0.002;        // m, standard deviation of the correlated part
constexpr double kComDriftPole = 0.95;     // per frame: correlation time of about 20 frames
constexpr double kZmpNoise = 0.003;        // m, standard deviation
constexpr double kPushProbability = 0.02;  // share of frames with a CoM push
constexpr double kPushMin = 0.004;         // m
constexpr double kPushMax = 0.008;         // m
constexpr std::uint64_t kSeed = 20160913;
constexpr int kWarmUpFrames = 2000;  // before any timing: transients settle, caches warm
constexpr int kBatch = 100;          // frames per timed batch (1 s at 100 Hz)

// Foot centre of step j in the world frame [m]; step j begins at frame j * kStepFrames.
std::array<double, 2> footOf(std::int64_t j) {
  return {static_cast<double>(j) * kStepLength, (j % 2 == 0) ? kFootY : -kFootY};
}

// Planned reference ZMP of frame f >= 0 [m], before any step modification.
std::array<double, 2> referenceZmp(std::int64_t f) {
  const std::int64_t j = f / kStepFrames;
  const std::int64_t phase = f - j * kStepFrames;
  const auto foot = footOf(j);
  if (phase >= kDoubleSupportFrames) return foot;
  const auto previous = footOf(j - 1);
  const double w = static_cast<double>(phase + 1) / (kDoubleSupportFrames + 1);
  return {previous[0] + w * (foot[0] - previous[0]), previous[1] + w * (foot[1] - previous[1])};
}

// Sensor errors per frame and axis, from a fixed seed. std::normal_distribution is not
// specified bit for bit, so Box-Muller on std::mt19937_64 (which is) keeps the table the same
// on every standard library.
struct NoiseTable {
  std::array<std::array<double, kNoiseFrames>, 2> com{};  // [axis][frame]
  std::array<std::array<double, kNoiseFrames>, 2> zmp{};

  static NoiseTable make() {
    std::mt19937_64 rng(kSeed);
    const auto uniform = [&rng] {  // in (0, 1)
      return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    };
    const auto normal = [&uniform] {
      const double radius = std::sqrt(-2.0 * std::log(uniform()));
      return radius * std::cos(2.0 * 3.14159265358979323846 * uniform());
    };
    NoiseTable t;
    const double drift_gain = kComDrift * std::sqrt(1.0 - kComDriftPole * kComDriftPole);
    for (int axis = 0; axis < 2; ++axis) {
      double drift = 0;  // a tracking error that persists over frames, as a real one does
      for (int f = 0; f < kNoiseFrames; ++f) {
        drift = kComDriftPole * drift + drift_gain * normal();
        double com = drift + kComNoise * normal();
        if (uniform() < kPushProbability) {
          const double push = kPushMin + (kPushMax - kPushMin) * uniform();
          com += uniform() < 0.5 ? -push : push;
        }
        t.com[static_cast<std::size_t>(axis)][static_cast<std::size_t>(f)] = com;
        t.zmp[static_cast<std::size_t>(axis)][static_cast<std::size_t>(f)] = kZmpNoise * normal();
      }
    }
    return t;
  }
};

std::size_t noiseIndex(std::int64_t frame) {
  return static_cast<std::size_t>(frame & (kNoiseFrames - 1));
}

PreviewParameters previewParameters(int n) {
  PreviewParameters p;  // Nao2012 defaults
  p.preview = n;
  return p;
}

StepModifierParameters modifierParameters(int kmax) {
  StepModifierParameters p;  // defaults: mmax (0.05, 0.02) m, t0 in 4..N-1
  p.kmax = kmax;
  return p;
}

// The next kTimelineSteps steps after frame `now`, replanned as they land.
class Timeline {
 public:
  Timeline() {
    for (int k = 0; k < kTimelineSteps; ++k) steps_[static_cast<std::size_t>(k)] = plan(k + 1);
  }
  // Drops the steps that have begun by frame `now` and plans new ones at the end.
  void advanceTo(std::int64_t now) noexcept {
    while (steps_[0].begin_frame <= now) {
      std::move(steps_.begin() + 1, steps_.end(), steps_.begin());
      steps_.back() = plan(steps_.back().id + 1);
    }
  }
  [[nodiscard]] std::span<const PlannedStep> steps() const noexcept { return steps_; }

 private:
  static PlannedStep plan(std::int64_t j) noexcept {
    PlannedStep s;
    s.id = j;
    s.begin_frame = j * kStepFrames;
    return s;
  }
  std::array<PlannedStep, kTimelineSteps> steps_{};
};

// A walking robot's controller and what its walking engine does around it, frame by frame.
class WalkingScenario {
 public:
  static std::unique_ptr<WalkingScenario> make(int n, int kmax, std::string& error) {
    auto controller = PreviewController::create(previewParameters(n), modifierParameters(kmax));
    if (!controller) {
      error = controller.error().message();
      return nullptr;
    }
    return std::unique_ptr<WalkingScenario>(new WalkingScenario(std::move(controller).value()));
  }

  [[nodiscard]] std::int64_t now() const noexcept { return controller_.axis(0).frame(); }
  [[nodiscard]] PreviewController& controller() noexcept { return controller_; }
  [[nodiscard]] const NoiseTable& noise() const noexcept { return noise_; }

  /// The planned sample the next pushReference needs, without the plan's accumulated shifts.
  [[nodiscard]] std::array<double, 2> nextPlannedSample() const noexcept {
    return referenceZmp(controller_.axis(0).reference().endFrame());
  }

  /// The caller's work before a frame: sensor reading and timeline.
  void prepare(std::array<AxisMeasurement, 2>& measurement) noexcept {
    const std::int64_t k = now();
    const std::size_t i = noiseIndex(k);
    for (std::size_t axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d& xh = controller_.axis(static_cast<int>(axis)).observedState();
      measurement[axis] = AxisMeasurement{xh(0) + noise_.com[axis][i], xh(2) + noise_.zmp[axis][i]};
    }
    timeline_.advanceTo(k);
  }

  /// The controller's work of one frame (what the frame benchmarks are about): the reference
  /// sample of frame k + N (planned sample + shifts decided so far), then frame k.
  unsigned frame(const std::array<AxisMeasurement, 2>& measurement,
                 const std::array<double, 2>& planned) noexcept {
    controller_.pushReference(planned[0] + shift_[0], planned[1] + shift_[1]);
    return controller_.step(&measurement, timeline_.steps(), out_);
  }

  /// The caller's work after a frame: move the plan by the decided amounts (every sample still
  /// to be pushed lies after the modified step's begin frame), and statistics.
  void account() noexcept {
    const rstep::Decision& d = out_.decision;
    for (int i = 0; i < d.count; ++i) {
      const rstep::Modification& m = d.items[static_cast<std::size_t>(i)];
      shift_[static_cast<std::size_t>(m.axis)] += m.amount;
    }
    frames_ += 1;
    decided_frames_ += d.count > 0 ? 1 : 0;
    modifications_ += d.count;
    for (int i = 0; i < d.count; ++i)
      deferred_ += d.items[static_cast<std::size_t>(i)].step_index > 0;
    if (out_.status != rstep::kFrameOk) bad_frames_ += 1;
  }

  [[nodiscard]] const ControllerFrame& out() const noexcept { return out_; }

  void run(int frames) noexcept {
    std::array<AxisMeasurement, 2> m{};
    for (int f = 0; f < frames; ++f) {
      prepare(m);
      benchmark::DoNotOptimize(frame(m, nextPlannedSample()));
      account();
    }
  }

  void resetStatistics() noexcept {
    frames_ = decided_frames_ = modifications_ = deferred_ = bad_frames_ = 0;
  }

  /// Counters every frame benchmark reports: what the frames did.
  void report(benchmark::State& state, std::uint64_t allocations_in_timed_region) const {
    const double frames = std::max<double>(1.0, static_cast<double>(frames_));
    state.counters["decided"] = static_cast<double>(decided_frames_) / frames;
    state.counters["mods_per_frame"] = static_cast<double>(modifications_) / frames;
    state.counters["deferred"] =
        static_cast<double>(deferred_) / std::max<double>(1.0, static_cast<double>(modifications_));
    state.counters["bad_status"] = static_cast<double>(bad_frames_) / frames;
    if (g_counting_works) {
      state.counters["allocs_per_frame"] =
          static_cast<double>(allocations_in_timed_region) / frames;
    }
  }

 private:
  explicit WalkingScenario(PreviewController controller)
      : controller_(std::move(controller)), noise_(NoiseTable::make()) {
    controller_.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0);
    // Initial fill: p_ref[1..N] for frame 0; then one push per frame keeps N + 1 ahead.
    for (int i = 0; i < controller_.gains().preview(); ++i) {
      const auto r = nextPlannedSample();
      controller_.pushReference(r[0], r[1]);
    }
  }

  PreviewController controller_;
  NoiseTable noise_;
  Timeline timeline_;
  ControllerFrame out_{};
  std::array<double, 2> shift_{0.0, 0.0};  // sum of decided modifications per axis [m]
  std::int64_t frames_ = 0;
  std::int64_t decided_frames_ = 0;
  std::int64_t modifications_ = 0;
  std::int64_t deferred_ = 0;  // modifications given to a later step than the next one
  std::int64_t bad_frames_ = 0;
};

std::unique_ptr<WalkingScenario> scenarioOrSkip(benchmark::State& state, int n, int kmax) {
  std::string error;
  auto s = WalkingScenario::make(n, kmax, error);
  if (!s) state.SkipWithError(error.c_str());
  return s;
}

// The floor: the two preview dot products of a frame, nothing else. Same types as
// AxisController::step (Eigen::VectorXd gd against a Map of contiguous doubles), and the
// window slides through a mirrored array of 2 (N + 1) samples as PreviewBuffer's does.
class FloorDots {
 public:
  explicit FloorDots(const PreviewGains& gains)
      : gd_(gains.gd), n_(gains.preview()), capacity_(gains.preview() + 1) {
    for (auto* axis : {&x_, &y_}) axis->resize(static_cast<std::size_t>(2 * capacity_));
    for (int i = 0; i < capacity_; ++i) {
      const auto r = referenceZmp(i);
      for (int mirror : {i, i + capacity_}) {
        x_[static_cast<std::size_t>(mirror)] = r[0];
        y_[static_cast<std::size_t>(mirror)] = r[1];
      }
    }
  }

  void run() noexcept {
    const double* px = x_.data() + head_;
    const double* py = y_.data() + head_;
    benchmark::DoNotOptimize(px);
    benchmark::DoNotOptimize(py);
    const double ux = gd_.dot(Eigen::Map<const Eigen::VectorXd>(px, n_));
    const double uy = gd_.dot(Eigen::Map<const Eigen::VectorXd>(py, n_));
    benchmark::DoNotOptimize(ux);
    benchmark::DoNotOptimize(uy);
    head_ = head_ + 1 == capacity_ ? 0 : head_ + 1;
  }

 private:
  Eigen::VectorXd gd_;
  int n_;
  int capacity_;
  std::vector<double> x_, y_;
  int head_ = 0;
};

// Percentile q in [0, 1] of sorted values (nearest rank).
double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

// Durations in whole nanoseconds, 0 .. kBins - 1, plus the largest seen; fixed storage.
class Histogram {
 public:
  static constexpr int kBins = 100000;  // 100 us
  Histogram() : bins_(kBins, 0) {}
  void add(std::int64_t ns) noexcept {
    const std::int64_t clamped = std::clamp<std::int64_t>(ns, 0, kBins - 1);
    bins_[static_cast<std::size_t>(clamped)] += 1;
    count_ += 1;
    max_ = std::max(max_, ns);
  }
  [[nodiscard]] double percentile(double q) const {
    if (count_ == 0) return 0.0;
    const auto target = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    std::uint64_t cumulative = 0;
    for (int i = 0; i < kBins; ++i) {
      cumulative += bins_[static_cast<std::size_t>(i)];
      if (cumulative >= std::max<std::uint64_t>(target, 1)) return i;
    }
    return kBins - 1;
  }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] double max() const noexcept { return static_cast<double>(max_); }

 private:
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
};

std::int64_t nanoseconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(to - from).count();
}

// Median cost of one clock read as the single-frame timing sees it (back-to-back reads).
double timerOverheadNs() {
  std::vector<double> d(20000);
  for (auto& x : d) {
    const auto t0 = Clock::now();
    const auto t1 = Clock::now();
    x = static_cast<double>(nanoseconds(t0, t1));
  }
  std::sort(d.begin(), d.end());
  return percentile(d, 0.5);
}

// ---------------------------------------------------------------------------------------------
// Benchmarks
// ---------------------------------------------------------------------------------------------

void BM_ComputeGains(benchmark::State& state) {
  const PreviewParameters p = previewParameters(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto gains = rstep::computePreviewGains(p);
    if (!gains) {
      state.SkipWithError(gains.error().message().c_str());
      break;
    }
    benchmark::DoNotOptimize(gains->ge_table.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ComputeGains)
    ->ArgName("N")
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond);

void BM_Floor(benchmark::State& state) {
  auto gains = rstep::computePreviewGains(previewParameters(static_cast<int>(state.range(0))));
  if (!gains) {
    state.SkipWithError(gains.error().message().c_str());
    return;
  }
  FloorDots floor(*gains);
  for (auto _ : state) floor.run();
}
BENCHMARK(BM_Floor)->ArgName("N")->Arg(50)->Arg(100)->Arg(200);

void BM_AxisStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto gains = rstep::computePreviewGains(previewParameters(n));
  if (!gains) {
    state.SkipWithError(gains.error().message().c_str());
    return;
  }
  const NoiseTable noise = NoiseTable::make();
  // The lateral reference repeats every two steps: a table of one period, no division by
  // frames in the loop beyond one modulo.
  std::array<double, 2 * kStepFrames> lateral{};
  for (int f = 0; f < 2 * kStepFrames; ++f)
    lateral[static_cast<std::size_t>(f)] = referenceZmp(f)[1];
  const auto sample = [&lateral](std::int64_t f) {
    return lateral[static_cast<std::size_t>(f % (2 * kStepFrames))];
  };

  AxisController axis = AxisController::create(*gains).value();
  axis.reset(Eigen::Vector3d::Zero(), 0);
  for (int i = 0; i < n; ++i) axis.reference().push(sample(axis.reference().endFrame()));
  AxisFrame out;
  const auto frame = [&] {
    const std::size_t i = noiseIndex(axis.frame());
    const Eigen::Vector3d& xh = axis.observedState();
    const AxisMeasurement m{xh(0) + noise.com[1][i], xh(2) + noise.zmp[1][i]};
    axis.reference().push(sample(axis.reference().endFrame()));
    return axis.step(&m, out);
  };
  for (int f = 0; f < kWarmUpFrames; ++f) frame();
  unsigned status = 0;
  for (auto _ : state) {
    status |= frame();
    benchmark::DoNotOptimize(out.u);
  }
  if (status != rstep::kFrameOk) state.SkipWithError("AxisController::step reported a status");
}
BENCHMARK(BM_AxisStep)->ArgName("N")->Arg(50)->Arg(100)->Arg(200);

void BM_Decide(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int kmax = static_cast<int>(state.range(1));
  auto gains = rstep::computePreviewGains(previewParameters(n));
  if (!gains) {
    state.SkipWithError(gains.error().message().c_str());
    return;
  }
  auto modifier = StepModifier::create(modifierParameters(kmax), *gains);
  if (!modifier) {
    state.SkipWithError(modifier.error().message().c_str());
    return;
  }
  // Observer errors e = L (y - Cm xh) of the scenario's sensor noise, per frame and axis.
  const NoiseTable noise = NoiseTable::make();
  std::vector<std::array<Eigen::Vector3d, 2>> errors(kNoiseFrames);
  for (std::size_t f = 0; f < errors.size(); ++f) {
    for (std::size_t axis = 0; axis < 2; ++axis) {
      errors[f][axis] = gains->l * Eigen::Vector2d(noise.com[axis][f], noise.zmp[axis][f]);
    }
  }
  Timeline timeline;
  std::int64_t now = 0;
  std::int64_t decided = 0;
  std::int64_t frames = 0;
  unsigned status = 0;
  for (auto _ : state) {
    timeline.advanceTo(now);
    const rstep::Decision d = modifier->decide(now, errors[noiseIndex(now)], timeline.steps());
    benchmark::DoNotOptimize(d);
    decided += d.count > 0 ? 1 : 0;
    status |= d.status;
    ++now;
    ++frames;
  }
  state.counters["decided"] =
      static_cast<double>(decided) / std::max<double>(1.0, static_cast<double>(frames));
  if (status != 0) state.SkipWithError("StepModifier::decide reported a status");
}
BENCHMARK(BM_Decide)->ArgNames({"N", "kmax"})->ArgsProduct({{50, 100, 200}, {1, 3}});

void BM_Frame(benchmark::State& state) {
  auto s =
      scenarioOrSkip(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (!s) return;
  s->run(kWarmUpFrames);
  s->resetStatistics();
  std::array<AxisMeasurement, 2> m{};
  const std::uint64_t allocations_before = allocations();
  for (auto _ : state) {
    s->prepare(m);
    benchmark::DoNotOptimize(s->frame(m, s->nextPlannedSample()));
    s->account();
  }
  s->report(state, allocations() - allocations_before);
}
BENCHMARK(BM_Frame)
    ->ArgNames({"N", "kmax"})
    ->Args({50, 1})
    ->Args({100, 1})
    ->Args({100, 3})
    ->Args({200, 1});

void BM_FrameBatches(benchmark::State& state) {
  auto s =
      scenarioOrSkip(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (!s) return;
  FloorDots floor(s->controller().gains());
  s->run(kWarmUpFrames);
  s->resetStatistics();

  std::vector<double> frame_ns;
  std::vector<double> floor_ns;
  frame_ns.reserve(static_cast<std::size_t>(state.max_iterations));
  floor_ns.reserve(static_cast<std::size_t>(state.max_iterations));
  std::array<std::array<double, 2>, kBatch> planned{};
  std::array<AxisMeasurement, 2> m{};
  std::uint64_t allocations_in_frames = 0;

  for (auto _ : state) {
    // Outside the timed region: the planned reference samples of the batch.
    const std::int64_t end = s->controller().axis(0).reference().endFrame();
    for (int i = 0; i < kBatch; ++i) planned[static_cast<std::size_t>(i)] = referenceZmp(end + i);

    const std::uint64_t allocations_before = allocations();
    const auto t0 = Clock::now();
    for (int i = 0; i < kBatch; ++i) {
      s->prepare(m);
      benchmark::DoNotOptimize(s->frame(m, planned[static_cast<std::size_t>(i)]));
      s->account();
    }
    const auto t1 = Clock::now();
    allocations_in_frames += allocations() - allocations_before;

    // The floor right after, so that both see the same state of the (shared) machine.
    const auto t2 = Clock::now();
    for (int i = 0; i < kBatch; ++i) floor.run();
    const auto t3 = Clock::now();

    const auto batch = nanoseconds(t0, t1);
    state.SetIterationTime(static_cast<double>(batch) * 1e-9);
    frame_ns.push_back(static_cast<double>(batch) / kBatch);
    floor_ns.push_back(static_cast<double>(nanoseconds(t2, t3)) / kBatch);
  }
  std::sort(frame_ns.begin(), frame_ns.end());
  std::sort(floor_ns.begin(), floor_ns.end());
  const double frame_med = percentile(frame_ns, 0.5);
  const double floor_med = percentile(floor_ns, 0.5);
  state.counters["frame_med_ns"] = frame_med;
  state.counters["frame_p99_ns"] = percentile(frame_ns, 0.99);
  state.counters["floor_med_ns"] = floor_med;
  state.counters["floor_p99_ns"] = percentile(floor_ns, 0.99);
  state.counters["ratio"] = floor_med > 0 ? frame_med / floor_med : 0.0;
  s->report(state, allocations_in_frames);
}
BENCHMARK(BM_FrameBatches)
    ->ArgNames({"N", "kmax"})
    ->Args({100, 1})
    ->Args({100, 3})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

void BM_FrameSingle(benchmark::State& state) {
  auto s =
      scenarioOrSkip(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (!s) return;
  s->run(kWarmUpFrames);
  s->resetStatistics();
  const double timer = timerOverheadNs();

  Histogram all;
  Histogram with_decision;
  Histogram without_decision;
  std::array<AxisMeasurement, 2> m{};
  std::uint64_t allocations_in_frames = 0;
  for (auto _ : state) {
    std::int64_t batch = 0;
    for (int i = 0; i < kBatch; ++i) {
      s->prepare(m);
      const auto planned = s->nextPlannedSample();
      const std::uint64_t allocations_before = allocations();
      const auto t0 = Clock::now();
      benchmark::DoNotOptimize(s->frame(m, planned));
      const auto t1 = Clock::now();
      allocations_in_frames += allocations() - allocations_before;
      const std::int64_t ns = nanoseconds(t0, t1);
      batch += ns;
      all.add(ns);
      (s->out().decision.count > 0 ? with_decision : without_decision).add(ns);
      s->account();
    }
    state.SetIterationTime(static_cast<double>(batch) * 1e-9);
  }
  state.counters["single_med_ns"] = all.percentile(0.5);
  state.counters["single_p99_ns"] = all.percentile(0.99);
  state.counters["single_p999_ns"] = all.percentile(0.999);
  state.counters["single_max_ns"] = all.max();
  state.counters["med_decided_ns"] = with_decision.percentile(0.5);
  state.counters["med_undecided_ns"] = without_decision.percentile(0.5);
  state.counters["timer_ns"] = timer;
  s->report(state, allocations_in_frames);
}
BENCHMARK(BM_FrameSingle)
    ->ArgNames({"N", "kmax"})
    ->Args({100, 1})
    ->Args({100, 3})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// The frames for an instruction count (valgrind --tool=callgrind, see docs/performance.md).
int runFramesStandalone(long frames, int kmax) {
  std::string error;
  auto s = WalkingScenario::make(100, kmax, error);
  if (!s) {
    std::fprintf(stderr, "rstep_bench: %s\n", error.c_str());
    return 1;
  }
  s->run(kWarmUpFrames);
  s->resetStatistics();
  const std::uint64_t allocations_before = allocations();
  double checksum = 0;
  for (long f = 0; f < frames; ++f) {
    s->run(1);
    checksum += s->out().axes[0].u + s->out().axes[1].u;
  }
  const std::uint64_t allocated = allocations() - allocations_before;
  // PreviewController::step ran kWarmUpFrames + frames times: divide instruction counts by that.
  std::printf(
      "frames %ld + %d warm-up = %ld controller frames (N = 100, kmax = %d), checksum %.17g, "
      "heap allocations after warm-up %s\n",
      frames, kWarmUpFrames, frames + kWarmUpFrames, kmax, checksum,
      g_counting_works ? std::to_string(allocated).c_str() : "not counted");
  return 0;
}

// The floor alone, K times, for the same instruction count: a function of its own so that
// callgrind's --toggle-collect can select it.
[[gnu::noinline]] void runFloorForCallgrind(FloorDots& floor, long frames) {
  for (long f = 0; f < frames; ++f) floor.run();
}

int runFloorStandalone(long frames) {
  auto gains = rstep::computePreviewGains(previewParameters(100));
  if (!gains) {
    std::fprintf(stderr, "rstep_bench: %s\n", gains.error().message().c_str());
    return 1;
  }
  FloorDots floor(*gains);
  runFloorForCallgrind(floor, frames);
  std::printf("floor frames %ld (N = 100)\n", frames);
  return 0;
}

// Does the allocation counter see operator new and Eigen's heap?
bool allocationCountingWorks() {
  const std::uint64_t before = allocations();
  {
    auto p = std::make_unique<double>(1.0);
    benchmark::DoNotOptimize(p.get());
    Eigen::VectorXd v = Eigen::VectorXd::Ones(64);
    benchmark::DoNotOptimize(v.data());
  }
  return allocations() >= before + 2;
}

bool parseFlag(const char* argument, const char* name, long& value) {
  const std::size_t length = std::strlen(name);
  if (std::strncmp(argument, name, length) != 0 || argument[length] != '=') return false;
  value = std::strtol(argument + length + 1, nullptr, 10);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  g_counting_works = allocationCountingWorks();
  long frames = 0;
  long kmax = 1;
  long floor_only = 0;
  bool standalone = false;
  for (int i = 1; i < argc; ++i) {
    standalone |= parseFlag(argv[i], "--rstep_frames", frames);
    parseFlag(argv[i], "--rstep_kmax", kmax);
    parseFlag(argv[i], "--rstep_floor", floor_only);
  }
  if (standalone && floor_only != 0) return runFloorStandalone(frames);
  if (standalone) return runFramesStandalone(frames, static_cast<int>(kmax));

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("rstep_allocation_counting", g_counting_works ? "on" : "off");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
