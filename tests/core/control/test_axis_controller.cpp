// AxisController: eq. (5) and the observer eq. (8) on one axis. Properties: zero steady-state
// error, observer convergence on a separate "true" plant, Theorem 1 at T+2, open loop on a
// missing measurement, no change while the preview is incomplete; and the documented frame
// order against a straight transcription of the published example's script (section VI-A).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "rstep/core/control/axis_controller.hpp"
#include "test_support.hpp"

namespace rstep {
namespace {

using Reference = std::function<double(std::int64_t)>;

// Drives one AxisController: fills the preview, then per frame k runs step() and pushes
// p_ref[k+N+1] (plus `offset` for frames >= offset_from, the caller's plan shift).
class Harness {
 public:
  Harness(const PreviewGains& gains, Reference reference,
          const Eigen::Vector3d& state = Eigen::Vector3d::Zero())
      : controller_(AxisController::create(gains).value()), reference_(std::move(reference)) {
    controller_.reset(state, 0);
    for (int j = 1; j <= gains.preview(); ++j) EXPECT_TRUE(push());
  }

  // Runs the current frame and refills the preview.
  unsigned step(const AxisMeasurement* measurement, AxisFrame& out) {
    const unsigned status = controller_.step(measurement, out);
    EXPECT_TRUE(push());
    return status;
  }

  // Shifts the reference by `m` from `from_frame` on: the buffered samples now, later ones as
  // they are pushed (what the plan does when it moves the footsteps).
  void modify(std::int64_t from_frame, double m) {
    controller_.reference().add(from_frame, m);
    offset_from_ = from_frame;
    offset_ += m;
  }

  double reference(std::int64_t frame) const {
    return reference_(frame) + (frame >= offset_from_ ? offset_ : 0.0);
  }
  AxisController& controller() { return controller_; }

 private:
  bool push() {
    const std::int64_t frame = controller_.reference().endFrame();
    return controller_.reference().push(reference(frame));
  }

