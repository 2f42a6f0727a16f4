// The closed-loop walk on the MuJoCo Nao (mujoco_walk.hpp).
#include "rstep/experiments/mujoco_walk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <utility>

#include "rstep/core/common/validation.hpp"
#include "rstep/experiments/report.hpp"

namespace rstep::experiments {
namespace {

// Accumulates StepRealisation frame by frame (until a fall).
class StepRealisationTracker {
 public:
  void observe(const EngineSignals& signals, const MujocoFrame& frame) {
    if (signals.phase == Phase::kSingleSupport) {
      const double load = frame.sole_force[index(other(signals.support))];
      load_sum_ += load;
      if (load > StepRealisation::kLoadedForce) ++loaded_frames_;
      ++single_frames_;
    }
    if (have_support_ && signals.support != support_) {
      pending_ = StepRealisation::kSettleFrames;
      from_ = support_;
    }
    support_ = signals.support;
    have_support_ = true;
    if (pending_ > 0 && --pending_ == 0) read(signals, frame);
  }
  [[nodiscard]] StepRealisation result() const {
    StepRealisation r = r_;
    if (r.steps > 0) r.shortfall_mean = shortfall_sum_ / r.steps;
    if (single_frames_ > 0) {
      r.swing_load_mean = load_sum_ / single_frames_;
      r.swing_loaded_fraction = static_cast<double>(loaded_frames_) / single_frames_;
    }
    return r;
  }

 private:
  void read(const EngineSignals& signals, const MujocoFrame& frame) {
    const Side to = other(from_);
    const Eigen::Vector2d commanded =
        (signals.foot[index(to)].position_world - signals.foot[index(from_)].position_world)
            .head<2>();
    const Eigen::Vector2d made =
        (frame.sole_true[index(to)] - frame.sole_true[index(from_)]).head<2>();
    const double shortfall = (commanded - made).norm();
    ++r_.steps;
    shortfall_sum_ += shortfall;
    r_.shortfall_max = std::max(r_.shortfall_max, shortfall);
    r_.commanded_max = std::max(r_.commanded_max, commanded.norm());
  }

  StepRealisation r_;
  double shortfall_sum_ = 0;
  double load_sum_ = 0;
  int loaded_frames_ = 0;
  int single_frames_ = 0;
  Side support_ = Side::kLeft;
  Side from_ = Side::kLeft;
  bool have_support_ = false;
  int pending_ = 0;
};

// Building a model goes through mj_loadXML, which MuJoCo 2.2.2 does not document as safe to
// call from several threads at once (trials run in parallel): one model is built at a time
// (about 4 ms each; the simulations then run concurrently, each on its own mjModel/mjData).
std::mutex g_model_build_mutex;

std::optional<Error> checkRange(const std::string& name, double value, double lo, double hi,
                                const std::string& unit) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    return valueError(
        name, value,
        "must be in [" + formatValue(lo) + ", " + formatValue(hi) + "] (" + unit + ")");
  }
  return std::nullopt;
}

}  // namespace

void setSensorDelay(int frames, MujocoWalkOptions& options, EngineParameters& parameters) {
  options.delay_frames = frames;
  parameters.sensors.delay_frames = frames;
}

const char* profileParameterFile(mujoco::RobotProfile profile) noexcept {
  switch (profile) {
    case mujoco::RobotProfile::kStiff:
      return "mujoco_stiff.yaml";
    case mujoco::RobotProfile::kRealNao:
      return "mujoco_real_nao.yaml";
    case mujoco::RobotProfile::kSimRobot2016:
      return "mujoco_simrobot2016.yaml";
  }
  return "mujoco.yaml";
}

