// rstep experiment push|pendulum|beam: the paper's experiments C, D and E on the MuJoCo Nao as
// repeated seeded trials, each configuration against the others (reactive stepping on and
// off, for the beam the observer off too): trials.csv, results.json, results.md, Fig. 9-like
// plots, and with --video one MP4 per configuration (docs/experiments.md, docs/commands.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/config/robot_loader.hpp"
#include "rstep/experiments/mujoco_experiment.hpp"
#include "rstep/experiments/process_group.hpp"
#include "rstep/experiments/report.hpp"

namespace rstep::app {

namespace ex = rstep::experiments;
namespace fs = std::filesystem;

std::optional<std::string> videoUnavailable(const std::string& flag, const std::string& value,
                                            const std::string& example) {
  const char* display = std::getenv("DISPLAY");
  const std::string what = flag + (value.empty() ? "" : " = " + value);
  if (display == nullptr || display[0] == '\0') {
    return what +
           ": rendering needs an X display and DISPLAY is unset: run under Xvfb, e.g. "
           "`xvfb-run -a " +
           example + "` (Debian: apt-get install xvfb xauth)";
  }
  if (!ex::findProgram("ffmpeg")) {
    return what + ": the video is encoded by ffmpeg, which is not on PATH (apt-get install ffmpeg)";
  }
  return std::nullopt;
}

namespace {

struct TrialFlags {
  std::optional<int> trials;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out;
  std::string config;
  std::string robot;
  bool video = false;
  std::optional<double> duration;
  std::optional<double> time;
  std::optional<double> window;
  std::optional<double> speed;
  std::optional<double> azimuth;
  double push_force = 20.0;
  double push_duration = 0.1;
  double momentum = 1.13;
  std::string layout = "one-foot";
  std::optional<double> beam_x, beam_y, beam_length;
  std::string profile{mujoco::name(mujoco::RobotProfile::kStiff)};
  ex::MujocoSensorNoise noise;
  std::optional<double> torque_scale;
  std::string model;           ///< --model FILE
  std::string configurations;  ///< --configurations LIST; empty: the experiment's
};

// Progress on stderr: one line a trial, or one line rewritten in place on a terminal.
class Progress {
 public:
  explicit Progress(std::vector<ex::TrialConfiguration> configurations)
      : configurations_(std::move(configurations)),
        falls_(configurations_.size(), 0),
        done_(configurations_.size(), 0),
        tty_(isatty(fileno(stderr)) != 0) {}

  void operator()(const ex::TrialResult& t, int finished, int total) {
    const std::size_t c = static_cast<std::size_t>(t.configuration);
    ++done_[c];
    if (t.summary.walk.fell) ++falls_[c];
    if (tty_) {
      std::string line = "\rtrials " + std::to_string(finished) + "/" + std::to_string(total);
      for (std::size_t i = 0; i < configurations_.size(); ++i) {
        line += "  " + configurations_[i].name + ": " + std::to_string(falls_[i]) + "/" +
                std::to_string(done_[i]) + " fell";
      }
      std::fprintf(stderr, "%s", line.c_str());
      if (finished == total) std::fprintf(stderr, "\n");
    } else {
      std::string what;
      if (std::isfinite(t.beam_x)) {
        what = "beam at x = " + formatValue(t.beam_x) + " m";
      } else {
        what = "hit at " + (std::isfinite(t.hit_time) ? formatValue(t.hit_time) + " s" : "none") +
               ", " + formatValue(t.impulse) + " N s";
      }
      std::fprintf(stderr, "trial %d/%d (#%d %s): %s: %s\n", finished, total, t.index,
                   configurations_[c].name.c_str(), what.c_str(),
                   ex::describeFall(t.summary.walk, t.summary.fall_body).c_str());
    }
    std::fflush(stderr);
  }