  AxisController controller_;
  Reference reference_;
  std::int64_t offset_from_ = std::numeric_limits<std::int64_t>::max();
  double offset_ = 0;
};

double constant(std::int64_t /*frame*/) { return 0.05; }

AxisMeasurement measure(const Eigen::Vector3d& x) { return {x(0), x(2)}; }

TEST(AxisController, ZeroSteadyStateErrorOnConstantReference) {
  const PreviewGains& g = test::nao2012Gains();
  Harness h(g, constant);
  AxisFrame out;
  for (int k = 0; k < 500; ++k) {
    const AxisMeasurement y = measure(h.controller().observedState());
    ASSERT_EQ(h.step(&y, out), kFrameOk);
  }
  const Eigen::Vector3d& xh = h.controller().observedState();
  EXPECT_NEAR(xh(2), 0.05, 1e-9) << "ZMP";
  EXPECT_NEAR(xh(0), 0.05, 1e-9) << "CoM";
  EXPECT_NEAR(xh(1), 0.0, 1e-9) << "CoM velocity";
  EXPECT_NEAR(out.u, 0.0, 1e-9);
  EXPECT_NEAR(out.targetCom(), 0.05, 1e-9);
}

// The integral action and the observer remove a model error too: a plant whose CoM height is
// 10% off still ends with the observed and the true ZMP on the reference.
TEST(AxisController, ZeroSteadyStateErrorWithMismatchedPlant) {
  const PreviewGains& g = test::nao2012Gains();
  const test::Lipm plant = test::lipm(9.8, 0.26 * 1.1, 0.01);
  Harness h(g, constant);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  AxisFrame out;
  for (int k = 0; k < 1500; ++k) {
    const AxisMeasurement y = measure(x);
    ASSERT_EQ(h.step(&y, out), kFrameOk);
    x = plant.a0 * x + plant.b * out.u;
  }
  EXPECT_NEAR(h.controller().observedState()(2), 0.05, 1e-9);
  EXPECT_NEAR(x(2), 0.05, 1e-9);
  EXPECT_NEAR(x(0), 0.05, 1e-9);
}

// A separate "true" LIPM driven by the controller's u; the observer starts 1 cm off in CoM and
// sees only y = Cm x_true. The error must obey eps[k+1] = (A0 - L Cm) eps[k], so it decays at the
// rate observer_spectral_radius. Returns |eps[k]| for k = 0..frames-1.
std::vector<double> observerErrors(const PreviewGains& g, int frames) {
  const test::Lipm m = test::lipm(g.parameters.g, g.parameters.zc, g.parameters.dt);
  const Eigen::Matrix3d ao = m.a0 - g.l * m.cm;
  EXPECT_NEAR(Eigen::EigenSolver<Eigen::Matrix3d>(ao).eigenvalues().cwiseAbs().maxCoeff(),
              g.observer_spectral_radius, 1e-12);
  Harness h(g, test::walkingZmpY, Eigen::Vector3d(0.01, 0.0, 0.0));
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // the true plant
  Eigen::Vector3d predicted(-0.01, 0.0, 0.0);   // x - xh at frame 0
  std::vector<double> norms;
  AxisFrame out;
  for (int k = 0; k < frames; ++k) {
    const AxisMeasurement y = measure(x);
    EXPECT_EQ(h.step(&y, out), kFrameOk);
    const Eigen::Vector3d eps = x - out.observed;  // both at frame k
    EXPECT_LT((eps - predicted).norm(), 1e-13) << "frame " << k;
    norms.push_back(eps.norm());
    predicted = ao * predicted;
    x = m.a0 * x + m.b * out.u;
  }
  return norms;
}

// With the Nao2012 weights (Ql = I, RO = I) the slowest observer mode is 0.9888 per frame (the
// unmeasured CoM velocity; time constant 0.9 s): after 3 s the error of a 1 cm CoM offset is
// still 4e-4 (mostly velocity, m/s), below 1e-6 only after about 8 s.
TEST(AxisController, ObserverConvergesFromWrongInitialStateNao2012) {
  const PreviewGains& g = test::nao2012Gains();
  const double rho = g.observer_spectral_radius;
  EXPECT_NEAR(rho, 0.988773, 1e-6);
  const std::vector<double> n = observerErrors(g, 1000);
  // Rate over frames 50..150, after the fast modes (0.38) have died out.
  EXPECT_NEAR(std::pow(n[150] / n[50], 1.0 / 100.0), rho, 1e-4);
  for (std::size_t k = 1; k < n.size(); ++k) {
    ASSERT_LE(n[k], 1.5 * std::pow(rho, static_cast<double>(k)) * n[0]) << "frame " << k;
  }
  EXPECT_LT(n[999], 1e-6) << "after 10 s";
}

// A faster observer (Ql weights the velocity: diag(1, 100, 1)) converges within 3 s.
TEST(AxisController, ObserverConvergesFromWrongInitialStateFastObserver) {
  PreviewParameters p = test::nao2012();
  p.ql = Eigen::Vector3d(1, 100, 1).asDiagonal();
  auto g = computePreviewGains(p);
  ASSERT_TRUE(g) << g.error().message();
  const double rho = g->observer_spectral_radius;
  EXPECT_LT(rho, 0.91);
  const std::vector<double> n = observerErrors(*g, 300);
  EXPECT_LT(n[299], 1e-6) << "after 3 s";
  EXPECT_NEAR(std::pow(n[60] / n[20], 1.0 / 40.0), rho, 1e-3);
}

// Theorem 1 (eq. 26). An impulse-like measurement error at frame T: the CoM
// reads 4 mm off, so e = L (0.004, 0). Right after the frame-T step the reference is shifted by
// m = Ge(t0) e from frame T + t0 on (buffered samples now, later ones as they are pushed). Then
// the observed ZMP at T+2 equals the undisturbed run's.
//
// Frame convention: "the ZMP at T+2" is xh[T+2](2), which is AxisFrame::observed of frame T+2
// (recorded at its start, the published script's output row) and, identically, AxisFrame::next of
// frame T+1. xh[T+1] = (undisturbed) + e cannot be changed by any reference shift (u[T] is already
// applied); xh[T+2] is the first state that u[T+1], which sees the shifted preview, reaches.
struct TheoremRun {
  std::vector<AxisFrame> frames;
};

TheoremRun runTheorem1(std::int64_t t_error, int t0, bool disturb, bool modify, int frames) {
  const PreviewGains& g = test::nao2012Gains();
  Harness h(g, test::walkingZmpX);
  TheoremRun run;
  AxisFrame out;
  for (std::int64_t k = 0; k < frames; ++k) {
    AxisMeasurement y = measure(h.controller().observedState());
    if (disturb && k == t_error) y.com += 0.004;
    EXPECT_EQ(h.controller().step(&y, out), kFrameOk);
    run.frames.push_back(out);
    if (modify && k == t_error) {
      const Eigen::Vector3d e = g.l * Eigen::Vector2d(0.004, 0.0);
      EXPECT_LT((out.error - e).norm(), 1e-15);
      h.modify(t_error + t0, g.ge(t0).dot(out.error));  // m = Ge(t0) e, eq. (26)
    }
    // The harness' own push after the step (the modification is already in place).
    const std::int64_t next = h.controller().reference().endFrame();
    EXPECT_TRUE(h.controller().reference().push(h.reference(next)));
  }
  return run;
}

TEST(AxisController, Theorem1ObservedZmpAtTPlus2EqualsUndisturbed) {
  constexpr std::int64_t kT = 150;
  const TheoremRun clean = runTheorem1(kT, 2, false, false, 260);
  const TheoremRun unmodified = runTheorem1(kT, 2, true, false, 260);
  const auto zmp = [](const TheoremRun& r, std::int64_t k) {
    return r.frames[static_cast<std::size_t>(k)].observed(2);
  };
  // Without a modification the impulse throws the ZMP at T+2 by about 0.115 m.
  const double jump = zmp(unmodified, kT + 2) - zmp(clean, kT + 2);
  EXPECT_GT(std::abs(jump), 0.1);
  EXPECT_NEAR(std::abs(jump), 0.115, 0.005);

  for (int t0 : {2, 3, 4, 10, 30, 50, 99, 100, 101}) {
    SCOPED_TRACE("t0 = " + std::to_string(t0));
    const TheoremRun modified = runTheorem1(kT, t0, true, true, 260);
    const auto& f1 = modified.frames[static_cast<std::size_t>(kT + 1)];
    const auto& f2 = modified.frames[static_cast<std::size_t>(kT + 2)];
    EXPECT_NEAR(zmp(modified, kT + 2), zmp(clean, kT + 2), 1e-12);
    EXPECT_EQ(f2.observed(2), f1.next(2)) << "observed of T+2 is next of T+1";
    // T+1 carries the error itself, whatever the reference does.
    const auto& c1 = clean.frames[static_cast<std::size_t>(kT + 1)];
    const Eigen::Vector3d e = test::nao2012Gains().l * Eigen::Vector2d(0.004, 0.0);
    EXPECT_LT((f1.observed - c1.observed - e).norm(), 1e-12);
    // Before T nothing differs.
    EXPECT_EQ(modified.frames[static_cast<std::size_t>(kT)].observed,
              clean.frames[static_cast<std::size_t>(kT)].observed);
  }
}

// The same frame convention, checked from the other side: applying the shift one frame late
// (after frame T+1, from T+1+t0) misses T+2.
TEST(AxisController, Theorem1NeedsTheShiftRightAfterFrameT) {
  constexpr std::int64_t kT = 150;
  constexpr int kT0 = 10;
  const PreviewGains& g = test::nao2012Gains();
  const TheoremRun clean = runTheorem1(kT, kT0, false, false, 200);
  Harness h(g, test::walkingZmpX);
  AxisFrame out;
  std::vector<AxisFrame> frames;
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (std::int64_t k = 0; k <= kT + 2; ++k) {
    AxisMeasurement y = measure(h.controller().observedState());
    if (k == kT) y.com += 0.004;
    h.controller().step(&y, out);
    frames.push_back(out);
    if (k == kT) e = out.error;
    if (k == kT + 1) h.modify(kT + 1 + kT0, g.ge(kT0).dot(e));
    const std::int64_t next = h.controller().reference().endFrame();
    h.controller().reference().push(h.reference(next));
  }
  EXPECT_GT(std::abs(frames[kT + 2].observed(2) - clean.frames[kT + 2].observed(2)), 0.1);
}

// After the modification the ZMP keeps following the modified reference (Theorem 1): from T+3
// on within 2e-4 m of it for t0 = 2, 10, 30, where the unmodified run is off by more than 6 mm
// (and by 0.115 m at T+2). (At T+2 itself the ZMP is the undisturbed one, which for t0 = 2 is
// one frame behind a reference that has already moved by m.)
TEST(AxisController, Theorem1ZmpKeepsFollowingModifiedReference) {
  constexpr std::int64_t kT = 150;
  constexpr int kFrames = 400;
  const auto worstTracking = [](const TheoremRun& run, std::int64_t from) {
    double worst = 0;
    for (std::int64_t k = from - 1; k < kFrames; ++k) {  // next of frame k is xh[k+1]
      const AxisFrame& f = run.frames[static_cast<std::size_t>(k)];
      worst = std::max(worst, std::abs(f.next(2) - f.reference_zmp));
    }
    return worst;
  };
  const TheoremRun unmodified = runTheorem1(kT, 2, true, false, kFrames);
  EXPECT_GT(worstTracking(unmodified, kT + 3), 6e-3);
  for (int t0 : {2, 10, 30}) {
    SCOPED_TRACE("t0 = " + std::to_string(t0));
    const TheoremRun modified = runTheorem1(kT, t0, true, true, kFrames);
    EXPECT_LT(worstTracking(modified, kT + 3), 2e-4);
  }
}

// A missing or non-finite measurement runs the frame open loop (e = 0), flagged; the result is
// bit for bit that of passing nullptr, and nothing non-finite enters the state.
TEST(AxisController, NonFiniteMeasurementRunsOpenLoopLikeNullptr) {
  const PreviewGains& g = test::nao2012Gains();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const AxisMeasurement bad[] = {{nan, 0.0}, {0.0, nan}, {inf, 0.0}, {0.0, -inf}, {nan, nan}};
  Harness a(g, test::walkingZmpY);
  Harness b(g, test::walkingZmpY);
  AxisFrame fa, fb;
  int rejected = 0;
  for (int k = 0; k < 400; ++k) {
    // A disturbed measurement, so that e != 0 on the good frames.
    const AxisMeasurement good{a.controller().observedState()(0) + 0.002 * std::sin(0.1 * k),
                               a.controller().observedState()(2) - 0.001 * std::cos(0.07 * k)};
    const bool drop = k % 7 == 3 || (k >= 200 && k < 230);
    const AxisMeasurement& ya = drop ? bad[k % 5] : good;
    const unsigned sa = a.step(&ya, fa);
    const unsigned sb = b.step(drop ? nullptr : &good, fb);
    if (drop) {
      ++rejected;
      EXPECT_EQ(sa, kMeasurementRejected) << "frame " << k;
      EXPECT_TRUE(fa.error.isZero(0.0));
    } else {
      EXPECT_EQ(sa, kFrameOk);
    }
    EXPECT_EQ(sb, kFrameOk) << "nullptr is a normal open-loop frame";
    ASSERT_TRUE(fa.next.allFinite() && std::isfinite(fa.u) && std::isfinite(fa.integrated_error))
        << "frame " << k;
    ASSERT_EQ(fa.next, fb.next) << "frame " << k;
    ASSERT_EQ(fa.u, fb.u);
    ASSERT_EQ(fa.integrated_error, fb.integrated_error);
  }
  EXPECT_GT(rejected, 60);
}

// Fewer than N buffered samples: the frame does not run and nothing changes.
TEST(AxisController, IncompletePreviewLeavesStateUnchanged) {
  const PreviewGains& g = test::nao2012Gains();
  AxisController c = AxisController::create(g).value();
  const Eigen::Vector3d state(0.01, -0.02, 0.03);
  c.reset(state, 7);
  EXPECT_EQ(c.reference().frontFrame(), 8) << "the first sample to push is frame + 1";
  for (int j = 0; j < g.preview() - 1; ++j) ASSERT_TRUE(c.reference().push(0.03));
  EXPECT_FALSE(c.previewReady());
  AxisFrame out;
  const AxisMeasurement y{0.5, 0.5};
  for (int attempt = 0; attempt < 3; ++attempt) {
    EXPECT_EQ(c.step(&y, out), kPreviewIncomplete);
    EXPECT_EQ(c.observedState(), state);
    EXPECT_EQ(c.integratedError(), 0.0);
    EXPECT_EQ(c.frame(), 7);
    EXPECT_EQ(c.reference().size(), g.preview() - 1);
    EXPECT_EQ(c.reference().frontFrame(), 8);
    EXPECT_EQ(out.frame, 7);
    EXPECT_EQ(out.observed, state);
    EXPECT_EQ(out.next, state);
    EXPECT_EQ(out.u, 0.0);
    EXPECT_TRUE(out.error.isZero(0.0));
  }
  ASSERT_TRUE(c.reference().push(0.03));
  EXPECT_TRUE(c.previewReady());
  EXPECT_EQ(c.step(&y, out), kFrameOk);
  EXPECT_EQ(c.frame(), 8);

  // A running controller whose caller forgot to push: stops, state (incl. v) kept.
  const Eigen::Vector3d xh = c.observedState();
  const double v = c.integratedError();
  ASSERT_NE(v, 0.0);
  EXPECT_EQ(c.step(&y, out), kPreviewIncomplete);
  EXPECT_EQ(c.observedState(), xh);
  EXPECT_EQ(c.integratedError(), v);
  EXPECT_EQ(c.frame(), 8);
}

// The documented frame order against a line-by-line transcription of the published example's
// frame loop (record, measure, e, u, update, integrate), with measurement errors, on 400 frames.
TEST(AxisController, MatchesSection7LoopTranscription) {
  const PreviewGains& g = test::nao2012Gains();
  const test::Lipm m = test::lipm(9.8, 0.26, 0.01);
  const int n = g.preview();
  const auto p_ref = [](std::int64_t f) { return test::walkingZmpY(f) + 0.01; };
  const auto com_err = [](std::int64_t f) { return f == 170 ? -0.005 : f == 200 ? 0.003 : 0.0; };
  const auto zmp_err = [](std::int64_t f) { return f == 230 ? 0.002 : 0.0; };

  Harness h(g, p_ref);
  h.controller().reset(Eigen::Vector3d::Zero(), 1);  // frames f = 1, 2, ...
  for (int j = 1; j <= n; ++j) ASSERT_TRUE(h.controller().reference().push(p_ref(1 + j)));

  Eigen::Vector3d xh = Eigen::Vector3d::Zero();
  double v = 0;
  AxisFrame out;
  for (std::int64_t f = 1; f <= 400; ++f) {
    const Eigen::Vector3d recorded = xh;                                            // 1.
    const Eigen::Vector2d y = m.cm * xh + Eigen::Vector2d(com_err(f), zmp_err(f));  // 2.
    const Eigen::Vector3d e = g.l * (y - m.cm * xh);                                // 3.
    double preview = 0;
    for (int j = 1; j <= n; ++j) preview += g.gd(j - 1) * p_ref(f + j);
    const double u = -g.gi * v - g.gx.dot(xh) - preview;  // 4.
    xh = m.a0 * xh + e + m.b * u;                         // 5.
    v = v + m.c.dot(xh) - p_ref(f + 1);                   // 6.

    const AxisMeasurement meas{h.controller().observedState()(0) + com_err(f),
                               h.controller().observedState()(2) + zmp_err(f)};
    ASSERT_EQ(h.step(&meas, out), kFrameOk);
    ASSERT_EQ(out.frame, f);
    ASSERT_LT((out.observed - recorded).norm(), 1e-12) << "frame " << f;
    ASSERT_LT((out.error - e).norm(), 1e-15);
    ASSERT_NEAR(out.u, u, 1e-9);
    ASSERT_LT((out.next - xh).norm(), 1e-12);
    ASSERT_EQ(out.reference_zmp, p_ref(f + 1));
    ASSERT_NEAR(out.integrated_error, v, 1e-12);
    ASSERT_EQ(out.integrated_error, h.controller().integratedError());
    ASSERT_EQ(out.next, h.controller().observedState());
  }
}

}  // namespace
}  // namespace rstep
