// Riccati-recursion interior-point solver of the stage-wise Herdt et al. MPC; see
// riccati_ipm.hpp and docs/mpc.md ("The structured solver").
#include "rstep/mpc/riccati_ipm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rstep::mpc {

namespace {

constexpr int kF = 6;  // index of the current foot (x, y) in the state
constexpr int kP = 8;  // index of the previous foot
constexpr double kFractionToBoundary = 0.995;
// The start: slacks max(d - C z0, 1 cm), multipliers 0.1 (from a sweep over 1e-3..1 along the
// benchmark's walk: 10.5 iterations on average at 100 Hz, against 11.2 with 0.01 and 12.1 with 1).
constexpr double kInitialSlack = 1e-2;  // [m]
constexpr double kInitialMultiplier = 0.1;

using State = StageProblem::State;
using Input = Eigen::Vector4d;

bool variable(StageStep s) { return s == StageStep::kVariableFoot; }

/// The ZMP-minus-centre functional along axis a of the support frame at sample i, d_a . x:
/// four state entries (one world axis) when the frame is the world's, eight when rotated (M7).
struct ZmpRow {
  int count = 4;
  std::array<int, 8> index;
  std::array<double, 8> value;
};
ZmpRow zmpRow(const StageProblem& p, int i, int axis) {
  const auto is = static_cast<std::size_t>(i);
  const double l = p.lambda[is];
  const double c = p.rotation[is](0);
  const double s = p.rotation[is](1);
  ZmpRow r;
  if (s == 0 && c == 1) {
    r.index = {3 * axis, 3 * axis + 2, kF + axis, kP + axis};
    r.value = {1.0, -p.h_over_g, -l, -(1.0 - l)};
    return r;
  }
  const double d[2] = {axis == 0 ? c : -s, axis == 0 ? s : c};
  r.count = 8;
  for (int w = 0; w < 2; ++w) {
    r.index[4 * w] = 3 * w;
    r.index[4 * w + 1] = 3 * w + 2;
    r.index[4 * w + 2] = kF + w;
    r.index[4 * w + 3] = kP + w;
    r.value[4 * w] = d[w];
    r.value[4 * w + 1] = -p.h_over_g * d[w];
    r.value[4 * w + 2] = -l * d[w];
    r.value[4 * w + 3] = -(1.0 - l) * d[w];
  }
  return r;
}
double dot(const ZmpRow& r, const State& x) {
  double v = 0;
  for (int j = 0; j < r.count; ++j) v += r.value[j] * x(r.index[j]);
  return v;
}

// The reachability row e of stage k (M6): the left polygon's normal mirrored for a right foot,
// rotated by the yaw of the foot before; its bound moved outward by the stage's shift.
Eigen::Vector2d edgeNormal(const StageProblem& p, int e, int k) {
  const auto ks = static_cast<std::size_t>(k);
  const Eigen::Vector3d& row = p.reach[static_cast<std::size_t>(e)];
  const double ny = p.mirror[ks] * row(1);
  const double c = p.reach_rotation[ks](0);
  const double s = p.reach_rotation[ks](1);
  return {c * row(0) - s * ny, s * row(0) + c * ny};
}
double edgeBound(const StageProblem& p, int e, int k) {
  const Eigen::Vector3d& row = p.reach[static_cast<std::size_t>(e)];
  return row(2) + p.reach_shift[static_cast<std::size_t>(k)] * row(1);
}

}  // namespace

void StageProblem::reserve(int n) {
  const auto size = static_cast<std::size_t>(std::max(n, 1));
  step.assign(size, StageStep::kNone);
  foot.assign(size, Eigen::Vector2d::Zero());
  mirror.assign(size, 1.0);
  reach_rotation.assign(size, Eigen::Vector2d(1.0, 0.0));
  reach_shift.assign(size, 0.0);
  lambda.assign(size, 1.0);
  velocity_ref.assign(size, Eigen::Vector2d::Zero());
  rotation.assign(size, Eigen::Vector2d(1.0, 0.0));
  lo.assign(size, Eigen::Vector2d::Zero());
  hi.assign(size, Eigen::Vector2d::Zero());
}

