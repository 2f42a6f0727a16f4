// rstep walk: the walking engine in closed loop with a plant (the 3D-LIPM robot), from a speed
// request, with pushes; log.csv, plots and summary.json (docs/commands.md).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rstep/config/engine_loader.hpp"
#include "rstep/config/robot_loader.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/experiments/walk.hpp"
#ifdef RSTEP_HAVE_MPC
#include "rstep/mpc/mpc_balance.hpp"
#include "rstep/mpc/mpc_walk.hpp"
#endif
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/config/mujoco_loader.hpp"
#include "rstep/experiments/mujoco_walk.hpp"
#endif

namespace rstep::app {

namespace ex = rstep::experiments;
namespace fs = std::filesystem;

fs::path shippedFile(const fs::path& relative) {
  if (fs::exists(relative)) return relative;
  // Installed (cmake --install, the .deb): <prefix>/bin/rstep, data/X in <prefix>/share/rstep/X.
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error && !relative.empty() && *relative.begin() == "data") {
    const fs::path installed =
        exe.parent_path().parent_path() / "share/rstep" / relative.lexically_relative("data");
    if (fs::exists(installed, error)) return installed;
  }
  return fs::path(RSTEP_SOURCE_DIR) / relative;
}

fs::path defaultRobotFile() { return shippedFile("data/robots/nao_v5.yaml"); }

std::string mujocoEngineSet(std::string_view profile) {
#ifdef RSTEP_HAVE_MUJOCO
  // An unknown name is refused where the profile is used, naming --profile.
  const auto parsed = mujoco::parseRobotProfile(profile);
  return std::string("data/engine/") +
         ex::profileParameterFile(parsed ? *parsed : mujoco::RobotProfile::kStiff);
#else
  (void)profile;
  return "data/engine/mujoco.yaml";
#endif
}

fs::path defaultMujocoEngineFile(std::string_view profile) {
  return shippedFile(mujocoEngineSet(profile));
}

Expected<EngineParameters> loadEngineParametersOr(const std::string& config,
                                                  const fs::path& fallback) {
  if (config.empty() && fallback.empty()) return EngineParameters{};
  return config::loadEngineParameters(config.empty() ? fallback : fs::path(config));
}

Expected<std::vector<double>> parseNumbers(const std::string& text, const std::string& what,
                                           std::size_t min_count, std::size_t max_count) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      values.push_back(v);
    } catch (const std::exception&) {
      return Error{what, "'" + text + "'", "must be comma-separated numbers"};
    }
  }
  if (values.size() < min_count || values.size() > max_count) {
    return Error{what, "'" + text + "'",
                 "must have " + std::to_string(min_count) +
                     (min_count == max_count ? "" : ".." + std::to_string(max_count)) +
                     " comma-separated numbers"};
  }
  return values;
}

Expected<sim::Push> parsePush(const std::string& text, double default_duration) {
  // T:FX,FY[:DUR]: a force (FX, FY) [N] on the body over DUR [s] from time T [s].
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ':')) parts.push_back(part);
  if (parts.size() < 2 || parts.size() > 3) {
    return Error{"--push", "'" + text + "'", "must be T:FX,FY or T:FX,FY:DUR (s, N, N, s)"};
  }
  auto time = parseNumbers(parts[0], "--push time", 1, 1);
  if (!time) return time.error();
  auto force = parseNumbers(parts[1], "--push force", 2, 2);
  if (!force) return force.error();
  double duration = default_duration;
  if (parts.size() == 3) {
    auto d = parseNumbers(parts[2], "--push duration", 1, 1);
    if (!d) return d.error();
    duration = (*d)[0];
  }
  sim::Push push;
  push.kind = sim::PushKind::kForce;
  push.time = (*time)[0];
  push.value = {(*force)[0], (*force)[1]};
  push.duration = duration;
  if (auto e = sim::validate(push, 0)) return *e;
  return push;
}

