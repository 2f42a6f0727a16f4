// The closed-loop walk on the LIPM robot (walk.hpp).
#include "rstep/experiments/walk.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "rstep/core/common/validation.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/sim/lipm_robot.hpp"

namespace rstep::experiments {
namespace {}  // namespace

std::optional<Error> validate(const WalkOptions& o) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(o.speed(i)) || std::abs(o.speed(i)) > 10.0) {
      return valueError("--speed[" + std::to_string(i) + "]", o.speed(i),
                        "must be finite and in [-10, 10] (m/s, m/s, rad/s)");
    }
  }
  if (!std::isfinite(o.duration) || o.duration <= 0 || o.duration > 3600) {
    return valueError("--duration", o.duration, "must be in (0, 3600] (s)");
  }
  if (!std::isfinite(o.start_time) || o.start_time < 0 || o.start_time > o.duration) {
    return valueError("start_time", o.start_time, "must be in [0, duration] (s)");
  }
  if (!std::isfinite(o.stop_time)) return valueError("--stop", o.stop_time, "must be finite (s)");
  if (static_cast<int>(o.pushes.size()) > sim::LipmPlantParameters::kMaxPushes) {
    return valueError(
        "--push", static_cast<double>(o.pushes.size()),
        "at most " + std::to_string(sim::LipmPlantParameters::kMaxPushes) + " pushes");
  }
  for (std::size_t i = 0; i < o.pushes.size(); ++i) {
    if (auto e = sim::validate(o.pushes[i], static_cast<int>(i))) return e;
    if (o.pushes[i].time > o.duration) {
      return valueError("--push[" + std::to_string(i) + "].time", o.pushes[i].time,
                        "must be within the run, [0, " + formatValue(o.duration) + "] (s)");
    }
  }
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(o.com_noise_std(i)) || o.com_noise_std(i) < 0 || o.com_noise_std(i) > 0.1)
      return valueError("--com-noise", o.com_noise_std(i), "must be in [0, 0.1] (m)");
    if (!std::isfinite(o.zmp_noise_std(i)) || o.zmp_noise_std(i) < 0 || o.zmp_noise_std(i) > 0.1)
      return valueError("--zmp-noise", o.zmp_noise_std(i), "must be in [0, 0.1] (m)");
    if (!std::isfinite(o.gyro_noise_std(i)) || o.gyro_noise_std(i) < 0 || o.gyro_noise_std(i) > 1)
      return valueError("--gyro-noise", o.gyro_noise_std(i), "must be in [0, 1] (rad/s)");
  }
  if (o.delay_frames < 0 || o.delay_frames > sim::LipmPlantParameters::kMaxDelay) {
    return valueError(
        "--delay", o.delay_frames,
        "must be in 0.." + std::to_string(sim::LipmPlantParameters::kMaxDelay) + " (frames)");
  }
  if (!std::isfinite(o.after_fall) || o.after_fall < 0 || o.after_fall > 60) {
    return valueError("after_fall", o.after_fall, "must be in [0, 60] (s)");
  }
  return std::nullopt;
}