void RiccatiIpm::reserve(int horizon) {
  cap_ = std::max(horizon, 1);
  const auto n = static_cast<std::size_t>(cap_);
  x_.assign(n + 1, State::Zero());
  dx_.assign(n + 1, State::Zero());
  u_.assign(n, Input::Zero());
  du_.assign(n, Input::Zero());
  Rows zero;
  for (Rows::Vector* v :
       {&zero.s, &zero.l, &zero.rp, &zero.rc, &zero.ds, &zero.dl, &zero.ds_aff, &zero.dl_aff}) {
    v->setZero();
  }
  zmp_.assign(n, zero);
  reach_.assign(n, zero);
  k_.assign(n, Mat4x10::Zero());
  l_.assign(n, Eigen::Matrix4d::Identity());
  kff_.assign(n, Input::Zero());
}

template <class F>
void RiccatiIpm::forEachRows(const StageProblem& p, F&& f) noexcept {
  for (int i = 0; i < n_; ++i) f(zmp_[static_cast<std::size_t>(i)], 4);
  for (int k = 0; k < n_; ++k) {
    if (variable(p.step[static_cast<std::size_t>(k)]))
      f(reach_[static_cast<std::size_t>(k)], p.edges);
  }
}

template <class F>
void RiccatiIpm::forEachRows(const StageProblem& p, F&& f) const noexcept {
  for (int i = 0; i < n_; ++i) f(zmp_[static_cast<std::size_t>(i)], 4);
  for (int k = 0; k < n_; ++k) {
    if (variable(p.step[static_cast<std::size_t>(k)]))
      f(reach_[static_cast<std::size_t>(k)], p.edges);
  }
}

// --- Dynamics (M1 per axis; the feet shift at a step), on vectors and matrices.

namespace {

struct Dynamics {
  const Eigen::Matrix3d& ad;
  const Eigen::Vector3d& bd;

  // A x
  State a(const State& x, StageStep s) const {
    State y;
    y.segment<3>(0) = ad * x.segment<3>(0);
    y.segment<3>(3) = ad * x.segment<3>(3);
    if (s == StageStep::kNone) {
      y.tail<4>() = x.tail<4>();
    } else {
      y.segment<2>(kF).setZero();
      y.segment<2>(kP) = x.segment<2>(kF);
    }
    return y;
  }
  // A x + B u (the known foot is the caller's)
  State step(const State& x, const Input& u, StageStep s) const {
    State y = a(x, s);
    y.segment<3>(0) += bd * u(0);
    y.segment<3>(3) += bd * u(1);
    if (variable(s)) y.segment<2>(kF) = u.tail<2>();
    return y;
  }
  // A' v
  State at(const State& v, StageStep s) const {
    State y;
    y.segment<3>(0) = ad.transpose() * v.segment<3>(0);
    y.segment<3>(3) = ad.transpose() * v.segment<3>(3);
    if (s == StageStep::kNone) {
      y.tail<4>() = v.tail<4>();
    } else {
      y.segment<2>(kF) = v.segment<2>(kP);
      y.segment<2>(kP).setZero();
    }
    return y;
  }
  // B' v (NU entries)
  template <int NU>
  Eigen::Matrix<double, NU, 1> bt(const State& v) const {
    Eigen::Matrix<double, NU, 1> y;
    y(0) = bd.dot(v.segment<3>(0));
    y(1) = bd.dot(v.segment<3>(3));
    if constexpr (NU == 4) y.template tail<2>() = v.segment<2>(kF);
    return y;
  }
};

}  // namespace

double RiccatiIpm::zmpValue(const StageProblem& p, int i, int axis, const State& x) const noexcept {
  return dot(zmpRow(p, i, axis), x);
}

