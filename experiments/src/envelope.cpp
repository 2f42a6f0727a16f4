// The push-recovery envelope (envelope.hpp).
#include "rstep/experiments/envelope.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>
#include <utility>

#include "rstep/core/common/validation.hpp"
#include "rstep/experiments/process_group.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/experiments/seed.hpp"

namespace rstep::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The threshold search

int impulseGridSize(double impulse_max, double resolution) {
  return std::max(1, static_cast<int>(std::ceil(impulse_max / resolution - 1e-9)));
}

Expected<ThresholdSearch> findThreshold(double impulse_max, double resolution,
                                        const std::function<Expected<bool>(double)>& survives) {
  ThresholdSearch search;
  const int n = impulseGridSize(impulse_max, resolution);
  search.step = impulse_max / n;
  const auto at = [&](int i) { return i == n ? impulse_max : i * search.step; };
  const auto test = [&](int i) -> Expected<bool> {
    ++search.walks;
    return survives(at(i));
  };
  auto top = test(n);
  if (!top) return top.error();
  if (*top) {
    search.censored = true;
    search.threshold = impulse_max;
    return search;
  }
  int lo = 0;  // survived (the undisturbed walk)
  int hi = n;  // fell
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    auto survived = test(mid);
    if (!survived) return survived.error();
    (*survived ? lo : hi) = mid;
  }
  search.threshold = at(lo);
  return search;
}

// ---------------------------------------------------------------------------------------------
// The LIPM plant

Eigen::Vector2d EnvelopeWalk::force() const {
  return impulse / push_duration *
         Eigen::Vector2d(std::cos(azimuth_deg * kDeg), std::sin(azimuth_deg * kDeg));
}

EnvelopePlant lipmEnvelopePlant(const RobotDescription& description,
                                const EngineParameters& parameters, const WalkOptions& base) {
  EnvelopePlant plant;
  plant.name = "lipm";
  plant.control_period = parameters.preview.dt;
  plant.step_duration = parameters.walking.step_duration;
  plant.speed = base.speed;
  plant.walk = [description, parameters,
                base](const EnvelopeWalk& w) -> Expected<EnvelopeWalkOutcome> {
    WalkOptions options = base;
    options.duration = w.duration;
    options.seed = w.seed;
    options.log = false;
    options.after_fall = 0;
    options.pushes.clear();
    if (w.pushed && w.impulse > 0) {
      sim::Push push;
      push.kind = sim::PushKind::kForce;
      push.time = w.push_time;
      push.duration = w.push_duration;
      push.value = w.force();
      options.pushes.push_back(push);
    }
    options.balance = balanceFactory(w.configuration);
    auto walked = runLipmWalk(description, configured(parameters, w.configuration), options);
    if (!walked) return walked.error();
    EnvelopeWalkOutcome outcome;
    outcome.fell = walked->summary.fell;
    outcome.fall_time = walked->summary.fall_time;
    if (w.footsteps) outcome.footsteps = std::move(walked->footsteps);
    return outcome;
  };
  return plant;
}

// ---------------------------------------------------------------------------------------------
// Options

std::vector<EngineConfiguration> defaultEnvelopeConfigurations() {
  return parseConfigurations("reactive,no_reactive", "--configurations").value();
}