#ifdef RSTEP_HAVE_MPC
namespace {

/// --solver: the MPC's QP solver by name.
Expected<mpc::MpcSolver> solverFlag(const std::string& name) {
  for (mpc::MpcSolver solver : {mpc::MpcSolver::kDense, mpc::MpcSolver::kRiccati}) {
    if (name == mpc::toString(solver)) return solver;
  }
  return Error{"--solver", "'" + name + "'", "must be dense or riccati"};
}

/// `rstep walk --controller mpc`: the MPC baseline on the LIPM plant from the same request and
/// pushes; the same kinds of outputs (log.csv, summary.json, top and x plots).
int runMpcWalkCommand(const CLI::App& app, const ex::WalkOptions& walk,
                      const RobotDescription& robot, const std::string& solver,
                      const std::string& out) {
  if (walk.stop_time >= 0 || walk.delay_frames != 0 || !walk.reactive || !walk.observer ||
      walk.com_noise_std.any() || walk.zmp_noise_std.any() || walk.gyro_noise_std.any()) {
    return fail(app,
                "--stop, --delay, --no-reactive, --no-observer and the noise options apply to "
                "the preview engine only: not with --controller mpc",
                kExitUsage);
  }
  mpc::MpcWalkOptions options;
  auto which = solverFlag(solver);
  if (!which) return fail(app, which.error(), kExitUsage);
  options.mpc.solver = *which;
  options.velocity = walk.speed.head<2>();
  options.yaw_rate = walk.speed.z();
  options.duration = walk.duration;
  options.pushes = walk.pushes;
  options.seed = walk.seed;
  options.plant.mass = totalMass(robot);
  if (auto e = mpc::validate(options)) return fail(app, *e, kExitUsage);
  auto result = mpc::runMpcWalk(options);
  if (!result) return fail(app, result.error(), kExitUsage);
  if (auto e = ex::createOutputDirectory(out)) return fail(app, *e, kExitFailure);

  const std::vector<mpc::MpcWalkFrame>& frames = result->frames;
  std::vector<ex::Column> columns;
  const auto add = [&](const std::string& name, auto f) {
    ex::Column c{name, {}};
    for (const mpc::MpcWalkFrame& frame : frames) c.values.push_back(f(frame));
    columns.push_back(std::move(c));
  };
  add("time", [](const mpc::MpcWalkFrame& f) { return f.time; });
  for (int i = 0; i < 2; ++i) {
    const std::string a(1, "xy"[i]);
    add("com_" + a, [i](const mpc::MpcWalkFrame& f) { return f.com_world(i); });
    add("com_vel_" + a, [i](const mpc::MpcWalkFrame& f) { return f.com_velocity_world(i); });
    add("zmp_cmd_" + a, [i](const mpc::MpcWalkFrame& f) { return f.zmp_world(i); });
    add("support_" + a, [i](const mpc::MpcWalkFrame& f) { return f.support_world(i); });
    add("next_foot_" + a, [i](const mpc::MpcWalkFrame& f) { return f.next_foot_world(i); });
  }
  add("support_yaw", [](const mpc::MpcWalkFrame& f) { return f.support_yaw; });
  add("heading", [](const mpc::MpcWalkFrame& f) { return f.heading; });
  add("solved", [](const mpc::MpcWalkFrame& f) { return f.solved ? 1.0 : 0.0; });
  add("solve_time_us", [](const mpc::MpcWalkFrame& f) { return f.solve_time_s * 1e6; });
  add("stance_changed", [](const mpc::MpcWalkFrame& f) { return f.stance_changed ? 1.0 : 0.0; });
  add("qp_status", [](const mpc::MpcWalkFrame& f) { return static_cast<double>(f.status); });
  add("qp_iterations",
      [](const mpc::MpcWalkFrame& f) { return static_cast<double>(f.iterations); });
  if (auto e = ex::writeCsv(fs::path(out) / "log.csv", columns)) return fail(app, *e, kExitFailure);

  const mpc::MpcWalkSummary& s = result->summary;
  ex::JsonObject json;
  json.add("plant", ex::jsonString("lipm"))
      .add("controller", ex::jsonString("mpc"))
      .add("solver", ex::jsonString(mpc::toString(options.mpc.solver)))
      .add("fell", s.fell ? "true" : "false")
      .add("fall_time", s.fell ? ex::jsonNumber(s.fall_time) : "null")
      .add("duration", frames.empty() ? 0.0 : frames.back().time + options.plant.dt)
      .add("steps", static_cast<double>(s.steps))
      .add("modified_steps", "null")  // the MPC places every step itself: nothing to modify
      .add("max_zmp_error", "null")   // no reference ZMP: see max_zmp_violation
      .add("max_zmp_violation", s.max_zmp_violation)
      .add("mean_velocity_last_two_steps", "[" + ex::jsonNumber(s.mean_velocity_world.x()) + ", " +
                                               ex::jsonNumber(s.mean_velocity_world.y()) + "]")
      .add("solves", static_cast<double>(s.solves))
      .add("failed_solves", static_cast<double>(s.failed_solves))
      .add("mean_solve_time_us", s.mean_solve_time_s * 1e6)
      .add("max_solve_time_us", s.max_solve_time_s * 1e6);
  if (auto e = ex::writeTextFile(fs::path(out) / "summary.json", json.text() + "\n")) {
    return fail(app, *e, kExitFailure);
  }

  const auto gnuplot = findGnuplotOrWarn();
  ex::LinePlot top;
  top.title = "MPC walk seen from above (world frame)";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  ex::Series com{"CoM (plant)", {}, {}, false, "#d62728", 2.0};
  ex::Series zmp{"ZMP (commanded)", {}, {}, false, "#ff7f0e", 2.0};
  ex::Series feet{"footsteps (ankles)", {}, {}, true, "#2ca02c", 1.0};
  for (const mpc::MpcWalkFrame& f : frames) {
    com.x.push_back(f.com_world.x());
    com.y.push_back(f.com_world.y());
    zmp.x.push_back(f.zmp_world.x());
    zmp.y.push_back(f.zmp_world.y());
  }
  for (const mpc::MpcFootstep& f : result->footsteps) {
    feet.x.push_back(f.ankle_world.x());
    feet.y.push_back(f.ankle_world.y());
  }
  top.series = {feet, zmp, com};
  ex::LinePlot x;
  x.title = "MPC walk, x over time";
  x.x_label = "time [s]";
  x.y_label = "x [m]";
  ex::Series cx{"CoM (plant)", {}, {}, false, "#d62728", 2.0};
  ex::Series zx{"ZMP (commanded)", {}, {}, false, "#ff7f0e", 2.0};
  for (const mpc::MpcWalkFrame& f : frames) {
    cx.x.push_back(f.time);
    cx.y.push_back(f.com_world.x());
    zx.x.push_back(f.time);
    zx.y.push_back(f.zmp_world.x());
  }
  x.series = {zx, cx};
  for (const sim::Push& p : walk.pushes) x.markers.push_back({p.time, "push", "red"});
  bool rendered = gnuplot.has_value();
  for (const auto& [plot, stem] : {std::pair{&top, "top"}, std::pair{&x, "x"}}) {
    auto r = ex::renderPlot(*plot, out, stem, gnuplot);
    if (!r) return fail(app, r.error(), kExitFailure);
    rendered = rendered && r->rendered;
  }
  std::printf(
      "walk (lipm, mpc): %d steps, %d solves (%d failed), %s, mean solve %.1f us, max %.1f us\n",
      s.steps, s.solves, s.failed_solves,
      s.fell ? ("FELL at " + std::to_string(s.fall_time) + " s").c_str() : "no fall",
      s.mean_solve_time_s * 1e6, s.max_solve_time_s * 1e6);
  std::printf("wrote %s/: log.csv, summary.json, top, x plots%s\n", out.c_str(),
              rendered ? "" : " (PNG skipped: no gnuplot)");
  return kExitOk;
}

}  // namespace
#endif

