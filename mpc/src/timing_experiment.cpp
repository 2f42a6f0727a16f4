#include "rstep/mpc/timing_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <thread>

#include "rstep/experiments/report.hpp"
#include "rstep/mpc/mpc_walk.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace rstep::mpc {

namespace ex = rstep::experiments;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string machineDescription() {
  std::string model = "unknown CPU";
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " logical CPUs";
}

/// Calls `report` at most every 0.25 s of wall time (and at the end).
class Throttle {
 public:
  bool due() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return false;
    last_ = now;
    return true;
  }

 private:
  std::chrono::steady_clock::time_point last_{};
};

Expected<TimingSeries> previewEngineSeries(const TimingOptions& o) {
  TimingSeries s;
  s.name = "preview_engine";
  s.description = "WalkingEngine::step (preview control, observer, reactive stepping, IK)";
  // As `rstep walk --plant lipm` with its defaults (experiments::runLipmWalk): reactive
  // stepping and the observer on, no sensor delay.
  EngineParameters parameters = o.engine;
  parameters.modifier.enabled = true;
  parameters.observer_feedback = true;
  parameters.sensors.delay_frames = 0;
  auto engine = WalkingEngine::create(*o.robot, parameters);
  if (!engine) return engine.error();
  sim::LipmPlantParameters plant = sim::plantFor(parameters, *o.robot);
  plant.seed = o.seed;
  auto robot = sim::LipmRobot::create(plant, o.robot->feet, o.pushes, parameters.sensors.pivot);
  if (!robot) return robot.error();
  robot->reset(*engine);
  const double dt = plant.dt;
  const auto frames = static_cast<int>(std::llround(o.duration / dt));
  Side last_support = engine->signals().support;
  Throttle throttle;
  for (int k = 0; k < frames; ++k) {
    // Standing for the first 0.5 s, as `rstep walk` (experiments::WalkOptions::start_time).
    WalkRequest request;
    request.walk = k * dt >= 0.5;
    if (request.walk) {
      request.vx = o.velocity_world.x();
      request.vy = o.velocity_world.y();
    }
    const auto start = std::chrono::steady_clock::now();
    engine->step(request, robot->sensors());
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    robot->advance(*engine);
    const Side support = engine->signals().support;
    s.time_s.push_back(k * dt);
    s.compute_us.push_back(us);
    s.stance_change.push_back(support != last_support);
    last_support = support;
    if (o.on_progress && throttle.due()) o.on_progress(s.name, static_cast<double>(k) / frames);
  }
  s.fell = robot->plant().fell();
  s.fall_time = robot->plant().fallTime();
  return s;
}

struct MpcConfiguration {
  std::string name;
  std::string description;
  double sampling_period;
  int horizon;
  double solve_period;
  double shadow_period;  // > 0: time the shadow MPC (resolve)
  SizePolicy policy;
  bool warm;
  MpcSolver solver = MpcSolver::kDense;
};

Expected<TimingSeries> mpcSeries(const TimingOptions& o, const MpcConfiguration& c) {
  MpcWalkOptions w;
  w.mpc.sampling_period = c.sampling_period;
  w.mpc.horizon = c.horizon;
  w.mpc.size_policy = c.policy;
  w.mpc.solver = c.solver;
  w.solve_period = c.solve_period;
  w.shadow_solve_period = c.shadow_period;
  w.warm_start = c.warm;
  w.velocity = o.velocity_world;
  w.pushes = o.pushes;
  w.seed = o.seed;
  w.duration = o.duration;
  Throttle throttle;
  if (o.on_progress) {
    w.on_progress = [&](double t, int, double duration) {
      if (throttle.due()) o.on_progress(c.name, t / duration);
    };
  }
  auto walk = runMpcWalk(w);
  if (!walk) return walk.error();
  TimingSeries s;
  s.name = c.name;
  s.description = c.description;
  for (const MpcWalkFrame& f : walk->frames) {
    const bool timed = c.shadow_period > 0 ? f.shadow_solved : f.solved;
    if (!timed) continue;
    if (s.variables == 0) {
      s.variables = f.variables;
      s.constraints = f.constraints;
    }
    s.time_s.push_back(f.time);
    s.compute_us.push_back(1e6 * (c.shadow_period > 0 ? f.shadow_solve_time_s : f.solve_time_s));
    s.stance_change.push_back(c.shadow_period > 0 ? f.shadow_stance_changed : f.stance_changed);
  }
  s.fell = walk->summary.fell;
  s.fall_time = walk->summary.fall_time;
  s.failed_solves = walk->summary.failed_solves;
  if (c.shadow_period > 0) s.variables = 2 * (c.horizon + 2);
  return s;
}