void RiccatiIpm::rollout(const StageProblem& p) noexcept {
  const Dynamics dyn{ad_, bd_};
  x_[0] = p.x0;
  for (int k = 0; k < n_; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const StageStep s = p.step[ks];
    u_[ks].setZero();
    if (variable(s)) u_[ks].tail<2>() = p.foot[ks];
    x_[ks + 1] = dyn.step(x_[ks], u_[ks], s);
    if (s == StageStep::kKnownFoot) x_[ks + 1].segment<2>(kF) = p.foot[ks];
  }
}

void RiccatiIpm::residuals(const StageProblem& p) noexcept {
  for (int i = 0; i < n_; ++i) {
    const auto is = static_cast<std::size_t>(i);
    Rows& r = zmp_[is];
    const State& x = x_[is + 1];
    for (int a = 0; a < 2; ++a) {
      const double z = zmpValue(p, i, a, x);
      r.rp(2 * a) = z + r.s(2 * a) - p.hi[is](a);
      r.rp(2 * a + 1) = -z + r.s(2 * a + 1) + p.lo[is](a);
    }
  }
  for (int k = 0; k < n_; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    if (!variable(p.step[ks])) continue;
    Rows& r = reach_[ks];
    const Eigen::Vector2d d = u_[ks].tail<2>() - x_[ks].segment<2>(kF);
    for (int e = 0; e < p.edges; ++e) {
      r.rp(e) = edgeNormal(p, e, k).dot(d) + r.s(e) - edgeBound(p, e, k);
    }
  }
}

// Gradient of the stage's cost plus C' c, c = eta (the Newton step's right-hand side) or the
// multipliers (the Lagrangian's gradient). k = 0..N; the state part for k >= 1, the input part
// for k < N.
void RiccatiIpm::stageGradient(const StageProblem& p, int k, bool use_eta, State& q,
                               Input& r) const noexcept {
  auto coefficient = [&](const Rows& rows, int j) {
    if (!use_eta) return rows.l(j);
    return rows.l(j) + (rows.l(j) * rows.rp(j) - rows.rc(j)) / rows.s(j);
  };
  q.setZero();
  r.setZero();
  const auto ks = static_cast<std::size_t>(k);
  if (k >= 1) {
    const int i = k - 1;
    const State& x = x_[ks];
    const Rows& rows = zmp_[static_cast<std::size_t>(i)];
    for (int a = 0; a < 2; ++a) {
      q(3 * a + 1) += p.alpha * (x(3 * a + 1) - p.velocity_ref[static_cast<std::size_t>(i)](a));
      // beta/2 |z - m|^2 = beta/2 sum_a (d_a . x)^2: the rotation leaves the cost unchanged.
      const ZmpRow row = zmpRow(p, i, a);
      const double c =
          p.beta * dot(row, x) + coefficient(rows, 2 * a) - coefficient(rows, 2 * a + 1);
      for (int j = 0; j < row.count; ++j) q(row.index[j]) += c * row.value[j];
    }
  }
  if (k < n_) {
    r(0) = p.gamma * u_[ks](0);
    r(1) = p.gamma * u_[ks](1);
    if (variable(p.step[ks])) {
      const Rows& rows = reach_[ks];
      for (int e = 0; e < p.edges; ++e) {
        const Eigen::Vector2d g = coefficient(rows, e) * edgeNormal(p, e, k);
        r.tail<2>() += g;
        q.segment<2>(kF) -= g;
      }
    }
  }
}

double RiccatiIpm::dualResidual(const StageProblem& p) noexcept {
  const Dynamics dyn{ad_, bd_};
  State q;
  Input r;
  stageGradient(p, n_, false, q, r);
  State nu = q;  // costate of x_N
  double worst = 0;
  for (int k = n_ - 1; k >= 0; --k) {
    stageGradient(p, k, false, q, r);
    const StageStep s = p.step[static_cast<std::size_t>(k)];
    if (variable(s)) {
      worst = std::max(worst, (r + dyn.bt<4>(nu)).cwiseAbs().maxCoeff());
    } else {
      worst = std::max(worst, (r.head<2>() + dyn.bt<2>(nu)).cwiseAbs().maxCoeff());
    }
    if (k > 0) nu = q + dyn.at(nu, s);
  }
  return worst;
}

