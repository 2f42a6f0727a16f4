// The experiments through Python: walk() (`rstep walk`), experiment() (`rstep experiment push|
// pendulum|beam`), envelope() (`rstep experiment envelope`) and timing() (`rstep experiment
// timing`), with the command's defaults, their results as dicts (the JSON the command writes,
// read back, and the per-frame log as NumPy columns). The GIL is released while they run.
#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "rstep/experiments/configuration.hpp"
#include "rstep/experiments/envelope.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/experiments/walk.hpp"
#ifdef RSTEP_HAVE_MPC
#include "rstep/mpc/timing_experiment.hpp"
#endif
#ifdef RSTEP_HAVE_MUJOCO
#include "rstep/experiments/mujoco_envelope.hpp"
#include "rstep/experiments/mujoco_experiment.hpp"
#include "rstep/experiments/mujoco_walk.hpp"
#endif

namespace rstep::python {
namespace {

namespace ex = rstep::experiments;

/// The plant of walk() and envelope(): "lipm", or "mujoco" when built.
bool mujocoPlant(const std::string& plant) {
#ifdef RSTEP_HAVE_MUJOCO
  if (plant == "mujoco") return true;
  if (plant == "lipm") return false;
  throw py::value_error("plant = '" + plant + "': must be lipm or mujoco");
#else
  if (plant == "lipm") return false;
  throw py::value_error("plant = '" + plant +
                        "': must be lipm (the MuJoCo plant is not available in this build)");
#endif
}

/// The engine parameters' default of a plant: the library's (lipm), the robot profile's set
/// (mujoco), as on the command line. An unknown profile is refused where it is used.
std::filesystem::path defaultParameterFile(bool mujoco, const std::string& profile = "stiff") {
  if (!mujoco) return {};
#ifdef RSTEP_HAVE_MUJOCO
  const auto parsed = mujoco::parseRobotProfile(profile);
  return shippedFile(std::string("engine/") +
                     ex::profileParameterFile(parsed ? *parsed : mujoco::RobotProfile::kStiff));
#else
  (void)profile;
  return shippedFile("engine/mujoco.yaml");
#endif
}

/// The value of run() (a long run: the GIL released while it goes), or a ValueError.
template <class Run>
auto released(Run&& run) {
  auto result = [&] {
    py::gil_scoped_release release;
    return run();
  }();
  return valueOr(std::move(result));
}

/// The LIPM's measurement noise has no meaning on the MuJoCo Nao.
void refuseLipmNoise(double com_noise, double zmp_noise) {
  if (com_noise != 0 || zmp_noise != 0) {
    throw py::value_error(
        "com_noise and zmp_noise are the LIPM plant's: with plant='mujoco' use the profile's "
        "sensor noise");
  }
}

py::dict columnsDict(const std::vector<ex::Column>& columns) {
  py::dict log;
  for (const ex::Column& c : columns) {
    log[py::str(c.name)] =
        py::array_t<double>(static_cast<py::ssize_t>(c.values.size()), c.values.data());
  }
  return log;
}

py::list footstepsList(const std::vector<Footstep>& footsteps) {
  py::list list;
  for (const Footstep& f : footsteps) {
    py::dict d;
    d["id"] = f.id;
    d["side"] = f.side == Side::kLeft ? "left" : "right";
    d["begin_frame"] = f.begin_frame;
    d["x"] = f.support_world.x;
    d["y"] = f.support_world.y;
    d["yaw"] = f.support_world.yaw;
    list.append(d);
  }
  return list;
}

py::dict walk(const std::string& plant, const Eigen::Vector3d& speed, double duration, double start,
              double stop, const std::vector<std::vector<double>>& pushes, double push_duration,
              bool reactive, bool observer, std::uint64_t seed, std::optional<int> delay,
              double com_noise, double zmp_noise, std::optional<double> gyro_noise,
              const py::object& robot, const py::object& parameters, const std::string& profile,
              bool log) {
  const bool mujoco = mujocoPlant(plant);
  ex::WalkOptions options;
  options.speed = speed;
  options.duration = duration;
  options.start_time = start;
  options.stop_time = stop;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    options.pushes.push_back(forcePulse(pushes[i], push_duration, static_cast<int>(i)));
  }
  options.reactive = reactive;
  options.observer = observer;
  options.seed = seed;
  options.delay_frames = delay.value_or(0);
  options.com_noise_std.setConstant(com_noise);
  options.zmp_noise_std.setConstant(zmp_noise);
  if (!mujoco) options.gyro_noise_std.setConstant(gyro_noise.value_or(0.0));
  options.log = log;
  raiseIf(ex::validate(options));
  const RobotDescription description = robotFrom(robot);
  EngineParameters p = engineParametersFrom(parameters, defaultParameterFile(mujoco, profile));
  py::dict out;
  if (!mujoco) {
    const ex::WalkResult r = released([&] { return ex::runLipmWalk(description, p, options); });
    out["summary"] = fromJson(ex::walkSummaryJson(r));
    out["log"] = columnsDict(ex::walkLogColumns(r));
    out["footsteps"] = footstepsList(r.footsteps);
    return out;
  }
#ifdef RSTEP_HAVE_MUJOCO
  refuseLipmNoise(com_noise, zmp_noise);
  ex::MujocoWalkOptions m;
  m.speed = speed;
  m.duration = duration;
  m.start_time = start;
  m.stop_time = stop;
  for (const sim::Push& push : options.pushes) {
    m.pushes.push_back(
        {push.time, Eigen::Vector3d(push.value.x(), push.value.y(), 0.0), push.duration});
  }
  m.reactive = reactive;
  m.observer = observer;
  m.seed = seed;
  m.noise.gyro = gyro_noise;
  m.profile = valueOr(mujoco::parseRobotProfile(profile));
  if (delay) ex::setSensorDelay(*delay, m, p);
  m.log = log;
  const ex::MujocoWalkResult r = released([&] { return ex::runMujocoWalk(description, p, m); });
  out["summary"] = fromJson(ex::mujocoWalkSummaryJson(r));
  out["log"] = columnsDict(ex::mujocoWalkLogColumns(r));
  out["footsteps"] = footstepsList(r.footsteps);
#endif
  return out;
}

std::vector<ex::EngineConfiguration> configurationsFrom(const py::object& configurations) {
  if (configurations.is_none()) return ex::defaultEnvelopeConfigurations();
  std::string list;
  if (py::isinstance<py::str>(configurations)) {
    list = configurations.cast<std::string>();
  } else {
    for (const auto& name : configurations) {
      list += (list.empty() ? "" : ",") + py::str(name).cast<std::string>();
    }
  }
  return valueOr(ex::parseConfigurations(list, "configurations"));
}

py::dict envelope(const std::string& plant_name, const Eigen::Vector3d& speed,
                  const py::object& configurations, int directions, int phases, double time,
                  double push_duration, double impulse_max, double resolution, double settle,
                  std::uint64_t seed, int seeds, int jobs, int scan, const py::object& robot,
                  const py::object& parameters, int delay, double com_noise, double zmp_noise,
                  std::optional<double> gyro_noise, const std::string& profile) {
  const bool mujoco = mujocoPlant(plant_name);
  ex::EnvelopeOptions options;
  options.configurations = configurationsFrom(configurations);
  options.directions = directions;
  options.phases = phases;
  options.time = time;
  options.push_duration = push_duration;
  options.impulse_max = impulse_max;
  options.resolution = resolution;
  options.settle = settle;
  options.seed = seed;
  options.seeds = seeds;
  options.jobs = jobs;
  options.scan_cells = scan;
  options.parameters_source = "the Python module's parameters";
  raiseIf(ex::validate(options));
  const RobotDescription description = robotFrom(robot);
  EngineParameters p = engineParametersFrom(parameters, defaultParameterFile(mujoco, profile));
  ex::EnvelopePlant plant;
  if (!mujoco) {
    ex::WalkOptions walk;
    walk.speed = speed;
    walk.delay_frames = delay;
    walk.com_noise_std.setConstant(com_noise);
    walk.zmp_noise_std.setConstant(zmp_noise);
    walk.gyro_noise_std.setConstant(gyro_noise.value_or(0.0));
    walk.duration = 1.0;
    raiseIf(ex::validate(walk));
    plant = ex::lipmEnvelopePlant(description, p, walk);
  } else {
#ifdef RSTEP_HAVE_MUJOCO
    refuseLipmNoise(com_noise, zmp_noise);
    ex::MujocoWalkOptions walk;
    if (delay != 0) ex::setSensorDelay(delay, walk, p);
    walk.profile = valueOr(mujoco::parseRobotProfile(profile));
    walk.speed = speed;
    walk.noise.gyro = gyro_noise;
    walk.duration = 1.0;
    (void)valueOr(ex::simulationOptions(walk));  // every check before the campaign
    plant = ex::mujocoEnvelopePlant(description, p, walk);
#endif
  }
  const ex::EnvelopeResult r = released([&] { return ex::runEnvelope(plant, options); });
  py::dict out = fromJson(ex::envelopeJson(r));
  py::list cells;
  for (const ex::EnvelopeCell& c : r.cells) {
    py::dict d;
    d["configuration"] = r.options.configurations[static_cast<std::size_t>(c.configuration)].name;
    d["direction"] = c.direction;
    d["phase"] = c.phase;
    d["azimuth_deg"] = c.azimuth_deg;
    d["push_time"] = c.push_time;
    d["support"] = c.support == Side::kLeft ? "left" : "right";
    d["single_support"] = c.single_support;
    d["step_fraction"] = c.step_fraction;
    d["threshold"] = c.search.threshold;
    d["censored"] = c.search.censored;
    d["walks"] = c.search.walks;
    d["realisation"] = c.realisation;
    d["seed"] = c.seed;
    cells.append(d);
  }
  out["cells"] = cells;
  return out;
}

#ifdef RSTEP_HAVE_MUJOCO
py::dict experiment(const std::string& name, std::optional<int> trials, std::uint64_t seed,
                    int jobs, std::optional<double> duration, std::optional<double> time,
                    std::optional<double> window, std::optional<double> speed,
                    std::optional<double> azimuth, double push_force, double push_duration,
                    double momentum, const std::string& layout, std::optional<double> beam_x,
                    std::optional<double> beam_y, std::optional<double> beam_length,
                    const std::string& profile, const py::object& robot,
                    const py::object& parameters) {
  const auto kind = ex::parseTrialExperiment(name);
  if (!kind) {
    throw py::value_error("experiment = '" + name +
                          "': must be one of push, pendulum, beam (the envelope: envelope())");
  }
  ex::TrialExperimentOptions options;
  options.experiment = *kind;
  if (trials && *trials <= 0) {
    throw py::value_error("trials = " + std::to_string(*trials) +
                          ": must be an integer in [1, 10000] (per configuration)");
  }
  options.trials = trials;
  options.seed = seed;
  options.jobs = jobs;
  options.duration = duration;
  options.window = window;
  options.profile = valueOr(mujoco::parseRobotProfile(profile));
  switch (*kind) {
    case ex::TrialExperiment::kPush:
      if (time) options.push_time = *time;
      if (speed) options.push_speed = *speed;
      if (azimuth) options.push_azimuth_deg = *azimuth;
      options.push_force = push_force;
      options.push_duration = push_duration;
      break;
    case ex::TrialExperiment::kPendulum:
      if (time) options.pendulum_time = *time;
      if (azimuth) options.pendulum_azimuth_deg = *azimuth;
      options.pendulum_momentum = momentum;
      break;
    case ex::TrialExperiment::kBeam:
      if (speed) options.beam_speed = *speed;
      if (layout == "one-foot") {
        options.beam_layout = ex::BeamLayout::kOneFoot;
      } else if (layout == "both-feet") {
        options.beam_layout = ex::BeamLayout::kBothFeet;
      } else {
        throw py::value_error("layout = '" + layout + "': must be one-foot or both-feet");
      }
      if (beam_x) options.beam_x = *beam_x;
      if (beam_y) options.beam_y = *beam_y;
      if (beam_length) options.beam_length = *beam_length;
      break;
  }
  const RobotDescription description = robotFrom(robot);
  const EngineParameters p = engineParametersFrom(parameters, defaultParameterFile(true, profile));
  options.parameters_source = "the Python module's parameters";
  raiseIf(ex::validate(options, p));
  const ex::TrialExperimentResult r =
      released([&] { return ex::runTrialExperiment(description, p, options); });
  py::dict out = fromJson(ex::resultsJson(r));
  py::list list;
  for (const ex::TrialResult& t : r.trials) {
    const ex::WalkSummary& s = t.summary.walk;
    py::dict d;
    d["index"] = t.index;
    d["configuration"] = r.configurations[static_cast<std::size_t>(t.configuration)].name;
    d["seed"] = t.seed;
    d["draw"] = t.draw;
    d["disturbance_time"] = t.disturbance_time;
    d["hit_time"] = t.hit_time;
    d["impulse"] = t.impulse;
    d["momentum_at_hit"] = t.momentum_at_hit;
    d["azimuth_deg"] = t.azimuth_deg;
    d["beam_x"] = t.beam_x;
    d["beam_y"] = t.beam_y;
    d["fell"] = s.fell;
    d["fall_time"] = s.fall_time;
    d["fall_reason"] = s.fall_reason;
    d["fall_body"] = t.summary.fall_body;
    d["steps"] = s.steps;
    d["modified_steps"] = s.modified_steps;
    d["max_tilt"] = t.summary.max_tilt;
    list.append(d);
  }
  out["trials"] = list;
  return out;
}
#endif

#ifdef RSTEP_HAVE_MPC
py::dict timing(double duration, bool cold, bool resolve, std::uint64_t seed,
                const py::object& robot, const py::object& parameters) {
  mpc::TimingOptions options;
  options.duration = duration;
  options.cold = cold;
  options.resolve = resolve;
  options.seed = seed;
  options.robot = robotFrom(robot);
  options.engine = engineParametersFrom(parameters, defaultParameterFile(false));
  const mpc::TimingResult r = released([&] { return mpc::runTimingExperiment(options); });
  py::dict out = fromJson(mpc::timingJson(r));
  py::dict series;
  for (const mpc::TimingSeries& t : r.series) {
    py::dict d;
    d["description"] = t.description;
    d["time_s"] = py::array_t<double>(static_cast<py::ssize_t>(t.time_s.size()), t.time_s.data());
    d["compute_us"] =
        py::array_t<double>(static_cast<py::ssize_t>(t.compute_us.size()), t.compute_us.data());
    d["fell"] = t.fell;
    d["failed_solves"] = t.failed_solves;
    d["variables"] = t.variables;
    d["constraints"] = t.constraints;
    series[py::str(t.name)] = d;
  }
  out["series"] = series;
  out["machine"] = r.machine;
  return out;
}
#endif

}  // namespace