std::string us(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, v < 100 ? "%.1f" : "%.0f", v);
  return b;
}

std::string paperFigure(const std::string& name) {
  if (name == "preview_engine") return "0.2-0.4 ms per frame (Fig. 7)";
  if (name.rfind("mpc_10hz", 0) == 0) return "< 1 ms mean (qpOASES)";
  if (name.rfind("mpc_100hz", 0) == 0) return "~2 ms mean, 50-100 ms at stance changes (Fig. 8)";
  return "";
}

}  // namespace

TimingStats timingStats(const std::vector<double>& times, const std::vector<bool>& flags) {
  TimingStats s;
  s.samples = static_cast<int>(times.size());
  s.stance_change_max_us = kNan;
  if (times.empty()) {
    s.mean_us = s.median_us = s.p99_us = s.max_us = kNan;
    return s;
  }
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (const double t : times) sum += t;
  s.mean_us = sum / static_cast<double>(times.size());
  const std::size_t n = sorted.size();
  s.median_us = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  // Nearest rank: the smallest value with at least 99 % of the samples at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
  s.p99_us = sorted[std::max<std::size_t>(rank, 1) - 1];
  s.max_us = sorted.back();
  for (std::size_t i = 0; i < times.size() && i < flags.size(); ++i) {
    if (!flags[i]) continue;
    ++s.stance_changes;
    s.stance_change_max_us =
        std::isnan(s.stance_change_max_us) ? times[i] : std::max(s.stance_change_max_us, times[i]);
  }
  return s;
}

Expected<TimingResult> runTimingExperiment(const TimingOptions& o) {
  if (!std::isfinite(o.duration) || o.duration <= 0 || o.duration > 600) {
    return Error{"--duration", formatValue(o.duration), "must be in (0, 600] (s)"};
  }
  TimingResult result;
  result.options = o;
  result.machine = machineDescription();
  if (o.robot) {
    auto s = previewEngineSeries(o);
    if (!s) return s.error();
    result.series.push_back(std::move(s).value());
  }
  std::vector<MpcConfiguration> configurations;
  for (const SizePolicy policy : {SizePolicy::kFixed, SizePolicy::kVarying}) {
    const std::string p = toString(policy);
    for (const bool warm : {true, false}) {
      if (!warm && !o.cold) continue;
      const std::string suffix = warm ? "" : "_cold";
      const std::string start = warm ? "warm start" : "cold start";
      configurations.push_back({"mpc_10hz_" + p + suffix,
                                "T = 0.1 s, N = 16, every 0.1 s, " + p + " size, " + start, 0.1, 16,
                                0.1, 0.0, policy, warm});
      configurations.push_back({"mpc_100hz_" + p + suffix,
                                "T = 0.01 s, N = 160, every 0.01 s, " + p + " size, " + start, 0.01,
                                160, 0.01, 0.0, policy, warm});
    }
    if (o.resolve) {
      configurations.push_back({"mpc_100hz_resolve_" + p,
                                "T = 0.1 s, N = 16, re-solved every 0.01 s (timed, not applied), " +
                                    p + " size, warm start",
                                0.1, 16, 0.1, 0.01, policy, true});
    }
  }
  configurations.push_back({"mpc_100hz_structured",
                            "T = 0.01 s, N = 160, every 0.01 s, fixed size, Riccati interior point "
                            "(cold)",
                            0.01, 160, 0.01, 0.0, SizePolicy::kFixed, false, MpcSolver::kRiccati});
  for (const MpcConfiguration& c : configurations) {
    auto s = mpcSeries(o, c);
    if (!s) return s.error();
    result.series.push_back(std::move(s).value());
    if (o.on_progress) o.on_progress(c.name, 1.0);
  }
  for (TimingSeries& s : result.series) s.stats = timingStats(s.compute_us, s.stance_change);
  return result;
}

std::string timingJson(const TimingResult& result) {
  ex::JsonObject root;
  for (const TimingSeries& s : result.series) {
    ex::JsonObject o;
    o.add("mean_us", s.stats.mean_us)
        .add("median_us", s.stats.median_us)
        .add("p99_us", s.stats.p99_us)
        .add("max_us", s.stats.max_us)
        .add("stance_change_max_us", s.stats.stance_change_max_us)
        .add("samples", s.stats.samples);
    root.add(s.name, o.text(4));
  }
  return root.text() + "\n";
}

