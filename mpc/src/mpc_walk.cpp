#include "rstep/mpc/mpc_walk.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace rstep::mpc {

namespace {

int periods(double duration, double dt) { return static_cast<int>(std::llround(duration / dt)); }

}  // namespace

std::optional<Error> validate(const MpcWalkOptions& o) {
  MpcParameters mpc = o.mpc;
  mpc.g = o.plant.g;
  mpc.com_height = o.plant.zc;
  if (auto e = validate(mpc)) return e;
  if (auto e = sim::validate(o.plant)) return e;
  const double dt = o.plant.dt;
  const int k = periods(o.solve_period, dt);
  if (!std::isfinite(o.solve_period) || k < 1 || std::abs(k * dt - o.solve_period) > 1e-9 ||
      o.solve_period > mpc.sampling_period + 1e-12) {
    return Error{"walk.solve_period", formatValue(o.solve_period),
                 "must be a multiple of the plant's dt = " + formatValue(dt) +
                     " and <= mpc.sampling_period = " + formatValue(mpc.sampling_period) + " (s)"};
  }
  const int shadow = periods(o.shadow_solve_period, dt);
  if (!std::isfinite(o.shadow_solve_period) || o.shadow_solve_period < 0 ||
      (o.shadow_solve_period > 0 &&
       (shadow < 1 || std::abs(shadow * dt - o.shadow_solve_period) > 1e-9))) {
    return Error{"walk.shadow_solve_period", formatValue(o.shadow_solve_period),
                 "must be 0 or a multiple of the plant's dt = " + formatValue(dt) + " (s)"};
  }
  if (!std::isfinite(o.duration) || o.duration <= 0 || o.duration > 3600) {
    return Error{"walk.duration", formatValue(o.duration), "must be in (0, 3600] (s)"};
  }
  if (!o.velocity.allFinite()) {
    return Error{"walk.velocity", formatValue(o.velocity.norm()), "must be finite (m/s)"};
  }
  if (!std::isfinite(o.yaw_rate)) {
    return Error{"walk.yaw_rate", formatValue(o.yaw_rate), "must be finite (rad/s)"};
  }
  return std::nullopt;
}

