// What the LIPM example (lipm_example.hpp) produces for people: its figures, the CSV of the
// three runs, the paper's Figs. 2 and 6 as plots, and a JSON summary. Shared by the
// `lipm-example` and `demo` commands.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/experiments/lipm_example.hpp"
#include "rstep/experiments/report.hpp"

namespace rstep::experiments {

/// Frames [first, last] over which a figure takes max |p - p_ref|, as in the published example.
struct FrameWindow {
  int first = 0;
  int last = 0;
  /// "150..260", or "195" for a single frame.
  [[nodiscard]] std::string text() const;
};
inline constexpr FrameWindow kTrackingWindow{150, 260};     ///< around the disturbances
inline constexpr FrameWindow kUndisturbedWindow{100, 400};  ///< the undisturbed run

/// One figure of the example.
struct LipmFigure {
  std::string key;          ///< stable name, used in summary.json, e.g. "reactive_max_zmp_error"
  std::string description;  ///< for tables
  FrameWindow frames;       ///< where it was taken
  double value = 0;         ///< [m]
};

/// The figures of the published example (section VI-A), in this order: max |p - p_ref| of the
/// disturbed run (no modification) and of the reactive run (against its modified reference) over
/// kTrackingWindow, of the undisturbed run over kUndisturbedWindow, then the total
/// modification of the reference at each step frame s ("modification_at_<s>").
std::vector<LipmFigure> lipmExampleFigures(const LipmExampleResult& result);

/// A figure as the authors' published reference computation printed it (section VI-A).
struct PublishedFigure {
  std::string_view key;      ///< as in lipmExampleFigures
  std::string_view printed;  ///< the digits printed, e.g. "0.143423" [m]
};
/// The published figures of the example with the file ../shared/data/lipm_example/zmp_ref.csv.
inline constexpr std::array<PublishedFigure, 5> kPublishedFigures{{
    {"disturbed_max_zmp_error", "0.143423"},
    {"reactive_max_zmp_error", "0.000265133"},
    {"undisturbed_max_zmp_error", "0.000193576"},
    {"modification_at_195", "-0.01701172"},
    {"modification_at_230", "-0.013420161"},
}};

/// True when `value` rounds to `printed`: it differs from it by at most half a unit of the
/// last printed decimal.
bool agreesToPrintedDigits(double value, std::string_view printed);

/// The 13 columns of lipm_example.csv: frame, then p_ref, c, cd, p of the undisturbed,
/// disturbed and reactive runs ("undisturbed_p_ref", ...), frames 1..input.frames.
std::vector<Column> lipmExampleColumns(const LipmExampleResult& result);

/// Fig. 2: the disturbed run without modification (reference ZMP, observed ZMP, CoM) with the
/// undisturbed run dashed; t = 1.0 .. 2.5 s; markers at the disturbances and steps.
LinePlot lipmFig2(const LipmExampleResult& result);
/// Fig. 6: the reactive run (modified and original reference ZMP, observed ZMP, CoM).
LinePlot lipmFig6(const LipmExampleResult& result);

/// summary.json: the reference's source and size, the run's set-up and every figure.
std::string lipmSummaryJson(const LipmExampleResult& result);

/// The figures as a small fixed-width text table (for a terminal).
std::string lipmFiguresTable(const std::vector<LipmFigure>& figures);

/// Where writeLipmExampleOutputs put everything.
struct LipmOutputs {
  std::filesystem::path csv, summary;
  std::vector<RenderedPlot> plots;  ///< fig2, fig6
  [[nodiscard]] bool plotsRendered() const;
};

/// Creates `dir` and writes lipm_example.csv, fig2 and fig6 (.gp, .dat and, with gnuplot, .png)
/// and, last, summary.json: a summary.json is only there when everything before it was written.
Expected<LipmOutputs> writeLipmExampleOutputs(const LipmExampleResult& result,
                                              const std::filesystem::path& dir,
                                              const std::optional<std::filesystem::path>& gnuplot);

}  // namespace rstep::experiments
