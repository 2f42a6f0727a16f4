// Output helpers shared by the experiments: CSV tables, JSON values, PNG line plots (through
// gnuplot, run as an external program) and markdown reports.
//
// Every file is written under a temporary name and renamed into place, so that an interrupted
// or failed run never leaves a truncated file that looks like a result.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rstep/core/common/expected.hpp"

namespace rstep::experiments {

// ---------------------------------------------------------------------------------------------
// Files

/// Writes `content` to `path` atomically (via `path` + ".part" and a rename). The error names
/// the file and what the system said.
std::optional<Error> writeTextFile(const std::filesystem::path& path, std::string_view content);

/// Creates `dir` and its parents if missing. The error names it as the `--out` directory.
std::optional<Error> createOutputDirectory(const std::filesystem::path& dir);

/// Moves every entry of `staging` into `dir` (created; same names replaced), then removes
/// `staging`: a run's outputs appear together, and only once complete.
std::optional<Error> publishDirectory(const std::filesystem::path& staging,
                                      const std::filesystem::path& dir);

/// "%.17g": every double printed so that reading it back gives the same double.
std::string formatExact(double value);

// ---------------------------------------------------------------------------------------------
// CSV

/// One named column of a table.
struct Column {
  std::string name;
  std::vector<double> values;
};

/// The CSV text of equally long columns: a header line of the names, then one line a row,
/// values in formatExact. Refuses columns of different lengths or names that need quoting.
Expected<std::string> csvText(std::span<const Column> columns);

/// A CSV field: formatExact, or empty for NaN and infinities.
std::string csvNumber(double value);

/// csvText, written to `path` with writeTextFile.
std::optional<Error> writeCsv(const std::filesystem::path& path, std::span<const Column> columns);

// ---------------------------------------------------------------------------------------------
// JSON (output only: the experiments write JSON, they never read it)

/// A JSON number in formatExact; null for NaN and infinities (JSON has neither).
std::string jsonNumber(double value);
/// A JSON string literal with the escapes RFC 8259 requires.
std::string jsonString(std::string_view text);
/// A JSON array of numbers, on one line.
std::string jsonArray(std::span<const double> values);

/// Builds one JSON object with its keys in insertion order. Values are JSON text (from the
/// functions above, or another object's text()).
class JsonObject {
 public:
  JsonObject& add(std::string_view key, std::string json_value);
  JsonObject& add(std::string_view key, double value) { return add(key, jsonNumber(value)); }
  /// One member a line, indented by `indent` spaces (nested objects and arrays keep theirs).
  [[nodiscard]] std::string text(int indent = 2) const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

// ---------------------------------------------------------------------------------------------
// Plots

/// One curve of a line plot.
struct Series {
  std::string title;         ///< legend entry
  std::vector<double> x, y;  ///< same length; NaN values leave a gap
  bool dashed = false;
  std::string color;  ///< gnuplot colour ("#1f77b4", "black"); empty: by position
  double line_width = 2.0;
};

/// A labelled vertical line (e.g. the frame of a disturbance or a step).
struct Marker {
  double x = 0;
  std::string label;
  std::string color = "gray40";
};

/// A 2D line plot, drawn by gnuplot's pngcairo terminal.
struct LinePlot {
  std::string title;
  std::string x_label;  ///< with the unit, e.g. "time [s]"
  std::string y_label;
  std::vector<Series> series;
  std::vector<Marker> markers;
  std::optional<std::pair<double, double>> x_range;  ///< unset: gnuplot's autoscale
  std::optional<std::pair<double, double>> y_range;
  int width = 1000;  ///< [pixels]
  int height = 600;
};

/// Looks `name` up in the directories of PATH, as a shell would: its absolute path, or nothing
/// when not found.
std::optional<std::filesystem::path> findProgram(std::string_view name);

/// The gnuplot script that draws `plot` from `data_file` (as written by plotData) into
/// `png_file`; both file names are relative to the directory gnuplot runs in.
std::string gnuplotScript(const LinePlot& plot, std::string_view data_file,
                          std::string_view png_file);

/// The data file of `plot`: one block per series (gnuplot's "index"), two columns x y.
std::string plotData(const LinePlot& plot);

/// What renderPlot produced.
struct RenderedPlot {
  std::filesystem::path png;     ///< the image (only if rendered)
  std::filesystem::path script;  ///< <stem>.gp, kept so the plot can be edited and redrawn
  std::filesystem::path data;    ///< <stem>.dat
  bool rendered = false;         ///< false: no gnuplot, only the script and data were written
};

/// Writes <dir>/<stem>.gp and <dir>/<stem>.dat, then runs `gnuplot` (if given) in `dir` to draw
/// <dir>/<stem>.png. Without a gnuplot program the script and data are still written and
/// `rendered` is false. A gnuplot that fails is an error (and leaves no PNG).
Expected<RenderedPlot> renderPlot(const LinePlot& plot, const std::filesystem::path& dir,
                                  std::string_view stem,
                                  const std::optional<std::filesystem::path>& gnuplot);

/// renderPlot for a script of one's own: writes <dir>/<stem>.gp (`script`, which reads
/// <stem>.dat and writes <stem>.png, relative to `dir`) and <dir>/<stem>.dat (`data`), then
/// runs gnuplot in `dir` if given.
Expected<RenderedPlot> renderGnuplot(const std::string& script, const std::string& data,
                                     const std::filesystem::path& dir, std::string_view stem,
                                     const std::optional<std::filesystem::path>& gnuplot);

/// A gnuplot single-quoted string: no escapes are interpreted, a quote is doubled.
std::string gnuplotQuote(std::string_view text);

/// The warning to print when gnuplot is missing (says how to install it).
std::string gnuplotMissingWarning();

// ---------------------------------------------------------------------------------------------
// Markdown

/// Builds a markdown document piece by piece.
class MarkdownReport {
 public:
  MarkdownReport& heading(int level, std::string_view text);
  MarkdownReport& paragraph(std::string_view text);
  /// A table; every row has as many cells as the header. '|' in cells is escaped.
  MarkdownReport& table(const std::vector<std::string>& header,
                        const std::vector<std::vector<std::string>>& rows);
  /// An embedded image; `relative_path` is relative to the report file.
  MarkdownReport& image(std::string_view alt, std::string_view relative_path);
  MarkdownReport& code(std::string_view text);

  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  std::string text_;
};

}  // namespace rstep::experiments