#ifdef RSTEP_HAVE_MUJOCO
namespace {

/// The command-line options of the MuJoCo plant only.
struct MujocoFlags {
  std::string video;
  std::string pendulum;  ///< T[:MOMENTUM]
  double pendulum_azimuth_deg = 180;
  std::string beam;  ///< X[,Y[,YAW]]
  double beam_length = 1.0;
  std::optional<double> torque_scale;
  std::string model;  ///< --model FILE
  std::string profile{mujoco::name(mujoco::RobotProfile::kStiff)};
  ex::MujocoSensorNoise noise;
};

/// `rstep walk --plant mujoco`: the walking engine in closed loop with the MuJoCo Nao.
int runMujocoWalkCommand(const CLI::App& app, const ex::WalkOptions& walk, bool delay_given,
                         const MujocoFlags& flags, const RobotDescription& robot,
                         EngineParameters parameters, const std::string& out,
                         const std::string& controller, const std::string& solver) {
  if (walk.com_noise_std.any() || walk.zmp_noise_std.any()) {
    return fail(app,
                "--com-noise and --zmp-noise are the LIPM plant's: with --plant mujoco use "
                "--joint-noise, --body-angle-noise, --gyro-noise, --accelerometer-noise, "
                "--fsr-noise",
                kExitUsage);
  }
  ex::MujocoWalkOptions options;
  options.speed = walk.speed;
  options.duration = walk.duration;
  options.start_time = walk.start_time;
  options.stop_time = walk.stop_time;
  for (const sim::Push& p : walk.pushes) {
    // --push T:FX,FY[:DUR]: a force pulse on the torso (world frame).
    options.pushes.push_back({p.time, Eigen::Vector3d(p.value.x(), p.value.y(), 0.0), p.duration});
  }
  options.reactive = walk.reactive;
  options.observer = walk.observer;
  options.seed = walk.seed;
#ifdef RSTEP_HAVE_MPC
  // --controller mpc: the MPC as the engine's balance controller (structured solver unless
  // --solver dense), its solves timed.
  std::shared_ptr<mpc::MpcSolveStatistics> mpc_statistics;
  if (controller == "mpc") {
    auto parsed = solverFlag(solver);
    if (!parsed) return fail(app, parsed.error(), kExitUsage);
    const mpc::MpcSolver which = *parsed;
    mpc_statistics = std::make_shared<mpc::MpcSolveStatistics>();
    options.balance = [which, mpc_statistics] {
      return mpc::makeMpcBalance(which, mpc_statistics);
    };
    options.reactive = false;
  }
#else
  if (controller == "mpc") {
    return fail(app, "--controller = 'mpc': this build has no MPC (RSTEP_BUILD_MPC=OFF)",
                kExitUsage);
  }
  (void)solver;
#endif
  options.noise = flags.noise;
  options.torque_scale = flags.torque_scale;
  auto profile = profileFlag(flags.profile);
  if (!profile) return fail(app, profile.error(), kExitUsage);
  options.profile = *profile;
  auto model = modelFlag(flags.model, *profile);
  if (!model) return fail(app, model.error(), kExitUsage);
  options.model_override = std::move(model).value();
  if (delay_given) ex::setSensorDelay(walk.delay_frames, options, parameters);
  if (!flags.pendulum.empty()) {
    // T[:MOMENTUM]: release time [s], bob momentum at the hit [N s].
    const std::size_t colon = flags.pendulum.find(':');
    auto time = parseNumbers(flags.pendulum.substr(0, colon), "--pendulum time", 1, 1);
    if (!time) return fail(app, time.error(), kExitUsage);
    mujoco::PendulumRelease release;
    release.time = (*time)[0];
    if (colon != std::string::npos) {
      auto momentum = parseNumbers(flags.pendulum.substr(colon + 1), "--pendulum momentum", 1, 1);
      if (!momentum) return fail(app, momentum.error(), kExitUsage);
      release.momentum = (*momentum)[0];
    }
    if (!std::isfinite(flags.pendulum_azimuth_deg) || std::abs(flags.pendulum_azimuth_deg) > 360) {
      return fail(app,
                  "--pendulum-azimuth = " + formatValue(flags.pendulum_azimuth_deg) +
                      ": must be in [-360, 360] (deg)",
                  kExitUsage);
    }
    release.azimuth =
        std::remainder(flags.pendulum_azimuth_deg * std::numbers::pi / 180.0, 2 * std::numbers::pi);
    options.pendulum = release;
  }
  if (!flags.beam.empty()) {
    auto beam = parseNumbers(flags.beam, "--beam", 1, 3);
    if (!beam) return fail(app, beam.error(), kExitUsage);
    mujoco::BeamOptions b;
    b.center_world = {(*beam)[0], beam->size() > 1 ? (*beam)[1] : 0.0};
    b.yaw = beam->size() > 2 ? (*beam)[2] : 0.0;
    b.length = flags.beam_length;
    options.beam = b;
  }
  if (!flags.video.empty()) {
    if (auto why = videoUnavailable("--video", flags.video, "rstep walk --plant mujoco ...")) {
      return fail(app, *why, kExitUsage);
    }
    options.video = flags.video;
  }
  // Every check before anything runs or is written.
  auto so = ex::simulationOptions(options);
  if (!so) {
    const Error& e = so.error();
    if (e.parameter.rfind("mujoco.pendulum_release", 0) == 0) {
      return fail(app, "--pendulum = '" + flags.pendulum + "': " + e.message(), kExitUsage);
    }
    return fail(app, e, kExitUsage);
  }
  auto result = ex::runMujocoWalk(robot, parameters, options);
  if (!result) {
    const bool video = result.error().parameter.rfind("mujoco.video", 0) == 0;
    return fail(app, result.error(), video ? kExitFailure : kExitUsage);
  }
  auto outputs = ex::writeMujocoWalkOutputs(*result, out, findGnuplotOrWarn());
  if (!outputs) return fail(app, outputs.error(), kExitFailure);
  const ex::MujocoWalkSummary& ms = result->summary;
  const ex::WalkSummary& s = ms.walk;
  std::printf(
      "walk (mujoco): %.2f s, %d steps, %lld modified, %s, max tilt %.3f rad, average speed "
      "(%.3f, %.3f, %.3f)\n",
      s.duration, s.steps, static_cast<long long>(s.modified_steps),
      ex::describeFall(s, ms.fall_body).c_str(), ms.max_tilt, s.average_speed.x(),
      s.average_speed.y(), s.average_speed.z());
  for (const std::string& p : ms.pushes) std::printf("  push: %s\n", p.c_str());
#ifdef RSTEP_HAVE_MPC
  if (mpc_statistics) {
    const mpc::MpcSolveStatistics& st = *mpc_statistics;
    std::printf(
        "  mpc (%s, every frame): %lld solves, %lld failed, mean %.0f us, median %.0f us, "
        "p99 %.0f us, max %.0f us\n",
        solver.c_str(), static_cast<long long>(st.solves), static_cast<long long>(st.failed),
        1e6 * st.mean(), 1e6 * st.quantile(0.5), 1e6 * st.quantile(0.99), 1e6 * st.max_s);
  }
#endif
  if (options.pendulum) {
    std::printf("  pendulum: released at %.3f s, %s\n", options.pendulum->time,
                ms.pendulum.hit_time
                    ? ("hit at " + formatValue(*ms.pendulum.hit_time) + " s with " +
                       formatValue(ms.pendulum.momentum_at_hit) + " N s (impulse " +
                       formatValue(ms.pendulum.impulse_on_robot) + " N s)")
                          .c_str()
                    : "no hit");
  }
  if (options.video) {
    std::printf("  video: %s (%d frames)\n", options.video->c_str(), ms.video_frames);
  }
  std::printf("wrote %s/: log.csv, summary.json, top, x, y plots%s\n", out.c_str(),
              outputs->plots_rendered ? "" : " (PNG skipped: no gnuplot)");
  return kExitOk;
}

}  // namespace
#endif