Expected<WalkResult> runLipmWalk(const RobotDescription& description,
                                 const EngineParameters& parameters_in,
                                 const WalkOptions& options) {
  if (auto e = validate(options)) return *e;
  EngineParameters parameters = parameters_in;
  parameters.modifier.enabled = parameters.modifier.enabled && options.reactive;
  parameters.observer_feedback = parameters.observer_feedback && options.observer;
  parameters.sensors.delay_frames = options.delay_frames;
  auto engine =
      WalkingEngine::create(description, parameters, options.balance ? options.balance() : nullptr);
  if (!engine) return engine.error();

  sim::LipmPlantParameters plant = sim::plantFor(parameters, description);
  plant.seed = options.seed;
  plant.com_noise_std = options.com_noise_std;
  plant.zmp_noise_std = options.zmp_noise_std;
  plant.gyro_noise_std = options.gyro_noise_std;
  auto robot =
      sim::LipmRobot::create(plant, description.feet, options.pushes, parameters.sensors.pivot);
  if (!robot) return robot.error();

  WalkResult result;
  result.options = options;
  result.foot = description.feet.outline;
  const double dt = parameters.preview.dt;
  const auto frames = static_cast<std::int64_t>(std::llround(options.duration / dt));
  if (options.log) result.rows.reserve(static_cast<std::size_t>(frames));
  robot->reset(*engine);
  double fall_end = -1;

  WalkSummaryTracker tracker;
  for (std::int64_t k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) * dt;
    const WalkRequest request =
        walkRequestAt(options.speed, options.start_time, options.stop_time, t);
    // The plant's state of frame k (aligned with the signals of frame k), then one period.
    WalkRow row;
    row.com_true = robot->plant().com();
    row.com_velocity_true = robot->plant().comVelocity();
    row.zmp_true = robot->plant().zmp();
    const JointCommand& command = engine->step(request, robot->sensors());
    robot->advance(*engine);
    row.signals = engine->signals();
    row.zmp_outside = robot->plant().zmpOutside();
    row.capture_outside = robot->plant().capturePointOutside();
    row.fell = robot->plant().fell();
    row.joints = command.angles;
    if (options.log) result.rows.push_back(row);
    tracker.observe(*engine, row, t, dt, request.walk);

    WalkSummary& s = tracker.summary;
    if (row.fell && !s.fell) {
      s.fell = true;
      s.fall_time = robot->plant().fallTime();
      s.fall_reason = sim::name(robot->plant().fallReason());
      fall_end = t + options.after_fall;
    }
    if (fall_end >= 0 && t >= fall_end) break;
  }
  tracker.finish(*engine);
  result.summary = tracker.summary;
  result.footsteps = std::move(tracker.footsteps);
  return result;
}

WalkRequest walkRequestAt(const Eigen::Vector3d& speed, double start_time, double stop_time,
                          double t) {
  WalkRequest request;
  request.walk = t >= start_time && (stop_time < 0 || t < stop_time);
  if (request.walk) {
    request.vx = speed.x();
    request.vy = speed.y();
    request.vtheta = speed.z();
  }
  return request;
}

void WalkSummaryTracker::observe(const WalkingEngine& engine, const WalkRow& row, double t,
                                 double dt, bool walking) {
  const EngineSignals& sig = row.signals;
  WalkSummary& s = summary;
  // Touchdowns: a new landing entry begins.
  const Stance stance = engine.plan().stanceAt(sig.frame);
  if (stance.step != nullptr && stance.step->landing && stance.step->begin_frame == sig.frame &&
      stance.step->id != last_landing_id_) {
    last_landing_id_ = stance.step->id;
    ++s.steps;
    footsteps.push_back(*stance.step);
  }
  if (walking && walk_start_ < 0 && sig.state == WalkState::kWalking) {
    walk_start_ = t;
    walk_start_com_ = row.com_true;
    walk_start_yaw_ = 0.5 * (sig.foot[0].yaw_world + sig.foot[1].yaw_world);
  }
  if (walk_start_ >= 0 && walking && !row.fell && t > walk_start_) {
    const double span = t - walk_start_;
    const double yaw = 0.5 * (sig.foot[0].yaw_world + sig.foot[1].yaw_world);
    s.average_speed = {(row.com_true.x() - walk_start_com_.x()) / span,
                       (row.com_true.y() - walk_start_com_.y()) / span,
                       (yaw - walk_start_yaw_) / span};
  }
  if (!row.fell) {
    // p of xh[k+1] against its target p_ref[k+1].
    s.max_zmp_error = std::max(s.max_zmp_error, (sig.zmp_command - sig.zmp_reference).norm());
    s.max_com_error = std::max(s.max_com_error, (sig.com_observed - row.com_true).norm());
  }
  if ((sig.flags & kEngineIkClamped) != 0) ++s.ik_clamped_frames;
  if ((sig.flags & kEngineNonFinite) != 0) ++s.nonfinite_frames;
  s.duration = t + dt;
}

void WalkSummaryTracker::finish(const WalkingEngine& engine) {
  summary.modified_steps = engine.signals().modified_steps;
}

