#include "rstep/experiments/report.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>

namespace rstep::experiments {
namespace fs = std::filesystem;

namespace {

Error fileError(const fs::path& path, const std::string& what) {
  return Error{"output file", path.string(), "could not be written: " + what};
}

// A single-quoted word for /bin/sh: nothing inside is special except the quote itself.
std::string shellQuote(std::string_view word) {
  std::string out = "'";
  for (const char ch : word) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// Distinct colours for series without one (gnuplot's own cycle is hard to tell apart).
constexpr std::array<const char*, 8> kPalette = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                 "#9467bd", "#8c564b", "#e377c2", "#17becf"};

}  // namespace

// A gnuplot single-quoted string: no escapes are interpreted, a quote is doubled.
std::string gnuplotQuote(std::string_view text) {
  std::string out = "'";
  for (const char ch : text) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

// ---------------------------------------------------------------------------------------------
// Files

std::optional<Error> writeTextFile(const fs::path& path, std::string_view content) {
  fs::path part = path;
  part += ".part";
  std::FILE* file = std::fopen(part.c_str(), "wb");
  if (file == nullptr) return fileError(path, std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const int write_errno = errno;
  if (std::fclose(file) != 0 || !written) {
    const std::string what = std::strerror(written ? errno : write_errno);
    std::error_code ignored;
    fs::remove(part, ignored);
    return fileError(path, what);
  }
  std::error_code ec;
  fs::rename(part, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(part, ignored);
    return fileError(path, ec.message());
  }
  return std::nullopt;
}

std::optional<Error> createOutputDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!ec) return std::nullopt;
  return Error{"--out", dir.string(), "must be a directory rstep can create: " + ec.message()};
}

std::string formatExact(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// ---------------------------------------------------------------------------------------------
// CSV

Expected<std::string> csvText(std::span<const Column> columns) {
  if (columns.empty()) return Error{"csv", "no columns", "needs at least one column"};
  const std::size_t rows = columns.front().values.size();
  std::string text;
  for (const Column& column : columns) {
    if (column.values.size() != rows) {
      return Error{"csv column " + column.name, std::to_string(column.values.size()) + " values",
                   "must have as many values as the first column (" + std::to_string(rows) + ")"};
    }
    if (column.name.empty() || column.name.find_first_of(",\"\r\n") != std::string::npos) {
      return Error{"csv column name", "'" + column.name + "'",
                   "must be non-empty and free of commas, quotes and line breaks"};
    }
    text += (text.empty() ? "" : ",") + column.name;
  }
  text += '\n';
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      if (j) text += ',';
      text += formatExact(columns[j].values[i]);
    }
    text += '\n';
  }
  return text;
}

std::optional<Error> writeCsv(const fs::path& path, std::span<const Column> columns) {
  auto text = csvText(columns);
  if (!text) return text.error();
  return writeTextFile(path, *text);
}

// ---------------------------------------------------------------------------------------------
// JSON

std::string csvNumber(double value) { return std::isfinite(value) ? formatExact(value) : ""; }

std::string jsonNumber(double value) { return std::isfinite(value) ? formatExact(value) : "null"; }

std::string jsonString(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(ch));
          out += buffer;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string jsonArray(std::span<const double> values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ", ";
    out += jsonNumber(values[i]);
  }
  return out + "]";
}

JsonObject& JsonObject::add(std::string_view key, std::string json_value) {
  members_.emplace_back(std::string(key), std::move(json_value));
  return *this;
}

std::string JsonObject::text(int indent) const {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  std::string out = "{";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    out += (i ? ",\n" : "\n") + pad + jsonString(members_[i].first) + ": ";
    // Continuation lines of a multi-line value move in by one level with their member.
    for (const char ch : members_[i].second) out += ch == '\n' ? "\n" + pad : std::string(1, ch);
  }
  return out + (members_.empty() ? "}" : "\n}");
}

// ---------------------------------------------------------------------------------------------
// Plots