std::optional<Error> validate(const EnvelopeOptions& o) {
  if (o.directions < 1 || o.directions > 360) {
    return valueError("--directions", o.directions, "must be an integer in [1, 360]");
  }
  if (o.phases < 1 || o.phases > 1000) {
    return valueError("--phases", o.phases, "must be an integer in [1, 1000]");
  }
  if (!std::isfinite(o.time) || o.time < 0 || o.time > 3600) {
    return valueError("--time", o.time, "must be in [0, 3600] (s)");
  }
  if (!std::isfinite(o.push_duration) || o.push_duration <= 0 || o.push_duration > 10) {
    return valueError("--push-duration", o.push_duration, "must be in (0, 10] (s)");
  }
  if (!std::isfinite(o.impulse_max) || o.impulse_max <= 0 || o.impulse_max > 100) {
    return valueError("--impulse-max", o.impulse_max, "must be in (0, 100] (N s)");
  }
  if (!std::isfinite(o.resolution) || o.resolution <= 0) {
    return valueError("--resolution", o.resolution, "must be > 0 (N s)");
  }
  if (o.resolution > o.impulse_max) {
    return valueError("--resolution", o.resolution,
                      "must not be coarser than the range: in (0, --impulse-max = " +
                          formatValue(o.impulse_max) + "] (N s)");
  }
  if (impulseGridSize(o.impulse_max, o.resolution) > 100000) {
    return valueError(
        "--resolution", o.resolution,
        "must be >= --impulse-max / 100000 = " + formatValue(o.impulse_max / 1e5) + " (N s)");
  }
  if (!std::isfinite(o.settle) || o.settle <= 0 || o.settle > 600) {
    return valueError("--settle", o.settle, "must be in (0, 600] (s)");
  }
  if (o.jobs < 1 || o.jobs > 64) {
    return valueError("--jobs", o.jobs, "must be an integer in [1, 64] (threads)");
  }
  if (o.seeds < 1 || o.seeds > 100) {
    return valueError("--seeds", o.seeds, "must be an integer in [1, 100] (realisations per cell)");
  }
  const int cells = o.directions * o.phases;
  if (o.scan_cells < 0 || o.scan_cells > cells) {
    return valueError("--scan", o.scan_cells,
                      "must be an integer in [0, " + std::to_string(cells) +
                          "] (cells per configuration: --directions x --phases)");
  }
  if (o.configurations.size() > 16) {
    return valueError("--configurations", static_cast<double>(o.configurations.size()),
                      "at most 16 configurations");
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// The campaign

bool EnvelopeScan::monotone() const {
  bool fallen = false;
  for (std::size_t i = 0; i < fell.size(); ++i) {
    if (fell[i]) fallen = true;
    if (fallen && !fell[i]) return false;
  }
  return true;
}

double EnvelopeScan::firstFall() const {
  for (std::size_t i = 0; i < fell.size(); ++i) {
    if (fell[i]) return impulses[i];
  }
  return kNaN;
}

namespace {

// Cells are stored by (configuration, direction, phase, realisation).
std::size_t cellIndex(const EnvelopeOptions& o, int configuration, int direction, int phase,
                      int realisation) {
  return static_cast<std::size_t>(
      ((configuration * o.directions + direction) * o.phases + phase) * o.seeds + realisation);
}

}  // namespace

const EnvelopeCell& EnvelopeResult::cell(int configuration, int direction, int phase,
                                         int realisation) const {
  return cells[cellIndex(options, configuration, direction, phase, realisation)];
}

double EnvelopeResult::threshold(int configuration, int direction, int phase) const {
  std::vector<double> values;
  for (int r = 0; r < options.seeds; ++r) {
    values.push_back(cell(configuration, direction, phase, r).search.threshold);
  }
  return median(values);
}

namespace {

// The gait phase of the undisturbed walk at time t: the landing whose step contains it.
struct GaitPhase {
  bool found = false;
  Side support = Side::kLeft;
  bool single_support = false;
  double fraction = kNaN;
};

GaitPhase gaitPhaseAt(const std::vector<Footstep>& footsteps, double t, double dt) {
  const auto frame = static_cast<std::int64_t>(std::llround(t / dt));
  for (const Footstep& f : footsteps) {
    if (frame < f.begin_frame || frame >= f.end_frame) continue;
    GaitPhase g;
    g.found = true;
    g.support = f.side;
    g.single_support = frame >= f.ss_begin_frame;
    g.fraction = static_cast<double>(frame - f.begin_frame) /
                 static_cast<double>(f.end_frame - f.begin_frame);
    return g;
  }
  return {};
}

// Which cells are scanned: per configuration, `count` cells spread evenly over its cells (their
// first realisation).
std::vector<int> scannedCells(const EnvelopeOptions& o, int configuration) {
  std::vector<int> cells;
  const int per = o.directions * o.phases;
  // Cell k is the (k * per / count)-th in direction-major order; with at most one scan a
  // direction its phase is advanced by k, so that the scans do not all fall on phase 0.
  for (int k = 0; k < o.scan_cells; ++k) {
    const int i = static_cast<int>((static_cast<long long>(k) * per) / o.scan_cells);
    const int d = i / o.phases;
    const int p = o.scan_cells <= o.directions ? (i % o.phases + k) % o.phases : i % o.phases;
    cells.push_back(static_cast<int>(cellIndex(o, configuration, d, p, 0)));
  }
  return cells;
}

}  // namespace

Expected<EnvelopeResult> runEnvelope(const EnvelopePlant& plant, const EnvelopeOptions& options,
                                     const EnvelopeProgress& progress) {
  if (auto e = validate(options)) return *e;
  if (!plant.walk || !(plant.control_period > 0) || !(plant.step_duration > 0)) {
    return Error{"envelope plant", plant.name,
                 "needs a walk function, a control period and a "
                 "step duration"};
  }
  EnvelopeResult result;
  result.plant = plant.name;
  result.speed = plant.speed;
  result.options = options;
  EnvelopeOptions& o = result.options;
  if (o.configurations.empty()) o.configurations = defaultEnvelopeConfigurations();
  const int nc = static_cast<int>(o.configurations.size());
  const int per = o.directions * o.phases * o.seeds;
  result.stride = 2.0 * plant.step_duration;
  // Every walk lasts as long (the latest push's end + settle), so that the phase does not
  // change how long the robot has to fall.
  result.walk_duration =
      o.time + result.stride * (o.phases - 1) / o.phases + o.push_duration + o.settle;
  const int grid = impulseGridSize(o.impulse_max, o.resolution);

  result.cells.resize(static_cast<std::size_t>(nc * per));
  for (int c = 0; c < nc; ++c) {
    for (int d = 0; d < o.directions; ++d) {
      for (int p = 0; p < o.phases; ++p) {
        for (int r = 0; r < o.seeds; ++r) {
          EnvelopeCell& cell = result.cells[cellIndex(o, c, d, p, r)];
          cell.configuration = c;
          cell.direction = d;
          cell.phase = p;
          cell.realisation = r;
          cell.azimuth_deg = 360.0 * d / o.directions;
          cell.push_time = o.time + result.stride * p / o.phases;
          // The same for every configuration: they are compared on the same noise.
          cell.seed = derivedSeed(
              o.seed, static_cast<std::uint64_t>((r * o.directions + d) * o.phases + p));
        }
      }
    }
  }
  std::vector<int> scan_cells;
  for (int c = 0; c < nc; ++c) {
    for (int i : scannedCells(o, c)) scan_cells.push_back(i);
  }

  // Items: the undisturbed walk of every configuration, every cell, every scan.
  const int n_base = nc;
  const int n_cells = nc * per;
  const int n_items = n_base + n_cells + static_cast<int>(scan_cells.size());
  const auto walkOf = [&](const EnvelopeCell& cell, double impulse) {
    EnvelopeWalk w;
    w.configuration = o.configurations[static_cast<std::size_t>(cell.configuration)];
    w.pushed = impulse > 0;
    w.push_time = cell.push_time;
    w.azimuth_deg = cell.azimuth_deg;
    w.impulse = impulse;
    w.push_duration = o.push_duration;
    w.duration = result.walk_duration;
    w.seed = cell.seed;
    return w;
  };
  // One item's record (text, exact), or an error record.
  const auto runItem = [&](int item) -> std::string {
    if (item < n_base) {
      EnvelopeWalk w;
      w.configuration = o.configurations[static_cast<std::size_t>(item)];
      w.duration = result.walk_duration;
      w.seed = o.seed;
      w.footsteps = true;
      auto walked = plant.walk(w);
      if (!walked) return errorRecord(walked.error());
      std::string record = walked->fell ? "1" : "0";
      for (int p = 0; p < o.phases; ++p) {
        const GaitPhase g = gaitPhaseAt(walked->footsteps, o.time + result.stride * p / o.phases,
                                        plant.control_period);
        record += " " + std::string(g.found ? "1" : "0") + (g.support == Side::kLeft ? "L" : "R") +
                  (g.single_support ? "S" : "D") + " " + exactText(g.fraction);
      }
      return record;
    }
    if (item < n_base + n_cells) {
      const EnvelopeCell& cell = result.cells[static_cast<std::size_t>(item - n_base)];
      auto search =
          findThreshold(o.impulse_max, o.resolution, [&](double impulse) -> Expected<bool> {
            auto walked = plant.walk(walkOf(cell, impulse));
            if (!walked) return walked.error();
            return !walked->fell;
          });
      if (!search) return errorRecord(search.error());
      return exactText(search->threshold) + " " + exactText(search->step) + " " +
             (search->censored ? "1" : "0") + " " + std::to_string(search->walks);
    }
    const EnvelopeCell& cell = result.cells[static_cast<std::size_t>(
        scan_cells[static_cast<std::size_t>(item - n_base - n_cells)])];
    std::string record;
    for (int i = 0; i <= grid; ++i) {
      const double impulse = i == grid ? o.impulse_max : i * (o.impulse_max / grid);
      auto walked = plant.walk(walkOf(cell, impulse));
      if (!walked) return errorRecord(walked.error());
      record += walked->fell ? '1' : '0';
    }
    return record;
  };

  // This process's items (round robin over the ranks), on its threads.
  std::vector<int> mine;
  for (int i = 0; i < n_items; ++i) {
    if (i % ProcessGroup::size() == ProcessGroup::rank()) mine.push_back(i);
  }
  std::vector<std::pair<int, std::string>> records(mine.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards the progress state and the callback
  EnvelopeProgressState state;
  state.total = static_cast<int>(mine.size());
  const int search_walks = 1 + static_cast<int>(std::ceil(std::log2(static_cast<double>(grid))));
  for (const int item : mine) {
    state.walks_bound += item < n_base ? 1 : item < n_base + n_cells ? search_walks : grid + 1;
  }
  const auto worker = [&] {
    for (std::size_t k = next++; k < mine.size() && !failed; k = next++) {
      const int item = mine[k];
      std::string record = runItem(item);
      if (!record.empty() && record[0] == '!') failed = true;
      long long item_walks = 1;
      if (item >= n_base + n_cells) {
        item_walks = grid + 1;
      } else if (item >= n_base && record[0] != '!') {
        item_walks = std::stoll(record.substr(record.rfind(' ') + 1));
      }
      records[k] = {item, std::move(record)};
      const std::lock_guard<std::mutex> lock(mutex);
      ++state.done;
      state.walks += item_walks;
      if (progress) progress(state);
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(1, mine.size())));
  threads.reserve(static_cast<std::size_t>(jobs));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  records.erase(std::remove_if(records.begin(), records.end(),
                               [](const auto& r) { return r.second.empty(); }),
                records.end());

  const std::vector<std::string> all = ProcessGroup::exchange(n_items, records);
  for (const std::string& record : all) {
    if (auto e = recordError(record)) return *e;
  }
  for (const std::string& record : all) {
    if (record.empty()) {
      return Error{"envelope", "an item without a result", "every item must be run (internal)"};
    }
  }

  // Baselines: fell, then per phase the gait phase of every cell of the configuration.
  result.baseline_fell.assign(static_cast<std::size_t>(nc), false);
  for (int c = 0; c < nc; ++c) {
    std::istringstream in(all[static_cast<std::size_t>(c)]);
    std::string fell;
    in >> fell;
    result.baseline_fell[static_cast<std::size_t>(c)] = fell == "1";
    ++result.walks;
    for (int p = 0; p < o.phases; ++p) {
      std::string flags, fraction;
      in >> flags >> fraction;
      for (int d = 0; d < o.directions; ++d) {
        for (int r = 0; r < o.seeds; ++r) {
          EnvelopeCell& cell = result.cells[cellIndex(o, c, d, p, r)];
          cell.support = flags.size() > 1 && flags[1] == 'R' ? Side::kRight : Side::kLeft;
          cell.single_support = flags.size() > 2 && flags[2] == 'S';
          cell.step_fraction = std::strtod(fraction.c_str(), nullptr);
        }
      }
    }
  }
  for (int i = 0; i < n_cells; ++i) {
    std::istringstream in(all[static_cast<std::size_t>(n_base + i)]);
    std::string threshold, step, censored;
    int cell_walks = 0;
    in >> threshold >> step >> censored >> cell_walks;
    ThresholdSearch& s = result.cells[static_cast<std::size_t>(i)].search;
    s.threshold = std::strtod(threshold.c_str(), nullptr);
    s.step = std::strtod(step.c_str(), nullptr);
    s.censored = censored == "1";
    s.walks = cell_walks;
    result.walks += cell_walks;
  }
  for (std::size_t k = 0; k < scan_cells.size(); ++k) {
    const std::string& record = all[static_cast<std::size_t>(n_base + n_cells) + k];
    EnvelopeScan scan;
    scan.cell = scan_cells[k];
    for (int i = 0; i <= grid; ++i) {
      scan.impulses.push_back(i == grid ? o.impulse_max : i * (o.impulse_max / grid));
      scan.fell.push_back(record[static_cast<std::size_t>(i)] == '1');
    }
    result.walks += grid + 1;
    result.scans.push_back(std::move(scan));
  }
  return result;
}

std::vector<DirectionSummary> directionSummaries(const EnvelopeResult& result, int configuration) {
  std::vector<DirectionSummary> out;
  const EnvelopeOptions& o = result.options;
  for (int d = 0; d < o.directions; ++d) {
    DirectionSummary s;
    s.azimuth_deg = 360.0 * d / o.directions;
    for (int p = 0; p < o.phases; ++p) {
      s.thresholds.push_back(result.threshold(configuration, d, p));
    }
    s.median = median(s.thresholds);
    s.min = *std::min_element(s.thresholds.begin(), s.thresholds.end());
    out.push_back(std::move(s));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Outputs

std::string envelopeCsv(const EnvelopeResult& result) {
  std::string text =
      "configuration,azimuth_deg,phase,push_time_s,support_foot,support_phase,step_fraction,"
      "threshold_ns,censored,walks,realisation,seed\n";
  for (const EnvelopeCell& c : result.cells) {
    const std::string fields[] = {
        result.options.configurations[static_cast<std::size_t>(c.configuration)].name,
        formatExact(c.azimuth_deg),
        std::to_string(c.phase),
        formatExact(c.push_time),
        std::isfinite(c.step_fraction) ? (c.support == Side::kLeft ? "left" : "right") : "",
        std::isfinite(c.step_fraction) ? (c.single_support ? "single" : "double") : "",
        csvNumber(c.step_fraction),
        formatExact(c.search.threshold),
        c.search.censored ? "1" : "0",
        std::to_string(c.search.walks),
        std::to_string(c.realisation),
        std::to_string(c.seed)};
    for (std::size_t i = 0; i < std::size(fields); ++i) text += (i ? "," : "") + fields[i];
    text += "\n";
  }
  return text;
}

std::string envelopeScanCsv(const EnvelopeResult& result) {
  std::string text = "configuration,azimuth_deg,phase,push_time_s,impulse_ns,fell\n";
  for (const EnvelopeScan& s : result.scans) {
    const EnvelopeCell& c = result.cells[static_cast<std::size_t>(s.cell)];
    for (std::size_t i = 0; i < s.impulses.size(); ++i) {
      text += result.options.configurations[static_cast<std::size_t>(c.configuration)].name + "," +
              formatExact(c.azimuth_deg) + "," + std::to_string(c.phase) + "," +
              formatExact(c.push_time) + "," + formatExact(s.impulses[i]) + "," +
              (s.fell[i] ? "1" : "0") + "\n";
    }
  }
  return text;
}

std::string envelopeJson(const EnvelopeResult& result) {
  const EnvelopeOptions& o = result.options;
  std::string configurations = "[";
  for (std::size_t c = 0; c < o.configurations.size(); ++c) {
    std::string directions = "[";
    const std::vector<DirectionSummary> summaries = directionSummaries(result, static_cast<int>(c));
    for (std::size_t d = 0; d < summaries.size(); ++d) {
      const DirectionSummary& s = summaries[d];
      directions += std::string(d ? ", " : "") + "{\"azimuth_deg\": " + jsonNumber(s.azimuth_deg) +
                    ", \"thresholds_ns\": " + jsonArray(s.thresholds) +
                    ", \"median_ns\": " + jsonNumber(s.median) +
                    ", \"min_ns\": " + jsonNumber(s.min) + "}";
    }
    directions += "]";
    configurations += std::string(c ? ",\n    " : "\n    ") +
                      "{\"name\": " + jsonString(o.configurations[c].name) +
                      ", \"baseline_fell\": " + (result.baseline_fell[c] ? "true" : "false") +
                      ", \"directions\": " + directions + "}";
  }
  configurations += "\n  ]";
  int non_monotone = 0;
  for (const EnvelopeScan& s : result.scans) non_monotone += s.monotone() ? 0 : 1;
  const double speed[3] = {result.speed.x(), result.speed.y(), result.speed.z()};
  JsonObject json;
  json.add("plant", jsonString(result.plant))
      .add("speed", jsonArray(speed))
      .add("push_duration", o.push_duration)
      .add("time", o.time)
      .add("stride", result.stride)
      .add("phases", static_cast<double>(o.phases))
      .add("directions", static_cast<double>(o.directions))
      .add("impulse_max", o.impulse_max)
      .add("resolution", o.resolution)
      .add("grid_step", o.impulse_max / impulseGridSize(o.impulse_max, o.resolution))
      .add("settle", o.settle)
      .add("walk_duration", result.walk_duration)
      .add("seed", static_cast<double>(o.seed))
      .add("seeds", static_cast<double>(o.seeds))
      .add("walks", static_cast<double>(result.walks))
      .add("scanned_cells", static_cast<double>(result.scans.size()))
      .add("non_monotone_cells", static_cast<double>(non_monotone))
      .add("configurations", configurations);
  return json.text() + "\n";
}

void addEnvelopeTable(MarkdownReport& md, const EnvelopeResult& result) {
  const EnvelopeOptions& o = result.options;
  const auto nc = o.configurations.size();
  // Every configuration's ratio to no_reactive (the engine without step adjustment), if run.
  std::optional<std::size_t> base;
  for (std::size_t c = 0; c < nc; ++c) {
    if (o.configurations[c].name == "no_reactive") base = c;
  }
  std::vector<std::size_t> compared;
  for (std::size_t c = 0; c < nc && base; ++c) {
    if (c != *base) compared.push_back(c);
  }
  std::vector<std::vector<DirectionSummary>> summaries;
  for (std::size_t c = 0; c < nc; ++c)
    summaries.push_back(directionSummaries(result, static_cast<int>(c)));
  std::vector<std::string> header{"azimuth [deg]"};
  for (const EngineConfiguration& c : o.configurations) {
    header.push_back(c.name + " median [N s]");
    header.push_back(c.name + " min [N s]");
  }
  for (std::size_t c : compared) {
    header.push_back("median ratio " + o.configurations[c].name + " / no_reactive");
  }
  const auto ratioText = [](double a, double b) { return b > 0 ? fixed(a / b, 2) : "-"; };
  std::vector<std::vector<std::string>> rows;
  for (std::size_t d = 0; d < static_cast<std::size_t>(o.directions); ++d) {
    std::vector<std::string> row{fixed(summaries[0][d].azimuth_deg, 1)};
    for (std::size_t c = 0; c < nc; ++c) {
      row.push_back(fixed(summaries[c][d].median, 2));
      row.push_back(fixed(summaries[c][d].min, 2));
    }
    for (std::size_t c : compared) {
      row.push_back(ratioText(summaries[c][d].median, summaries[*base][d].median));
    }
    rows.push_back(std::move(row));
  }
  // Over every cell of the configuration.
  std::vector<std::string> all{"all"};
  std::vector<double> medians;
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<double> values;
    for (int d = 0; d < o.directions; ++d) {
      for (int p = 0; p < o.phases; ++p)
        values.push_back(result.threshold(static_cast<int>(c), d, p));
    }
    medians.push_back(median(values));
    all.push_back(fixed(medians.back(), 2));
    all.push_back(fixed(*std::min_element(values.begin(), values.end()), 2));
  }
  for (std::size_t c : compared) all.push_back(ratioText(medians[c], medians[*base]));
  rows.push_back(std::move(all));
  md.table(header, rows);
  for (std::size_t c = 0; c < nc; ++c) {
    if (result.baseline_fell[c]) {
      md.paragraph("Warning: the undisturbed walk of " + o.configurations[c].name +
                   " fell: its thresholds say nothing about pushes.");
    }
  }
  for (std::size_t c : compared) {
    int better = 0, worse = 0, same = 0;
    for (int d = 0; d < o.directions; ++d) {
      for (int p = 0; p < o.phases; ++p) {
        const double a = result.threshold(static_cast<int>(c), d, p);
        const double b = result.threshold(static_cast<int>(*base), d, p);
        const double tie = 0.5 * result.cell(static_cast<int>(c), d, p).search.step;
        (a > b + tie ? better : (a < b - tie ? worse : same))++;
      }
    }
    md.paragraph(
        "Cell by cell against no_reactive (same direction and phase): " + o.configurations[c].name +
        " survives a larger impulse in " + std::to_string(better) + ", a smaller one in " +
        std::to_string(worse) + ", the same in " + std::to_string(same) + " of " +
        std::to_string(o.directions * o.phases) + " cells.");
  }
}

std::string envelopeMarkdown(const EnvelopeResult& result, bool plots_rendered) {
  const EnvelopeOptions& o = result.options;
  MarkdownReport md;
  md.heading(1, "rstep experiment envelope (" + result.plant + ")");
  char setup[900];
  std::snprintf(
      setup, sizeof setup,
      "Walking at (%.3g m/s, %.3g m/s, %.3g rad/s) on the %s plant; a force pulse of "
      "%.4g s on the body from %d directions (azimuth of the force, 0 = pushed "
      "forwards, 180 = from the front) at %d moments of one stride (%.4g s, pushes "
      "from %.4g s); every walk lasts %.4g s (the latest pulse's end + %.4g s). Per "
      "cell, the threshold is the largest impulse survived, found by bisection on a "
      "grid of %.4g N s up to %.4g N s (a threshold of %.4g means it survived the "
      "largest). %lld walks; seed %llu; engine parameters: %s.",
      result.speed.x(), result.speed.y(), result.speed.z(), result.plant.c_str(), o.push_duration,
      o.directions, o.phases, result.stride, o.time, result.walk_duration, o.settle,
      o.impulse_max / impulseGridSize(o.impulse_max, o.resolution), o.impulse_max, o.impulse_max,
      result.walks, static_cast<unsigned long long>(o.seed), o.parameters_source.c_str());
  std::string text = setup;
  if (o.seeds > 1) {
    text += " Every cell was walked with " + std::to_string(o.seeds) +
            " realisations of the sensor noise (--seeds); its threshold is their median.";
  }
  md.paragraph(text);

  addEnvelopeTable(md, result);
  if (plots_rendered) {
    md.image("threshold impulse per direction (median and min over the phases)", "polar.png");
    for (const EngineConfiguration& c : o.configurations) {
      md.image(c.name + ": threshold impulse per direction and phase",
               "heatmap_" + c.name + ".png");
    }
  } else {
    md.paragraph(
        "Plots skipped: gnuplot is not installed (`apt-get install gnuplot-nox`); their "
        "scripts (polar.gp, heatmap_*.gp) were written.");
  }
  if (!result.scans.empty()) {
    int non_monotone = 0;
    std::vector<std::vector<std::string>> scan_rows;
    for (const EnvelopeScan& s : result.scans) {
      const EnvelopeCell& c = result.cells[static_cast<std::size_t>(s.cell)];
      non_monotone += s.monotone() ? 0 : 1;
      int islands = 0;  // survived runs above the first fall
      bool fallen = false, in_island = false;
      for (bool f : s.fell) {
        if (f) {
          fallen = true;
          in_island = false;
        } else if (fallen && !in_island) {
          ++islands;
          in_island = true;
        }
      }
      scan_rows.push_back({o.configurations[static_cast<std::size_t>(c.configuration)].name,
                           fixed(c.azimuth_deg, 1), std::to_string(c.phase),
                           fixed(c.search.threshold, 3), fixed(s.firstFall(), 3),
                           s.monotone() ? "yes" : "no", std::to_string(islands)});
    }
    md.heading(2, "Is survival monotone in the impulse?");
    md.paragraph(std::to_string(result.scans.size()) +
                 " cells were scanned at every impulse of the grid (scan.csv): " +
                 std::to_string(non_monotone) +
                 " are not monotone (a larger impulse survived above one that fell). The "
                 "bisection's threshold then lies in one of the survived ranges, not "
                 "necessarily below the lowest fall.");
    md.table({"configuration", "azimuth [deg]", "phase", "bisection [N s]", "lowest fall [N s]",
              "monotone", "survived ranges above a fall"},
             scan_rows);
  }
  md.paragraph(
      "Every cell: [envelope.csv](envelope.csv); the summary: [envelope.json](envelope.json).");
  return md.text();
}

namespace {

const std::array<const char*, 8> kColours = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                             "#9467bd", "#8c564b", "#e377c2", "#17becf"};

// The polar plot: per configuration its median and min threshold per direction, azimuth 0
// (pushed forwards) at the top, 90 (pushed to the left) to the left, as seen from above.
std::pair<std::string, std::string> polarPlot(const EnvelopeResult& result) {
  const EnvelopeOptions& o = result.options;
  std::string data, plot;
  double largest = 0;
  int index = 0;
  for (std::size_t c = 0; c < o.configurations.size(); ++c) {
    const std::vector<DirectionSummary> summaries = directionSummaries(result, static_cast<int>(c));
    for (int which = 0; which < 2; ++which) {
      data += (index ? "\n\n# " : "# ") + o.configurations[c].name + (which ? " min" : " median") +
              "\n";
      for (std::size_t d = 0; d <= summaries.size(); ++d) {  // closed: the first point again
        const DirectionSummary& s = summaries[d % summaries.size()];
        const double v = which ? s.min : s.median;
        largest = std::max(largest, v);
        data += formatExact(d == summaries.size() ? 360.0 : s.azimuth_deg) + " " + formatExact(v) +
                "\n";
      }
      plot += std::string(index ? ", \\\n     ''" : " 'polar.dat'") + " index " +
              std::to_string(index) + " using 1:2 with linespoints linewidth 2 pointtype 7 " +
              "pointsize 0.8 dashtype " + (which ? "2" : "1") + " linecolor rgb '" +
              kColours[c % kColours.size()] + "' title " +
              gnuplotQuote(o.configurations[c].name + (which ? ": min" : ": median"));
      ++index;
    }
  }
  const double r = largest > 0 ? largest * 1.1 : 1.0;
  std::string s;
  s += "# Written by rstep: draws polar.png from polar.dat. To redraw, run gnuplot on this file.\n";
  s += "set terminal pngcairo size 900,950 noenhanced font 'Sans,12'\nset output 'polar.png'\n";
  s += "set title " +
       gnuplotQuote("Threshold impulse [N s] by push direction (" + result.plant + ")") + "\n";
  s += "set label 'azimuth of the force [deg]: 0 = pushed forwards, 90 = to the left, 180 = "
       "from the front' at screen 0.5, 0.02 center\n";
  s += "set polar\nset angles degrees\nset theta top ccw\nset size square\nunset border\n";
  s += "unset xtics\nunset ytics\nset ttics 0,45\nset rtics axis\nset grid polar 45\n";
  s += "set rrange [0:" + formatExact(r) + "]\nset key above horizontal\n";
  s += "plot" + plot + "\n";
  return {s, data};
}

// The heat map of one configuration: threshold by push time (phase) and direction.
std::pair<std::string, std::string> heatMap(const EnvelopeResult& result, int configuration) {
  const EnvelopeOptions& o = result.options;
  const std::string name = o.configurations[static_cast<std::size_t>(configuration)].name;
  std::string data = "# push_time_s azimuth_deg threshold_ns\n";
  for (int d = 0; d < o.directions; ++d) {
    for (int p = 0; p < o.phases; ++p) {
      const EnvelopeCell& c = result.cell(configuration, d, p);
      data += formatExact(c.push_time) + " " + formatExact(c.azimuth_deg) + " " +
              formatExact(result.threshold(configuration, d, p)) + "\n";
    }
    data += "\n";
  }
  const std::string stem = "heatmap_" + name;
  const double dx = result.stride / o.phases;
  const double dy = 360.0 / o.directions;
  std::string s;
  s += "# Written by rstep: draws " + stem + ".png from " + stem + ".dat.\n";
  s += "set terminal pngcairo size 1000,650 noenhanced font 'Sans,12'\nset output '" + stem +
       ".png'\n";
  s += "set title " +
       gnuplotQuote(name + " (" + result.plant +
                    "): threshold impulse [N s] by push start and direction") +
       "\n";
  s += "set xlabel 'push start [s] (one stride)'\nset ylabel 'azimuth of the force [deg] "
       "(0 = pushed forwards, 180 = from the front)'\n";
  s += "set xrange [" + formatExact(o.time - dx / 2) + ":" +
       formatExact(o.time + result.stride - dx / 2) + "]\n";
  s += "set yrange [" + formatExact(-dy / 2) + ":" + formatExact(360 - dy / 2) + "]\n";
  s += "set ytics 0," + formatExact(dy) + "\nset cbrange [0:" + formatExact(o.impulse_max) +
       "]\nset cblabel 'threshold [N s]'\nset palette defined (0 '#b2182b', 0.5 '#fddbc7', 1 "
       "'#2166ac')\n";
  s += "plot '" + stem +
       ".dat' using 1:2:3 with image notitle, '' using 1:2:(sprintf('%.2f', "
       "$3)) with labels font ',8' notitle\n";
  return {s, data};
}

}  // namespace

Expected<EnvelopeOutputs> writeEnvelopeOutputs(
    const EnvelopeResult& result, const std::filesystem::path& dir,
    const std::optional<std::filesystem::path>& gnuplot) {
  if (auto e = createOutputDirectory(dir)) return *e;
  EnvelopeOutputs outputs;
  outputs.plots_rendered = gnuplot.has_value();
  if (auto e = writeTextFile(dir / "envelope.csv", envelopeCsv(result))) return *e;
  outputs.files.push_back(dir / "envelope.csv");
  if (!result.scans.empty()) {
    if (auto e = writeTextFile(dir / "scan.csv", envelopeScanCsv(result))) return *e;
    outputs.files.push_back(dir / "scan.csv");
  }
  const auto render = [&](const std::pair<std::string, std::string>& plot,
                          const std::string& stem) -> std::optional<Error> {
    auto rendered = renderGnuplot(plot.first, plot.second, dir, stem, gnuplot);
    if (!rendered) return rendered.error();
    outputs.files.push_back(rendered->rendered ? rendered->png : rendered->script);
    outputs.plots_rendered = outputs.plots_rendered && rendered->rendered;
    return std::nullopt;
  };
  if (auto e = render(polarPlot(result), "polar")) return *e;
  for (std::size_t c = 0; c < result.options.configurations.size(); ++c) {
    if (auto e = render(heatMap(result, static_cast<int>(c)),
                        "heatmap_" + result.options.configurations[c].name)) {
      return *e;
    }
  }
  if (auto e =
          writeTextFile(dir / "envelope.md", envelopeMarkdown(result, outputs.plots_rendered))) {
    return *e;
  }
  outputs.files.push_back(dir / "envelope.md");
  // Last: envelope.json is there only when everything else is.
  if (auto e = writeTextFile(dir / "envelope.json", envelopeJson(result))) return *e;
  outputs.files.push_back(dir / "envelope.json");
  return outputs;
}

}  // namespace rstep::experiments
