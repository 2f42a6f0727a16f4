#include "rstep/experiments/lipm_example_output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rstep::experiments {
namespace fs = std::filesystem;

namespace {

// The time span the paper's Figs. 2 and 6 show [s].
constexpr std::pair<double, double> kFigureTime{1.0, 2.5};

std::vector<double> timeAxis(const LipmExampleResult& result) {
  std::vector<double> t(static_cast<std::size_t>(result.input.frames));
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = static_cast<double>(i + 1) * result.input.parameters.dt;  // frame f at f * dt
  }
  return t;
}

std::string signedMillimetres(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%+g mm", metres * 1000.0);
  return buffer;
}

// "f170:" (appended rather than "f" + std::to_string(...), which trips GCC 12's -Wrestrict).
std::string frameLabel(std::int64_t frame) {
  std::string label = "f";
  label += std::to_string(frame);
  return label += ":";
}

// Vertical lines at the injected errors and at the planned steps.
std::vector<Marker> eventMarkers(const LipmExampleResult& result) {
  const double dt = result.input.parameters.dt;
  std::vector<Marker> markers;
  for (const InjectedError& e : result.input.errors) {
    std::string label = frameLabel(e.frame);
    if (e.com != 0) label += " CoM error " + signedMillimetres(e.com);
    if (e.zmp != 0) label += " ZMP error " + signedMillimetres(e.zmp);
    markers.push_back({static_cast<double>(e.frame) * dt, label, "#7f7f7f"});
  }
  for (const std::int64_t s : result.input.step_frames) {
    markers.push_back({static_cast<double>(s) * dt, frameLabel(s) + " step", "#2ca02c"});
  }
  return markers;
}

LinePlot figureFrame(const LipmExampleResult& result, std::string title) {
  LinePlot plot;
  // The file name is enough to tell the plots apart; the full path is in summary.json.
  const std::string source = fs::path(result.input.zmp_ref_source).filename().string();
  plot.title = std::move(title) + " (reference: " + source + ")";
  plot.x_label = "time t [s]";
  plot.y_label = "lateral position y [m]";
  plot.x_range = kFigureTime;
  plot.markers = eventMarkers(result);
  return plot;
}

}  // namespace

std::string FrameWindow::text() const {
  return first == last ? std::to_string(first)
                       : std::to_string(first) + ".." + std::to_string(last);
}

std::vector<LipmFigure> lipmExampleFigures(const LipmExampleResult& result) {
  const auto tracking = [](const LipmRun& run, FrameWindow w) {
    return run.maxZmpError(w.first, w.last);
  };
  std::vector<LipmFigure> figures{
      {"disturbed_max_zmp_error", "max |p - p_ref|, disturbed, no modification", kTrackingWindow,
       tracking(result.disturbed, kTrackingWindow)},
      {"reactive_max_zmp_error", "max |p - p_ref|, reactive (modified p_ref)", kTrackingWindow,
       tracking(result.reactive, kTrackingWindow)},
      {"undisturbed_max_zmp_error", "max |p - p_ref|, undisturbed", kUndisturbedWindow,
       tracking(result.undisturbed, kUndisturbedWindow)},
  };
  for (std::size_t i = 0; i < result.input.step_frames.size(); ++i) {
    const auto s = static_cast<int>(result.input.step_frames[i]);
    figures.push_back({"modification_at_" + std::to_string(s),
                       "total modification of p_ref at step " + std::to_string(s),
                       {s, s},
                       result.modification_at_step[i]});
  }
  return figures;
}

bool agreesToPrintedDigits(double value, std::string_view printed) {
  const std::string text(printed);
  const std::size_t point = text.find('.');
  const int decimals = point == std::string::npos ? 0 : static_cast<int>(text.size() - point - 1);
  return std::abs(value - std::strtod(text.c_str(), nullptr)) <= 0.5 * std::pow(10.0, -decimals);
}

std::vector<Column> lipmExampleColumns(const LipmExampleResult& result) {
  std::vector<Column> columns(1);
  columns[0].name = "frame";
  for (int f = 1; f <= result.input.frames; ++f) columns[0].values.push_back(f);
  const std::pair<const char*, const LipmRun*> runs[] = {{"undisturbed", &result.undisturbed},
                                                         {"disturbed", &result.disturbed},
                                                         {"reactive", &result.reactive}};
  for (const auto& [name, run] : runs) {
    const std::string prefix = std::string(name) + "_";
    columns.push_back({prefix + "p_ref", run->p_ref});
    columns.push_back({prefix + "c", run->c});
    columns.push_back({prefix + "cd", run->cd});
    columns.push_back({prefix + "p", run->p});
  }
  return columns;
}

