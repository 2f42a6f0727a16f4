// Herdt et al. (2010) MPC with automatic footstep placement; see herdt_mpc.hpp and docs/mpc.md.
#include "rstep/mpc/herdt_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rstep::mpc {

namespace {

constexpr double kTimeEps = 1e-9;
constexpr int kRing = 64;

int slot(int phase) { return ((phase % kRing) + kRing) % kRing; }

Error refuse(const std::string& name, double value, const std::string& allowed) {
  return Error{"mpc." + name, formatValue(value), allowed};
}

bool finitePositive(double v) { return std::isfinite(v) && v > 0; }

// The most steps that can start within a horizon of length NT (phases after the current one
// that hold a sample, see HerdtMpc::build).
int maxFeetInHorizon(int horizon, double sampling_period, double step_period) {
  return static_cast<int>(std::ceil(horizon * sampling_period / step_period - kTimeEps));
}

// R(yaw) v, exact (v itself) at yaw 0.
Eigen::Vector2d rotate(double c, double s, const Eigen::Vector2d& v) {
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

}  // namespace

const char* toString(SizePolicy policy) noexcept {
  return policy == SizePolicy::kFixed ? "fixed" : "varying";
}

const char* toString(MpcSolver solver) noexcept {
  return solver == MpcSolver::kDense ? "dense" : "riccati";
}

std::optional<Error> validate(const MpcParameters& p) {
  if (!finitePositive(p.g)) return refuse("g", p.g, "must be finite and > 0 (m/s^2)");
  if (!finitePositive(p.com_height)) {
    return refuse("com_height", p.com_height, "must be finite and > 0 (m)");
  }
  if (!std::isfinite(p.sampling_period) || p.sampling_period < 0.001 || p.sampling_period > 1) {
    return refuse("sampling_period", p.sampling_period, "must be in [0.001, 1] (s)");
  }
  if (p.horizon < 1 || p.horizon > 400) {
    return refuse("horizon", p.horizon, "must be an integer in [1, 400] (samples)");
  }
  if (!std::isfinite(p.step_period) || p.step_period < 2 * p.sampling_period - kTimeEps) {
    return refuse(
        "step_period", p.step_period,
        "must be finite and >= 2 sampling_period = " + formatValue(2 * p.sampling_period) + " (s)");
  }
  const int needed = maxFeetInHorizon(p.horizon, p.sampling_period, p.step_period);
  if (needed > 8) {
    return refuse("horizon", p.horizon,
                  "must span at most 8 steps: horizon * sampling_period <= 8 step_period");
  }
  if (p.size_policy == SizePolicy::kFixed &&
      (p.previewed_steps < needed || p.previewed_steps > 8)) {
    return refuse("previewed_steps", p.previewed_steps,
                  "must be in [" + std::to_string(needed) +
                      ", 8] (the steps that start within the horizon, ceil(N T / step_period))");
  }
  if (!std::isfinite(p.alpha) || p.alpha < 0) {
    return refuse("alpha", p.alpha, "must be finite and >= 0");
  }
  if (!finitePositive(p.beta)) return refuse("beta", p.beta, "must be finite and > 0");
  if (!finitePositive(p.gamma)) return refuse("gamma", p.gamma, "must be finite and > 0");
  const std::pair<const char*, double> foot[] = {{"foot.front", p.foot.front},
                                                 {"foot.back", p.foot.back},
                                                 {"foot.inner", p.foot.inner},
                                                 {"foot.outer", p.foot.outer}};
  for (const auto& [name, value] : foot) {
    if (!finitePositive(value)) return refuse(name, value, "must be finite and > 0 (m)");
  }
  const double half = 0.5 * std::min(p.foot.front + p.foot.back, p.foot.inner + p.foot.outer);
  if (!std::isfinite(p.zmp_margin) || p.zmp_margin < 0 || p.zmp_margin >= half) {
    return refuse("zmp_margin", p.zmp_margin,
                  "must be in [0, " + formatValue(half) + ") (m): the ZMP region is empty");
  }
  if (!finitePositive(p.lateral_distance)) {
    return refuse("lateral_distance", p.lateral_distance, "must be finite and > 0 (m)");
  }
  const auto vertices = static_cast<int>(p.reachable.size());
  if (vertices < 3 || vertices > MpcParameters::kMaxPolygonVertices) {
    return refuse("reachable", vertices, "must have 3 to 8 vertices (it has this many)");
  }
  double area = 0;
  for (int i = 0; i < vertices; ++i) {
    const Eigen::Vector2d& a = p.reachable[i];
    const Eigen::Vector2d& b = p.reachable[(i + 1) % vertices];
    const Eigen::Vector2d& c = p.reachable[(i + 2) % vertices];
    if (!a.allFinite()) return refuse("reachable", i, "vertex is not finite (index given)");
    const double cross = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
    if (cross < 0) {
      return refuse("reachable", i,
                    "must be convex and counter-clockwise (turns clockwise after this vertex)");
    }
    area += a.x() * b.y() - b.x() * a.y();
  }
  if (!(0.5 * area > 1e-8)) {
    return refuse("reachable", 0.5 * area, "must enclose an area > 0 (m^2): the polygon is empty");
  }
  if (!std::isfinite(p.double_support) || p.double_support < 0 ||
      p.double_support > 0.5 * p.step_period) {
    return refuse("double_support", p.double_support,
                  "must be in [0, step_period / 2 = " + formatValue(0.5 * p.step_period) + "] (s)");
  }
  if (p.freeze_samples < 0 || p.freeze_samples > p.horizon) {
    return refuse("freeze_samples", p.freeze_samples, "must be in [0, horizon] (samples)");
  }
  if (!std::isfinite(p.max_step_yaw) || p.max_step_yaw < 0 || p.max_step_yaw > 1.5) {
    return refuse("max_step_yaw", p.max_step_yaw, "must be in [0, 1.5] (rad)");
  }
  if (p.qp.max_iterations < 1) {
    return refuse("qp.max_iterations", p.qp.max_iterations, "must be >= 1");
  }
  if (!finitePositive(p.qp.feasibility_tolerance)) {
    return refuse("qp.feasibility_tolerance", p.qp.feasibility_tolerance, "must be finite and > 0");
  }
  if (p.ipm.max_iterations < 1) {
    return refuse("ipm.max_iterations", p.ipm.max_iterations, "must be >= 1");
  }
  const std::pair<const char*, double> ipm[] = {{"ipm.complementarity", p.ipm.complementarity},
                                                {"ipm.primal", p.ipm.primal},
                                                {"ipm.dual", p.ipm.dual}};
  for (const auto& [name, value] : ipm) {
    if (!finitePositive(value)) return refuse(name, value, "must be finite and > 0");
  }
  return std::nullopt;
}

PredictionMatrices predictionMatrices(int horizon, double t, double h_over_g) {
  PredictionMatrices m;
  const int n = horizon;
  m.pvs.setZero(n, 3);
  m.pzs.setZero(n, 3);
  m.pvu.setZero(n, n);
  m.pzu.setZero(n, n);
  for (int i = 1; i <= n; ++i) {
    const double it = i * t;
    m.pvs.row(i - 1) << 0.0, 1.0, it;                       // M3
    m.pzs.row(i - 1) << 1.0, it, 0.5 * it * it - h_over_g;  // M3
    for (int j = 1; j <= i; ++j) {
      const double k = i - j;
      m.pvu(i - 1, j - 1) = (1.0 + 2.0 * k) * t * t / 2.0;
      m.pzu(i - 1, j - 1) = (1.0 + 3.0 * k + 3.0 * k * k) * t * t * t / 6.0 - t * h_over_g;
    }
  }
  return m;
}

Eigen::Vector3d integrateJerk(const Eigen::Vector3d& s, double jerk, double dt) noexcept {
  // M1: the discrete triple integrator.
  return {s(0) + dt * s(1) + dt * dt / 2 * s(2) + dt * dt * dt / 6 * jerk,
          s(1) + dt * s(2) + dt * dt / 2 * jerk, s(2) + dt * jerk};
}

Expected<HerdtMpc> HerdtMpc::create(const MpcParameters& parameters) {
  if (auto error = validate(parameters)) return *error;
  return HerdtMpc(parameters);
}

HerdtMpc::HerdtMpc(const MpcParameters& parameters)
    : p_(parameters), solver_(parameters.qp), ipm_(parameters.ipm) {
  const int n = p_.horizon;
  pm_ = predictionMatrices(n, p_.sampling_period, p_.com_height / p_.g);
  quu_ = p_.alpha * pm_.pvu.transpose() * pm_.pvu + p_.beta * pm_.pzu.transpose() * pm_.pzu;
  quu_.diagonal().array() += p_.gamma;
  edges_ = static_cast<int>(p_.reachable.size());
  reach_rows_.resize(edges_, 3);
  reach_centre_.setZero();
  for (int e = 0; e < edges_; ++e) {
    const Eigen::Vector2d& a = p_.reachable[e];
    const Eigen::Vector2d& b = p_.reachable[(e + 1) % edges_];
    Eigen::Vector2d normal(b.y() - a.y(), -(b.x() - a.x()));  // outward for a CCW polygon
    normal.normalize();
    reach_rows_.row(e) << normal.x(), normal.y(), normal.dot(a);
    reach_centre_ += a / edges_;
  }
  const int feet = std::max(p_.size_policy == SizePolicy::kFixed ? p_.previewed_steps : 0,
                            maxFeetInHorizon(n, p_.sampling_period, p_.step_period));
  const int vars = 2 * (n + feet);
  const int rows = 4 * n + edges_ * feet;
  qp_.reserve(vars, 2 * feet, rows);
  solver_.reserve(vars, 2 * feet, rows);
  stage_.reserve(n);
  ipm_.reserve(n);
  row_keys_.assign(static_cast<std::size_t>(rows), 0);
  active_keys_.assign(static_cast<std::size_t>(rows), 0);
  guess_.assign(static_cast<std::size_t>(rows), 0);
  sample_phase_.resize(n);
  lambda_.resize(n);
  var_.resize(n, 2);
  weight_.resize(n, 2);
  zc_.resize(n, 2);
  zmp_lo_.resize(n, 2);
  zmp_hi_.resize(n, 2);
  rot_.resize(n, 2);
  vref_.setZero(n, 2);
  e_.resize(n);
  w_.resize(n);
  plan_u_x_.setZero(n);
  plan_u_y_.setZero(n);
  reset();
}

void HerdtMpc::reset(bool first_support_left) noexcept {
  first_left_ = first_support_left;
  phase_ = 0;
  started_ = false;
  known_.fill(false);
  planned_.fill(false);
  yaw_given_.fill(false);
  feet_.fill(Eigen::Vector2d::Zero());  // the ring's unknown entries are never read but copied
  yaw_.fill(0.0);
  heading_ = heading_time_ = yaw_rate_ = 0;
  initial_left_ = {0.0, p_.lateral_distance};
  initial_right_ = {0.0, -p_.lateral_distance};
  feet_[0] = 0.5 * (initial_left_ + initial_right_);
  feet_[1] = first_left_ ? initial_left_ : initial_right_;
  known_[0] = known_[1] = true;
  planned_[0] = planned_[1] = true;
  has_plan_ = false;
  plan_u_x_.setZero();
  plan_u_y_.setZero();
  active_key_count_ = 0;
  last_n_ = last_me_ = last_mi_ = -1;
}

void HerdtMpc::setLandedFoot(int phase, const Eigen::Vector2d& ankle, double yaw) noexcept {
  if (phase < 1 || phase > phase_ + 1 || !ankle.allFinite() || !std::isfinite(yaw)) return;
  feet_[slot(phase)] = ankle;
  yaw_[slot(phase)] = yaw;
  known_[slot(phase)] = true;
  planned_[slot(phase)] = true;
}

void HerdtMpc::setPlannedYaw(int phase, double yaw) noexcept {
  if (phase <= phase_ || phase >= phase_ + kRing / 2 || !std::isfinite(yaw)) return;
  yaw_[slot(phase)] = yaw;
  yaw_given_[slot(phase)] = true;
}

int HerdtMpc::phaseAt(double time) const noexcept {
  return std::max(0, static_cast<int>(std::floor(time / p_.step_period + kTimeEps)));
}

Eigen::Vector2d HerdtMpc::plannedFoot(int phase) const noexcept { return feet_[slot(phase)]; }

double HerdtMpc::plannedYaw(int phase) const noexcept { return yaw_[slot(phase)]; }

std::array<Eigen::Vector2d, 4> Rectangle::corners() const noexcept {
  std::array<Eigen::Vector2d, 4> c{Eigen::Vector2d(x_min, y_min), Eigen::Vector2d(x_max, y_min),
                                   Eigen::Vector2d(x_max, y_max), Eigen::Vector2d(x_min, y_max)};
  if (yaw == 0) return c;  // exactly the bounds
  const double cy = std::cos(yaw);
  const double sy = std::sin(yaw);
  for (Eigen::Vector2d& v : c) v = pivot + rotate(cy, sy, v - pivot);
  return c;
}

Rectangle HerdtMpc::footRectangle(int phase, const Eigen::Vector2d& ankle) const noexcept {
  const FootRectangle& f = p_.foot;
  Rectangle r;
  r.pivot = ankle;
  r.yaw = phase == 0 ? 0.0 : yaw_[slot(phase)];
  r.x_min = ankle.x() - f.back;
  r.x_max = ankle.x() + f.front;
  if (phase == 0) {  // initial double support: the bounding rectangle of both feet
    r.x_min = std::min(initial_left_.x(), initial_right_.x()) - f.back;
    r.x_max = std::max(initial_left_.x(), initial_right_.x()) + f.front;
    r.y_min = initial_right_.y() - f.outer;
    r.y_max = initial_left_.y() + f.outer;
  } else if (isLeft(phase)) {
    r.y_min = ankle.y() - f.inner;
    r.y_max = ankle.y() + f.outer;
  } else {
    r.y_min = ankle.y() - f.outer;
    r.y_max = ankle.y() + f.inner;
  }
  return r;
}

SupportRegion HerdtMpc::supportAt(double time) const noexcept {
  const int phase = phaseAt(time);
  SupportRegion r;
  r.current = footRectangle(phase, feet_[slot(phase)]);
  // Every step starts with a double support, the first one (phase 1) on the standing feet: the
  // right foot lifts double_support after the start of phase 1, as a support foot after a
  // landing (the QP's rows are the single foot's from phase 1's first sample on).
  r.double_support = phase >= 1 && time - phase * p_.step_period < p_.double_support - kTimeEps;
  r.previous = r.double_support ? footRectangle(phase - 1, feet_[slot(phase - 1)]) : r.current;
  return r;
}

Eigen::Vector2d HerdtMpc::jerkAt(double time) const noexcept {
  if (!has_plan_) return Eigen::Vector2d::Zero();
  const int i = static_cast<int>(std::floor((time - plan_time_) / p_.sampling_period + kTimeEps));
  if (i < 0 || i >= p_.horizon) return Eigen::Vector2d::Zero();
  return {plan_u_x_(i), plan_u_y_(i)};
}

int HerdtMpc::variableOf(int phase) const noexcept {
  if (phase <= phase_) return -1;
  if (p_.size_policy != SizePolicy::kFixed && known_[slot(phase)]) return -1;
  return phase - first_var_phase_;
}

// The middle of the reachable polygon of step `phase` relative to the foot before it, in the
// world frame (M6: rotated by that foot's yaw, moved outward by reachShift).
Eigen::Vector2d HerdtMpc::reachCentre(int phase) const noexcept {
  const double before = yaw_[slot(phase - 1)];
  const Eigen::Vector2d o(reach_centre_.x(),
                          (isLeft(phase) ? 1.0 : -1.0) * (reach_centre_.y() + reachShift(phase)));
  return rotate(std::cos(before), std::sin(before), o);
}

// How far the landing foot of `phase` must move outward (its reachable polygon, in the frame of
// the foot before it) so that its inner corners keep the clearance they have at equal yaws: a
// foot yawed by d relative to the support brings its inner edge in by inner (1 - cos d) and its
// heel (opening) or toe (closing) by back or front times |sin d|. 0 at equal yaws.
double HerdtMpc::reachShift(int phase) const noexcept {
  const double d = yaw_[slot(phase)] - yaw_[slot(phase - 1)];
  if (d == 0) return 0.0;
  const double m = (isLeft(phase) ? 1.0 : -1.0) * std::sin(d);
  return p_.foot.inner * (1 - std::cos(d)) + std::max(p_.foot.back * m, -p_.foot.front * m);
}

// M7: the yaw of every foot not yet landed or frozen is the reference heading at its landing,
// heading + yaw_rate (landing - time), at most max_step_yaw from the foot before it.
void HerdtMpc::planYaws(int first, double time) noexcept {
  for (int ph = first; ph <= phase_ + kMaxFeet + 1; ++ph) {
    if (known_[slot(ph)] || yaw_given_[slot(ph)]) continue;
    const double before = yaw_[slot(ph - 1)];
    const double heading = heading_ + yaw_rate_ * (ph * p_.step_period - time);
    yaw_[slot(ph)] = std::clamp(heading, before - p_.max_step_yaw, before + p_.max_step_yaw);
  }
}

void HerdtMpc::layout(double time) noexcept {
  const int n = p_.horizon;
  const double t_s = p_.sampling_period;
  const double m = p_.zmp_margin;
  const bool fixed = p_.size_policy == SizePolicy::kFixed;

  // Which step holds each sample (the sample at a landing time belongs to the step ending
  // there), and how far into its double support it is (lambda: 0 at the landing, 1 once the
  // ZMP region is the new foot's).
  int last_phase = phase_;
  for (int i = 0; i < n; ++i) {
    const double tau = time + (i + 1) * t_s;
    const int ph =
        std::max(phase_, static_cast<int>(std::ceil(tau / p_.step_period - kTimeEps)) - 1);
    sample_phase_(i) = ph;
    const double into = tau - ph * p_.step_period;
    lambda_(i) =
        (ph <= 1 || p_.double_support <= 0) ? 1.0 : std::clamp(into / p_.double_support, 0.0, 1.0);
    last_phase = std::max(last_phase, ph);
  }
  // Variable feet: kFixed always previewed_steps from the next step on (known ones pinned by
  // equalities); kVarying the unknown steps up to the last one the horizon reaches.
  first_var_phase_ = phase_ + 1;
  if (fixed) {
    nf_ = p_.previewed_steps;
  } else {
    while (first_var_phase_ <= last_phase && known_[slot(first_var_phase_)]) ++first_var_phase_;
    nf_ = std::max(0, last_phase - first_var_phase_ + 1);
  }
  equalities_ = 0;
  if (fixed) {
    for (int j = 0; j < nf_; ++j) equalities_ += known_[slot(first_var_phase_ + j)] ? 2 : 0;
  }
  // Per sample: the ZMP region is the support rectangle centred at sum_w w F (new foot weight
  // lambda, previous foot 1 - lambda): the known part zc_, the variable part (var_, weight_).
  for (int i = 0; i < n; ++i) {
    const int ph = sample_phase_(i);
    const double l = lambda_(i);
    zc_.row(i).setZero();
    const int feet_in_sample = l < 1.0 ? 2 : 1;
    for (int k = 0; k < 2; ++k) {
      var_(i, k) = -1;
      weight_(i, k) = 0.0;
      if (k >= feet_in_sample) continue;
      const int phk = ph - k;
      const double w = k == 0 ? l : 1.0 - l;
      const int j = variableOf(phk);
      if (j >= 0) {
        var_(i, k) = j;
        weight_(i, k) = w;
      } else {
        zc_.row(i) += w * feet_[slot(phk)].transpose();
      }
    }
    const Rectangle now = footRectangle(ph, Eigen::Vector2d::Zero());
    Rectangle off = now;
    if (feet_in_sample == 2) {
      const Rectangle before = footRectangle(ph - 1, Eigen::Vector2d::Zero());
      off.x_min = l * now.x_min + (1 - l) * before.x_min;
      off.x_max = l * now.x_max + (1 - l) * before.x_max;
      off.y_min = l * now.y_min + (1 - l) * before.y_min;
      off.y_max = l * now.y_max + (1 - l) * before.y_max;
    }
    zmp_lo_.row(i) << off.x_min + m, off.y_min + m;
    zmp_hi_.row(i) << off.x_max - m, off.y_max - m;
    // M5 in the support foot's frame; in a double support the frame's yaw slides with lambda
    // (the rectangle stays within the two soles' hull up to r (1 - cos(dyaw / 2)), r the
    // sole's half diagonal: 0.8 mm at 0.24 rad, inside zmp_margin).
    double yaw = now.yaw;
    if (feet_in_sample == 2) yaw = l * yaw + (1 - l) * (ph - 1 == 0 ? 0.0 : yaw_[slot(ph - 1)]);
    rot_.row(i) << std::cos(yaw), std::sin(yaw);
  }
  reached_.fill(false);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k) {
      if (var_(i, k) >= 0 && weight_(i, k) > 0) reached_[var_(i, k)] = true;
    }
  }
}