JsonObject walkSummaryObject(const WalkSummary& s, std::string_view plant,
                             const Eigen::Vector3d& requested_speed, bool reactive, bool observer,
                             std::uint64_t seed, std::size_t pushes) {
  JsonObject speed;
  speed.add("vx", requested_speed.x())
      .add("vy", requested_speed.y())
      .add("vtheta", requested_speed.z());
  JsonObject average;
  average.add("vx", s.average_speed.x())
      .add("vy", s.average_speed.y())
      .add("vtheta", s.average_speed.z());
  JsonObject json;
  json.add("plant", jsonString(plant))
      .add("fell", s.fell ? "true" : "false")
      .add("fall_time", s.fell ? jsonNumber(s.fall_time) : "null")
      .add("fall_reason", s.fell ? jsonString(s.fall_reason) : "null")
      .add("duration", s.duration)
      .add("steps", static_cast<double>(s.steps))
      .add("modified_steps", static_cast<double>(s.modified_steps))
      .add("max_zmp_error", s.max_zmp_error)
      .add("max_com_error", s.max_com_error)
      .add("requested_speed", speed.text(4))
      .add("average_speed", average.text(4))
      .add("reactive", reactive ? "true" : "false")
      .add("observer", observer ? "true" : "false")
      .add("seed", static_cast<double>(seed))
      .add("pushes", static_cast<double>(pushes))
      .add("ik_clamped_frames", static_cast<double>(s.ik_clamped_frames))
      .add("nonfinite_frames", static_cast<double>(s.nonfinite_frames));
  return json;
}

std::string walkSummaryJson(const WalkResult& result) {
  const WalkOptions& o = result.options;
  return walkSummaryObject(result.summary, "lipm", o.speed, o.reactive, o.observer, o.seed,
                           o.pushes.size())
             .text() +
         "\n";
}

std::vector<Column> walkLogColumns(std::span<const WalkRow> rows,
                                   std::span<const RowColumn> plant) {
  std::vector<Column> columns;
  const auto add = [&](const std::string& name, const std::function<double(const WalkRow&)>& f) {
    Column c{name, {}};
    c.values.reserve(rows.size());
    for (const WalkRow& r : rows) c.values.push_back(f(r));
    columns.push_back(std::move(c));
  };
  add("time", [](const WalkRow& r) { return r.signals.time; });
  add("frame", [](const WalkRow& r) { return static_cast<double>(r.signals.frame); });
  add("state", [](const WalkRow& r) { return static_cast<double>(r.signals.state); });
  add("phase", [](const WalkRow& r) { return static_cast<double>(r.signals.phase); });
  add("support_left",
      [](const WalkRow& r) { return r.signals.support == Side::kLeft ? 1.0 : 0.0; });
  const char* axes = "xy";
  for (int i = 0; i < 3; ++i) {
    add(std::string("speed_cmd_") + "xyt"[i],
        [i](const WalkRow& r) { return r.signals.commanded_speed(i); });
  }
  for (int i = 0; i < 2; ++i) {
    const std::string a(1, axes[i]);
    add("zmp_ref_" + a, [i](const WalkRow& r) { return r.signals.zmp_reference(i); });
    add("zmp_obs_" + a, [i](const WalkRow& r) { return r.signals.zmp_observed(i); });
    add("zmp_cmd_" + a, [i](const WalkRow& r) { return r.signals.zmp_command(i); });
    add("zmp_meas_" + a, [i](const WalkRow& r) { return r.signals.zmp_measured(i); });
    add("zmp_true_" + a, [i](const WalkRow& r) { return r.zmp_true(i); });
    add("com_obs_" + a, [i](const WalkRow& r) { return r.signals.com_observed(i); });
    add("com_vel_obs_" + a, [i](const WalkRow& r) { return r.signals.com_velocity_observed(i); });
    add("com_meas_" + a, [i](const WalkRow& r) { return r.signals.com_measured(i); });
    add("com_vel_meas_" + a, [i](const WalkRow& r) { return r.signals.com_velocity_measured(i); });
    add("com_true_" + a, [i](const WalkRow& r) { return r.com_true(i); });
    add("com_vel_true_" + a, [i](const WalkRow& r) { return r.com_velocity_true(i); });
    add("com_target_" + a, [i](const WalkRow& r) { return r.signals.com_target(i); });
    for (int j = 0; j < 3; ++j) {
      add("obs_err_" + a + std::to_string(j), [i, j](const WalkRow& r) {
        return r.signals.observer_error[static_cast<std::size_t>(i)](j);
      });
    }
    add("modification_" + a, [i](const WalkRow& r) {
      double sum = 0;
      for (int m = 0; m < r.signals.modification_count; ++m) {
        const AppliedModification& am = r.signals.modifications[static_cast<std::size_t>(m)];
        if (am.decided.axis == i) sum += am.applied;
      }
      return sum;
    });
  }
  add("com_target_z", [](const WalkRow& r) { return r.signals.com_target.z(); });
  for (Side side : {Side::kLeft, Side::kRight}) {
    const std::string f = side == Side::kLeft ? "foot_l_" : "foot_r_";
    for (int j = 0; j < 3; ++j) {
      add(f + "xyz"[j],
          [side, j](const WalkRow& r) { return r.signals.foot[index(side)].position_world(j); });
    }
    add(f + "yaw", [side](const WalkRow& r) { return r.signals.foot[index(side)].yaw_world; });
  }
  add("swing_target_x", [](const WalkRow& r) { return r.signals.swing_target.position_world.x(); });
  add("swing_target_y", [](const WalkRow& r) { return r.signals.swing_target.position_world.y(); });
  add("body_roll", [](const WalkRow& r) { return r.signals.body_angle.x(); });
  add("body_pitch", [](const WalkRow& r) { return r.signals.body_angle.y(); });
  add("landed_roll", [](const WalkRow& r) { return r.signals.landed_foot_angle.x(); });
  add("landed_pitch", [](const WalkRow& r) { return r.signals.landed_foot_angle.y(); });
  for (int j = 0; j < 3; ++j) {
    add(std::string("torso_") + "xyz"[j],
        [j](const WalkRow& r) { return r.signals.torso_position(j); });
  }
  add("modified_steps",
      [](const WalkRow& r) { return static_cast<double>(r.signals.modified_steps); });
  add("engine_flags", [](const WalkRow& r) { return static_cast<double>(r.signals.flags); });
  add("sensor_flags", [](const WalkRow& r) { return static_cast<double>(r.signals.sensor_flags); });
  add("controller_status",
      [](const WalkRow& r) { return static_cast<double>(r.signals.controller_status); });
  for (const RowColumn& p : plant) {
    Column c{p.name, {}};
    c.values.reserve(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) c.values.push_back(p.value(r));
    columns.push_back(std::move(c));
  }
  add("fell", [](const WalkRow& r) { return r.fell ? 1.0 : 0.0; });
  for (std::size_t j = 0; j < kJointCount; ++j) {
    add("q_" + std::string(kJointNames[j]), [j](const WalkRow& r) { return r.joints[j]; });
  }
  return columns;
}

