#include "rstep/experiments/lipm_example.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "rstep/core/control/axis_controller.hpp"

namespace rstep::experiments {
namespace {

enum class Mode { kUndisturbed, kDisturbed, kReactive };

LipmRun runOnce(const LipmExampleInput& in, const PreviewGains& gains, Mode mode,
                std::vector<double>* modification_at_step) {
  const int n = gains.preview();
  std::vector<double> p_ref = in.zmp_ref;  // modified in place by the reactive run
  const auto ref = [&](std::int64_t f) -> double& {
    return p_ref[static_cast<std::size_t>(f - 1)];
  };

  AxisController axis = AxisController::create(gains).value();
  axis.reset(Eigen::Vector3d::Zero(), 1);
  for (int f = 2; f <= n + 1; ++f) axis.reference().push(ref(f));

  LipmRun run;
  const auto frames = static_cast<std::size_t>(in.frames);
  run.c.reserve(frames);
  run.cd.reserve(frames);
  run.p.reserve(frames);
  AxisFrame out;
  for (std::int64_t f = 1; f <= in.frames; ++f) {
    // 1-2. The measurement is the observed state plus the injected error of this frame.
    AxisMeasurement y{axis.observedState()(0), axis.observedState()(2)};
    if (mode != Mode::kUndisturbed) {
      for (const InjectedError& e : in.errors) {
        if (e.frame == f) {
          y.com += e.com;
          y.zmp += e.zmp;
        }
      }
    }
    // 3-6. e, u, the next observed state and the integrated error (eqs. 5 and 8).
    axis.step(&y, out);
    run.c.push_back(out.observed(0));
    run.cd.push_back(out.observed(1));
    run.p.push_back(out.observed(2));

    // 7. Step modification: step s absorbs the error of frame f when 3 < s - f < N, with
    //    Ge(s - f) (eq. 26) times its weight, on p_ref[s .. s + N].
    if (mode == Mode::kReactive && !out.error.isZero(0.0)) {
      double absorbed_weight = 0;
      for (std::size_t i = 0; i < in.step_frames.size(); ++i) {
        const std::int64_t s = in.step_frames[i];
        const std::int64_t t0 = s - f;
        if (!(3 < t0 && t0 < n)) continue;
        const bool last = i + 1 == in.step_frames.size();
        const double w = last ? 1.0 - absorbed_weight : in.step_weights[i];
        absorbed_weight += w;
        const double m = gains.ge(static_cast<int>(t0)).dot(w * out.error);
        for (std::int64_t k = s; k <= s + n; ++k) ref(k) += m;
        axis.reference().add(s, m);  // the buffered part of the same samples
      }
    }
    axis.reference().push(ref(f + n + 1));
  }
  run.p_ref.assign(p_ref.begin(), p_ref.begin() + in.frames);
  if (modification_at_step) {
    modification_at_step->clear();
    for (const std::int64_t s : in.step_frames) {
      modification_at_step->push_back(ref(s) - in.zmp_ref[static_cast<std::size_t>(s - 1)]);
    }
  }
  return run;
}

}  // namespace

double LipmRun::maxZmpError(int first, int last) const {
  double worst = 0;
  for (int f = std::max(first, 1); f <= last && f <= static_cast<int>(p.size()); ++f) {
    const auto i = static_cast<std::size_t>(f - 1);
    worst = std::max(worst, std::abs(p[i] - p_ref[i]));
  }
  return worst;
}

std::vector<double> builtinWalkInPlaceReference(int samples, double dt) {
  constexpr double kAmplitude = 0.032;     // lateral ZMP offset over each foot [m]
  constexpr double kStart = 0.36;          // standing before the first shift [s]
  constexpr double kShift = 0.19;          // duration of the first shift onto a foot [s]
  constexpr double kStep = 0.18;           // one step [s]
  constexpr double kTransfer = 0.12;       // ZMP transfer between the feet within a step [s]
  constexpr double kFirstCrossing = 0.67;  // time of the first centre crossing [s]
  // Smooth 0 -> 1 with zero slope at both ends (cubic).
  const auto smooth = [](double s) {
    s = std::clamp(s, 0.0, 1.0);
    return s * s * (3.0 - 2.0 * s);
  };
  std::vector<double> out(static_cast<std::size_t>(samples));
  for (int f = 1; f <= samples; ++f) {
    const double t = f * dt;
    double y;
    if (t < kFirstCrossing - kTransfer / 2) {
      y = -kAmplitude * smooth((t - kStart) / kShift);
    } else {
      // Crossing i at kFirstCrossing + i * kStep, alternating sides (first to +).
      const double since = t - (kFirstCrossing - kTransfer / 2);
      const int i = static_cast<int>(std::floor(since / kStep));
      const double phase = since - i * kStep;
      const double from = (i % 2 == 0) ? -kAmplitude : kAmplitude;
      y = from - 2.0 * from * smooth(phase / kTransfer);
    }
    out[static_cast<std::size_t>(f - 1)] = y + 0.0;  // + 0.0: no "-0" while standing
  }
  return out;
}

Expected<std::vector<double>> readZmpReference(const std::string& path) {
  std::ifstream file(path);
  if (!file) return Error{"--zmp-ref", path, "must be a readable file (one value a line, m)"};
  std::vector<double> values;
  std::string line;
  int number = 0;
  while (std::getline(file, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream stream(line);
    double v;
    std::string rest;
    if (!(stream >> v) || (stream >> rest) || !std::isfinite(v)) {
      return Error{"--zmp-ref", path + " line " + std::to_string(number) + " '" + line + "'",
                   "every line must hold one finite number (m)"};
    }
    values.push_back(v);
  }
  if (values.empty()) return Error{"--zmp-ref", path, "must hold at least one value"};
  return values;
}

Expected<LipmExampleResult> runLipmExample(const LipmExampleInput& input) {
  auto gains = computePreviewGains(input.parameters);
  if (!gains) return gains.error();
  const int n = gains->preview();
  if (input.frames < 1) {
    return Error{"frames", std::to_string(input.frames), "must be >= 1"};
  }
  if (!std::is_sorted(input.step_frames.begin(), input.step_frames.end()) ||
      (!input.step_frames.empty() && input.step_frames.front() < 1)) {
    return Error{"step_frames", "unordered or < 1", "must be increasing frames >= 1"};
  }
  if (!input.step_frames.empty() && input.step_weights.size() + 1 < input.step_frames.size()) {
    return Error{"step_weights", std::to_string(input.step_weights.size()) + " weights",
                 "needs one weight for every step but the last"};
  }
  std::int64_t needed = input.frames + n + 1;
  for (const std::int64_t s : input.step_frames) needed = std::max(needed, s + n);
  if (static_cast<std::int64_t>(input.zmp_ref.size()) < needed) {
    return Error{"zmp_ref", std::to_string(input.zmp_ref.size()) + " samples",
                 "must cover frame " + std::to_string(needed) +
                     " (frames + N + 1 and every "
                     "step frame + N)"};
  }

  LipmExampleResult result{input, std::move(gains).value(), {}, {}, {}, {}};
  result.undisturbed = runOnce(input, result.gains, Mode::kUndisturbed, nullptr);
  result.disturbed = runOnce(input, result.gains, Mode::kDisturbed, nullptr);
  result.reactive = runOnce(input, result.gains, Mode::kReactive, &result.modification_at_step);
  return result;
}

}  // namespace rstep::experiments