std::optional<fs::path> findProgram(std::string_view name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string_view dirs(path);
  while (true) {
    const std::size_t colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    // An empty entry means the current directory, as for the shell.
    const fs::path candidate = fs::path(dir.empty() ? "." : std::string(dir)) / std::string(name);
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return fs::absolute(candidate, ec);  // absolute: renderPlot runs it from another directory
    }
    if (colon == std::string_view::npos) return std::nullopt;
    dirs.remove_prefix(colon + 1);
  }
}

std::string gnuplotScript(const LinePlot& plot, std::string_view data_file,
                          std::string_view png_file) {
  std::string s;
  s += "# Written by rstep: draws " + std::string(png_file) + " from " + std::string(data_file) +
       ". To redraw, run gnuplot on this file in this directory.\n";
  // noenhanced: titles are printed as written (no '_' subscripts).
  s += "set terminal pngcairo size " + std::to_string(plot.width) + "," +
       std::to_string(plot.height) + " noenhanced font 'Sans,12'\n";
  s += "set output " + gnuplotQuote(png_file) + "\n";
  s += "set title " + gnuplotQuote(plot.title) + "\n";
  s += "set xlabel " + gnuplotQuote(plot.x_label) + "\n";
  s += "set ylabel " + gnuplotQuote(plot.y_label) + "\n";
  // The legend goes above the graph: it never hides a curve or the axis labels.
  s += "set grid\nset key above horizontal\nset datafile missing 'NaN'\n";
  if (plot.x_range) {
    s += "set xrange [" + formatExact(plot.x_range->first) + ":" +
         formatExact(plot.x_range->second) + "]\n";
  }
  if (plot.y_range) {
    s += "set yrange [" + formatExact(plot.y_range->first) + ":" +
         formatExact(plot.y_range->second) + "]\n";
  }
  for (const Marker& m : plot.markers) {
    // Arrows are not clipped: leave out markers outside the visible range.
    if (plot.x_range && (m.x < plot.x_range->first || m.x > plot.x_range->second)) continue;
    const std::string x = formatExact(m.x);
    const std::string colour = "rgb " + gnuplotQuote(m.color);
    s += "set arrow from first " + x + ", graph 0 to first " + x +
         ", graph 1 nohead dashtype 3 linewidth 1.5 linecolor " + colour + " back\n";
    s += "set label " + gnuplotQuote(m.label) + " at first " + x +
         ", graph 0.98 right rotate by 90 offset -0.7,0 font ',10' textcolor " + colour + "\n";
  }
  s += "plot";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const Series& series = plot.series[i];
    const std::string colour = series.color.empty() ? kPalette[i % kPalette.size()] : series.color;
    s += std::string(i ? ", \\\n     " : " ") + (i ? "''" : gnuplotQuote(data_file)) + " index " +
         std::to_string(i) + " using 1:2 with lines linewidth " + formatExact(series.line_width) +
         " dashtype " + (series.dashed ? "2" : "1") + " linecolor rgb " + gnuplotQuote(colour) +
         " title " + gnuplotQuote(series.title);
  }
  return s + "\n";
}

std::string plotData(const LinePlot& plot) {
  std::string d;
  const auto value = [](double v) { return std::isnan(v) ? std::string("NaN") : formatExact(v); };
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const Series& series = plot.series[i];
    d += (i ? "\n\n# " : "# ") + series.title + "\n";  // two blank lines end a block
    const std::size_t n = std::min(series.x.size(), series.y.size());
    if (n == 0) d += "NaN NaN\n";  // keeps the block, so later indices stay right
    for (std::size_t k = 0; k < n; ++k) d += value(series.x[k]) + " " + value(series.y[k]) + "\n";
  }
  return d;
}