#ifdef RSTEP_HAVE_MUJOCO
void addMujocoModelOptions(CLI::App& app, std::string& profile, ex::MujocoSensorNoise& noise,
                           std::optional<double>& torque_scale, std::string& model_file,
                           bool gyro_flag) {
  app.add_option("--profile", profile,
                 "mujoco: the simulated robot: stiff, real_nao or simrobot2016 (servos, latencies, "
                 "sensor noise and delay; docs/simulation.md)")
      ->capture_default_str();
  app.add_option("--torque-scale", torque_scale,
                 "mujoco: the leg motors' torque limit as a multiple of the description's "
                 "max_torque (default " +
                     formatValue(mujoco::ModelOptions{}.torque_scale) + ", docs/simulation.md)");
  app.add_option("--model", model_file,
                 "mujoco: a YAML file of model and simulation options (a map `mujoco`: servo, "
                 "kp, servo_time_constant, delay_frames, ...) applied on top of the profile's; "
                 "`rstep config --print-model` writes one (docs/simulation.md)")
      ->type_name("FILE");
  app.add_option("--joint-noise", noise.joint,
                 "mujoco: encoder noise, std (rad; default the profile's)");
  app.add_option("--body-angle-noise", noise.body_angle,
                 "mujoco: body angle noise, std (rad; default the profile's)");
  if (gyro_flag) {
    app.add_option("--gyro-noise", noise.gyro,
                   "mujoco: gyro noise, std (rad/s; default the profile's)");
  }
  app.add_option("--accelerometer-noise", noise.accelerometer,
                 "mujoco: accelerometer noise, std (m/s^2; default the profile's)");
  app.add_option("--fsr-noise", noise.fsr,
                 "mujoco: FSR noise, std per FSR (N; default the profile's)");
}