 private:
  std::vector<ex::TrialConfiguration> configurations_;
  std::vector<int> falls_, done_;
  bool tty_;
};

int runTrials(const CLI::App& app, ex::TrialExperiment experiment, const TrialFlags& f) {
  ex::TrialExperimentOptions options;
  options.experiment = experiment;
  if (f.trials && *f.trials <= 0) {
    return fail(app,
                "--trials = " + std::to_string(*f.trials) +
                    ": must be an integer in [1, 10000] (per configuration)",
                kExitUsage);
  }
  options.trials = f.trials;
  if (!f.configurations.empty()) {
    auto parsed = ex::parseConfigurations(f.configurations, "--configurations");
    if (!parsed) return fail(app, parsed.error(), kExitUsage);
    options.configurations = std::move(parsed).value();
  }
  options.seed = f.seed;
  options.jobs = f.jobs;
  options.duration = f.duration;
  options.window = f.window;
  auto profile = profileFlag(f.profile);
  if (!profile) return fail(app, profile.error(), kExitUsage);
  options.profile = *profile;
  auto model = modelFlag(f.model, *profile);
  if (!model) return fail(app, model.error(), kExitUsage);
  options.model_override = std::move(model).value();
  options.noise = f.noise;
  options.torque_scale = f.torque_scale;
  switch (experiment) {
    case ex::TrialExperiment::kPush:
      if (f.time) options.push_time = *f.time;
      if (f.speed) options.push_speed = *f.speed;
      if (f.azimuth) options.push_azimuth_deg = *f.azimuth;
      options.push_force = f.push_force;
      options.push_duration = f.push_duration;
      break;
    case ex::TrialExperiment::kPendulum:
      if (f.time) options.pendulum_time = *f.time;
      if (f.azimuth) options.pendulum_azimuth_deg = *f.azimuth;
      options.pendulum_momentum = f.momentum;
      break;
    case ex::TrialExperiment::kBeam:
      if (f.speed) options.beam_speed = *f.speed;
      if (f.layout == "one-foot") {
        options.beam_layout = ex::BeamLayout::kOneFoot;
      } else if (f.layout == "both-feet") {
        options.beam_layout = ex::BeamLayout::kBothFeet;
      } else {
        return fail(app, "--layout = '" + f.layout + "': must be one-foot or both-feet",
                    kExitUsage);
      }
      if (f.beam_x) options.beam_x = *f.beam_x;
      if (f.beam_y) options.beam_y = *f.beam_y;
      if (f.beam_length) options.beam_length = *f.beam_length;
      break;
  }
  const fs::path robot_file = f.robot.empty() ? defaultRobotFile() : fs::path(f.robot);
  auto robot = config::loadRobotDescription(robot_file);
  if (!robot) return fail(app, robot.error(), kExitUsage);
  auto loaded = loadEngineParametersOr(f.config, defaultMujocoEngineFile(f.profile));
  if (!loaded) return fail(app, loaded.error(), kExitUsage);
  const EngineParameters parameters = *loaded;
  options.parameters_source =
      "`" + (f.config.empty() ? mujocoEngineSet(f.profile) : f.config) + "`";
  const std::string name = ex::trialExperimentName(experiment);
  if (f.video) {
    if (auto why = videoUnavailable("--video", "", "rstep experiment " + name + " --video ...")) {
      return fail(app, *why, kExitUsage);
    }
  }
  if (auto e = ex::validate(options, parameters)) return fail(app, *e, kExitUsage);
  const fs::path out = f.out.empty() ? fs::path("out") / ("experiment-" + name) : fs::path(f.out);
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    return fail(app,
                "--out = " + out.string() + ": must be a directory rstep can create: it is a file",
                kExitFailure);
  }

  // Everything goes into a staging directory beside --out, moved into it at the end. Under
  // mpirun rank 0 writes (and renders the videos); the other ranks only run trials.
  const bool root = ex::ProcessGroup::isRoot();
  fs::path staging = out;
  if (root) {
    auto staged = createStaging(out);
    if (!staged) return fail(app, staged.error(), kExitFailure);
    staging = *staged;
  }
  const auto abandon = [&staging](int code) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    return code;
  };
  if (f.video) options.video_dir = staging;

  const ex::TrialExperimentOptions resolved = ex::resolveDefaults(options, parameters);
  const std::size_t configurations = resolved.configurations.size();
  if (root) {
    std::fprintf(stderr,
                 "experiment %s: %d trials per configuration x %zu configurations, %g s each, %d "
                 "job%s x %d process%s\n",
                 name.c_str(), *resolved.trials, configurations, *resolved.duration, f.jobs,
                 f.jobs == 1 ? "" : "s", ex::ProcessGroup::size(),
                 ex::ProcessGroup::size() == 1 ? "" : "es");
  }
  Progress progress(resolved.configurations);
  auto result =
      ex::runTrialExperiment(*robot, parameters, options,
                             [&progress, root](const ex::TrialResult& t, int finished, int total) {
                               if (root) progress(t, finished, total);
                             });
  if (!result) {
    const bool video = result.error().parameter.rfind("mujoco.video", 0) == 0;
    if (!root) return video ? kExitFailure : kExitUsage;
    fail(app, result.error(), video ? kExitFailure : kExitUsage);
    return abandon(video ? kExitFailure : kExitUsage);
  }
  if (!root) return kExitOk;
  auto outputs = ex::writeTrialOutputs(*result, staging, findGnuplotOrWarn());
  if (!outputs) {
    fail(app, outputs.error(), kExitFailure);
    return abandon(kExitFailure);
  }
  if (auto e = ex::publishDirectory(staging, out)) {
    fail(app, *e, kExitFailure);
    return abandon(kExitFailure);
  }
  for (const ex::ConfigurationOutcome& c : result->outcomes) {
    std::printf("%-12s %3d/%-3d fell  (95 %% Wilson [%.1f %%, %.1f %%])\n",
                c.configuration.name.c_str(), c.falls, c.trials, 100 * c.fall_rate_ci95[0],
                100 * c.fall_rate_ci95[1]);
  }
  if (result->configurations.size() >= 2) {
    std::printf("Fisher's exact test (%s vs %s, two-sided): p = %.3g\n",
                result->configurations[0].name.c_str(), result->configurations[1].name.c_str(),
                result->fisher_p);
  }
  std::printf("wrote %s/: trials.csv, results.json, results.md, fig9_*%s%s\n", out.c_str(),
              outputs->plots_rendered ? "" : " (PNG skipped: no gnuplot)",
              f.video ? ", video_*.mp4" : "");
  return kExitOk;
}

