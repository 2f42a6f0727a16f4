// The trial experiments on the MuJoCo Nao (mujoco_experiment.hpp).
#include "rstep/experiments/mujoco_experiment.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>
#include <utility>

#include "rstep/core/common/validation.hpp"
#include "rstep/experiments/process_group.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/experiments/seed.hpp"
#include "rstep/experiments/trial_statistics.hpp"

namespace rstep::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;

std::optional<Error> checkRange(const std::string& name, double value, double lo, double hi,
                                bool open_lo, const std::string& unit) {
  if (!std::isfinite(value) || value < lo || value > hi || (open_lo && value == lo)) {
    return valueError(name, value,
                      std::string("must be in ") + (open_lo ? "(" : "[") + formatValue(lo) + ", " +
                          formatValue(hi) + "] (" + unit + ")");
  }
  return std::nullopt;
}

// A uniform number in [0, 1) from 53 bits of the trial's generator (portable, unlike
// std::uniform_real_distribution).
double uniform01(std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  return static_cast<double>(generator() >> 11) * 0x1.0p-53;
}

std::string percent(double rate) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * rate);
  return buffer;
}

// A trial's result as a record for the other ranks (ProcessGroup): every field the outputs
// read, exactly. The log and the video stay with the rank that ran the trial (rank 0).
std::string trialRecord(const TrialResult& t) {
  const WalkSummary& w = t.summary.walk;
  const MujocoWalkSummary& m = t.summary;
  const auto x = [](double v) { return exactText(v); };
  const auto i = [](long long v) { return std::to_string(v); };
  return joinFields({i(t.index),
                     i(t.configuration),
                     std::to_string(t.seed),
                     x(t.draw),
                     x(t.disturbance_time),
                     x(t.hit_time),
                     x(t.impulse),
                     x(t.momentum_at_hit),
                     x(t.azimuth_deg),
                     x(t.beam_x),
                     x(t.beam_y),
                     i(w.fell),
                     x(w.fall_time),
                     w.fall_reason,
                     x(w.duration),
                     i(w.steps),
                     i(w.modified_steps),
                     x(w.max_zmp_error),
                     x(w.max_com_error),
                     x(w.average_speed.x()),
                     x(w.average_speed.y()),
                     x(w.average_speed.z()),
                     i(w.ik_clamped_frames),
                     i(w.nonfinite_frames),
                     m.fall_body,
                     x(m.max_tilt),
                     x(m.applied_impulse_world.x()),
                     x(m.applied_impulse_world.y()),
                     x(m.applied_impulse_world.z()),
                     joinFields(m.pushes, '\x1d'),
                     i(m.pendulum.released),
                     i(m.pendulum.hit_time.has_value()),
                     x(m.pendulum.hit_time.value_or(0)),
                     x(m.pendulum.momentum_at_hit),
                     x(m.pendulum.impulse_on_robot),
                     i(m.video_frames)});
}

std::optional<TrialResult> trialFromRecord(const std::string& record) {
  const std::vector<std::string> f = splitFields(record);
  if (f.size() != 36) return std::nullopt;
  std::size_t k = 0;
  const auto x = [&] { return std::strtod(f[k++].c_str(), nullptr); };
  const auto i = [&] { return std::stoll(f[k++]); };
  TrialResult t;
  t.index = static_cast<int>(i());
  t.configuration = static_cast<int>(i());
  t.seed = std::stoull(f[k++]);
  t.draw = x();
  t.disturbance_time = x();
  t.hit_time = x();
  t.impulse = x();
  t.momentum_at_hit = x();
  t.azimuth_deg = x();
  t.beam_x = x();
  t.beam_y = x();
  WalkSummary& w = t.summary.walk;
  w.fell = i() != 0;
  w.fall_time = x();
  w.fall_reason = f[k++];
  w.duration = x();
  w.steps = static_cast<int>(i());
  w.modified_steps = i();
  w.max_zmp_error = x();
  w.max_com_error = x();
  w.average_speed.x() = x();
  w.average_speed.y() = x();
  w.average_speed.z() = x();
  w.ik_clamped_frames = static_cast<int>(i());
  w.nonfinite_frames = static_cast<int>(i());
  MujocoWalkSummary& m = t.summary;
  m.fall_body = f[k++];
  m.max_tilt = x();
  m.applied_impulse_world.x() = x();
  m.applied_impulse_world.y() = x();
  m.applied_impulse_world.z() = x();
  const std::string pushes = f[k++];
  if (!pushes.empty()) m.pushes = splitFields(pushes, '\x1d');
  m.pendulum.released = i() != 0;
  const bool hit = i() != 0;
  const double hit_time = x();
  if (hit) m.pendulum.hit_time = hit_time;
  m.pendulum.momentum_at_hit = x();
  m.pendulum.impulse_on_robot = x();
  m.video_frames = static_cast<int>(i());
  return t;
}

}  // namespace