double RiccatiIpm::cost(const StageProblem& p) const noexcept {
  double j = 0;
  for (int k = 1; k <= n_; ++k) {
    const State& x = x_[static_cast<std::size_t>(k)];
    for (int a = 0; a < 2; ++a) {
      const double v = x(3 * a + 1) - p.velocity_ref[static_cast<std::size_t>(k - 1)](a);
      const double z = zmpValue(p, k - 1, a, x);
      j += 0.5 * (p.alpha * v * v + p.beta * z * z);
    }
    j += 0.5 * p.gamma * u_[static_cast<std::size_t>(k - 1)].head<2>().squaredNorm();
  }
  return j;
}

// --- The Riccati factorisation of the Newton step's stage Hessians (cost + barrier).

namespace {

// Small dense Cholesky factorisation and solves (NU = 2 or 4: Eigen's LLT and triangular
// solves dispatch to its general kernels for these sizes, which cost more than the arithmetic).
template <int NU>
bool cholesky(Eigen::Matrix<double, NU, NU>& a) {  // lower factor in place
  for (int j = 0; j < NU; ++j) {
    double d = a(j, j);
    for (int c = 0; c < j; ++c) d -= a(j, c) * a(j, c);
    if (!(d > 0)) return false;
    a(j, j) = std::sqrt(d);
    for (int i = j + 1; i < NU; ++i) {
      double v = a(i, j);
      for (int c = 0; c < j; ++c) v -= a(i, c) * a(j, c);
      a(i, j) = v / a(j, j);
    }
  }
  return true;
}

template <int NU, class B>
void choleskySolve(const Eigen::Matrix4d& l, B& b) {  // b := (L L')^-1 b, L the top-left NU x NU
  for (int i = 0; i < NU; ++i) {
    for (int c = 0; c < i; ++c) b.row(i) -= l(i, c) * b.row(c);
    b.row(i) /= l(i, i);
  }
  for (int i = NU - 1; i >= 0; --i) {
    for (int c = i + 1; c < NU; ++c) b.row(i) -= l(c, i) * b.row(c);
    b.row(i) /= l(i, i);
  }
}

// Q_k's cost and ZMP-barrier part (state x_k = sample k - 1).
void addStateHessian(const StageProblem& p, int i, const Eigen::Matrix<double, 8, 1>& s,
                     const Eigen::Matrix<double, 8, 1>& l, Eigen::Matrix<double, 10, 10>& q) {
  for (int a = 0; a < 2; ++a) {
    q(3 * a + 1, 3 * a + 1) += p.alpha;
    const double w = p.beta + l(2 * a) / s(2 * a) + l(2 * a + 1) / s(2 * a + 1);
    const ZmpRow row = zmpRow(p, i, a);
    for (int u = 0; u < row.count; ++u) {
      for (int v = 0; v < row.count; ++v) {
        q(row.index[u], row.index[v]) += w * row.value[u] * row.value[v];
      }
    }
  }
}

}  // namespace