std::optional<Error> validate(const MujocoWalkOptions& o) {
  for (int i = 0; i < 3; ++i) {
    if (auto e = checkRange("--speed[" + std::to_string(i) + "]", o.speed(i), -10, 10,
                            "m/s, m/s, rad/s")) {
      return e;
    }
  }
  if (!std::isfinite(o.duration) || o.duration <= 0 || o.duration > 3600) {
    return valueError("--duration", o.duration, "must be in (0, 3600] (s)");
  }
  // A start after the end: the robot stands the whole run.
  if (auto e = checkRange("start_time", o.start_time, 0, 1e6, "s")) return e;
  if (!std::isfinite(o.stop_time)) return valueError("--stop", o.stop_time, "must be finite (s)");
  if (o.pushes.size() > 64) {
    return valueError("--push", static_cast<double>(o.pushes.size()), "at most 64 pushes");
  }
  for (std::size_t i = 0; i < o.pushes.size(); ++i) {
    const mujoco::Push& p = o.pushes[i];
    const std::string name = "--push[" + std::to_string(i) + "]";
    if (auto e = checkRange(name + ".time", p.start, 0, o.duration, "s, within the run")) return e;
    if (!std::isfinite(p.duration) || p.duration <= 0 || p.duration > 10) {
      return valueError(name + ".duration", p.duration, "must be in (0, 10] (s)");
    }
    for (int j = 0; j < 3; ++j) {
      if (!std::isfinite(p.force_world(j))) {
        return valueError(name + ".force", p.force_world(j), "must be finite (N)");
      }
    }
    if (p.force_world.norm() > 1000) {
      return valueError(name + ".force", p.force_world.norm(), "|F| must be <= 1000 (N)");
    }
  }
  if (o.pendulum) {
    if (auto e =
            checkRange("--pendulum.time", o.pendulum->time, 0, o.duration, "s, within the run")) {
      return e;
    }
    // The upper bound depends on the pendulum's geometry: mujoco::validate checks it.
    if (!std::isfinite(o.pendulum->momentum) || o.pendulum->momentum <= 0) {
      return valueError("--pendulum.momentum", o.pendulum->momentum, "must be > 0 (N s)");
    }
  }
  if (o.beam) {
    if (auto e = checkRange("--beam.x", o.beam->center_world.x(), -10, 10, "m")) return e;
    if (auto e = checkRange("--beam.y", o.beam->center_world.y(), -10, 10, "m")) return e;
    if (auto e =
            checkRange("--beam.yaw", o.beam->yaw, -std::numbers::pi, std::numbers::pi, "rad")) {
      return e;
    }
    if (!std::isfinite(o.beam->length) || o.beam->length <= 0 || o.beam->length > 10) {
      return valueError("--beam.length", o.beam->length, "must be in (0, 10] (m)");
    }
  }
  const auto noise = [](const char* flag, const std::optional<double>& v, double max,
                        const char* unit) -> std::optional<Error> {
    return v ? checkRange(flag, *v, 0, max, unit) : std::nullopt;
  };
  if (auto e = noise("--joint-noise", o.noise.joint, 0.1, "rad")) return e;
  if (auto e = noise("--body-angle-noise", o.noise.body_angle, 0.1, "rad")) return e;
  if (auto e = noise("--gyro-noise", o.noise.gyro, 1, "rad/s")) return e;
  if (auto e = noise("--accelerometer-noise", o.noise.accelerometer, 5, "m/s^2")) return e;
  if (auto e = noise("--fsr-noise", o.noise.fsr, 5, "N")) return e;
  if (o.delay_frames && (*o.delay_frames < 0 || *o.delay_frames > SensorParameters::kMaxDelay)) {
    return Error{"--delay", std::to_string(*o.delay_frames), "must be in [0, 32] (frames)"};
  }
  if (auto e = checkRange("after_fall", o.after_fall, 0, 60, "s")) return e;
  return std::nullopt;
}

EngineParameters walkParameters(const EngineParameters& parameters,
                                const MujocoWalkOptions& options) {
  EngineParameters p = parameters;
  p.modifier.enabled = p.modifier.enabled && options.reactive;
  p.observer_feedback = p.observer_feedback && options.observer;
  return p;
}