Expected<mujoco::RobotProfile> profileFlag(const std::string& text) {
  auto profile = mujoco::parseRobotProfile(text);
  if (!profile) return Error{"--profile", text, profile.error().allowed};
  return profile;
}

Expected<std::function<std::optional<Error>(mujoco::SimulationOptions&)>> modelFlag(
    const std::string& file, mujoco::RobotProfile profile) {
  using Override = std::function<std::optional<Error>(mujoco::SimulationOptions&)>;
  if (file.empty()) return Override{};
  auto applied = config::mujocoOptionsOverride(file);
  if (!applied) return applied.error();
  mujoco::SimulationOptions checked = mujoco::profileOptions(profile);
  if (auto e = (*applied)(checked)) return *e;
  return Override(std::move(applied).value());
}
#endif

Command addWalkCommand(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "walk",
      "Walk in closed loop on a plant (the 3D-LIPM robot, or the Nao in MuJoCo) from a speed "
      "request, with pushes; writes log.csv, plots and summary.json");
  struct Options {
    std::string plant = "lipm";
    std::string controller = "preview";
    std::string solver = "dense";
    std::string speed = "0.1,0,0";
    double duration = 10.0;
    double stop = -1.0;
    std::vector<std::string> pushes;
    double push_duration = 0.1;
    bool no_reactive = false;
    bool no_observer = false;
    std::uint64_t seed = 1;
    int delay = 0;
    double com_noise = 0;
    double zmp_noise = 0;
    std::optional<double> gyro_noise;  ///< both plants
    std::string robot;
    std::string config;
    std::string out = "out/walk";
#ifdef RSTEP_HAVE_MUJOCO
    MujocoFlags mujoco;
#endif
  };
  auto o = std::make_shared<Options>();