template <int NU>
bool RiccatiIpm::factorStage(const StageProblem& p, int k, const Mat10& next, Mat10* out) noexcept {
  const auto ks = static_cast<std::size_t>(k);
  const StageStep st = p.step[ks];
  // PA = P_{k+1} A_k
  Mat10 pa;
  pa.middleCols<3>(0).noalias() = next.middleCols<3>(0) * ad_;
  pa.middleCols<3>(3).noalias() = next.middleCols<3>(3) * ad_;
  if (st == StageStep::kNone) {
    pa.rightCols<4>() = next.rightCols<4>();
  } else {
    pa.middleCols<2>(kF) = next.middleCols<2>(kP);
    pa.middleCols<2>(kP).setZero();
  }
  // Sbar = S + B' P A, Rbar = R + B' P B
  Eigen::Matrix<double, NU, kNx> sbar;
  sbar.row(0).noalias() = bd_.transpose() * pa.middleRows<3>(0);
  sbar.row(1).noalias() = bd_.transpose() * pa.middleRows<3>(3);
  Eigen::Matrix<double, kNx, NU> pb;
  pb.col(0).noalias() = next.middleCols<3>(0) * bd_;
  pb.col(1).noalias() = next.middleCols<3>(3) * bd_;
  if constexpr (NU == 4) {
    sbar.row(2) = pa.row(kF);
    sbar.row(3) = pa.row(kF + 1);
    pb.col(2) = next.col(kF);
    pb.col(3) = next.col(kF + 1);
  }
  Eigen::Matrix<double, NU, NU> rbar;
  rbar.row(0).noalias() = bd_.transpose() * pb.template middleRows<3>(0);
  rbar.row(1).noalias() = bd_.transpose() * pb.template middleRows<3>(3);
  Eigen::Matrix2d reach_h = Eigen::Matrix2d::Zero();
  if constexpr (NU == 4) {
    rbar.row(2) = pb.row(kF);
    rbar.row(3) = pb.row(kF + 1);
    const Rows& rows = reach_[ks];
    for (int e = 0; e < p.edges; ++e) {
      const Eigen::Vector2d g = edgeNormal(p, e, k);
      reach_h.noalias() += (rows.l(e) / rows.s(e)) * g * g.transpose();
    }
    rbar.template bottomRightCorner<2, 2>() += reach_h;
    sbar.template block<2, 2>(2, kF) -= reach_h;
  }
  rbar(0, 0) += p.gamma;
  rbar(1, 1) += p.gamma;
  if (!cholesky<NU>(rbar)) return false;
  l_[ks].template topLeftCorner<NU, NU>() = rbar;
  Eigen::Matrix<double, NU, kNx> gain = -sbar;
  choleskySolve<NU>(l_[ks], gain);
  k_[ks].template topRows<NU>() = gain;
  if (out == nullptr) return true;
  // P_k = Q_k + A' P A + Sbar' K
  Mat10& pk = *out;
  pk.middleRows<3>(0).noalias() = ad_.transpose() * pa.middleRows<3>(0);
  pk.middleRows<3>(3).noalias() = ad_.transpose() * pa.middleRows<3>(3);
  if (st == StageStep::kNone) {
    pk.bottomRows<4>() = pa.bottomRows<4>();
  } else {
    pk.middleRows<2>(kF) = pa.middleRows<2>(kP);
    pk.middleRows<2>(kP).setZero();
  }
  pk += sbar.transpose().lazyProduct(gain);
  addStateHessian(p, k - 1, zmp_[ks - 1].s, zmp_[ks - 1].l, pk);
  if constexpr (NU == 4) pk.block<2, 2>(kF, kF) += reach_h;
  for (int i = 0; i < kNx; ++i) {  // keep P symmetric against round-off
    for (int j = i + 1; j < kNx; ++j) pk(i, j) = pk(j, i) = 0.5 * (pk(i, j) + pk(j, i));
  }
  return std::isfinite(pk(0, 0));
}

bool RiccatiIpm::factor(const StageProblem& p) noexcept {
  std::array<Mat10, 2> buffer;  // P_{k+1} and P_k, alternating
  buffer[0].setZero();
  addStateHessian(p, n_ - 1, zmp_[static_cast<std::size_t>(n_ - 1)].s,
                  zmp_[static_cast<std::size_t>(n_ - 1)].l, buffer[0]);
  for (int k = n_ - 1; k >= 0; --k) {
    const Mat10& next = buffer[static_cast<std::size_t>(k % 2 == n_ % 2 ? 1 : 0)];
    Mat10* here = k > 0 ? &buffer[static_cast<std::size_t>(k % 2 == n_ % 2 ? 0 : 1)] : nullptr;
    const bool ok = variable(p.step[static_cast<std::size_t>(k)])
                        ? factorStage<4>(p, k, next, here)
                        : factorStage<2>(p, k, next, here);
    if (!ok) return false;
  }
  return true;
}