void HerdtMpc::build(double time, const Eigen::Vector3d& sx, const Eigen::Vector3d& sy) noexcept {
  layout(time);
  const int n = p_.horizon;
  const double t_s = p_.sampling_period;
  const int na = n + nf_;  // variables per axis
  const int me = equalities_;
  const int mi = 4 * n + edges_ * nf_;
  qp_.setSize(2 * na, me, mi);
  qp_.setZero();

  // --- Hessian (M4, identical for x and y): [Quu, Quf; Qfu, Qff].
  auto h = qp_.hessian();
  auto hx = h.topLeftCorner(na, na);
  hx.topLeftCorner(n, n) = quu_;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k) {
      const int j = var_(i, k);
      if (j < 0) continue;
      hx.block(0, n + j, n, 1) -= p_.beta * weight_(i, k) * pm_.pzu.row(i).transpose();
      for (int k2 = 0; k2 < 2; ++k2) {
        if (var_(i, k2) >= 0)
          hx(n + j, n + var_(i, k2)) += p_.beta * weight_(i, k) * weight_(i, k2);
      }
    }
  }
  hx.block(n, 0, nf_, n) = hx.block(0, n, n, nf_).transpose();
  // Feet that no sample reaches (kFixed only): beta/2 |F_j - F_prev - o_j|^2, o_j the middle
  // of the reachable polygon, so that the Hessian stays definite without moving the others.
  std::array<bool, kMaxFeet> empty{};
  for (int j = 0; j < nf_; ++j) {
    const int ph = first_var_phase_ + j;
    empty[j] = !reached_[j];  // a pinned one too: its equality decides, H stays definite
    if (!empty[j]) continue;
    hx(n + j, n + j) += p_.beta;
    if (variableOf(ph - 1) >= 0) {
      hx(n + j - 1, n + j - 1) += p_.beta;
      hx(n + j - 1, n + j) -= p_.beta;
      hx(n + j, n + j - 1) -= p_.beta;
    }
  }
  h.bottomRightCorner(na, na) = hx;

  // --- Gradient, per axis.
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d& s = axis == 0 ? sx : sy;
    const int col = axis * na;
    auto g = qp_.gradient().segment(col, na);
    // e = Pzs s - Zc (Zc: the known part of the support centre at each sample)
    e_.noalias() = pm_.pzs * s;
    e_ -= zc_.col(axis);
    w_.noalias() = pm_.pvs * s;
    w_ -= vref_.col(axis);
    g.head(n).noalias() = p_.alpha * pm_.pvu.transpose() * w_;
    g.head(n).noalias() += p_.beta * pm_.pzu.transpose() * e_;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 2; ++k) {
        if (var_(i, k) >= 0) g(n + var_(i, k)) -= p_.beta * weight_(i, k) * e_(i);
      }
    }
    for (int j = 0; j < nf_; ++j) {
      if (!empty[j]) continue;
      const int ph = first_var_phase_ + j;
      const double o = reachCentre(ph)(axis);
      if (variableOf(ph - 1) >= 0) {
        g(n + j) -= p_.beta * o;
        g(n + j - 1) += p_.beta * o;
      } else {
        g(n + j) -= p_.beta * (feet_[slot(ph - 1)](axis) + o);
      }
    }
  }

  // --- ZMP rows (M5) along the axes of the support frame, d = (cos, sin) or (-sin, cos):
  // lo <= d . (z_i - sum_w w F - zc_i) <= hi. Zero coefficients are skipped, so that at yaw 0
  // the rows are exactly those of the single axis.
  {
    auto a = qp_.ineqMatrix();
    auto b = qp_.ineqVector();
    const Eigen::Vector3d* states[2] = {&sx, &sy};
    for (int i = 0; i < n; ++i) {
      const double c = rot_(i, 0);
      const double sn = rot_(i, 1);
      for (int local = 0; local < 2; ++local) {
        const Eigen::Vector2d d = local == 0 ? Eigen::Vector2d(c, sn) : Eigen::Vector2d(-sn, c);
        const int up = 4 * i + 2 * local;
        double dzc = 0;
        double dzs = 0;
        for (int axis = 0; axis < 2; ++axis) {
          if (d(axis) == 0) continue;
          const int col = axis * na;
          a.row(up).segment(col, n) += d(axis) * pm_.pzu.row(i);
          a.row(up + 1).segment(col, n) -= d(axis) * pm_.pzu.row(i);
          for (int k = 0; k < 2; ++k) {
            const int j = var_(i, k);
            if (j < 0) continue;
            a(up, col + n + j) -= d(axis) * weight_(i, k);
            a(up + 1, col + n + j) += d(axis) * weight_(i, k);
          }
          dzc += d(axis) * zc_(i, axis);
          dzs += d(axis) * pm_.pzs.row(i).dot(*states[axis]);
        }
        b(up) = dzc + zmp_hi_(i, local) - dzs;
        b(up + 1) = -(dzc + zmp_lo_(i, local)) + dzs;
      }
    }
  }

  // --- Reachability rows (M6) and the equalities of known feet (kFixed).
  auto a = qp_.ineqMatrix();
  auto b = qp_.ineqVector();
  int eq = 0;
  for (int j = 0; j < nf_; ++j) {
    const int ph = first_var_phase_ + j;
    const double mirror = isLeft(ph) ? 1.0 : -1.0;
    const double before = yaw_[slot(ph - 1)];  // M6 in the frame of the foot before
    const double c = std::cos(before);
    const double sn = std::sin(before);
    const double shift = reachShift(ph);
    const int prev = variableOf(ph - 1);
    const bool pinned = known_[slot(ph)];  // only kFixed has pinned variables
    if (pinned) {
      qp_.eqMatrix()(eq, n + j) = 1.0;
      qp_.eqVector()(eq++) = feet_[slot(ph)].x();
      qp_.eqMatrix()(eq, na + n + j) = 1.0;
      qp_.eqVector()(eq++) = feet_[slot(ph)].y();
    }
    for (int e = 0; e < edges_; ++e) {
      const int row = 4 * n + edges_ * j + e;
      if (pinned) {
        b(row) = 1.0;  // 0 <= 1: keeps the size; the foot is where it was placed or landed
        continue;
      }
      const Eigen::Vector2d normal =
          rotate(c, sn, Eigen::Vector2d(reach_rows_(e, 0), mirror * reach_rows_(e, 1)));
      const double nx = normal.x();
      const double ny = normal.y();
      a(row, n + j) = nx;
      a(row, na + n + j) = ny;
      b(row) = reach_rows_(e, 2) + shift * reach_rows_(e, 1);
      if (prev >= 0) {
        a(row, n + prev) = -nx;
        a(row, na + n + prev) = -ny;
      } else {
        b(row) += nx * feet_[slot(ph - 1)].x() + ny * feet_[slot(ph - 1)].y();
      }
    }
  }

  // Keys that identify a row across solves: ZMP rows by absolute sample and side, reachability
  // rows by step and edge.
  const auto base = static_cast<std::int64_t>(std::llround(time / t_s));
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k)
      row_keys_[static_cast<std::size_t>(4 * i + k)] = (base + i + 1) * 4 + k;
  }
  for (int j = 0; j < nf_; ++j) {
    for (int e = 0; e < edges_; ++e) {
      row_keys_[static_cast<std::size_t>(4 * n + edges_ * j + e)] =
          -1 - (static_cast<std::int64_t>(first_var_phase_ + j) * edges_ + e);
    }
  }
}

