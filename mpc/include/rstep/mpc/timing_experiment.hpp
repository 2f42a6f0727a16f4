// `rstep experiment timing`: the paper's timing comparison (section VI-B, Figs. 7 and 8) on
// this machine, in one run: the per-frame computation time of the preview walking engine
// (WalkingEngine::step on the LIPM robot) and the solve time of the MPC baseline (Herdt et al.
// 2010) at 10 Hz and 100 Hz, for both size policies, warm and cold started, during the same
// disturbed walk (docs/mpc.md, "Timing experiment").
//
// Configurations (names are the keys of timing.json):
//   preview_engine           WalkingEngine::step, every 10 ms frame
//   mpc_10hz_<p>[_cold]      T = 0.1 s, N = 16, solved every 0.1 s (Herdt's setting)
//   mpc_100hz_<p>[_cold]     T = 0.01 s, N = 160 (the same 1.6 s horizon), solved every 10 ms
//   mpc_100hz_structured     the same, kFixed, solved by the Riccati interior-point method
//                            (MpcSolver::kRiccati, riccati_ipm.hpp)
//   mpc_100hz_resolve_<p>    the T = 0.1 s problem re-solved every 10 ms (shadow MPC: timed on
//                            the 10 Hz walk's states, not applied; see MpcWalkOptions)
// with <p> = fixed | varying (SizePolicy). Times are wall-clock (std::chrono::steady_clock) of
// the whole call: for the MPC, building the QP and solving it.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/sim/lipm_plant.hpp"

namespace rstep::mpc {

struct TimingOptions {
  double duration = 4.0;                     ///< [s] (the paper's Fig. 8 spans 4 s)
  Eigen::Vector2d velocity_world{0.1, 0.0};  ///< request [m/s]
  /// Default: a forward impulse of 0.5 N s at 1.6 s (Fig. 8's walk is disturbed at 1.6 s);
  /// both controllers recover from it (the preview engine falls at 1 N s here).
  std::vector<sim::Push> pushes{{sim::PushKind::kImpulse, 1.6, {0.5, 0.0}, 0.0}};
  std::uint64_t seed = 1;
  bool cold = true;     ///< also the cold-started configurations
  bool resolve = true;  ///< also mpc_100hz_resolve_*
  /// The preview engine's robot and parameters; without a robot, preview_engine is skipped.
  std::optional<RobotDescription> robot;
  EngineParameters engine{};
  /// Progress: (configuration, fraction done in [0, 1]); called a few times a second at most.
  std::function<void(const std::string&, double)> on_progress;
};

struct TimingStats {
  double mean_us = 0, median_us = 0, p99_us = 0, max_us = 0;
  double stance_change_max_us = 0;  ///< max over frames with a stance change (NaN if none)
  int samples = 0;                  ///< timed frames (solves)
  int stance_changes = 0;
};

/// Mean, median, p99 (nearest rank), max of `times_us` and the max over the flagged entries.
TimingStats timingStats(const std::vector<double>& times_us,
                        const std::vector<bool>& stance_change);

struct TimingSeries {
  std::string name;
  std::string description;
  std::vector<double> time_s;      ///< of each timed frame
  std::vector<double> compute_us;  ///< its computation time
  std::vector<bool> stance_change;
  TimingStats stats;
  bool fell = false;
  double fall_time = -1;  ///< [s], < 0 if no fall
  int failed_solves = 0;
  int variables = 0;  ///< the MPC's QP size at the first solve (0 for preview_engine)
  int constraints = 0;
};

struct TimingResult {
  TimingOptions options;
  std::vector<TimingSeries> series;
  std::string machine;  ///< CPU model and cores, for the report
};

Expected<TimingResult> runTimingExperiment(const TimingOptions& options);

/// timing.json's text: {"<configuration>": {"mean_us", "median_us", "p99_us", "max_us",
/// "stance_change_max_us", "samples"}, ...}.
std::string timingJson(const TimingResult& result);
/// The markdown table of the statistics beside the paper's figures.
std::string timingTable(const TimingResult& result);

struct TimingOutputs {
  std::vector<std::filesystem::path> files;
  bool plots_rendered = false;
};
/// timing.json, timing.md, timing.csv (every timed frame: configuration, time, us, stance
/// change), fig7_preview.png and fig8_mpc.png (per-frame time over the walk) in `dir`.
Expected<TimingOutputs> writeTimingOutputs(const TimingResult& result,
                                           const std::filesystem::path& dir,
                                           const std::optional<std::filesystem::path>& gnuplot);

}  // namespace rstep::mpc