const char* trialExperimentName(TrialExperiment experiment) {
  switch (experiment) {
    case TrialExperiment::kPush:
      return "push";
    case TrialExperiment::kPendulum:
      return "pendulum";
    case TrialExperiment::kBeam:
      return "beam";
  }
  return "";
}

std::optional<TrialExperiment> parseTrialExperiment(const std::string& name) {
  for (TrialExperiment e :
       {TrialExperiment::kPush, TrialExperiment::kPendulum, TrialExperiment::kBeam}) {
    if (name == trialExperimentName(e)) return e;
  }
  return std::nullopt;
}

const char* beamLayoutName(BeamLayout layout) {
  return layout == BeamLayout::kOneFoot ? "one-foot" : "both-feet";
}

std::vector<TrialConfiguration> trialConfigurations(TrialExperiment experiment) {
  return parseConfigurations(experiment == TrialExperiment::kBeam
                                 ? "reactive,no_reactive,no_observer"
                                 : "reactive,no_reactive",
                             "configurations")
      .value();
}

TrialExperimentOptions resolveDefaults(const TrialExperimentOptions& options,
                                       const EngineParameters& parameters) {
  TrialExperimentOptions o = options;
  if (o.configurations.empty()) o.configurations = trialConfigurations(o.experiment);
  if (!o.trials) {
    o.trials = o.experiment == TrialExperiment::kPendulum ? 30 : 10;
  }
  if (!o.window) o.window = 2.0 * parameters.walking.step_duration;
  const bool one_foot = o.beam_layout == BeamLayout::kOneFoot;
  if (!o.beam_length) o.beam_length = one_foot ? 0.06 : 1.0;
  if (!o.beam_y) o.beam_y = one_foot ? parameters.walking.lateral_distance : 0.0;
  if (!o.duration) {
    switch (o.experiment) {
      case TrialExperiment::kPush:
        o.duration = o.push_time + *o.window + 3.5;
        break;
      case TrialExperiment::kPendulum:
        o.duration = o.pendulum_time + *o.window + 4.0;
        break;
      case TrialExperiment::kBeam: {
        const double farthest = o.beam_x + *o.window * o.beam_speed;
        o.duration = o.beam_speed > 0 ? 0.5 + (farthest + 0.2) / o.beam_speed + 3.0 : 10.0;
        o.duration = std::min(*o.duration, 3600.0);
        break;
      }
    }
  }
  return o;
}

MujocoWalkOptions trialWalkOptions(const TrialExperimentOptions& o, int index, double* draw) {
  const std::vector<TrialConfiguration> configurations =
      o.configurations.empty() ? trialConfigurations(o.experiment) : o.configurations;
  const TrialConfiguration& c =
      configurations[static_cast<std::size_t>(index) % configurations.size()];
  const std::uint64_t seed = derivedSeed(o.seed, static_cast<std::uint64_t>(index));
  const double u = uniform01(seed);
  if (draw != nullptr) *draw = u;
  const double window = o.window.value_or(0.5);
  MujocoWalkOptions w;
  w.duration = o.duration.value_or(10.0);
  w.reactive = c.reactive;
  w.observer = c.observer;
  w.balance = balanceFactory(c);
  w.seed = seed;
  w.noise = o.noise;
  w.profile = o.profile;
  w.torque_scale = o.torque_scale;
  w.model_override = o.model_override;
  w.log = false;
  switch (o.experiment) {
    case TrialExperiment::kPush: {
      w.speed = {o.push_speed, 0.0, 0.0};
      mujoco::Push p;
      p.start = o.push_time + u * window;
      p.force_world = o.push_force * Eigen::Vector3d(std::cos(o.push_azimuth_deg * kDeg),
                                                     std::sin(o.push_azimuth_deg * kDeg), 0.0);
      p.duration = o.push_duration;
      w.pushes = {p};
      break;
    }
    case TrialExperiment::kPendulum: {
      w.speed = Eigen::Vector3d::Zero();  // walking in place
      mujoco::PendulumRelease r;
      r.time = o.pendulum_time + u * window;
      r.momentum = o.pendulum_momentum;
      r.azimuth = std::remainder(o.pendulum_azimuth_deg * kDeg, 2.0 * std::numbers::pi);
      w.pendulum = r;
      break;
    }
    case TrialExperiment::kBeam: {
      w.speed = {o.beam_speed, 0.0, 0.0};
      mujoco::BeamOptions b;
      b.center_world = {o.beam_x + u * window * o.beam_speed, o.beam_y.value_or(0.0)};
      b.length = o.beam_length.value_or(1.0);
      w.beam = b;
      break;
    }
  }
  return w;
}