Expected<mujoco::SimulationOptions> simulationOptions(const MujocoWalkOptions& options) {
  if (auto e = validate(options)) return *e;
  mujoco::SimulationOptions so = mujoco::profileOptions(options.profile);
  if (options.model_override) {
    if (auto e = options.model_override(so)) return *e;
  }
  if (options.delay_frames) so.delay_frames = *options.delay_frames;
  so.seed = options.seed;
  const MujocoSensorNoise& n = options.noise;
  so.joint_noise = n.joint.value_or(so.joint_noise);
  so.body_angle_noise = n.body_angle.value_or(so.body_angle_noise);
  so.gyro_noise = n.gyro.value_or(so.gyro_noise);
  so.accelerometer_noise = n.accelerometer.value_or(so.accelerometer_noise);
  so.fsr_noise = n.fsr.value_or(so.fsr_noise);
  so.pushes = options.pushes;
  so.model.beam = options.beam;
  if (options.torque_scale) so.model.torque_scale = *options.torque_scale;
  if (options.pendulum) {
    so.model.pendulum = mujoco::PendulumOptions{};
    so.pendulum_release = options.pendulum;
  }
  if (auto e = mujoco::validate(so)) return *e;
  return so;
}

Expected<MujocoWalkResult> runMujocoWalk(const RobotDescription& description,
                                         const EngineParameters& parameters_in,
                                         const MujocoWalkOptions& options,
                                         const MujocoProgress& progress) {
  const EngineParameters parameters = walkParameters(parameters_in, options);
  auto so = simulationOptions(options);
  if (!so) return so.error();
  auto engine =
      WalkingEngine::create(description, parameters, options.balance ? options.balance() : nullptr);
  if (!engine) return engine.error();

  auto created = [&] {
    const std::lock_guard<std::mutex> lock(g_model_build_mutex);
    return mujoco::NaoSimulation::create(description, *so);
  }();
  if (!created) return created.error();
  mujoco::NaoSimulation sim = std::move(created).value();
  sim.reset(engine->standingPose());

  std::optional<mujoco::VideoRecorder> video;
  if (options.video) {
    auto recorder = mujoco::VideoRecorder::create(sim, *options.video, options.video_options);
    if (!recorder) return recorder.error();
    video.emplace(std::move(recorder).value());
    if (auto e = video->capture()) return *e;  // the first frame, at time 0
  }

  MujocoWalkResult result;
  result.options = options;
  result.options.delay_frames = so->delay_frames;
  result.options.noise = {so->joint_noise, so->body_angle_noise, so->gyro_noise,
                          so->accelerometer_noise, so->fsr_noise};
  // What ran (a configuration may have switched them off already).
  result.options.reactive = parameters.modifier.enabled;
  result.options.observer = parameters.observer_feedback;
  result.foot = description.feet.outline;
  const double dt = description.control_period;
  const auto frames = static_cast<std::int64_t>(std::llround(options.duration / dt));
  if (options.log) {
    result.rows.reserve(static_cast<std::size_t>(frames));
    result.frames.reserve(static_cast<std::size_t>(frames));
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  WalkSummaryTracker tracker;
  StepRealisationTracker steps_made;
  MujocoWalkSummary& ms = result.summary;
  double fall_end = -1;
  for (std::int64_t k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) * dt;
    const WalkRequest request =
        walkRequestAt(options.speed, options.start_time, options.stop_time, t);
    // The simulation's state of frame k (the one the sensors of this frame describe, before
    // their delay), then one period.
    WalkRow row;
    MujocoFrame frame;
    const Eigen::Vector3d com = sim.comWorld();
    const Eigen::Vector3d com_velocity = sim.comVelocityWorld();
    row.com_true = com.head<2>();
    row.com_velocity_true = com_velocity.head<2>();
    frame.com_z = com.z();
    frame.com_velocity_z = com_velocity.z();
    const std::optional<Eigen::Vector3d> cop = sim.copWorld();
    frame.cop_valid = cop.has_value();
    row.zmp_true = cop ? Eigen::Vector2d(cop->head<2>()) : Eigen::Vector2d(kNaN, kNaN);
    frame.torso_tilt = sim.torsoTilt();
    frame.sole_force = sim.soleForce();
    for (Side side : {Side::kLeft, Side::kRight}) {
      const Eigen::Isometry3d sole = sim.soleWorld(side);
      const Eigen::Vector3d z = sole.linear().col(2);
      frame.sole_true[index(side)] = {sole.translation().x(), sole.translation().y(),
                                      std::atan2(z.x(), z.z())};
    }
    if (options.log) frame.joints_true = sim.jointAngles();

    const JointCommand& command = engine->step(request, sim.sensors());
    sim.step(command.angles);
    if (video) {
      if (auto e = video->capture()) return *e;
    }
    row.signals = engine->signals();
    row.fell = sim.fallen();
    row.joints = command.angles;
    frame.impulse_world = sim.appliedImpulseWorld();
    tracker.observe(*engine, row, t, dt, request.walk);
    if (!tracker.summary.fell && !row.fell) steps_made.observe(row.signals, frame);
    if (!row.fell) ms.max_tilt = std::max(ms.max_tilt, frame.torso_tilt);
    if (options.log) {
      result.rows.push_back(row);
      result.frames.push_back(frame);
    }
    WalkSummary& s = tracker.summary;
    if (row.fell && !s.fell) {
      s.fell = true;
      s.fall_time = sim.fallTime().value_or(t + dt);
      s.fall_reason = mujoco::name(sim.fallReason());
      ms.fall_body = sim.fallBody();
      fall_end = t + options.after_fall;
    }
    if (progress) progress(t + dt);
    if (fall_end >= 0 && t >= fall_end) break;
  }
  tracker.finish(*engine);
  ms.walk = tracker.summary;
  ms.step_realisation = steps_made.result();
  result.footsteps = std::move(tracker.footsteps);
  ms.applied_impulse_world = sim.appliedImpulseWorld();
  for (const mujoco::Push& p : options.pushes) ms.pushes.push_back(mujoco::describe(p));
  ms.pendulum = sim.pendulum();
  if (video) {
    ms.video_frames = video->frames();
    if (auto e = video->finish()) return *e;
  }
  return result;
}

