// rstep experiment envelope: the push-recovery envelope of the walking engine on the LIPM robot
// or the MuJoCo Nao: the threshold impulse of every (configuration, direction, phase) cell by
// bisection; envelope.csv, envelope.json, envelope.md, polar and heat-map plots
// (docs/experiments.md "Envelope", docs/commands.md). Under mpirun the cells are split over the
// ranks and rank 0 writes the same files.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/config/robot_loader.hpp"
#include "rstep/experiments/envelope.hpp"
#include "rstep/experiments/process_group.hpp"
#include "rstep/experiments/report.hpp"
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/experiments/mujoco_envelope.hpp"
#endif

namespace rstep::app {
namespace {

namespace ex = rstep::experiments;
namespace fs = std::filesystem;

struct EnvelopeFlags {
  std::string plant = "lipm";
  std::string speed = "0.1,0,0";
  std::string configurations = "reactive,no_reactive";
  ex::EnvelopeOptions options;
  std::string out = "out/experiment-envelope";
  std::string config;
  std::string robot;
  int delay = 0;
  double com_noise = 0;
  double zmp_noise = 0;
  std::optional<double> gyro_noise;  ///< both plants
#ifdef RSTEP_HAVE_MUJOCO
  ex::MujocoSensorNoise noise;
  std::optional<double> torque_scale;
  std::string model;  ///< --model FILE
  std::string profile{mujoco::name(mujoco::RobotProfile::kStiff)};
#endif
};

// A progress bar with the remaining time on a terminal; a line every tenth otherwise.
class EnvelopeBar {
 public:
  EnvelopeBar() : tty_(isatty(fileno(stderr)) != 0), start_(std::chrono::steady_clock::now()) {}

