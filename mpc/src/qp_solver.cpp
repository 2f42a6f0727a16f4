// Goldfarb-Idnani dual active-set method; see qp_solver.hpp. The update formulas follow
// Goldfarb and Idnani (1983), section 4 (steps 1, 2a-2c), in the numerically stable
// J = L^-T Q, R form of their section 5 (as in quadprog and eiquadprog).
#include "rstep/mpc/qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rstep::mpc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

const char* toString(QpStatus status) noexcept {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration limit";
    case QpStatus::kNotConvex:
      return "Hessian not positive definite";
    case QpStatus::kDependentEqualities:
      return "dependent equalities";
    case QpStatus::kTooLarge:
      return "larger than the reserved capacity";
    case QpStatus::kDegenerate:
      return "degenerate (numerically dependent constraint)";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// QpProblem

void QpProblem::reserve(int n, int me, int mi) {
  if (n > h_.rows()) {
    h_.resize(n, n);
    g_.resize(n);
  }
  if (me > ae_.rows() || n > ae_.cols()) {
    ae_.resize(std::max<Eigen::Index>(me, ae_.rows()), std::max<Eigen::Index>(n, h_.rows()));
    be_.resize(ae_.rows());
  }
  if (mi > ai_.rows() || n > ai_.cols()) {
    ai_.resize(std::max<Eigen::Index>(mi, ai_.rows()), std::max<Eigen::Index>(n, h_.rows()));
    bi_.resize(ai_.rows());
  }
}

void QpProblem::setSize(int n, int me, int mi) {
  reserve(n, me, mi);
  n_ = n;
  me_ = me;
  mi_ = mi;
}

void QpProblem::setZero() noexcept {
  hessian().setZero();
  gradient().setZero();
  eqMatrix().setZero();
  eqVector().setZero();
  ineqMatrix().setZero();
  ineqVector().setZero();
}

// ---------------------------------------------------------------------------------------------
// QpSolver

void QpSolver::reserve(int n, int me, int mi) {
  cap_n_ = std::max(cap_n_, n);
  cap_me_ = std::max(cap_me_, me);
  cap_mi_ = std::max(cap_mi_, mi);
  const int nn = cap_n_;
  chol_.resize(nn, nn);
  j0_.resize(nn, nn);
  j_.resize(nn, nn);
  r_.resize(nn, nn);
  x_.resize(nn);
  x0_.resize(nn);
  z_.resize(nn);
  d_.resize(nn);
  rr_.resize(nn + 1);
  u_.resize(nn + 1);
  np_.resize(nn);
  active_.resize(nn + 1);
  s_.resize(cap_mi_);
  mu_.resize(cap_mi_);
  row_norm_.resize(cap_mi_);
  in_active_.resize(cap_mi_);
  guess_ok_.resize(cap_mi_);
  lambda_.resize(cap_me_);
  active_out_.resize(static_cast<std::size_t>(nn));
}

void QpSolver::loadNormal(const QpProblem& p, int id) noexcept {
  // Inequality i: ai x <= bi is n'x >= b with n = -ai; equality k (id = -(k+1)): n = ae_k.
  if (id >= 0) {
    np_.head(n_) = -p.ineqMatrix().row(id).transpose();
  } else {
    np_.head(n_) = p.eqMatrix().row(-id - 1).transpose();
  }
}

double QpSolver::slack(const QpProblem& p, int id) const noexcept {
  if (id >= 0) return p.ineqVector()(id) - p.ineqMatrix().row(id).dot(x_.head(n_));
  const int k = -id - 1;
  return p.eqMatrix().row(k).dot(x_.head(n_)) - p.eqVector()(k);
}

void QpSolver::computeStep() noexcept {
  const int n = n_;
  const int q = iq_;
  auto d = d_.head(n);
  d.noalias() = j_.topLeftCorner(n, n).transpose() * np_.head(n);
  // z = J2 d2: the primal step direction (GI step 2a: z = H np in their notation)
  z_.head(n).noalias() = j_.block(0, q, n, n - q) * d_.segment(q, n - q);
  // r = R^-1 d1: minus the dual step direction (GI step 2a: r = N* np)
  if (q > 0) {
    rr_.head(q) = d_.head(q);
    r_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(rr_.head(q));
  }
}

bool QpSolver::addConstraint() noexcept {
  const int n = n_;
  // Givens rotations zero d(q+1..n-1) into d(q); the same rotations on J's columns keep
  // J' np = d (GI section 5).
  for (int j = n - 1; j >= iq_ + 1; --j) {
    double cc = d_(j - 1);
    double ss = d_(j);
    const double h = std::hypot(cc, ss);
    if (h == 0.0) continue;
    d_(j) = 0.0;
    ss /= h;
    cc /= h;
    if (cc < 0.0) {
      cc = -cc;
      ss = -ss;
      d_(j - 1) = -h;
    } else {
      d_(j - 1) = h;
    }
    const double xny = ss / (1.0 + cc);
    double* a = j_.col(j - 1).data();
    double* b = j_.col(j).data();
    for (int k = 0; k < n; ++k) {
      const double t1 = a[k];
      const double t2 = b[k];
      a[k] = t1 * cc + t2 * ss;
      b[k] = xny * (t1 + a[k]) - t2;
    }
  }
  ++iq_;
  r_.col(iq_ - 1).head(iq_) = d_.head(iq_);
  if (std::abs(d_(iq_ - 1)) <= kEps * r_norm_) return false;
  r_norm_ = std::max(r_norm_, std::abs(d_(iq_ - 1)));
  return true;
}

void QpSolver::deleteConstraint(int position) noexcept {
  const int n = n_;
  // Remove entry `position` of A, u and R (the pending entry at iq moves down with them).
  for (int i = position; i < iq_ - 1; ++i) {
    active_(i) = active_(i + 1);
    u_(i) = u_(i + 1);
    r_.col(i).head(i + 2) = r_.col(i + 1).head(i + 2);
  }
  active_(iq_ - 1) = active_(iq_);
  u_(iq_ - 1) = u_(iq_);
  active_(iq_) = 0;
  u_(iq_) = 0.0;
  r_.col(iq_ - 1).head(iq_).setZero();
  --iq_;
  if (iq_ == 0) return;
  // R is now upper Hessenberg from `position` on: Givens rotations restore it, applied to J's
  // columns as well.
  for (int j = position; j < iq_; ++j) {
    double cc = r_(j, j);
    double ss = r_(j + 1, j);
    const double h = std::hypot(cc, ss);
    if (h == 0.0) continue;
    cc /= h;
    ss /= h;
    r_(j + 1, j) = 0.0;
    if (cc < 0.0) {
      r_(j, j) = -h;
      cc = -cc;
      ss = -ss;
    } else {
      r_(j, j) = h;
    }
    const double xny = ss / (1.0 + cc);
    for (int k = j + 1; k < iq_; ++k) {
      const double t1 = r_(j, k);
      const double t2 = r_(j + 1, k);
      r_(j, k) = t1 * cc + t2 * ss;
      r_(j + 1, k) = xny * (t1 + r_(j, k)) - t2;
    }
    double* a = j_.col(j).data();
    double* b = j_.col(j + 1).data();
    for (int k = 0; k < n; ++k) {
      const double t1 = a[k];
      const double t2 = b[k];
      a[k] = t1 * cc + t2 * ss;
      b[k] = xny * (a[k] + t1) - t2;
    }
  }
}

QpStatus QpSolver::resetToEqualities(const QpProblem& p) noexcept {
  const int n = n_;
  j_.topLeftCorner(n, n) = j0_.topLeftCorner(n, n);
  iq_ = 0;
  r_norm_ = 1.0;
  x_.head(n) = x0_.head(n);
  for (int k = 0; k < me_; ++k) {
    loadNormal(p, -(k + 1));
    computeStep();
    const double zn = z_.head(n).dot(np_.head(n));
    if (z_.head(n).squaredNorm() <= kEps || zn == 0.0) return QpStatus::kDependentEqualities;
    // Full step onto the equality (GI step 2c with t = t2).
    const double t2 = -slack(p, -(k + 1)) / zn;
    x_.head(n) += t2 * z_.head(n);
    u_(iq_) = t2;
    u_.head(iq_) -= t2 * rr_.head(iq_);
    active_(iq_) = -(k + 1);
    if (!addConstraint()) return QpStatus::kDependentEqualities;
  }
  return QpStatus::kOptimal;
}

QpStatus QpSolver::startFromGuess(const QpProblem& p, std::span<const int> guess,
                                  int& kept) noexcept {
  const int n = n_;
  guess_ok_.head(mi_).setZero();
  for (const int i : guess) {
    if (i >= 0 && i < mi_) guess_ok_(i) = 1;
  }
  kept = 0;
  // Each round adds the guessed rows as equalities (full steps, like the equality phase) and
  // removes the ones with a negative multiplier; a round that removes nothing is an S-pair.
  for (int round = 0; round <= mi_; ++round) {
    if (const QpStatus st = resetToEqualities(p); st != QpStatus::kOptimal) return st;
    bool restart = false;
    for (int i = 0; i < mi_ && iq_ < n; ++i) {
      if (guess_ok_(i) == 0) continue;
      loadNormal(p, i);
      computeStep();
      const double zn = z_.head(n).dot(np_.head(n));
      if (z_.head(n).squaredNorm() <= kEps || zn <= 0.0) {
        guess_ok_(i) = 0;  // dependent on the rows already added: not part of the start
        continue;
      }
      const double t2 = -slack(p, i) / zn;
      x_.head(n) += t2 * z_.head(n);
      u_(iq_) = t2;
      u_.head(iq_) -= t2 * rr_.head(iq_);
      active_(iq_) = i;
      if (!addConstraint()) {
        guess_ok_(i) = 0;
        restart = true;
        break;
      }
    }
    if (!restart) {
      for (int k = me_; k < iq_; ++k) {
        if (u_(k) < 0.0) {
          guess_ok_(active_(k)) = 0;
          restart = true;
        }
      }
    }
    if (!restart) {
      kept = iq_ - me_;
      return QpStatus::kOptimal;
    }
  }
  if (const QpStatus st = resetToEqualities(p); st != QpStatus::kOptimal) return st;
  return QpStatus::kOptimal;
}

void QpSolver::finish(const QpProblem& p, QpInfo& info) noexcept {
  const int n = n_;
  lambda_.head(me_).setZero();
  mu_.head(mi_).setZero();
  active_count_ = 0;
  for (int k = 0; k < iq_; ++k) {
    const int id = active_(k);
    if (id < 0) {
      lambda_(-id - 1) = -u_(k);
    } else {
      mu_(id) = u_(k);
      active_out_[static_cast<std::size_t>(active_count_++)] = id;
    }
  }
  info.active = active_count_;
  z_.head(n).noalias() = p.hessian() * x_.head(n);
  info.objective = 0.5 * x_.head(n).dot(z_.head(n)) + p.gradient().dot(x_.head(n));
}

QpInfo QpSolver::solve(const QpProblem& p, std::span<const int> warm_start) noexcept {
  QpInfo info;
  n_ = p.variables();
  me_ = p.equalities();
  mi_ = p.inequalities();
  active_count_ = 0;
  if (n_ > cap_n_ || me_ > cap_me_ || mi_ > cap_mi_ || n_ <= 0) {
    info.status = QpStatus::kTooLarge;
    n_ = me_ = mi_ = 0;
    return info;
  }
  const int n = n_;
  iq_ = 0;

  // H = L L'; J0 = L^-T; the unconstrained minimiser x0 = -H^-1 g = -J0 J0' g.
  auto l = chol_.topLeftCorner(n, n);
  l = p.hessian();
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(l);
  if (llt.info() != Eigen::Success) {
    info.status = QpStatus::kNotConvex;
    return info;
  }
  auto j0 = j0_.topLeftCorner(n, n);
  j0.setIdentity();
  // Column by column: L^-T is upper triangular, so column c solves the leading (c+1) block. A
  // solve with the whole matrix as right-hand side would take Eigen's blocked path, whose
  // workspace is heap-allocated beyond 128 KiB (n > 128).
  for (int c = 0; c < n; ++c) {
    l.topLeftCorner(c + 1, c + 1)
        .triangularView<Eigen::Lower>()
        .transpose()
        .solveInPlace(j0.col(c).head(c + 1));
  }
  d_.head(n).noalias() = j0.transpose() * p.gradient();
  x0_.head(n).noalias() = -j0 * d_.head(n);
  for (int i = 0; i < mi_; ++i) row_norm_(i) = std::max(p.ineqMatrix().row(i).norm(), kEps);

  if (!warm_start.empty()) {
    info.status = startFromGuess(p, warm_start, info.warm_start_kept);
  } else {
    info.status = resetToEqualities(p);
  }
  if (info.status != QpStatus::kOptimal) {
    finish(p, info);
    return info;
  }
  in_active_.head(mi_).setZero();
  for (int k = me_; k < iq_; ++k) in_active_(active_(k)) = 1;

  const double tol = settings_.feasibility_tolerance;
  for (;;) {
    // Step 1: the most violated inequality (scaled by its row norm), or optimal.
    int ip = -1;
    double worst = -tol;
    for (int i = 0; i < mi_; ++i) {
      if (in_active_(i) != 0) continue;
      const double si = slack(p, i);
      s_(i) = si;
      if (si / row_norm_(i) < worst) {
        worst = si / row_norm_(i);
        ip = i;
      }
    }
    if (ip < 0) {
      info.status = QpStatus::kOptimal;
      break;
    }
    loadNormal(p, ip);
    active_(iq_) = ip;
    u_(iq_) = 0.0;
    double sp = s_(ip);
    bool added = false;
    while (!added) {
      if (info.iterations >= settings_.max_iterations) {
        info.status = QpStatus::kIterationLimit;
        finish(p, info);
        return info;
      }
      ++info.iterations;
      // Step 2a: directions.
      computeStep();
      // Step 2b: partial (dual) step t1 keeps the multipliers >= 0; full step t2 satisfies ip.
      double t1 = kInf;
      int l_pos = -1;
      for (int k = me_; k < iq_; ++k) {
        if (rr_(k) > 0.0) {
          const double t = u_(k) / rr_(k);
          if (t < t1) {
            t1 = t;
            l_pos = k;
          }
        }
      }
      const double zn = z_.head(n).dot(np_.head(n));
      const double t2 = (z_.head(n).squaredNorm() > kEps && zn > 0.0) ? -sp / zn : kInf;
      const double t = std::min(t1, t2);
      // Step 2c.
      if (t >= kInf) {
        info.status = QpStatus::kInfeasible;  // case (i): no step in primal or dual space
        finish(p, info);
        return info;
      }
      if (t2 >= kInf) {
        // case (ii): dual step only, then drop the blocking constraint.
        u_.head(iq_) -= t * rr_.head(iq_);
        u_(iq_) += t;
        in_active_(active_(l_pos)) = 0;
        deleteConstraint(l_pos);
        continue;
      }
      // case (iii): primal and dual step.
      x_.head(n) += t * z_.head(n);
      u_.head(iq_) -= t * rr_.head(iq_);
      u_(iq_) += t;
      if (t2 <= t1) {
        if (!addConstraint()) {
          info.status = QpStatus::kDegenerate;
          finish(p, info);
          return info;
        }
        in_active_(ip) = 1;
        added = true;
      } else {
        in_active_(active_(l_pos)) = 0;
        deleteConstraint(l_pos);
        sp = slack(p, ip);
      }
    }
  }
  finish(p, info);
  return info;
}

}  // namespace rstep::mpc