void RiccatiIpm::solveNewton(const StageProblem& p) noexcept {
  const Dynamics dyn{ad_, bd_};
  State q;
  Input r;
  stageGradient(p, n_, true, q, r);
  State pv = q;
  for (int k = n_ - 1; k >= 0; --k) {
    const auto ks = static_cast<std::size_t>(k);
    stageGradient(p, k, true, q, r);
    const StageStep s = p.step[ks];
    auto backward = [&](auto nu_tag) {
      constexpr int NU = decltype(nu_tag)::value;
      const Eigen::Matrix<double, NU, 1> rb = r.head<NU>() + dyn.bt<NU>(pv);
      Eigen::Matrix<double, NU, 1> v = -rb;
      choleskySolve<NU>(l_[ks], v);
      kff_[ks].head<NU>() = v;
      if (k > 0) pv = q + dyn.at(pv, s) + k_[ks].template topRows<NU>().transpose().lazyProduct(rb);
    };
    if (variable(s)) {
      backward(std::integral_constant<int, 4>{});
    } else {
      backward(std::integral_constant<int, 2>{});
    }
  }
  dx_[0].setZero();
  for (int k = 0; k < n_; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const StageStep s = p.step[ks];
    if (variable(s)) {
      du_[ks] = k_[ks] * dx_[ks] + kff_[ks];
    } else {
      du_[ks].head<2>() = k_[ks].topRows<2>() * dx_[ks] + kff_[ks].head<2>();
      du_[ks].tail<2>().setZero();
    }
    dx_[ks + 1] = dyn.step(dx_[ks], du_[ks], s);
  }
  // Slack and multiplier steps: ds = -rp - C dz, dl = (-rc - l ds) / s.
  for (int i = 0; i < n_; ++i) {
    const auto is = static_cast<std::size_t>(i);
    Rows& rows = zmp_[is];
    for (int a = 0; a < 2; ++a) {
      const double dz = zmpValue(p, i, a, dx_[is + 1]);
      rows.ds(2 * a) = -rows.rp(2 * a) - dz;
      rows.ds(2 * a + 1) = -rows.rp(2 * a + 1) + dz;
    }
    for (int j = 0; j < 4; ++j) rows.dl(j) = (-rows.rc(j) - rows.l(j) * rows.ds(j)) / rows.s(j);
  }
  for (int k = 0; k < n_; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    if (!variable(p.step[ks])) continue;
    Rows& rows = reach_[ks];
    const Eigen::Vector2d d = du_[ks].tail<2>() - dx_[ks].segment<2>(kF);
    for (int e = 0; e < p.edges; ++e) {
      rows.ds(e) = -rows.rp(e) - edgeNormal(p, e, k).dot(d);
      rows.dl(e) = (-rows.rc(e) - rows.l(e) * rows.ds(e)) / rows.s(e);
    }
  }
}

void RiccatiIpm::complementarityTarget(const StageProblem& p, bool corrector,
                                       double sigma_mu) noexcept {
  forEachRows(p, [&](Rows& r, int m) {
    for (int j = 0; j < m; ++j) {
      r.rc(j) = r.s(j) * r.l(j);
      if (corrector) r.rc(j) += r.ds_aff(j) * r.dl_aff(j) - sigma_mu;
    }
  });
}

double RiccatiIpm::maxStep(const StageProblem& p) const noexcept {
  double step = 1.0 / kFractionToBoundary;
  forEachRows(p, [&](const Rows& r, int m) {
    for (int j = 0; j < m; ++j) {
      if (r.ds(j) < 0) step = std::min(step, -r.s(j) / r.ds(j));
      if (r.dl(j) < 0) step = std::min(step, -r.l(j) / r.dl(j));
    }
  });
  return step;
}