std::optional<Error> validate(const TrialExperimentOptions& in,
                              const EngineParameters& parameters) {
  if (in.trials && (*in.trials < 1 || *in.trials > 10000)) {
    return valueError("--trials", *in.trials,
                      "must be an integer in [1, 10000] (per configuration)");
  }
  if (in.jobs < 1 || in.jobs > 64) {
    return valueError("--jobs", in.jobs, "must be an integer in [1, 64] (threads)");
  }
  if (in.duration) {
    if (auto e = checkRange("--duration", *in.duration, 0, 3600, true, "s")) return e;
  }
  if (in.window) {
    if (auto e = checkRange("--window", *in.window, 0, 10, false, "s")) return e;
  }
  if (auto e = validate(parameters)) return e;
  const TrialExperimentOptions o = resolveDefaults(in, parameters);
  const double window = *o.window;
  const double duration = *o.duration;
  switch (o.experiment) {
    case TrialExperiment::kPush:
      if (auto e = checkRange("--speed", o.push_speed, -1, 1, false, "m/s")) return e;
      if (auto e = checkRange("--push-force", o.push_force, 0, 1000, true, "N")) return e;
      if (auto e = checkRange("--push-duration", o.push_duration, 0, 10, true, "s")) return e;
      if (auto e = checkRange("--azimuth", o.push_azimuth_deg, -360, 360, false, "deg")) return e;
      if (auto e = checkRange("--time", o.push_time, 0, std::max(0.0, duration - window), false,
                              "s: the latest push, time + --window, must start within "
                              "--duration = " +
                                  formatValue(duration) + " s")) {
        return e;
      }
      break;
    case TrialExperiment::kPendulum:
      if (auto e = checkRange("--azimuth", o.pendulum_azimuth_deg, -360, 360, false, "deg")) {
        return e;
      }
      if (auto e = checkRange("--time", o.pendulum_time, 0, std::max(0.0, duration - window), false,
                              "s: the latest release, time + --window, must be within "
                              "--duration = " +
                                  formatValue(duration) + " s")) {
        return e;
      }
      if (!std::isfinite(o.pendulum_momentum) || o.pendulum_momentum <= 0) {
        return valueError("--momentum", o.pendulum_momentum, "must be > 0 (N s)");
      }
      break;
    case TrialExperiment::kBeam:
      if (auto e = checkRange("--speed", o.beam_speed, 0, 1, true, "m/s")) return e;
      if (auto e = checkRange("--beam-x", o.beam_x, 0, 10, false, "m")) return e;
      if (auto e = checkRange("--beam-length", *o.beam_length, 0, 10, true, "m")) return e;
      if (auto e = checkRange("--beam-y", *o.beam_y, -10, 10, false, "m")) return e;
      break;
  }
  // What the simulation checks itself (e.g. the pendulum's largest momentum), for the first
  // trial of every configuration (the others differ only in their draw).
  const int configurations = static_cast<int>(o.configurations.size());
  for (int i = 0; i < configurations; ++i) {
    const MujocoWalkOptions walk = trialWalkOptions(o, i);
    auto so = simulationOptions(walk);
    if (!so) {
      const Error& e = so.error();
      if (e.parameter == "mujoco.pendulum_release.momentum") {
        return Error{"--momentum", e.value, e.allowed};
      }
      return e;
    }
  }
  return std::nullopt;
}