std::vector<LinePlot> walkPlots(std::span<const WalkRow> rows, std::span<const Footstep> footsteps,
                                const FootOutline& foot, const std::vector<Marker>& markers) {
  const char* axes = "xy";
  const auto series = [&](const std::string& title, const std::function<double(const WalkRow&)>& fx,
                          const std::function<double(const WalkRow&)>& fy, const std::string& color,
                          bool dashed) {
    Series s;
    s.title = title;
    s.color = color;
    s.dashed = dashed;
    s.x.reserve(rows.size());
    s.y.reserve(rows.size());
    for (const WalkRow& r : rows) {
      s.x.push_back(fx(r));
      s.y.push_back(fy(r));
    }
    return s;
  };
  LinePlot top;
  top.title = "Seen from above: feet, ZMP and CoM (world frame)";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  top.width = 1000;
  top.height = 700;
  for (const Footstep& f : footsteps) {
    // Sole outline of every landing (final, modified position).
    const FootOutline& o = foot;
    const double sg = sign(f.side);
    Series s;
    s.title = "";
    s.color = f.side == Side::kLeft ? "#2ca02c" : "#9467bd";
    s.line_width = 1.0;
    const double c = std::cos(f.support_world.yaw);
    const double sn = std::sin(f.support_world.yaw);
    const double xs[5] = {o.front, o.front, -o.back, -o.back, o.front};
    const double ys[5] = {sg * o.outer, -sg * o.inner, -sg * o.inner, sg * o.outer, sg * o.outer};
    for (int i = 0; i < 5; ++i) {
      s.x.push_back(f.support_world.x + c * xs[i] - sn * ys[i]);
      s.y.push_back(f.support_world.y + sn * xs[i] + c * ys[i]);
    }
    top.series.push_back(std::move(s));
  }
  top.series.push_back(series(
      "reference ZMP", [](const WalkRow& r) { return r.signals.zmp_reference.x(); },
      [](const WalkRow& r) { return r.signals.zmp_reference.y(); }, "#1f77b4", true));
  top.series.push_back(series(
      "ZMP (plant)", [](const WalkRow& r) { return r.zmp_true.x(); },
      [](const WalkRow& r) { return r.zmp_true.y(); }, "#ff7f0e", false));
  top.series.push_back(series(
      "CoM (plant)", [](const WalkRow& r) { return r.com_true.x(); },
      [](const WalkRow& r) { return r.com_true.y(); }, "#d62728", false));
  std::vector<LinePlot> plots{top};
  for (int i = 0; i < 2; ++i) {
    LinePlot p;
    p.title = std::string("Axis ") + axes[i] + " over time (world frame)";
    p.x_label = "time [s]";
    p.y_label = std::string(1, axes[i]) + " [m]";
    p.markers = markers;
    p.series.push_back(series(
        "reference ZMP",
        [dt = rows.empty() ? 0.0
                           : (rows.size() > 1 ? rows[1].signals.time - rows[0].signals.time : 0.0)](
            const WalkRow& r) { return r.signals.time + dt; },
        [i](const WalkRow& r) { return r.signals.zmp_reference(i); }, "#1f77b4", true));
    p.series.push_back(series(
        "observed ZMP", [](const WalkRow& r) { return r.signals.time; },
        [i](const WalkRow& r) { return r.signals.zmp_observed(i); }, "#ff7f0e", false));
    p.series.push_back(series(
        "ZMP (plant)", [](const WalkRow& r) { return r.signals.time; },
        [i](const WalkRow& r) { return r.zmp_true(i); }, "#17becf", false));
    p.series.push_back(series(
        "measured CoM", [](const WalkRow& r) { return r.signals.time; },
        [i](const WalkRow& r) { return r.signals.com_measured(i); }, "#8c564b", true));
    p.series.push_back(series(
        "observed CoM", [](const WalkRow& r) { return r.signals.time; },
        [i](const WalkRow& r) { return r.signals.com_observed(i); }, "#d62728", false));
    p.series.push_back(series(
        "CoM (plant)", [](const WalkRow& r) { return r.signals.time; },
        [i](const WalkRow& r) { return r.com_true(i); }, "black", false));
    plots.push_back(std::move(p));
  }
  return plots;
}