LinePlot lipmFig2(const LipmExampleResult& result) {
  const std::vector<double> t = timeAxis(result);
  LinePlot plot = figureFrame(result, "Fig. 2: disturbed run without step modification");
  plot.series = {
      {"reference ZMP p_ref", t, result.disturbed.p_ref, false, "black"},
      {"observed ZMP p", t, result.disturbed.p, false, "#d62728"},
      {"observed CoM c", t, result.disturbed.c, false, "#1f77b4"},
      {"undisturbed ZMP p", t, result.undisturbed.p, true, "#ff9896"},
      {"undisturbed CoM c", t, result.undisturbed.c, true, "#aec7e8"},
  };
  return plot;
}

LinePlot lipmFig6(const LipmExampleResult& result) {
  const std::vector<double> t = timeAxis(result);
  const auto frames = static_cast<std::ptrdiff_t>(result.input.frames);
  const std::vector<double> original(result.input.zmp_ref.begin(),
                                     result.input.zmp_ref.begin() + frames);
  LinePlot plot = figureFrame(result, "Fig. 6: reactive run, reference ZMP modified (Theorem 1)");
  plot.series = {
      {"modified reference ZMP p_ref", t, result.reactive.p_ref, false, "black"},
      {"original reference ZMP", t, original, true, "#7f7f7f"},
      {"observed ZMP p", t, result.reactive.p, false, "#d62728"},
      {"observed CoM c", t, result.reactive.c, false, "#1f77b4"},
  };
  return plot;
}

std::string lipmSummaryJson(const LipmExampleResult& result) {
  const LipmExampleInput& in = result.input;
  std::vector<double> steps(in.step_frames.begin(), in.step_frames.end());
  std::string errors = "[";
  for (std::size_t i = 0; i < in.errors.size(); ++i) {
    errors += (i ? ", " : "") + std::string("{\"frame\": ") + std::to_string(in.errors[i].frame) +
              ", \"com\": " + jsonNumber(in.errors[i].com) +
              ", \"zmp\": " + jsonNumber(in.errors[i].zmp) + "}";
  }
  errors += "]";

  JsonObject figures;
  for (const LipmFigure& f : lipmExampleFigures(result)) {
    figures.add(f.key, JsonObject()
                           .add("description", jsonString(f.description))
                           .add("first_frame", f.frames.first)
                           .add("last_frame", f.frames.last)
                           .add("value", f.value)
                           .add("unit", jsonString("m"))
                           .text());
  }
  return JsonObject()
             .add("zmp_ref_source", jsonString(in.zmp_ref_source))
             .add("zmp_ref_samples", static_cast<double>(in.zmp_ref.size()))
             .add("frames", in.frames)
             .add("dt", in.parameters.dt)
             .add("preview", in.parameters.preview)
             .add("step_frames", jsonArray(steps))
             .add("injected_errors", errors)
             .add("figures", figures.text())
             .text() +
         "\n";
}

std::string lipmFiguresTable(const std::vector<LipmFigure>& figures) {
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "  %-46s %-9s %s\n", "figure", "frames", "value [m]");
  out += line;
  for (const LipmFigure& f : figures) {
    std::snprintf(line, sizeof line, "  %-46s %-9s %.10g\n", f.description.c_str(),
                  f.frames.text().c_str(), f.value);
    out += line;
  }
  return out;
}

bool LipmOutputs::plotsRendered() const {
  for (const RenderedPlot& p : plots) {
    if (!p.rendered) return false;
  }
  return !plots.empty();
}

Expected<LipmOutputs> writeLipmExampleOutputs(const LipmExampleResult& result, const fs::path& dir,
                                              const std::optional<fs::path>& gnuplot) {
  if (auto e = createOutputDirectory(dir)) return *e;

  LipmOutputs out{dir / "lipm_example.csv", dir / "summary.json", {}};
  for (const auto& [stem, plot] :
       {std::pair{"fig2", lipmFig2(result)}, std::pair{"fig6", lipmFig6(result)}}) {
    auto rendered = renderPlot(plot, dir, stem, gnuplot);
    if (!rendered) return rendered.error();
    out.plots.push_back(std::move(rendered).value());
  }
  if (auto e = writeCsv(out.csv, lipmExampleColumns(result))) return *e;
  if (auto e = writeTextFile(out.summary, lipmSummaryJson(result))) return *e;
  return out;
}

}  // namespace rstep::experiments