Expected<TrialExperimentResult> runTrialExperiment(const RobotDescription& description,
                                                   const EngineParameters& parameters,
                                                   const TrialExperimentOptions& options,
                                                   const TrialProgress& progress) {
  if (auto e = validate(options, parameters)) return *e;
  TrialExperimentResult result;
  result.options = resolveDefaults(options, parameters);
  const TrialExperimentOptions& o = result.options;
  result.configurations = o.configurations;
  const int n = static_cast<int>(result.configurations.size());
  const int total = *o.trials * n;
  result.trials.resize(static_cast<std::size_t>(total));

  std::mutex mutex;  // guards finished, first_error and the progress callback
  int finished = 0;
  int local_total = total;  // the trials this rank runs
  std::optional<Error> first_error;
  std::atomic<bool> failed{false};
  // One trial: its walk, its summary (and for the first of each configuration, its log).
  const auto run = [&](int index, bool with_video) {
    TrialResult trial;
    trial.index = index;
    trial.configuration = index % n;
    MujocoWalkOptions walk = trialWalkOptions(o, index, &trial.draw);
    trial.seed = walk.seed;
    walk.log = index < n;
    if (with_video) {
      trial.video =
          *o.video_dir /
          ("video_" + result.configurations[static_cast<std::size_t>(trial.configuration)].name +
           ".mp4");
      walk.video = trial.video;
    }
    const TrialConfiguration& c =
        result.configurations[static_cast<std::size_t>(trial.configuration)];
    auto walked = runMujocoWalk(description, configured(parameters, c), walk);
    if (!walked) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!first_error) first_error = walked.error();
      failed = true;
      return;
    }
    trial.summary = walked->summary;
    const MujocoWalkSummary& s = trial.summary;
    trial.disturbance_time = kNaN;
    trial.hit_time = kNaN;
    trial.momentum_at_hit = kNaN;
    trial.azimuth_deg = kNaN;
    trial.beam_x = kNaN;
    trial.beam_y = kNaN;
    trial.impulse = kNaN;
    if (!walk.pushes.empty()) {
      trial.disturbance_time = walk.pushes.front().start;
      trial.hit_time = walk.pushes.front().start;
      trial.impulse = s.applied_impulse_world.norm();
      const Eigen::Vector3d& j = s.applied_impulse_world;
      trial.azimuth_deg = std::atan2(j.y(), j.x()) / kDeg;
    }
    if (walk.pendulum) {
      trial.disturbance_time = walk.pendulum->time;
      if (s.pendulum.hit_time) trial.hit_time = *s.pendulum.hit_time;
      trial.impulse = s.pendulum.impulse_on_robot;
      trial.momentum_at_hit = s.pendulum.momentum_at_hit;
      trial.azimuth_deg = walk.pendulum->azimuth / kDeg;
    }
    if (walk.beam) {
      trial.beam_x = walk.beam->center_world.x();
      trial.beam_y = walk.beam->center_world.y();
    }
    if (walk.log) trial.log = std::move(walked).value();
    const std::lock_guard<std::mutex> lock(mutex);
    result.trials[static_cast<std::size_t>(index)] = std::move(trial);
    ++finished;
    if (progress) {
      progress(result.trials[static_cast<std::size_t>(index)], finished, local_total);
    }
  };

  // The trials of this rank (ProcessGroup): the first of each configuration (with its log and
  // video) on rank 0, the others round robin. Workers take them in index order; with a video,
  // the first trial of each configuration renders on this thread (OpenGL through GLFW: one
  // thread) meanwhile.
  const bool video = o.video_dir.has_value();
  const auto owner = [&](int i) { return i < n ? 0 : i % ProcessGroup::size(); };
  std::vector<int> mine;
  for (int i = video ? n : 0; i < total; ++i) {
    if (owner(i) == ProcessGroup::rank()) mine.push_back(i);
  }
  local_total =
      static_cast<int>(mine.size()) + (video && ProcessGroup::isRoot() ? std::min(n, total) : 0);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t k = next++; k < mine.size() && !failed; k = next++) run(mine[k], false);
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(o.jobs));
  for (int j = 0; j < o.jobs; ++j) threads.emplace_back(worker);
  if (video && ProcessGroup::isRoot()) {
    for (int i = 0; i < std::min(n, total) && !failed; ++i) run(i, true);
  }
  for (std::thread& t : threads) t.join();

  // Every rank gets every trial; the records are exact, so a trial reads the same on every rank.
  std::vector<std::pair<int, std::string>> records;
  if (first_error) {
    records.emplace_back(0, errorRecord(*first_error));
  } else {
    for (int i = 0; i < total; ++i) {
      if (owner(i) == ProcessGroup::rank()) {
        records.emplace_back(i, trialRecord(result.trials[static_cast<std::size_t>(i)]));
      }
    }
  }
  const std::vector<std::string> all = ProcessGroup::exchange(total, records);
  for (const std::string& record : all) {
    if (auto e = recordError(record)) return *e;
  }
  for (int i = 0; i < total; ++i) {
    if (owner(i) == ProcessGroup::rank()) continue;
    std::optional<TrialResult> t = trialFromRecord(all[static_cast<std::size_t>(i)]);
    if (!t) return Error{"trial " + std::to_string(i), "no result", "every trial must run"};
    result.trials[static_cast<std::size_t>(i)] = std::move(*t);
  }

  for (int c = 0; c < n; ++c) {
    ConfigurationOutcome outcome;
    outcome.configuration = result.configurations[static_cast<std::size_t>(c)];
    for (const TrialResult& t : result.trials) {
      if (t.configuration != c) continue;
      ++outcome.trials;
      if (t.summary.walk.fell) ++outcome.falls;
    }
    outcome.fall_rate_ci95 = wilsonInterval(outcome.falls, outcome.trials);
    result.outcomes.push_back(outcome);
  }
  // The first two (by default reactive and no_reactive).
  if (result.outcomes.size() >= 2) {
    result.fisher_p = fisherExactTwoSided(result.outcomes[0].falls, result.outcomes[0].trials,
                                          result.outcomes[1].falls, result.outcomes[1].trials);
  }
  return result;
}