Expected<MpcWalkResult> runMpcWalk(const MpcWalkOptions& o) {
  if (auto e = validate(o)) return *e;
  MpcParameters parameters = o.mpc;
  parameters.g = o.plant.g;
  parameters.com_height = o.plant.zc;
  auto created = HerdtMpc::create(parameters);
  if (!created) return created.error();
  HerdtMpc mpc = std::move(created).value();
  HerdtMpc shadow = mpc;
  const int shadow_every =
      o.shadow_solve_period > 0 ? periods(o.shadow_solve_period, o.plant.dt) : 0;
  sim::LipmPlantParameters plant_parameters = o.plant;
  plant_parameters.seed = o.seed;
  auto plant_created = sim::LipmPlant::create(plant_parameters, o.pushes);
  if (!plant_created) return plant_created.error();
  sim::LipmPlant plant = std::move(plant_created).value();

  const double dt = o.plant.dt;
  const double h_over_g = parameters.com_height / parameters.g;
  const int solve_every = periods(o.solve_period, dt);
  const int frames = periods(o.duration, dt);
  MpcWalkResult result;
  result.frames.reserve(static_cast<std::size_t>(frames));
  plant.reset(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  mpc.reset();
  Eigen::Vector3d sx = Eigen::Vector3d::Zero();
  Eigen::Vector3d sy = Eigen::Vector3d::Zero();
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  int landed_phase = 1;  // phase 1's support (the left foot) stands from the start
  double solve_time_sum = 0;

  // The state from the plant; c'' from the last commanded ZMP (LIPM: c'' = g/h (c - z)), so
  // that the commanded ZMP stays continuous.
  auto plantState = [&](Eigen::Vector3d& x, Eigen::Vector3d& y) {
    const Eigen::Vector2d c = plant.com();
    const Eigen::Vector2d v = plant.comVelocity();
    x << c.x(), v.x(), (c.x() - zmp.x()) / h_over_g;
    y << c.y(), v.y(), (c.y() - zmp.y()) / h_over_g;
  };
  for (int k = 0; k < frames && !plant.fell(); ++k) {
    const double t = k * dt;
    MpcWalkFrame f;
    f.time = t;
    if (k % solve_every == 0) {
      plantState(sx, sy);
      const auto start = std::chrono::steady_clock::now();
      const MpcSolveInfo info = mpc.solve(t, sx, sy, o.velocity, o.warm_start, o.yaw_rate);
      f.solve_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      f.solved = true;
      f.stance_changed = info.stance_changed;
      f.status = info.qp.status;
      f.iterations = info.qp.iterations;
      f.variables = info.variables;
      f.constraints = info.equalities + info.inequalities;
      ++result.summary.solves;
      if (info.qp.status != QpStatus::kOptimal) ++result.summary.failed_solves;
      solve_time_sum += f.solve_time_s;
      result.summary.max_solve_time_s = std::max(result.summary.max_solve_time_s, f.solve_time_s);
      if (o.on_progress) o.on_progress(t, result.summary.solves, o.duration);
    }
    if (shadow_every > 0 && k % shadow_every == 0) {
      Eigen::Vector3d shx;
      Eigen::Vector3d shy;
      plantState(shx, shy);
      const auto start = std::chrono::steady_clock::now();
      const MpcSolveInfo info = shadow.solve(t, shx, shy, o.velocity, o.warm_start, o.yaw_rate);
      f.shadow_solve_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      f.shadow_solved = true;
      f.shadow_stance_changed = info.stance_changed;
    }
    // Footsteps that landed (the timeline is the MPC's).
    const int phase = mpc.phaseAt(t);
    while (landed_phase < phase) {
      ++landed_phase;
      result.footsteps.push_back({landed_phase * parameters.step_period, landed_phase,
                                  mpc.plannedFoot(landed_phase), mpc.plannedYaw(landed_phase)});
    }
    const SupportRegion region = mpc.supportAt(t);
    std::array<Eigen::Vector2d, 8> corners;
    int count = 0;
    for (const Rectangle* r : {&region.current, &region.previous}) {
      for (const Eigen::Vector2d& c : r->corners()) corners[count++] = c;
    }
    std::array<Eigen::Vector2d, 9> hull;  // convexHull needs one more than the input
    const int vertices = rstep::convexHull(corners, hull);
    plant.setSupportPolygon(std::span<const Eigen::Vector2d>(hull.data(), vertices));
    // Integrate the plan over the period (M1) and command its ZMP (M2).
    const Eigen::Vector2d jerk = mpc.jerkAt(t);
    const Eigen::Vector2d z0(sx(0) - h_over_g * sx(2), sy(0) - h_over_g * sy(2));
    sx = integrateJerk(sx, jerk.x(), dt);
    sy = integrateJerk(sy, jerk.y(), dt);
    const Eigen::Vector2d z1(sx(0) - h_over_g * sx(2), sy(0) - h_over_g * sy(2));
    result.summary.max_zmp_violation = std::max(
        result.summary.max_zmp_violation,
        rstep::distanceOutside(std::span<const Eigen::Vector2d>(hull.data(), vertices), z0));
    f.com_world = plant.com();
    f.com_velocity_world = plant.comVelocity();
    f.zmp_world = z0;
    f.support_world = mpc.plannedFoot(phase);
    f.next_foot_world = mpc.plannedFoot(phase + 1);
    f.support_yaw = phase == 0 ? 0.0 : mpc.plannedYaw(phase);
    f.heading = mpc.heading();
    plant.advance(z0, z1);
    zmp = z1;
    if (k % solve_every != solve_every - 1) {
      // Between solves the plan runs open loop on the plant's state, which a push changes.
      plantState(sx, sy);
    }
    result.frames.push_back(f);
  }
  MpcWalkSummary& s = result.summary;
  s.fell = plant.fell();
  s.fall_time = plant.fallTime();
  s.steps = static_cast<int>(result.footsteps.size());
  if (s.solves > 0) s.mean_solve_time_s = solve_time_sum / s.solves;
  // Mean velocity over the last two steps (or the whole walk if shorter).
  if (!result.frames.empty()) {
    const MpcWalkFrame& last = result.frames.back();
    const double window = std::min(last.time, 2 * parameters.step_period);
    const auto back = static_cast<std::size_t>(std::llround(window / dt));
    if (back > 0 && back < result.frames.size()) {
      const MpcWalkFrame& first = result.frames[result.frames.size() - 1 - back];
      s.mean_velocity_world = (last.com_world - first.com_world) / (last.time - first.time);
    }
  }
  return result;
}

}  // namespace rstep::mpc