std::string describeFall(const WalkSummary& s, const std::string& fall_body) {
  if (!s.fell) return "no fall";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "FELL at %.3f s", s.fall_time);
  return std::string(buffer) + " (" + s.fall_reason + (fall_body.empty() ? "" : ": " + fall_body) +
         ")";
}

std::string mujocoWalkSummaryJson(const MujocoWalkResult& result) {
  const MujocoWalkOptions& o = result.options;
  const MujocoWalkSummary& s = result.summary;
  JsonObject json =
      walkSummaryObject(s.walk, "mujoco", o.speed, o.reactive, o.observer, o.seed, o.pushes.size());
  const auto vector3 = [](const Eigen::Vector3d& v) {
    const double values[3] = {v.x(), v.y(), v.z()};
    return jsonArray(values);
  };
  std::string pushes = "[";
  for (std::size_t i = 0; i < s.pushes.size(); ++i) {
    pushes += (i ? ", " : "") + jsonString(s.pushes[i]);
  }
  pushes += "]";
  const Eigen::Vector3d& impulse = s.applied_impulse_world;
  json.add("fall_body", s.walk.fell && !s.fall_body.empty() ? jsonString(s.fall_body) : "null")
      .add("max_tilt", s.max_tilt)
      .add("applied_impulse", vector3(impulse))
      .add("applied_impulse_norm", impulse.norm())
      .add("applied_impulse_azimuth_deg",
           impulse.head<2>().norm() > 0
               ? jsonNumber(std::atan2(impulse.y(), impulse.x()) * 180.0 / std::numbers::pi)
               : "null")
      .add("push_descriptions", pushes);
  const StepRealisation& r = s.step_realisation;
  JsonObject steps;
  steps.add("steps", static_cast<double>(r.steps))
      .add("shortfall_mean", r.shortfall_mean)
      .add("shortfall_max", r.shortfall_max)
      .add("commanded_max", r.commanded_max)
      .add("swing_load_mean", r.swing_load_mean)
      .add("swing_loaded_fraction", r.swing_loaded_fraction);
  json.add("step_realisation", steps.text(4));
  if (o.pendulum) {
    JsonObject p;
    p.add("release_time", o.pendulum->time)
        .add("requested_momentum", o.pendulum->momentum)
        .add("azimuth", o.pendulum->azimuth)
        .add("hit_time", s.pendulum.hit_time ? jsonNumber(*s.pendulum.hit_time) : "null")
        .add("momentum_at_hit", s.pendulum.momentum_at_hit)
        .add("impulse_on_robot", s.pendulum.impulse_on_robot);
    json.add("pendulum", p.text(4));
  } else {
    json.add("pendulum", "null");
  }
  if (o.beam) {
    JsonObject b;
    b.add("x", o.beam->center_world.x())
        .add("y", o.beam->center_world.y())
        .add("yaw", o.beam->yaw)
        .add("length", o.beam->length)
        .add("width", o.beam->width);
    json.add("beam", b.text(4));
  } else {
    json.add("beam", "null");
  }
  JsonObject noise;
  noise.add("joint", o.noise.joint.value_or(0))
      .add("body_angle", o.noise.body_angle.value_or(0))
      .add("gyro", o.noise.gyro.value_or(0))
      .add("accelerometer", o.noise.accelerometer.value_or(0))
      .add("fsr", o.noise.fsr.value_or(0));
  json.add("profile", jsonString(mujoco::name(o.profile)))
      .add("sensor_delay_frames", static_cast<double>(o.delay_frames.value_or(0)));
  json.add("noise", noise.text(4)).add("video_frames", static_cast<double>(s.video_frames));
  return json.text() + "\n";
}