std::string trialsCsv(const TrialExperimentResult& result) {
  std::string text =
      "index,configuration,seed,draw,disturbance_time,hit_time,impulse,momentum_at_hit,"
      "azimuth_deg,beam_x,beam_y,fell,fall_time,fall_reason,fall_body,steps,modified_steps,"
      "max_tilt,average_speed_x,duration\n";
  for (const TrialResult& t : result.trials) {
    const WalkSummary& w = t.summary.walk;
    const std::string fields[] = {
        std::to_string(t.index),
        result.configurations[static_cast<std::size_t>(t.configuration)].name,
        std::to_string(t.seed),
        csvNumber(t.draw),
        csvNumber(t.disturbance_time),
        csvNumber(t.hit_time),
        csvNumber(t.impulse),
        csvNumber(t.momentum_at_hit),
        csvNumber(t.azimuth_deg),
        csvNumber(t.beam_x),
        csvNumber(t.beam_y),
        w.fell ? "1" : "0",
        w.fell ? csvNumber(w.fall_time) : "",
        w.fell ? w.fall_reason : "",
        w.fell ? t.summary.fall_body : "",
        std::to_string(w.steps),
        std::to_string(w.modified_steps),
        csvNumber(t.summary.max_tilt),
        csvNumber(w.average_speed.x()),
        csvNumber(w.duration)};
    for (std::size_t i = 0; i < std::size(fields); ++i) {
      text += (i ? "," : "") + fields[i];
    }
    text += "\n";
  }
  return text;
}

std::string resultsJson(const TrialExperimentResult& result) {
  std::string configurations = "[";
  for (std::size_t i = 0; i < result.outcomes.size(); ++i) {
    const ConfigurationOutcome& c = result.outcomes[i];
    configurations +=
        std::string(i ? ", " : "") + "{\"name\": " + jsonString(c.configuration.name) +
        ", \"trials\": " + std::to_string(c.trials) + ", \"falls\": " + std::to_string(c.falls) +
        ", \"fall_rate_ci95\": " + jsonArray(std::span<const double>(c.fall_rate_ci95)) + "}";
  }
  configurations += "]";
  JsonObject json;
  json.add("experiment", jsonString(trialExperimentName(result.options.experiment)))
      .add("configurations", configurations)
      .add("fisher_p", result.fisher_p);
  return json.text() + "\n";
}