void HerdtMpc::mapWarmStart(double time) noexcept {
  const int n = p_.horizon;
  const auto base = static_cast<std::int64_t>(std::llround(time / p_.sampling_period));
  guess_count_ = 0;
  for (int k = 0; k < active_key_count_; ++k) {
    const std::int64_t key = active_keys_[static_cast<std::size_t>(k)];
    int row = -1;
    if (key >= 0) {
      const std::int64_t i = key / 4 - base - 1;
      if (i >= 0 && i < n) row = static_cast<int>(4 * i + key % 4);
    } else {
      const std::int64_t v = -key - 1;
      const std::int64_t j = v / edges_ - first_var_phase_;
      if (j >= 0 && j < nf_ && !known_[slot(static_cast<int>(v / edges_))]) {
        row = static_cast<int>(4 * n + edges_ * j + v % edges_);
      }
    }
    if (row >= 0) guess_[static_cast<std::size_t>(guess_count_++)] = row;
  }
}

MpcSolveInfo HerdtMpc::solve(double time, const Eigen::Vector3d& state_x,
                             const Eigen::Vector3d& state_y, const Eigen::Vector2d& velocity_ref,
                             bool warm, double yaw_rate) noexcept {
  MpcSolveInfo info;
  const int ph = phaseAt(time);
  info.stance_changed = started_ && ph != phase_;
  // M7: the reference heading integrates the yaw rate requests.
  heading_ += yaw_rate_ * (time - heading_time_);
  heading_time_ = time;
  while (phase_ < ph) {
    ++phase_;
    if (!planned_[slot(phase_)]) {  // no solve ever placed it: the middle of its reach
      planYaws(phase_, time);
      feet_[slot(phase_)] = feet_[slot(phase_ - 1)] + reachCentre(phase_);
      planned_[slot(phase_)] = true;
    }
    known_[slot(phase_)] = true;  // landed where it was last planned (frozen before)
    known_[slot(phase_ + kRing / 2)] = false;
    planned_[slot(phase_ + kRing / 2)] = false;
    yaw_given_[slot(phase_ + kRing / 2)] = false;
  }
  started_ = true;
  // Freeze the next foot when it lands within freeze_samples samples.
  const int next = phase_ + 1;
  const double to_landing = next * p_.step_period - time;
  if (!known_[slot(next)] && planned_[slot(next)] &&
      to_landing <= p_.freeze_samples * p_.sampling_period + kTimeEps) {
    known_[slot(next)] = true;
  }
  info.next_frozen = known_[slot(next)];
  yaw_rate_ = std::isfinite(yaw_rate) ? yaw_rate : 0.0;
  planYaws(phase_ + 1, time);
  // The reference velocity at each sample: the request rotated by the heading then (M7).
  for (int i = 0; i < p_.horizon; ++i) {
    const double heading = heading_ + yaw_rate_ * ((i + 1) * p_.sampling_period);
    vref_.row(i) = rotate(std::cos(heading), std::sin(heading), velocity_ref).transpose();
  }
  last_time_ = time;
  last_sx_ = state_x;
  last_sy_ = state_y;
  if (p_.solver == MpcSolver::kRiccati) {
    solveStages(time, state_x, state_y, info);
    return info;
  }

  build(time, state_x, state_y);
  const int nv = qp_.variables();
  const int me = qp_.equalities();
  const int mi = qp_.inequalities();
  const bool same_size = nv == last_n_ && me == last_me_ && mi == last_mi_;
  info.warm = warm && active_key_count_ > 0 && (p_.size_policy == SizePolicy::kFixed || same_size);
  if (info.warm) mapWarmStart(time);
  info.qp = solver_.solve(
      qp_, info.warm ? std::span<const int>(guess_.data(), static_cast<std::size_t>(guess_count_))
                     : std::span<const int>{});
  last_n_ = nv;
  last_me_ = me;
  last_mi_ = mi;
  info.phase = phase_;
  info.variables = nv;
  info.equalities = me;
  info.inequalities = mi;
  info.variable_feet = nf_;
  if (info.qp.status != QpStatus::kOptimal) {
    active_key_count_ = 0;
    return info;
  }
  const int n = p_.horizon;
  const int na = n + nf_;
  const auto x = solver_.x();
  plan_u_x_ = x.segment(0, n);
  plan_u_y_ = x.segment(na, n);
  plan_time_ = time;
  has_plan_ = true;
  for (int j = 0; j < nf_; ++j) {
    const int phj = first_var_phase_ + j;
    if (known_[slot(phj)]) continue;
    feet_[slot(phj)] = {x(n + j), x(na + n + j)};
    planned_[slot(phj)] = true;
  }
  const auto active = solver_.activeSet();
  active_key_count_ = static_cast<int>(active.size());
  for (std::size_t k = 0; k < active.size(); ++k) {
    active_keys_[k] = row_keys_[static_cast<std::size_t>(active[k])];
  }
  return info;
}