#ifdef RSTEP_HAVE_MUJOCO
  app->add_option("--plant", o->plant, "the plant: lipm or mujoco (the Nao in MuJoCo 2.2.2)")
      ->capture_default_str();
#else
  app->add_option("--plant", o->plant, "the plant: lipm")->capture_default_str();
#endif
  app->add_option("--controller", o->controller,
                  "preview (the walking engine) or mpc (the MPC baseline with automatic footstep "
                  "placement, docs/mpc.md)")
      ->capture_default_str();
  CLI::Option* solver =
      app->add_option("--solver", o->solver,
                      "with --controller mpc: its QP solver, dense (active set) or riccati "
                      "(structured interior point); --plant mujoco: riccati unless given")
          ->capture_default_str();
  app->add_option("--speed", o->speed, "request vx,vy,vtheta (m/s, m/s, rad/s), robot frame")
      ->capture_default_str()
      ->type_name("VX,VY,VT");
  app->add_option("--duration", o->duration, "simulated time (s)")->capture_default_str();
  app->add_option("--stop", o->stop, "time of the stop request (s); default: walk to the end")
      ->type_name("S");
  app->add_option("--push", o->pushes,
                  "a force FX,FY (N, world frame) on the body from time T (s) for DUR (s, "
                  "default --push-duration); repeatable")
      ->type_name("T:FX,FY[:DUR]");
  app->add_option("--push-duration", o->push_duration, "default push duration (s)")
      ->capture_default_str();
  app->add_flag("--no-reactive", o->no_reactive, "switch reactive stepping (Algorithm 1) off");
  app->add_flag("--no-observer", o->no_observer, "run the observer open loop (no sensor feedback)");
  app->add_option("--seed", o->seed, "seed of the sensor noise")->capture_default_str();
  CLI::Option* delay =
      app->add_option("--delay", o->delay,
                      "sensor delay (frames), compensated by the engine (mujoco: default the "
                      "engine's sensors.delay_frames)")
          ->capture_default_str();
  app->add_option("--com-noise", o->com_noise, "CoM measurement noise, std (m)")
      ->capture_default_str();
  app->add_option("--zmp-noise", o->zmp_noise, "ZMP measurement noise, std (m)")
      ->capture_default_str();
  app->add_option(
      "--gyro-noise", o->gyro_noise,
      "gyro noise, std (rad/s; lipm: of the roll and pitch rates, default 0; mujoco: default "
      "the profile's)");
  app->add_option("--robot", o->robot, "robot description (default data/robots/nao_v5.yaml)")
      ->type_name("FILE");
  app->add_option(
         "--config", o->config,
         "engine parameters (YAML, e.g. data/engine/default.yaml); default: the "
         "library's (lipm), the robot profile's set (mujoco: data/engine/mujoco_stiff.yaml, "
         "mujoco_real_nao.yaml, mujoco_simrobot2016.yaml)")
      ->type_name("FILE");
  app->add_option("--out", o->out, "output directory (created)")
      ->capture_default_str()
      ->type_name("DIR");