namespace {

std::string setupText(const TrialExperimentOptions& o) {
  char buffer[600];
  const double window = o.window.value_or(0);
  switch (o.experiment) {
    case TrialExperiment::kPush:
      std::snprintf(buffer, sizeof buffer,
                    "Walking at vx = %.3g m/s; a force of %.4g N for %.4g s (%.4g N s) on the "
                    "torso towards azimuth %.4g deg (180: from the front), starting at a time "
                    "drawn per trial in [%.4g, %.4g) s (one step cycle).",
                    o.push_speed, o.push_force, o.push_duration, o.push_force * o.push_duration,
                    o.push_azimuth_deg, o.push_time, o.push_time + window);
      break;
    case TrialExperiment::kPendulum:
      std::snprintf(buffer, sizeof buffer,
                    "Walking in place; a pendulum (1 kg bob, 0.5 m) released at a time drawn "
                    "per trial in [%.4g, %.4g) s hits the chest with %.4g N s from azimuth "
                    "%.4g deg (180: from the front).",
                    o.pendulum_time, o.pendulum_time + window, o.pendulum_momentum,
                    o.pendulum_azimuth_deg);
      break;
    case TrialExperiment::kBeam:
      std::snprintf(buffer, sizeof buffer,
                    "Walking at vx = %.3g m/s towards a 5 mm x 5 mm beam lying across the path "
                    "(layout %s: %.3g m long, centre y = %.3g m), its centre x drawn per trial "
                    "in [%.4g, %.4g) m (one step cycle of walking).",
                    o.beam_speed, beamLayoutName(o.beam_layout), o.beam_length.value_or(0),
                    o.beam_y.value_or(0), o.beam_x, o.beam_x + window * o.beam_speed);
      break;
  }
  return buffer;
}

// What the paper reports for the experiment (section VI), per configuration.
std::string paperOutcome(TrialExperiment e, BeamLayout layout, const std::string& name) {
  switch (e) {
    case TrialExperiment::kPush:
      return name == "reactive" ? "recovers (one trial, simulation)"
                                : "falls at once (one trial, simulation)";
    case TrialExperiment::kPendulum:
      return name == "reactive" ? "0/30" : "11/30";
    case TrialExperiment::kBeam:
      if (layout == BeamLayout::kOneFoot) {
        return name == "no_observer" ? "10/10" : (name == "reactive" ? "0/10" : "-");
      }
      return name == "no_reactive" ? "every trial"
                                   : (name == "reactive" ? "none (steps back)" : "-");
  }
  return "-";
}

}  // namespace

std::string resultsMarkdown(const TrialExperimentResult& result, bool plots_rendered) {
  const TrialExperimentOptions& o = result.options;
  MarkdownReport md;
  md.heading(1, std::string("rstep experiment ") + trialExperimentName(o.experiment))
      .paragraph(setupText(o) + " " + std::to_string(*o.trials) +
                 " trials per configuration, alternating (trial i uses configuration i mod " +
                 std::to_string(result.configurations.size()) + "), seed " +
                 std::to_string(o.seed) + ", " + formatValue(o.duration.value_or(0)) +
                 " s per trial; engine parameters: " + o.parameters_source +
                 "; the simulated Nao in MuJoCo 2.2.2 (docs/experiments.md).");
  std::vector<std::vector<std::string>> rows;
  for (const ConfigurationOutcome& c : result.outcomes) {
    rows.push_back({c.configuration.name, std::to_string(c.trials), std::to_string(c.falls),
                    percent(c.trials ? double(c.falls) / c.trials : 0.0),
                    "[" + percent(c.fall_rate_ci95[0]) + ", " + percent(c.fall_rate_ci95[1]) + "]",
                    paperOutcome(o.experiment, o.beam_layout, c.configuration.name)});
  }
  md.table(
      {"configuration", "trials", "falls", "fall rate", "95 % Wilson interval", "paper (falls)"},
      rows);
  char p[64];
  std::snprintf(p, sizeof p, "%.3g", result.fisher_p);
  const std::string test = result.configurations.size() >= 2
                               ? "Fisher's exact test, two-sided, " +
                                     result.configurations[0].name + " against " +
                                     result.configurations[1].name + ": p = " + p + ". "
                               : std::string();
  md.paragraph(test + "Every trial: [trials.csv](trials.csv).");
  for (const TrialConfiguration& c : result.configurations) {
    const std::string stem = "fig9_" + c.name;
    if (plots_rendered) {
      md.image(c.name + ": measured and observed CoM x around the disturbance", stem + ".png");
    }
  }
  if (!plots_rendered) {
    md.paragraph(
        "Plots skipped: gnuplot is not installed (`apt-get install gnuplot-nox`); their "
        "scripts (fig9_*.gp) were written.");
  }
  return md.text();
}