void bindExperiments(py::module_& m) {
  const std::vector<std::vector<double>> none;
  m.def("walk", &walk, py::arg("plant") = "lipm", py::arg("speed") = Eigen::Vector3d(0.1, 0.0, 0.0),
        py::arg("duration") = 10.0, py::arg("start") = 0.5, py::arg("stop") = -1.0,
        py::arg("pushes") = none, py::arg("push_duration") = 0.1, py::arg("reactive") = true,
        py::arg("observer") = true, py::arg("seed") = 1, py::arg("delay") = py::none(),
        py::arg("com_noise") = 0.0, py::arg("zmp_noise") = 0.0, py::arg("gyro_noise") = py::none(),
        py::arg("robot") = py::none(), py::arg("parameters") = py::none(),
        py::arg("profile") = "stiff", py::arg("log") = true,
        "`rstep walk`: the engine in closed loop with a plant. Returns {'summary': summary.json "
        "as a dict, 'log': log.csv's columns as NumPy arrays, 'footsteps': the landings}.");
  m.def("envelope", &envelope, py::arg("plant") = "lipm",
        py::arg("speed") = Eigen::Vector3d(0.1, 0.0, 0.0), py::arg("configurations") = py::none(),
        py::arg("directions") = 8, py::arg("phases") = 10, py::arg("time") = 4.0,
        py::arg("push_duration") = 0.1, py::arg("impulse_max") = 6.0, py::arg("resolution") = 0.05,
        py::arg("settle") = 3.0, py::arg("seed") = 1, py::arg("seeds") = 1, py::arg("jobs") = 1,
        py::arg("scan") = 0, py::arg("robot") = py::none(), py::arg("parameters") = py::none(),
        py::arg("delay") = 0, py::arg("com_noise") = 0.0, py::arg("zmp_noise") = 0.0,
        py::arg("gyro_noise") = py::none(), py::arg("profile") = "stiff",
        "`rstep experiment envelope`: the threshold impulse of every (configuration, direction, "
        "phase) cell, the median over `seeds` noise realisations. Returns envelope.json as a "
        "dict, with 'cells' (one per search).");
#ifdef RSTEP_HAVE_MUJOCO
  m.def("experiment", &experiment, py::arg("name"), py::arg("trials") = py::none(),
        py::arg("seed") = 1, py::arg("jobs") = 1, py::arg("duration") = py::none(),
        py::arg("time") = py::none(), py::arg("window") = py::none(), py::arg("speed") = py::none(),
        py::arg("azimuth") = py::none(), py::arg("push_force") = 20.0,
        py::arg("push_duration") = 0.1, py::arg("momentum") = 1.13, py::arg("layout") = "one-foot",
        py::arg("beam_x") = py::none(), py::arg("beam_y") = py::none(),
        py::arg("beam_length") = py::none(), py::arg("profile") = "stiff",
        py::arg("robot") = py::none(), py::arg("parameters") = py::none(),
        "`rstep experiment push|pendulum|beam` on the MuJoCo Nao. Returns results.json as a "
        "dict, with 'trials'.");
#endif
#ifdef RSTEP_HAVE_MPC
  m.def("timing", &timing, py::arg("duration") = 4.0, py::arg("cold") = true,
        py::arg("resolve") = true, py::arg("seed") = 1, py::arg("robot") = py::none(),
        py::arg("parameters") = py::none(),
        "`rstep experiment timing`: the per-frame computation time of the preview engine and the "
        "MPC baseline on the LIPM plant. Returns timing.json as a dict, with 'series' (each "
        "configuration's frame times as NumPy arrays) and 'machine'.");
#endif
}

}  // namespace rstep::python