Expected<RenderedPlot> renderPlot(const LinePlot& plot, const fs::path& dir, std::string_view stem,
                                  const std::optional<fs::path>& gnuplot) {
  if (plot.series.empty()) {
    return Error{"plot " + std::string(stem), "no series", "needs at least one series"};
  }
  for (const Series& series : plot.series) {
    if (series.x.size() != series.y.size()) {
      return Error{
          "plot series " + series.title,
          std::to_string(series.x.size()) + " x, " + std::to_string(series.y.size()) + " y",
          "x and y must have the same length"};
    }
  }
  const std::string name(stem);
  return renderGnuplot(gnuplotScript(plot, name + ".dat", name + ".png"), plotData(plot), dir, stem,
                       gnuplot);
}

Expected<RenderedPlot> renderGnuplot(const std::string& script, const std::string& data,
                                     const fs::path& dir, std::string_view stem,
                                     const std::optional<fs::path>& gnuplot) {
  const std::string name(stem);
  RenderedPlot out{dir / (name + ".png"), dir / (name + ".gp"), dir / (name + ".dat"), false};
  if (auto e = writeTextFile(out.data, data)) return *e;
  if (auto e = writeTextFile(out.script, script)) return *e;
  if (!gnuplot) return out;

  // gnuplot runs in the output directory so that the script names its files relatively and
  // can be rerun there by hand.
  const std::string command = "cd " + shellQuote(dir.string()) + " && " +
                              shellQuote(gnuplot->string()) + " " + shellQuote(name + ".gp");
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::error_code ignored;
    fs::remove(out.png, ignored);  // a failed run may leave an empty or partial image
    return Error{"plot " + name, "gnuplot status " + std::to_string(status),
                 "gnuplot must draw it without errors (see its messages above; script " +
                     out.script.string() + ")"};
  }
  out.rendered = true;
  return out;
}

std::string gnuplotMissingWarning() {
  return "warning: gnuplot was not found on PATH, so the PNG plots were skipped (their gnuplot "
         "scripts and data were written). Install it with `apt-get install gnuplot-nox` and run "
         "again to get the plots.";
}

// ---------------------------------------------------------------------------------------------
// Markdown

MarkdownReport& MarkdownReport::heading(int level, std::string_view text) {
  text_ += std::string(static_cast<std::size_t>(std::clamp(level, 1, 6)), '#') + " ";
  text_ += std::string(text) + "\n\n";
  return *this;
}

MarkdownReport& MarkdownReport::paragraph(std::string_view text) {
  text_ += std::string(text) + "\n\n";
  return *this;
}

MarkdownReport& MarkdownReport::table(const std::vector<std::string>& header,
                                      const std::vector<std::vector<std::string>>& rows) {
  const auto line = [](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const std::string& cell : cells) {
      out += " ";
      for (const char ch : cell) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
      out += " |";
    }
    return out + "\n";
  };
  text_ += line(header) + "|";
  for (std::size_t i = 0; i < header.size(); ++i) text_ += " --- |";
  text_ += "\n";
  for (const auto& row : rows) text_ += line(row);
  text_ += "\n";
  return *this;
}

MarkdownReport& MarkdownReport::image(std::string_view alt, std::string_view relative_path) {
  text_ += "![" + std::string(alt) + "](" + std::string(relative_path) + ")\n\n";
  return *this;
}

MarkdownReport& MarkdownReport::code(std::string_view text) {
  text_ += "```\n" + std::string(text);
  if (!text.empty() && text.back() != '\n') text_ += "\n";
  text_ += "```\n\n";
  return *this;
}

// ---------------------------------------------------------------------------------------------
// Output directories

std::optional<Error> publishDirectory(const std::filesystem::path& staging,
                                      const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (auto e = createOutputDirectory(dir)) return e;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(staging, ec)) {
    const fs::path target = dir / entry.path().filename();
    if (fs::is_directory(target, ec)) fs::remove_all(target, ec);
    fs::rename(entry.path(), target, ec);
    if (ec)
      return Error{"--out", dir.string(),
                   "could not move " + entry.path().string() + " into it: " + ec.message()};
  }
  if (ec) return Error{"--out", staging.string(), "could not be read: " + ec.message()};
  fs::remove_all(staging, ec);
  return std::nullopt;
}

}  // namespace rstep::experiments