std::vector<Column> mujocoWalkLogColumns(const MujocoWalkResult& result) {
  const std::vector<MujocoFrame>& f = result.frames;
  std::vector<RowColumn> plant{
      {"com_true_z", [&f](std::size_t i) { return f[i].com_z; }},
      {"com_vel_true_z", [&f](std::size_t i) { return f[i].com_velocity_z; }},
      {"torso_tilt", [&f](std::size_t i) { return f[i].torso_tilt; }},
      {"cop_valid", [&f](std::size_t i) { return f[i].cop_valid ? 1.0 : 0.0; }},
      {"sole_force_l", [&f](std::size_t i) { return f[i].sole_force[index(Side::kLeft)]; }},
      {"sole_force_r", [&f](std::size_t i) { return f[i].sole_force[index(Side::kRight)]; }},
      {"sole_true_l_x", [&f](std::size_t i) { return f[i].sole_true[0].x(); }},
      {"sole_true_l_y", [&f](std::size_t i) { return f[i].sole_true[0].y(); }},
      {"sole_true_l_pitch", [&f](std::size_t i) { return f[i].sole_true[0].z(); }},
      {"sole_true_r_x", [&f](std::size_t i) { return f[i].sole_true[1].x(); }},
      {"sole_true_r_y", [&f](std::size_t i) { return f[i].sole_true[1].y(); }},
      {"sole_true_r_pitch", [&f](std::size_t i) { return f[i].sole_true[1].z(); }},
      {"impulse_x", [&f](std::size_t i) { return f[i].impulse_world.x(); }},
      {"impulse_y", [&f](std::size_t i) { return f[i].impulse_world.y(); }}};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    plant.push_back({"q_true_" + std::string(kJointNames[j]),
                     [&f, j](std::size_t i) { return f[i].joints_true[j]; }});
  }
  return walkLogColumns(result.rows, plant);
}

Expected<WalkOutputs> writeMujocoWalkOutputs(const MujocoWalkResult& result,
                                             const std::filesystem::path& dir,
                                             const std::optional<std::filesystem::path>& gnuplot) {
  std::vector<Marker> markers;
  for (const mujoco::Push& p : result.options.pushes) markers.push_back({p.start, "push", "red"});
  if (result.summary.pendulum.hit_time) {
    markers.push_back({*result.summary.pendulum.hit_time, "pendulum", "red"});
  }
  const WalkSummary& s = result.summary.walk;
  if (s.fell) markers.push_back({s.fall_time, "fall", "black"});
  return writeWalkFiles(dir, mujocoWalkLogColumns(result), mujocoWalkSummaryJson(result),
                        walkPlots(result.rows, result.footsteps, result.foot, markers), gnuplot);
}

}  // namespace rstep::experiments
