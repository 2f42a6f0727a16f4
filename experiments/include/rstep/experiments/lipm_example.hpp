// The paper's LIPM example (section VI-A, Figs. 2 and 6) as the authors' published script
// computes it (docs/commands.md, "rstep lipm-example"): one axis (lateral), three runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/control/preview_gains.hpp"

namespace rstep::experiments {

/// A measurement error injected at one frame (the measured CoM and ZMP are the observed ones
/// plus these) [m].
struct InjectedError {
  std::int64_t frame = 0;
  double com = 0;
  double zmp = 0;
};

struct LipmExampleInput {
  /// Reference ZMP p_ref[f] for frames f = 1, 2, ... (element f - 1) [m]. Must cover frame
  /// frames + N + 1 and every step frame + N.
  std::vector<double> zmp_ref;
  std::string zmp_ref_source = "built-in";          ///< where zmp_ref came from (for reports)
  std::vector<std::int64_t> step_frames{195, 230};  ///< planned step frames s_1 < s_2 < ...
  /// Weights of every step but the last; the last takes 1 - (sum of the weights of the steps
  /// that absorbed in the frame).
  std::vector<double> step_weights{1.0};
  std::vector<InjectedError> errors{{170, -0.005, 0.0}, {200, 0.003, 0.0}, {205, -0.003, 0.0}};
  int frames = 400;
  PreviewParameters parameters{};
};

/// One run, frames 1..frames (element f - 1): the observed state recorded at the start of
/// the frame, and the reference as modified by the end of the run.
struct LipmRun {
  std::vector<double> p_ref, c, cd, p;
  /// Largest |p - p_ref| over frames [first, last].
  [[nodiscard]] double maxZmpError(int first, int last) const;
};

struct LipmExampleResult {
  LipmExampleInput input;
  PreviewGains gains;
  LipmRun undisturbed, disturbed, reactive;
  /// Total modification of the reference at each step frame (reactive run) [m].
  std::vector<double> modification_at_step;
};

/// The built-in lateral reference of walking in place: same amplitude (0.032 m) and rhythm
/// (0.18 s a step) as the published one; 0.36 s standing, then a shift onto the first
/// support foot, then steps whose ZMP crosses between the feet on a smooth cubic.
std::vector<double> builtinWalkInPlaceReference(int samples = 700, double dt = 0.01);

/// Reads one value a line (metres); refuses empty, non-numeric or non-finite lines.
Expected<std::vector<double>> readZmpReference(const std::string& path);

/// Runs the example's three runs (undisturbed, disturbed, reactive). Refuses a reference too short
/// for the frames, unordered step frames, or bad parameters.
Expected<LipmExampleResult> runLipmExample(const LipmExampleInput& input);

}  // namespace rstep::experiments
