// The MPC as the walking engine's balance controller (mpc_balance.hpp).
#include "rstep/mpc/mpc_balance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>

namespace rstep::mpc {

namespace {

Eigen::Vector2d rotated(double yaw, const Eigen::Vector2d& v) {
  return Eigen::Rotation2Dd(yaw) * v;
}

}  // namespace

void MpcSolveStatistics::add(double seconds, bool ok) noexcept {
  ++solves;
  if (!ok) ++failed;
  total_s += seconds;
  max_s = std::max(max_s, seconds);
  const auto bin = static_cast<int>(std::min(seconds / kBin, static_cast<double>(kBins - 1)));
  ++histogram[static_cast<std::size_t>(std::max(bin, 0))];
}

double MpcSolveStatistics::quantile(double q) const noexcept {
  if (solves <= 0) return 0.0;
  const auto rank = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::ceil(q * static_cast<double>(solves))));
  std::int64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += histogram[static_cast<std::size_t>(i)];
    if (seen >= rank) return (i + 1) * kBin;
  }
  return max_s;
}

MpcParameters defaultMpcBalanceParameters() {
  MpcParameters p;
  p.solver = MpcSolver::kRiccati;
  p.sampling_period = 0.01;
  p.horizon = 100;
  // The ZMP centred in the soles as much as the velocity is tracked: with Herdt's 1e-6 the ZMP
  // rides the soles' margins and the MuJoCo Nao falls within 10 s of turning (docs/mpc.md).
  p.beta = 1.0;
  return p;
}

MpcBalance::MpcBalance(MpcBalanceOptions options) : options_(std::move(options)) {}

std::optional<Error> MpcBalance::initialize(const EngineParameters& e) {
  mpc_.reset();
  MpcParameters p = options_.mpc;
  const WalkingParameters& w = e.walking;
  dt_ = e.preview.dt;
  step_frames_ = w.stepFrames();
  double_support_frames_ = w.doubleSupportFrames();
  // One source of truth: the engine's model, gait timing, soles and reach.
  p.g = e.preview.g;
  p.com_height = e.preview.zc;
  p.step_period = step_frames_ * dt_;
  p.double_support = double_support_frames_ * dt_;
  p.foot = {w.foot.front, w.foot.back, w.foot.inner, w.foot.outer};
  p.lateral_distance = w.lateral_distance;
  p.reachable = {{w.reach_x_min, w.min_lateral_distance},
                 {w.reach_x_max, w.min_lateral_distance},
                 {w.reach_x_max, w.reach_y_max},
                 {w.reach_x_min, w.reach_y_max}};
  p.max_step_yaw = std::min(w.reach_yaw_max, 1.5);
  const int needed =
      static_cast<int>(std::ceil(p.horizon * p.sampling_period / p.step_period - 1e-9));
  p.previewed_steps = std::max(p.previewed_steps, needed);
  // The MPC runs once a frame: its samples must be whole frames.
  const double samples = p.sampling_period / dt_;
  if (!(std::abs(samples - std::round(samples)) <= 1e-9 && samples >= 1)) {
    return Error{
        "mpc.sampling_period", formatValue(p.sampling_period),
        "must be a whole multiple of the engine's preview.dt = " + formatValue(dt_) + " (s)"};
  }
  auto created = HerdtMpc::create(p);
  if (!created) return created.error();
  mpc_.emplace(std::move(created).value());
  parameters_ = p;
  h_over_g_ = p.com_height / p.g;
  reset();
  return std::nullopt;
}

void MpcBalance::reset() noexcept {
  started_ = false;
  info_ = MpcSolveInfo{};
  if (mpc_) mpc_->reset();
}