Expected<WalkOutputs> writeWalkFiles(const std::filesystem::path& dir, std::span<const Column> log,
                                     const std::string& summary_json,
                                     const std::vector<LinePlot>& plots,
                                     const std::optional<std::filesystem::path>& gnuplot) {
  if (auto e = createOutputDirectory(dir)) return *e;
  WalkOutputs outputs;
  if (auto e = writeCsv(dir / "log.csv", log)) return *e;
  outputs.files.push_back(dir / "log.csv");
  if (auto e = writeTextFile(dir / "summary.json", summary_json)) return *e;
  outputs.files.push_back(dir / "summary.json");
  const char* stems[] = {"top", "x", "y"};
  outputs.plots_rendered = gnuplot.has_value();
  for (std::size_t i = 0; i < plots.size() && i < 3; ++i) {
    auto rendered = renderPlot(plots[i], dir, stems[i], gnuplot);
    if (!rendered) return rendered.error();
    outputs.files.push_back(rendered->rendered ? rendered->png : rendered->script);
    outputs.plots_rendered = outputs.plots_rendered && rendered->rendered;
  }
  return outputs;
}

std::vector<Column> walkLogColumns(const WalkResult& result) {
  const std::vector<WalkRow>& rows = result.rows;
  const std::vector<RowColumn> plant{
      {"zmp_outside", [&rows](std::size_t i) { return rows[i].zmp_outside; }},
      {"capture_outside", [&rows](std::size_t i) { return rows[i].capture_outside; }}};
  return walkLogColumns(rows, plant);
}

Expected<WalkOutputs> writeWalkOutputs(const WalkResult& result, const std::filesystem::path& dir,
                                       const std::optional<std::filesystem::path>& gnuplot) {
  const std::vector<WalkRow>& rows = result.rows;
  std::vector<Marker> markers;
  for (const sim::Push& p : result.options.pushes) markers.push_back({p.time, "push", "red"});
  if (result.summary.fell) markers.push_back({result.summary.fall_time, "fall", "black"});
  return writeWalkFiles(dir, walkLogColumns(result), walkSummaryJson(result),
                        walkPlots(rows, result.footsteps, result.foot, markers), gnuplot);
}

}  // namespace rstep::experiments