RiccatiIpmInfo RiccatiIpm::solve(const StageProblem& p) noexcept {
  RiccatiIpmInfo info;
  if (p.horizon < 1 || p.horizon > cap_ || p.edges > StageProblem::kMaxEdges ||
      static_cast<int>(p.step.size()) < p.horizon) {
    info.status = QpStatus::kTooLarge;
    return info;
  }
  n_ = p.horizon;
  const double t = p.sampling_period;
  ad_ << 1, t, t * t / 2, 0, 1, t, 0, 0, 1;
  bd_ << t * t * t / 6, t * t / 2, t;
  rollout(p);
  rows_ = 0;
  forEachRows(p, [&](Rows& r, int m) {
    rows_ += m;
    for (int j = 0; j < m; ++j) {
      r.s(j) = 0;
      r.l(j) = 0;
    }
  });
  residuals(p);  // with s = 0: rp = C z - d
  forEachRows(p, [&](Rows& r, int m) {
    for (int j = 0; j < m; ++j) {
      r.s(j) = std::max(-r.rp(j), kInitialSlack);
      r.l(j) = kInitialMultiplier;
    }
  });
  info.status = QpStatus::kIterationLimit;
  for (int it = 0;; ++it) {
    residuals(p);
    double gap = 0;
    double primal = 0;
    double multiplier = 1;  // the dual residual's scale: round-off grows with the multipliers
    forEachRows(p, [&](const Rows& r, int m) {
      for (int j = 0; j < m; ++j) {
        gap += r.s(j) * r.l(j);
        primal = std::max(primal, std::abs(r.rp(j)));
        multiplier = std::max(multiplier, r.l(j));
      }
    });
    const double mu = gap / std::max(rows_, 1);
    // The dual residual (a backward pass) only when the others are small enough to stop.
    const bool near = mu <= settings_.complementarity && primal <= settings_.primal;
    const double dual = near ? dualResidual(p) : std::numeric_limits<double>::infinity();
    info.iterations = it;
    info.complementarity = mu;
    info.primal_residual = primal;
    info.dual_residual = dual;
    if (!std::isfinite(mu + primal)) {
      info.status = QpStatus::kNotConvex;
      break;
    }
    if (mu <= settings_.complementarity && primal <= settings_.primal &&
        dual <= settings_.dual * multiplier) {
      info.status = QpStatus::kOptimal;
      break;
    }
    if (it >= settings_.max_iterations) break;
    if (!factor(p)) {
      info.status = QpStatus::kNotConvex;
      break;
    }
    // Predictor (affine scaling), then Mehrotra's corrector with sigma = (mu_aff / mu)^3.
    complementarityTarget(p, false, 0.0);
    solveNewton(p);
    const double a_aff = std::min(1.0, maxStep(p));
    double gap_aff = 0;
    forEachRows(p, [&](Rows& r, int m) {
      for (int j = 0; j < m; ++j) {
        gap_aff += (r.s(j) + a_aff * r.ds(j)) * (r.l(j) + a_aff * r.dl(j));
        r.ds_aff(j) = r.ds(j);
        r.dl_aff(j) = r.dl(j);
      }
    });
    const double sigma = std::pow(gap_aff / gap, 3);
    complementarityTarget(p, true, sigma * mu);
    solveNewton(p);
    const double a = std::min(1.0, kFractionToBoundary * maxStep(p));
    for (int k = 0; k < n_; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      x_[ks + 1] += a * dx_[ks + 1];
      u_[ks] += a * du_[ks];
    }
    forEachRows(p, [&](Rows& r, int m) {
      for (int j = 0; j < m; ++j) {
        r.s(j) += a * r.ds(j);
        r.l(j) += a * r.dl(j);
      }
    });
  }
  info.cost = cost(p);
  info.active = 0;
  forEachRows(p, [&](const Rows& r, int m) {
    for (int j = 0; j < m; ++j) info.active += r.s(j) < r.l(j) ? 1 : 0;
  });
  return info;
}

}  // namespace rstep::mpc