void MpcBalance::step(const BalanceInput& in, BalanceOutput& out) noexcept {
  out.active = false;
  out.target_count = 0;
  if (!mpc_ || in.plan == nullptr) return;
  const PatternGenerator& plan = *in.plan;
  using Kind = Footstep::Kind;
  if (!started_) {
    // The walk's first entry fixes the MPC's time origin, frame and first support foot.
    for (int i = 0; i < plan.stepCount(); ++i) {
      const Footstep& f = plan.step(i);
      if (f.kind != Kind::kStart || f.end_frame <= in.frame) continue;  // a walk yet to come
      first_landing_ = f.end_frame;
      origin_ = first_landing_ - 2 * step_frames_;
      centre_ = 0.5 * (f.support_world.position() + f.other_world.position());
      yaw_ = meanYaw(f.support_world.yaw, f.other_world.yaw);
      mpc_->reset(f.side == Side::kLeft);
      started_ = true;
      break;
    }
    if (!started_) return;
  }
  if (in.frame < origin_) return;
  const int current = plan.indexAt(in.frame);
  if (current >= 0) {
    const Footstep& f = plan.step(current);
    if (f.kind == Kind::kStand && f.begin_frame >= first_landing_) {
      started_ = false;  // standing again: the preview controller stops the robot
      return;
    }
  }
  const auto toMpc = [&](const Eigen::Vector2d& world) -> Eigen::Vector2d {
    return rotated(-yaw_, world - centre_);
  };
  const auto toWorld = [&](const Eigen::Vector2d& local) -> Eigen::Vector2d {
    return centre_ + rotated(yaw_, local);
  };
  const auto phaseOf = [&](std::int64_t begin_frame) {
    return 2 + static_cast<int>(std::llround(static_cast<double>(begin_frame - first_landing_) /
                                             static_cast<double>(step_frames_)));
  };
  // The current support foot where the plan really put it.
  if (current >= 0) {
    const Footstep& f = plan.step(current);
    const int phase = f.kind == Kind::kStart ? 1 : (f.landing ? phaseOf(f.begin_frame) : 0);
    if (phase >= 1 && f.kind != Kind::kStand) {
      mpc_->setLandedFoot(phase, toMpc(f.support_world.position()), f.support_world.yaw - yaw_);
    }
  }
  // The yaws of the plan's next landings (the MPC's soles and reach turn with them).
  for (int i = std::max(current, 0); i < plan.stepCount(); ++i) {
    const Footstep& f = plan.step(i);
    if (f.kind != Kind::kStep || !f.landing || f.begin_frame <= in.frame) continue;
    mpc_->setPlannedYaw(phaseOf(f.begin_frame), f.support_world.yaw - yaw_);
  }
  // The estimate in the MPC's frame: (c, c', c'') with c'' = g/h (c - p) (M2).
  const Eigen::Vector2d c = toMpc({in.state[0](0), in.state[1](0)});
  const Eigen::Vector2d v = rotated(-yaw_, {in.state[0](1), in.state[1](1)});
  const Eigen::Vector2d z = toMpc({in.state[0](2), in.state[1](2)});
  const Eigen::Vector2d a = (c - z) / h_over_g_;
  const Eigen::Vector3d sx(c.x(), v.x(), a.x());
  const Eigen::Vector3d sy(c.y(), v.y(), a.y());
  const double t = static_cast<double>(in.frame - origin_) * dt_;
  const auto start = std::chrono::steady_clock::now();
  info_ = mpc_->solve(t, sx, sy, in.commanded_speed.head<2>(), true, in.commanded_speed.z());
  out.solved = info_.qp.status == QpStatus::kOptimal;
  if (options_.statistics) {
    options_.statistics->add(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
        out.solved);
  }
  // The plan's first jerk over one frame (M1): the next state, back in the world frame.
  const Eigen::Vector2d jerk = mpc_->jerkAt(t);
  const Eigen::Vector3d nx = integrateJerk(sx, jerk.x(), dt_);
  const Eigen::Vector3d ny = integrateJerk(sy, jerk.y(), dt_);
  const Eigen::Vector2d c1 = toWorld({nx(0), ny(0)});
  const Eigen::Vector2d v1 = rotated(yaw_, {nx(1), ny(1)});
  const Eigen::Vector2d z1 = toWorld({nx(0) - h_over_g_ * nx(2), ny(0) - h_over_g_ * ny(2)});
  for (int axis = 0; axis < 2; ++axis) {
    out.next[static_cast<std::size_t>(axis)] = {c1(axis), v1(axis), z1(axis)};
  }
  out.active = true;
  // The MPC's next feet become the plan's landings (only the steps it has planned).
  const int now = mpc_->phaseAt(t);
  for (int i = std::max(current, 0); i < plan.stepCount(); ++i) {
    const Footstep& f = plan.step(i);
    if (f.kind != Kind::kStep || !f.landing || f.begin_frame <= in.frame) continue;
    const int phase = phaseOf(f.begin_frame);
    if (phase <= now || phase > now + parameters_.previewed_steps) continue;
    if (out.target_count >= BalanceOutput::kMaxTargets) break;
    out.targets[static_cast<std::size_t>(out.target_count++)] = {f.id,
                                                                 toWorld(mpc_->plannedFoot(phase))};
  }
}

std::unique_ptr<BalanceController> makeMpcBalance(MpcSolver solver,
                                                  std::shared_ptr<MpcSolveStatistics> statistics) {
  MpcBalanceOptions options;
  options.mpc.solver = solver;
  options.statistics = std::move(statistics);
  return std::make_unique<MpcBalance>(std::move(options));
}

}  // namespace rstep::mpc