void HerdtMpc::buildStages(const Eigen::Vector3d& sx, const Eigen::Vector3d& sy) noexcept {
  const int n = p_.horizon;
  StageProblem& sp = stage_;
  sp.horizon = n;
  sp.sampling_period = p_.sampling_period;
  sp.h_over_g = p_.com_height / p_.g;
  sp.alpha = p_.alpha;
  sp.beta = p_.beta;
  sp.gamma = p_.gamma;
  // The foot before the current one (phase 0 has none: its weight is 0 there).
  sp.x0 << sx, sy, feet_[slot(phase_)], feet_[slot(std::max(phase_ - 1, 0))];
  sp.edges = edges_;
  for (int e = 0; e < edges_; ++e) sp.reach[static_cast<std::size_t>(e)] = reach_rows_.row(e);
  int phase = phase_;
  Eigen::Vector2d before = feet_[slot(phase_)];
  for (int i = 0; i < n; ++i) {
    const auto is = static_cast<std::size_t>(i);
    const int ph = sample_phase_(i);
    sp.step[is] = StageStep::kNone;
    if (ph != phase) {  // a new step starts with sample i: its foot is known or a variable
      const bool known = known_[slot(ph)];
      sp.step[is] = known ? StageStep::kKnownFoot : StageStep::kVariableFoot;
      sp.foot[is] = known || planned_[slot(ph)] ? feet_[slot(ph)] : before + reachCentre(ph);
      sp.mirror[is] = isLeft(ph) ? 1.0 : -1.0;
      const double yaw = yaw_[slot(ph - 1)];
      sp.reach_rotation[is] = {std::cos(yaw), std::sin(yaw)};
      sp.reach_shift[is] = reachShift(ph);
      before = sp.foot[is];
      phase = ph;
    }
    sp.lambda[is] = lambda_(i);
    sp.velocity_ref[is] = vref_.row(i).transpose();
    sp.rotation[is] = rot_.row(i).transpose();
    sp.lo[is] = zmp_lo_.row(i).transpose();
    sp.hi[is] = zmp_hi_.row(i).transpose();
  }
}