std::string timingTable(const TimingResult& result) {
  std::vector<std::vector<std::string>> rows;
  for (const TimingSeries& s : result.series) {
    std::string size =
        s.variables > 0 ? std::to_string(s.variables) + " x " + std::to_string(s.constraints) : "-";
    std::string note = s.fell ? "fell at " + formatValue(s.fall_time) + " s" : "";
    if (s.failed_solves > 0)
      note += (note.empty() ? "" : ", ") + std::to_string(s.failed_solves) + " failed solves";
    rows.push_back({s.name, size, us(s.stats.mean_us), us(s.stats.median_us), us(s.stats.p99_us),
                    us(s.stats.max_us), us(s.stats.stance_change_max_us),
                    std::to_string(s.stats.samples), paperFigure(s.name), note});
  }
  ex::MarkdownReport md;
  md.table({"configuration", "QP size (vars x rows)", "mean [us]", "median [us]", "p99 [us]",
            "max [us]", "max at stance change [us]", "samples", "paper (i5 1.8 GHz)", "note"},
           rows);
  return md.text();
}

Expected<TimingOutputs> writeTimingOutputs(const TimingResult& result,
                                           const std::filesystem::path& dir,
                                           const std::optional<std::filesystem::path>& gnuplot) {
  if (auto e = ex::createOutputDirectory(dir)) return *e;
  TimingOutputs out;
  if (auto e = ex::writeTextFile(dir / "timing.json", timingJson(result))) return *e;
  out.files.push_back(dir / "timing.json");

  // One CSV of every timed frame: configuration index, time, microseconds, stance change.
  std::vector<ex::Column> columns{
      {"configuration", {}}, {"time_s", {}}, {"compute_us", {}}, {"stance_change", {}}};
  for (std::size_t c = 0; c < result.series.size(); ++c) {
    const TimingSeries& s = result.series[c];
    for (std::size_t i = 0; i < s.time_s.size(); ++i) {
      columns[0].values.push_back(static_cast<double>(c));
      columns[1].values.push_back(s.time_s[i]);
      columns[2].values.push_back(s.compute_us[i]);
      columns[3].values.push_back(s.stance_change[i] ? 1.0 : 0.0);
    }
  }
  if (auto e = ex::writeCsv(dir / "timing.csv", columns)) return *e;
  out.files.push_back(dir / "timing.csv");

  auto plot = [&](const std::string& stem, const std::string& title,
                  const std::vector<std::string>& names) -> std::optional<Error> {
    ex::LinePlot p;
    p.title = title;
    p.x_label = "time [s]";
    p.y_label = "computation time per frame [ms]";
    for (const TimingSeries& s : result.series) {
      if (std::find(names.begin(), names.end(), s.name) == names.end()) continue;
      ex::Series line;
      line.title = s.name;
      line.x = s.time_s;
      for (const double v : s.compute_us) line.y.push_back(v / 1000.0);
      line.line_width = 1.0;
      p.series.push_back(std::move(line));
    }
    for (const sim::Push& push : result.options.pushes) p.markers.push_back({push.time, "push"});
    if (p.series.empty()) return std::nullopt;
    auto r = ex::renderPlot(p, dir, stem, gnuplot);
    if (!r) return r.error();
    out.plots_rendered = r->rendered;
    out.files.push_back(r->rendered ? r->png : r->script);
    return std::nullopt;
  };
  if (auto e = plot("fig7_preview", "Preview walking engine, one frame (cf. paper Fig. 7)",
                    {"preview_engine"})) {
    return *e;
  }
  if (auto e = plot("fig8_mpc", "MPC solve (build + QP) per solve (cf. paper Fig. 8)",
                    {"mpc_10hz_fixed", "mpc_10hz_varying", "mpc_100hz_fixed", "mpc_100hz_varying",
                     "mpc_100hz_fixed_cold", "mpc_100hz_varying_cold", "mpc_100hz_structured"})) {
    return *e;
  }

  ex::MarkdownReport md;
  md.heading(1, "Timing: preview walking engine vs. MPC with automatic footstep placement");
  md.paragraph("Machine: " + result.machine +
               ". Walk: " + formatValue(result.options.velocity_world.x()) + " m/s forward for " +
               formatValue(result.options.duration) +
               " s on the LIPM plant, pushed as in the options (default 0.5 N s forward at 1.6 s). "
               "Times are wall-clock per call; the MPC's include building the QP. The paper "
               "measured on an Intel Core i5 at 1.8 GHz with qpOASES; see docs/mpc.md.");
  md.paragraph(timingTable(result));
  for (const TimingSeries& s : result.series) md.paragraph("- `" + s.name + "`: " + s.description);
  if (out.plots_rendered) {
    md.image("preview engine per frame", "fig7_preview.png");
    md.image("MPC per solve", "fig8_mpc.png");
  }
  if (auto e = ex::writeTextFile(dir / "timing.md", md.text())) return *e;
  out.files.push_back(dir / "timing.md");
  return out;
}

}  // namespace rstep::mpc