Expected<TrialOutputs> writeTrialOutputs(const TrialExperimentResult& result,
                                         const std::filesystem::path& dir,
                                         const std::optional<std::filesystem::path>& gnuplot) {
  if (auto e = createOutputDirectory(dir)) return *e;
  TrialOutputs outputs;
  outputs.plots_rendered = gnuplot.has_value();
  if (auto e = writeTextFile(dir / "trials.csv", trialsCsv(result))) return *e;
  outputs.files.push_back(dir / "trials.csv");

  // Fig. 9: the first trial of each configuration, measured and observed CoM x around the hit.
  for (const TrialResult& t : result.trials) {
    if (!t.log) continue;
    const std::string& name = result.configurations[static_cast<std::size_t>(t.configuration)].name;
    const MujocoWalkResult& log = *t.log;
    auto walk = writeMujocoWalkOutputs(log, dir / ("trial_" + name), gnuplot);
    if (!walk) return walk.error();
    outputs.files.push_back(dir / ("trial_" + name));
    outputs.plots_rendered = outputs.plots_rendered && walk->plots_rendered;

    LinePlot plot;
    plot.title = "Trial " + std::to_string(t.index) + " (" + name + "): CoM x, world frame" +
                 (t.summary.walk.fell ? " (fell)" : "");
    plot.x_label = "time [s]";
    plot.y_label = "CoM x [m]";
    const bool has_hit = std::isfinite(t.hit_time);
    // Around the hit; the whole run when there is none (the beam) or the run ended before it.
    const bool around = has_hit && !log.rows.empty() && log.rows.back().signals.time > t.hit_time;
    const double from = around ? t.hit_time - 1.0 : -1e9;
    // Until the fall: tipped over, the engine's estimates are meaningless
    // (they run away by metres) and would hide the part that matters.
    double to = around ? t.hit_time + 2.5 : 1e9;
    if (t.summary.walk.fell) to = std::min(to, t.summary.walk.fall_time);
    Series measured{"measured CoM", {}, {}, true, "#8c564b", 2.0};
    Series observed{"observed CoM", {}, {}, false, "#d62728", 2.0};
    Series truth{"true CoM (simulation)", {}, {}, false, "black", 1.0};
    for (const WalkRow& r : log.rows) {
      const double time = r.signals.time;
      if (time < from || time > to) continue;
      measured.x.push_back(time);
      measured.y.push_back(r.signals.com_measured.x());
      observed.x.push_back(time);
      observed.y.push_back(r.signals.com_observed.x());
      truth.x.push_back(time);
      truth.y.push_back(r.com_true.x());
    }
    plot.series = {measured, observed, truth};
    if (around) plot.markers.push_back({t.hit_time, "hit", "red"});
    if (t.summary.walk.fell) plot.markers.push_back({t.summary.walk.fall_time, "fall", "black"});
    auto rendered = renderPlot(plot, dir, "fig9_" + name, gnuplot);
    if (!rendered) return rendered.error();
    outputs.files.push_back(rendered->rendered ? rendered->png : rendered->script);
    outputs.plots_rendered = outputs.plots_rendered && rendered->rendered;
  }
  if (auto e = writeTextFile(dir / "results.md", resultsMarkdown(result, outputs.plots_rendered))) {
    return *e;
  }
  outputs.files.push_back(dir / "results.md");
  // Last: results.json is there only when everything else is.
  if (auto e = writeTextFile(dir / "results.json", resultsJson(result))) return *e;
  outputs.files.push_back(dir / "results.json");
  return outputs;
}

}  // namespace rstep::experiments