Command addTrialCommand(CLI::App& experiment, ex::TrialExperiment kind,
                        const std::string& description) {
  const std::string name = ex::trialExperimentName(kind);
  CLI::App* app = experiment.add_subcommand(name, description);
  auto f = std::make_shared<TrialFlags>();
  app->add_option("--trials", f->trials,
                  "trials per configuration (default: push 10, pendulum 30, beam 10)");
  app->add_option("--configurations", f->configurations,
                  "compared configurations, comma-separated: reactive, no_reactive, no_observer, "
                  "capture_point, authors, velocity, mpc (default: reactive,no_reactive; beam: "
                  "reactive,no_reactive,no_observer); Fisher's test compares the first two");
  app->add_option("--seed", f->seed, "seed of the trials' draws")->capture_default_str();
  app->add_option("--jobs", f->jobs, "threads, [1, 64]; the results do not depend on it")
      ->capture_default_str();
  app->add_option("--out", f->out, "output directory (default out/experiment-" + name + ")")
      ->type_name("DIR");
  app->add_option("--config", f->config,
                  "engine parameters (YAML); default: the robot profile's set "
                  "(data/engine/mujoco_stiff.yaml, mujoco_real_nao.yaml, mujoco_simrobot2016.yaml)")
      ->type_name("FILE");
  app->add_option("--robot", f->robot, "robot description (default data/robots/nao_v5.yaml)")
      ->type_name("FILE");
  app->add_flag("--video", f->video,
                "render the first trial of each configuration into video_<configuration>.mp4 "
                "(needs an X display: `xvfb-run -a`, and ffmpeg)");
  app->add_option("--duration", f->duration, "simulated time of a trial (s); default: see docs");
  app->add_option("--window", f->window,
                  "the per-trial draw's range (s of walking; default one step cycle)");
  addMujocoModelOptions(*app, f->profile, f->noise, f->torque_scale, f->model);
  switch (kind) {
    case ex::TrialExperiment::kPush:
      app->add_option("--time", f->time, "earliest push start (s, default 6.5)");
      app->add_option("--speed", f->speed, "walking speed vx (m/s, default 0.1)");
      app->add_option("--push-force", f->push_force, "force of the pulse (N)")
          ->capture_default_str();
      app->add_option("--push-duration", f->push_duration, "duration of the pulse (s)")
          ->capture_default_str();
      app->add_option("--azimuth", f->azimuth,
                      "direction of the force, atan2(Fy, Fx) (deg, default 180: from the front)");
      break;
    case ex::TrialExperiment::kPendulum:
      app->add_option("--time", f->time, "earliest release of the pendulum (s, default 4)");
      app->add_option("--momentum", f->momentum, "bob momentum at the hit (N s)")
          ->capture_default_str();
      app->add_option("--azimuth", f->azimuth,
                      "direction of the bob's velocity (deg, default 180: from the front)");
      break;
    case ex::TrialExperiment::kBeam:
      app->add_option("--speed", f->speed, "walking speed vx (m/s, default 0.05)");
      app->add_option("--layout", f->layout,
                      "one-foot (a 0.06 m bar under the left foot) or both-feet (1 m across)")
          ->capture_default_str();
      app->add_option("--beam-x", f->beam_x, "nearest beam centre x (m, default 0.25)");
      app->add_option("--beam-y", f->beam_y,
                      "beam centre y (m, default: the left ankle's line for one-foot, 0)");
      app->add_option("--beam-length", f->beam_length,
                      "beam length (m, default 0.06 one-foot, 1.0 both-feet)");
      break;
  }
  return {app, [app, kind, f] { return runTrials(*app, kind, *f); }};
}

}  // namespace

std::vector<Command> addTrialExperimentCommands(CLI::App& experiment) {
  return {addTrialCommand(experiment, ex::TrialExperiment::kPush,
                          "Experiment C on the MuJoCo Nao: walking at 0.1 m/s, a 2 N s push "
                          "from the front at 6.5 s + a per-trial offset; reactive vs "
                          "no_reactive"),
          addTrialCommand(experiment, ex::TrialExperiment::kPendulum,
                          "Experiment D: walking in place, a pendulum hit of 1.13 N s from the "
                          "front at a per-trial time; reactive vs no_reactive"),
          addTrialCommand(experiment, ex::TrialExperiment::kBeam,
                          "Experiment E: walking at 0.05 m/s towards a 5 mm beam (one-foot or "
                          "both-feet layout); reactive, no_reactive, no_observer")};
}

}  // namespace rstep::app