#ifdef RSTEP_HAVE_MUJOCO
  MujocoFlags& mf = o->mujoco;
  app->add_option("--video", mf.video,
                  "mujoco: render the run into this MP4 (needs an X display: run under "
                  "`xvfb-run -a`, and ffmpeg)")
      ->type_name("FILE.mp4");
  app->add_option("--pendulum", mf.pendulum,
                  "mujoco: release the pendulum (1 kg, 0.5 m) at T (s) to hit the chest with "
                  "MOMENTUM (N s, default 1.13)")
      ->type_name("T[:MOMENTUM]");
  app->add_option("--pendulum-azimuth", mf.pendulum_azimuth_deg,
                  "mujoco: direction of the bob's velocity (deg; 180: from the front)")
      ->capture_default_str();
  app->add_option("--beam", mf.beam,
                  "mujoco: a 5 mm x 5 mm beam on the floor, centre X,Y (m) and YAW (rad) of its "
                  "axis from world y (default Y = 0, YAW = 0: across the path)")
      ->type_name("X[,Y[,YAW]]");
  app->add_option("--beam-length", mf.beam_length, "mujoco: length of the beam (m)")
      ->capture_default_str();
  addMujocoModelOptions(*app, mf.profile, mf.noise, mf.torque_scale, mf.model, false);
