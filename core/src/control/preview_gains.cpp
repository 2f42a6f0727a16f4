#include "rstep/core/control/preview_gains.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "rstep/core/common/validation.hpp"
#include "rstep/core/control/dare.hpp"

namespace rstep {
namespace {

std::string formatMatrix(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (i) out += "; ";
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (j) out += " ";
      out += formatValue(m(i, j));
    }
  }
  return out + "]";
}

// Symmetric and with eigenvalues >= 0 (strict: > 0), to a relative tolerance.
std::optional<Error> definite(const char* name, const Eigen::MatrixXd& m, bool strict) {
  const char* what = strict ? "must be finite, symmetric and positive definite"
                            : "must be finite, symmetric and positive semidefinite";
  const auto refuse = [&] { return Error{name, formatMatrix(m), what}; };
  if (!m.allFinite()) return refuse();
  const double scale = m.norm();
  if ((m - m.transpose()).norm() > 1e-12 * scale) return refuse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  const double smallest = eig.eigenvalues().minCoeff();
  if (strict ? !(smallest > 1e-14 * scale) : smallest < -1e-12 * scale) return refuse();
  return std::nullopt;
}

}  // namespace

std::optional<Error> validate(const PreviewParameters& p) {
  // The declarations see the diagonals only; the whole matrices must be (semi)definite.
  if (auto e = definite("preview.ql", p.ql, false)) return e;
  if (auto e = definite("preview.ro", p.ro, true)) return e;
  return checkDeclared(p, "preview");
}

namespace {

/// Observer (8): L = dlqr(A0^T, Cm^T, Ql, RO)^T; and the same with the CoM velocity measured
/// too (Cm = I, RO extended by rv): L_v.
std::optional<Error> observerGains(const PreviewParameters& parameters, PreviewGains& out) {
  const Eigen::Matrix3d a0t = out.model.a0.transpose();
  auto dual = solveDare(a0t, out.model.cm.transpose(), parameters.ql, parameters.ro,
                        "preview.ql, preview.ro");
  if (!dual) return dual.error();
  out.l = dual->k.transpose();
  out.observer_residual = dual->relative_residual;
  out.observer_spectral_radius = dual->spectral_radius;
  Eigen::Matrix3d ro3 = Eigen::Matrix3d::Zero();
  ro3(0, 0) = parameters.ro(0, 0);
  ro3(0, 2) = parameters.ro(0, 1);
  ro3(2, 0) = parameters.ro(1, 0);
  ro3(2, 2) = parameters.ro(1, 1);
  ro3(1, 1) = parameters.rv;
  auto dual3 = solveDare(a0t, Eigen::Matrix3d::Identity(), parameters.ql, ro3,
                         "preview.ql, preview.ro, preview.rv");
  if (!dual3) return dual3.error();
  out.l_velocity = dual3->k.transpose();
  return std::nullopt;
}

}  // namespace

Expected<PreviewGains> computePreviewGains(const PreviewParameters& parameters) {
  if (auto e = validate(parameters)) return *e;
  const int n = parameters.preview;

  PreviewGains out;
  out.parameters = parameters;
  out.model =
      LipmModel::make(parameters.g, parameters.zc, parameters.dt, parameters.discretization);
  const Eigen::Matrix3d& a0 = out.model.a0;
  const Eigen::Vector3d& b = out.model.b;
  const Eigen::RowVector3d& c = out.model.c;

  // Augmented system of the integral-action preview controller (Katayama form).
  Eigen::Matrix4d at = Eigen::Matrix4d::Zero();
  at(0, 0) = 1.0;
  at.block<1, 3>(0, 1) = c * a0;
  at.block<3, 3>(1, 1) = a0;
  Eigen::Vector4d bt;
  bt(0) = c * b;
  bt.tail<3>() = b;
  Eigen::Matrix<double, 4, 3> ft;
  ft.row(0) = c * a0;
  ft.bottomRows<3>() = a0;
  Eigen::Matrix4d qt = Eigen::Matrix4d::Zero();
  qt(0, 0) = parameters.qe;
  qt.block<3, 3>(1, 1) = c.transpose() * parameters.qx * c;
  const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, parameters.r);

  auto riccati = solveDare(at, bt, qt, r, "preview.qe, preview.qx, preview.r");
  if (!riccati) return riccati.error();
  out.p = riccati->x;
  out.residual = riccati->relative_residual;

  const double s = parameters.r + bt.dot(out.p * bt);  // R + Bt^T P Bt
  const Eigen::RowVector4d k = (bt.transpose() * out.p) / s;
  out.gi = k(0);  // K It
  out.gx = k * ft;
  const Eigen::Matrix4d ac = at - bt * (k * at);
  out.spectral_radius =
      Eigen::EigenSolver<Eigen::Matrix4d>(ac, false).eigenvalues().cwiseAbs().maxCoeff();

  // Preview gains: Gd_1 = -Gi, X_2 = -Ac^T P It, Gd_j = Bt^T X_j / s, X_{j+1} = Ac^T X_j.
  out.gd.resize(n);
  out.gd(0) = -out.gi;
  Eigen::Vector4d xj = -ac.transpose() * out.p.col(0);
  for (int j = 2; j <= n; ++j) {
    out.gd(j - 1) = bt.dot(xj) / s;
    xj = ac.transpose() * xj;
  }

  // Ge(t0) = (C b sum_{i=t0-1..N} Gd_i)^-1 C (A0 - b Gi C - b Gx), t0 = 2..N+1   (26)
  const double cb = c * b;
  const Eigen::RowVector3d numerator = c * a0 - cb * (out.gi * c + out.gx);
  out.ge_table.resize(n, 3);
  double tail = 0;  // sum_{i=t0-1..N} Gd_i, built from the end
  for (int t0 = n + 1; t0 >= 2; --t0) {
    tail += out.gd(t0 - 2);
    const double denominator = cb * tail;
    out.ge_table.row(t0 - 2) = numerator / denominator;
    if (!std::isfinite(denominator) || denominator == 0.0 ||
        !out.ge_table.row(t0 - 2).allFinite()) {
      // Gd_j decays like rho^j: for a very long preview its tail underflows and eq. (26)
      // would divide by zero.
      return Error{"preview.preview", std::to_string(n),
                   "too long for these weights: the preview gains from Gd_" +
                       std::to_string(t0 - 1) + " on sum to " + formatValue(tail) + " and Ge(" +
                       std::to_string(t0) +
                       ") of eq. (26) does not exist; use a "
                       "shorter preview (Gd_N is " +
                       formatValue(out.gd(n - 1)) + ")"};
    }
  }

  if (auto e = observerGains(parameters, out)) return *e;
  if (!out.gd.allFinite() || !out.gx.allFinite() || !std::isfinite(out.gi) || !out.l.allFinite() ||
      !out.l_velocity.allFinite() || !out.ge_table.allFinite()) {
    return Error{"preview", "non-finite gains", "the parameters must give finite gains"};
  }
  return out;
}

}  // namespace rstep