  void operator()(const ex::EnvelopeProgressState& p) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    // From the walks: an item's cost varies (a scan runs the whole grid); the bound counts a
    // full bisection for every cell, so the estimate errs long.
    const double left =
        p.walks > 0 ? elapsed * static_cast<double>(std::max(0LL, p.walks_bound - p.walks)) /
                          static_cast<double>(p.walks)
                    : 0.0;
    const bool last = p.done == p.total;
    const int tenth = p.walks_bound > 0
                          ? static_cast<int>(10 * std::min(p.walks, p.walks_bound) / p.walks_bound)
                          : 10;
    if (!tty_ && !last && tenth == last_tenth_) return;  // a line every tenth of the walks
    last_tenth_ = tenth;
    constexpr int kWidth = 30;
    const int filled =
        p.walks_bound > 0
            ? static_cast<int>(kWidth * std::min(p.walks, p.walks_bound) / p.walks_bound)
            : kWidth;
    std::fprintf(stderr, "%s[%s%s] %d/%d items, %lld walks, %.0f s, ~%.0f s left%s",
                 tty_ ? "\r" : "",
                 std::string(static_cast<std::size_t>(last ? kWidth : filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(last ? 0 : kWidth - filled), '.').c_str(),
                 p.done, p.total, p.walks, elapsed, last ? 0.0 : left, tty_ && !last ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  bool tty_;
  int last_tenth_ = 0;
  std::chrono::steady_clock::time_point start_;
};

int runEnvelopeCommand(const CLI::App& app, EnvelopeFlags f) {
  const bool mujoco_plant = f.plant == "mujoco";
#ifdef RSTEP_HAVE_MUJOCO
  if (f.plant != "lipm" && !mujoco_plant) {
    return fail(app, "--plant = '" + f.plant + "': must be lipm or mujoco", kExitUsage);
  }
#else
  if (f.plant != "lipm") {
    return fail(app,
                "--plant = '" + f.plant +
                    "': must be lipm (the MuJoCo plant is not available in this build)",
                kExitUsage);
  }
#endif
  auto speed = parseNumbers(f.speed, "--speed", 3, 3);
  if (!speed) return fail(app, speed.error(), kExitUsage);
  ex::EnvelopeOptions& options = f.options;
  const Eigen::Vector3d request{(*speed)[0], (*speed)[1], (*speed)[2]};
  auto configurations = ex::parseConfigurations(f.configurations, "--configurations");
  if (!configurations) return fail(app, configurations.error(), kExitUsage);
  options.configurations = *configurations;
  if (auto e = ex::validate(options)) return fail(app, *e, kExitUsage);

  const fs::path robot_file = f.robot.empty() ? defaultRobotFile() : fs::path(f.robot);
  auto robot = config::loadRobotDescription(robot_file);
  if (!robot) return fail(app, robot.error(), kExitUsage);
#ifdef RSTEP_HAVE_MUJOCO
  const std::string& profile_name = f.profile;
#else
  const std::string profile_name = "stiff";
#endif
  auto loaded = loadEngineParametersOr(
      f.config, mujoco_plant ? defaultMujocoEngineFile(profile_name) : fs::path());
  if (!loaded) return fail(app, loaded.error(), kExitUsage);
  EngineParameters parameters = *loaded;
  options.parameters_source =
      f.config.empty()
          ? (mujoco_plant ? "`" + mujocoEngineSet(profile_name) + "`" : "the library defaults")
          : "`" + f.config + "`";

  ex::EnvelopePlant plant;
  if (!mujoco_plant) {
#ifdef RSTEP_HAVE_MUJOCO
    if (!f.model.empty()) return fail(app, "--model needs --plant mujoco", kExitUsage);
#endif
    ex::WalkOptions walk;
    walk.speed = request;
    walk.delay_frames = f.delay;
    walk.com_noise_std.setConstant(f.com_noise);
    walk.zmp_noise_std.setConstant(f.zmp_noise);
    walk.gyro_noise_std.setConstant(f.gyro_noise.value_or(0.0));
    walk.duration = 1.0;
    if (auto e = ex::validate(walk)) return fail(app, *e, kExitUsage);
    if (auto e = validate(parameters)) return fail(app, *e, kExitUsage);
    plant = ex::lipmEnvelopePlant(*robot, parameters, walk);
  } else {
#ifdef RSTEP_HAVE_MUJOCO
    if (f.com_noise != 0 || f.zmp_noise != 0) {
      return fail(app,
                  "--com-noise and --zmp-noise are the LIPM plant's: with --plant mujoco use "
                  "--joint-noise, --body-angle-noise, --gyro-noise, --accelerometer-noise, "
                  "--fsr-noise",
                  kExitUsage);
    }
    ex::MujocoWalkOptions walk;
    if (f.delay != 0) ex::setSensorDelay(f.delay, walk, parameters);
    auto profile = profileFlag(f.profile);
    if (!profile) return fail(app, profile.error(), kExitUsage);
    walk.profile = *profile;
    auto model = modelFlag(f.model, *profile);
    if (!model) return fail(app, model.error(), kExitUsage);
    walk.model_override = std::move(model).value();
    walk.speed = request;
    walk.noise = f.noise;
    if (f.gyro_noise) walk.noise.gyro = f.gyro_noise;
    walk.torque_scale = f.torque_scale;
    walk.duration = 1.0;
    auto so = ex::simulationOptions(walk);
    if (!so) return fail(app, so.error(), kExitUsage);
    plant = ex::mujocoEnvelopePlant(*robot, parameters, walk);
#endif
  }
  const bool root = ex::ProcessGroup::isRoot();
  const fs::path out(f.out);
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    return fail(app,
                "--out = " + out.string() + ": must be a directory rstep can create: it is a file",
                kExitFailure);
  }
  const int per = options.directions * options.phases * options.seeds;
  const std::size_t nc = options.configurations.size();
  if (root) {
    const std::string seeds =
        options.seeds == 1 ? "" : " x " + std::to_string(options.seeds) + " seeds";
    std::fprintf(stderr,
                 "envelope (%s): %zu configurations x %d directions x %d phases%s = %zu cells, "
                 "impulse up to %g N s in steps of <= %g N s, %d job%s x %d process%s\n",
                 plant.name.c_str(), nc, options.directions, options.phases, seeds.c_str(),
                 nc * per, options.impulse_max, options.resolution, options.jobs,
                 options.jobs == 1 ? "" : "s", ex::ProcessGroup::size(),
                 ex::ProcessGroup::size() == 1 ? "" : "es");
  }
  EnvelopeBar bar;
  auto result = ex::runEnvelope(plant, options, [&bar, root](const ex::EnvelopeProgressState& p) {
    if (root) bar(p);
  });
  if (!result) return root ? fail(app, result.error(), kExitUsage) : kExitUsage;
  if (!root) return kExitOk;  // rank 0 writes the files

  auto staging = createStaging(out);
  if (!staging) return fail(app, staging.error(), kExitFailure);
  const auto abandon = [&staging](int code) {
    std::error_code ignored;
    fs::remove_all(*staging, ignored);
    return code;
  };
  auto outputs = ex::writeEnvelopeOutputs(*result, *staging, findGnuplotOrWarn());
  if (!outputs) {
    fail(app, outputs.error(), kExitFailure);
    return abandon(kExitFailure);
  }
  if (auto e = ex::publishDirectory(*staging, out)) {
    fail(app, *e, kExitFailure);
    return abandon(kExitFailure);
  }
  for (std::size_t c = 0; c < nc; ++c) {
    std::printf("%-12s", options.configurations[c].name.c_str());
    for (const ex::DirectionSummary& s : ex::directionSummaries(*result, static_cast<int>(c))) {
      std::printf("  %5.1f: %.2f", s.azimuth_deg, s.median);
    }
    std::printf("   (median threshold [N s] by azimuth [deg])\n");
  }
  std::printf("wrote %s/: envelope.csv, envelope.json, envelope.md, polar, heatmap_*%s%s\n",
              out.c_str(), result->scans.empty() ? "" : ", scan.csv",
              outputs->plots_rendered ? "" : " (PNG skipped: no gnuplot)");
  return kExitOk;
}

}  // namespace

Command addEnvelopeCommand(CLI::App& experiment) {
  CLI::App* app = experiment.add_subcommand(
      "envelope",
      "The push-recovery envelope: the largest impulse survived per configuration, push "
      "direction and moment of the stride, by bisection, on the LIPM robot or the MuJoCo Nao");
  auto f = std::make_shared<EnvelopeFlags>();
  ex::EnvelopeOptions& o = f->options;
#ifdef RSTEP_HAVE_MUJOCO
  app->add_option("--plant", f->plant, "lipm or mujoco")->capture_default_str();
#else
  app->add_option("--plant", f->plant, "lipm")->capture_default_str();
#endif
  app->add_option("--speed", f->speed, "walk request vx,vy,vtheta (m/s, m/s, rad/s)")
      ->capture_default_str()
      ->type_name("VX,VY,VT");
  std::string names;
  for (const ex::EngineConfiguration& c : ex::knownConfigurations()) {
    names += (names.empty() ? "" : ", ") + c.name;
  }
  app->add_option("--configurations", f->configurations,
                  "compared configurations, comma-separated: " + names)
      ->capture_default_str();
  app->add_option("--directions", o.directions,
                  "force directions, evenly from azimuth 0 (pushed forwards; 180: from the front)")
      ->capture_default_str();
  app->add_option("--phases", o.phases, "push start times, evenly over one stride (two steps)")
      ->capture_default_str();
  app->add_option("--time", o.time, "the first push start (s)")->capture_default_str();
  app->add_option("--push-duration", o.push_duration, "duration of the force pulse (s)")
      ->capture_default_str();
  app->add_option("--impulse-max", o.impulse_max, "upper end of the bisection (N s)")
      ->capture_default_str();
  app->add_option("--resolution", o.resolution, "resolution of the bisection (N s)")
      ->capture_default_str();
  app->add_option("--settle", o.settle, "walked after the pulse's end (s)")->capture_default_str();
  app->add_option("--seed", o.seed, "seed of the cells' sensor noise")->capture_default_str();
  app->add_option("--seeds", o.seeds,
                  "noise realisations per cell, [1, 100]; a cell's threshold is their median")
      ->capture_default_str();
  app->add_option("--jobs", o.jobs, "threads, [1, 64]; the results do not depend on it")
      ->capture_default_str();
  app->add_option("--scan", o.scan_cells,
                  "cells per configuration re-checked at every impulse of the grid (is survival "
                  "monotone?)")
      ->capture_default_str();
  app->add_option("--out", f->out, "output directory")->capture_default_str()->type_name("DIR");
  app->add_option("--config", f->config,
                  "engine parameters (YAML); default: the library's (lipm), the robot profile's "
                  "set (mujoco: data/engine/mujoco_stiff.yaml, mujoco_real_nao.yaml, "
                  "mujoco_simrobot2016.yaml)")
      ->type_name("FILE");
  app->add_option("--robot", f->robot, "robot description (default data/robots/nao_v5.yaml)")
      ->type_name("FILE");
  app->add_option("--delay", f->delay,
                  "sensor delay (frames), compensated by the engine (mujoco: default the "
                  "profile's sensor delay and the engine's sensors.delay_frames)")
      ->capture_default_str();
  app->add_option("--com-noise", f->com_noise, "lipm: CoM measurement noise, std (m)")
      ->capture_default_str();
  app->add_option("--zmp-noise", f->zmp_noise, "lipm: ZMP measurement noise, std (m)")
      ->capture_default_str();
  app->add_option(
      "--gyro-noise", f->gyro_noise,
      "gyro noise, std (rad/s; lipm: of the roll and pitch rates, default 0; mujoco: default "
      "the profile's)");
#ifdef RSTEP_HAVE_MUJOCO
  addMujocoModelOptions(*app, f->profile, f->noise, f->torque_scale, f->model, false);
#endif
  return {app, [app, f] { return runEnvelopeCommand(*app, *f); }};
}

}  // namespace rstep::app