void HerdtMpc::solveStages(double time, const Eigen::Vector3d& sx, const Eigen::Vector3d& sy,
                           MpcSolveInfo& info) noexcept {
  layout(time);
  buildStages(sx, sy);
  const RiccatiIpmInfo r = ipm_.solve(stage_);
  const int n = p_.horizon;
  info.phase = phase_;
  info.variables = 2 * (n + nf_);
  info.equalities = equalities_;
  info.inequalities = 4 * n + edges_ * nf_;
  info.variable_feet = nf_;
  info.qp.status = r.status;
  info.qp.iterations = r.iterations;
  info.qp.active = r.active;
  if (r.status != QpStatus::kOptimal) return;
  for (int i = 0; i < n; ++i) {
    const RiccatiIpm::Input& u = ipm_.input(i);
    plan_u_x_(i) = u(0);
    plan_u_y_(i) = u(1);
    if (stage_.step[static_cast<std::size_t>(i)] == StageStep::kVariableFoot) {
      feet_[slot(sample_phase_(i))] = u.tail<2>();
      planned_[slot(sample_phase_(i))] = true;
    }
  }
  plan_time_ = time;
  has_plan_ = true;
  // The dense objective 1/2 v'Hv + g'v is the stage-wise cost without its constant terms: the
  // free response's (M4 at U = 0, F = 0) and, for a variable foot that no sample reaches
  // (kFixed), the constant of beta/2 |F_j - F_prev - o_j|^2, whose optimum F_j = F_prev + o_j
  // is set here (as the dense solver finds it).
  double constant = 0;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d& s = axis == 0 ? sx : sy;
    for (int i = 0; i < n; ++i) {
      const double v = pm_.pvs.row(i).dot(s) - vref_(i, axis);
      const double e = pm_.pzs.row(i).dot(s) - zc_(i, axis);
      constant += 0.5 * (p_.alpha * v * v + p_.beta * e * e);
    }
  }
  for (int j = 0; j < nf_; ++j) {
    const int ph = first_var_phase_ + j;
    if (reached_[j] || known_[slot(ph)]) continue;
    feet_[slot(ph)] = feet_[slot(ph - 1)] + reachCentre(ph);
    planned_[slot(ph)] = true;
    const Eigen::Vector2d o =
        variableOf(ph - 1) >= 0 ? reachCentre(ph) : Eigen::Vector2d(feet_[slot(ph)]);
    constant += 0.5 * p_.beta * o.squaredNorm();
  }
  info.qp.objective = r.cost - constant;
}

const QpProblem& HerdtMpc::denseProblem() noexcept {
  build(last_time_, last_sx_, last_sy_);
  return qp_;
}

void HerdtMpc::planAsQpVariables(Eigen::VectorXd& v) const {
  const int n = p_.horizon;
  const int na = n + nf_;
  v.resize(2 * na);
  v.segment(0, n) = plan_u_x_;
  v.segment(na, n) = plan_u_y_;
  for (int j = 0; j < nf_; ++j) {
    const Eigen::Vector2d& f = feet_[slot(first_var_phase_ + j)];
    v(n + j) = f.x();
    v(na + n + j) = f.y();
  }
}

}  // namespace rstep::mpc