#endif
  return {
      app, [app, o, delay, solver]() -> int {
#ifdef RSTEP_HAVE_MUJOCO
        const bool mujoco_plant = o->plant == "mujoco";
        if (o->plant != "lipm" && !mujoco_plant) {
          return fail(*app, "--plant = '" + o->plant + "': must be lipm or mujoco", kExitUsage);
        }
        const MujocoFlags& m = o->mujoco;
        if (!mujoco_plant && (!m.video.empty() || !m.pendulum.empty() || !m.beam.empty() ||
                              m.torque_scale || !m.model.empty())) {
          return fail(*app,
                      "--video, --pendulum, --beam, --torque-scale and --model need --plant mujoco",
                      kExitUsage);
        }
#else
        (void)delay;
        const bool mujoco_plant = false;
        if (o->plant != "lipm") {
          return fail(*app,
                      "--plant = '" + o->plant + "': must be lipm (the MuJoCo plant is " +
                          "not available in this build)",
                      kExitUsage);
        }
#endif
        ex::WalkOptions options;
        auto speed = parseNumbers(o->speed, "--speed", 3, 3);
        if (!speed) return fail(*app, speed.error(), kExitUsage);
        options.speed = {(*speed)[0], (*speed)[1], (*speed)[2]};
        options.duration = o->duration;
        options.stop_time = o->stop;
        for (const std::string& text : o->pushes) {
          auto push = parsePush(text, o->push_duration);
          if (!push) return fail(*app, push.error(), kExitUsage);
          options.pushes.push_back(*push);
        }
        options.reactive = !o->no_reactive;
        options.observer = !o->no_observer;
        options.seed = o->seed;
        options.delay_frames = o->delay;
        options.com_noise_std.setConstant(o->com_noise);
        options.zmp_noise_std.setConstant(o->zmp_noise);
        if (!mujoco_plant) options.gyro_noise_std.setConstant(o->gyro_noise.value_or(0.0));
        if (auto e = ex::validate(options)) return fail(*app, *e, kExitUsage);
        if (o->controller != "preview" && o->controller != "mpc") {
          return fail(*app, "--controller = '" + o->controller + "': must be preview or mpc",
                      kExitUsage);
        }
        if (o->controller != "mpc" && solver->count() > 0) {
          return fail(*app, "--solver applies to --controller mpc only", kExitUsage);
        }
        const fs::path robot_file = o->robot.empty() ? defaultRobotFile() : fs::path(o->robot);
        auto robot = config::loadRobotDescription(robot_file);
        if (!robot) return fail(*app, robot.error(), kExitUsage);

        if (o->controller == "mpc" && !mujoco_plant) {
#ifdef RSTEP_HAVE_MPC
          return runMpcWalkCommand(*app, options, *robot, o->solver, o->out);
#else
          return fail(*app, "--controller = 'mpc': this build has no MPC (RSTEP_BUILD_MPC=OFF)",
                      kExitUsage);
#endif
        }
#ifdef RSTEP_HAVE_MUJOCO
        const std::string& profile_name = o->mujoco.profile;
#else
        const std::string profile_name = "stiff";
#endif
        // The MuJoCo plant's default is its robot profile's parameter set (docs/simulation.md).
        auto loaded = loadEngineParametersOr(
            o->config, mujoco_plant ? defaultMujocoEngineFile(profile_name) : fs::path());
        if (!loaded) return fail(*app, loaded.error(), kExitUsage);
        const EngineParameters parameters = *loaded;
#ifdef RSTEP_HAVE_MUJOCO
        if (mujoco_plant) {
          MujocoFlags flags = m;
          if (o->gyro_noise) flags.noise.gyro = o->gyro_noise;
          // The MPC on the Nao: the structured solver unless --solver names one.
          const std::string which = solver->count() > 0 ? o->solver : "riccati";
          return runMujocoWalkCommand(*app, options, delay->count() > 0, flags, *robot, parameters,
                                      o->out, o->controller, which);
        }
#endif
        auto result = ex::runLipmWalk(*robot, parameters, options);
        if (!result) return fail(*app, result.error(), kExitUsage);
        auto outputs = ex::writeWalkOutputs(*result, o->out, findGnuplotOrWarn());
        if (!outputs) return fail(*app, outputs.error(), kExitFailure);
        const ex::WalkSummary& s = result->summary;
        std::printf(
            "walk (lipm): %.2f s, %d steps, %lld modified, %s, max |ZMP error| %.4f m, "
            "average speed (%.3f, %.3f, %.3f)\n",
            s.duration, s.steps, static_cast<long long>(s.modified_steps),
            s.fell
                ? ("FELL at " + std::to_string(s.fall_time) + " s (" + s.fall_reason + ")").c_str()
                : "no fall",
            s.max_zmp_error, s.average_speed.x(), s.average_speed.y(), s.average_speed.z());
        std::printf("wrote %s/: log.csv, summary.json, top, x, y plots%s\n", o->out.c_str(),
                    outputs->plots_rendered ? "" : " (PNG skipped: no gnuplot)");
        return kExitOk;
      }};
}

}  // namespace rstep::app
