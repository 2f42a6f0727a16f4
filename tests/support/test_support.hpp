// Shared helpers of the core tests: parameter sets built in code, the LIPM and the augmented
// preview system rebuilt from eq. (4) and the Katayama form (independently of core/src),
// relative tolerances.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "rstep/core/control/preview_gains.hpp"

namespace rstep::test {

/// Tolerance for EXPECT_NEAR(actual, expected, relTol(expected, rel)): rel * |expected|, never
/// below `floor` (for expected values that are exactly 0).
inline double relTol(double expected, double rel, double floor = 0.0) {
  return std::max(rel * std::abs(expected), floor);
}

/// ||a - b|| / ||b|| (Frobenius), for matrices and vectors.
template <class A, class B>
double relDiff(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  const double scale = b.norm();
  return scale > 0 ? (a - b).norm() / scale : (a - b).norm();
}

/// The "Nao2012" set of the paper's published example (section VI-A).
inline PreviewParameters nao2012() {
  PreviewParameters p;
  p.g = 9.8;
  p.zc = 0.26;
  p.dt = 0.01;
  p.preview = 100;
  p.qe = 10.0;
  p.qx = 1e-10;
  p.r = 1e-10;
  p.ql = Eigen::Matrix3d::Identity();
  p.ro = Eigen::Matrix2d::Identity();
  return p;
}

/// The gains of nao2012(), computed once for the whole test executable.
inline const PreviewGains& nao2012Gains() {
  static const PreviewGains gains = [] {
    auto g = computePreviewGains(nao2012());
    if (!g) {
      ADD_FAILURE() << "Nao2012 gains refused: " << g.error().message();
      return PreviewGains{};
    }
    return std::move(g).value();
  }();
  return gains;
}

/// A0, b, C of eq. (4), written out here from the paper (not taken from LipmModel).
struct Lipm {
  Eigen::Matrix3d a0;
  Eigen::Vector3d b;
  Eigen::RowVector3d c;
  Eigen::Matrix<double, 2, 3> cm;
};

inline Lipm lipm(double g, double zc, double dt) {
  Lipm m;
  const double w2 = g / zc;
  m.a0 << 1, dt, 0, w2 * dt, 1, -w2 * dt, 0, 0, 1;
  m.b << 0, 0, dt;
  m.c << 0, 0, 1;
  m.cm << 1, 0, 0, 0, 0, 1;
  return m;
}

/// The augmented system of the preview control (5) (At, Bt, Qt, R) for given weights.
struct Augmented {
  Eigen::MatrixXd at, bt, qt, r, ft;
};

inline Augmented augmented(const PreviewParameters& p) {
  const Lipm m = lipm(p.g, p.zc, p.dt);
  Augmented s;
  s.at = Eigen::MatrixXd::Zero(4, 4);
  s.at(0, 0) = 1;
  s.at.block(0, 1, 1, 3) = m.c * m.a0;
  s.at.block(1, 1, 3, 3) = m.a0;
  s.bt = Eigen::MatrixXd::Zero(4, 1);
  s.bt(0, 0) = m.c * m.b;
  s.bt.block(1, 0, 3, 1) = m.b;
  s.qt = Eigen::MatrixXd::Zero(4, 4);
  s.qt(0, 0) = p.qe;
  s.qt.block(1, 1, 3, 3) = m.c.transpose() * p.qx * m.c;
  s.r = Eigen::MatrixXd::Constant(1, 1, p.r);
  s.ft = Eigen::MatrixXd::Zero(4, 3);
  s.ft.row(0) = m.c * m.a0;
  s.ft.block(1, 0, 3, 3) = m.a0;
  return s;
}

/// Relative DARE residual ||X - (A^T X A - A^T X B (R + B^T X B)^-1 B^T X A + Q)|| / ||X||,
/// evaluated in long double in the textbook form (not the solver's Joseph form).
inline double dareResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                           const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                           const Eigen::MatrixXd& x) {
  using M = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const M al = a.cast<long double>(), bl = b.cast<long double>(), ql = q.cast<long double>(),
          rl = r.cast<long double>(), xl = x.cast<long double>();
  const M s = rl + bl.transpose() * xl * bl;
  const M bxa = bl.transpose() * xl * al;
  const M rhs = al.transpose() * xl * al - bxa.transpose() * s.fullPivLu().solve(bxa) + ql;
  return static_cast<double>((xl - rhs).norm() / xl.norm());
}

/// A reference ZMP sequence that looks like walking: x advances at constant speed with plateaus,
/// y alternates between the feet (period 50 frames), both starting from 0. Frame-indexed.
inline double walkingZmpX(std::int64_t frame) {
  const double f = static_cast<double>(frame);
  return f < 100 ? 0.0 : 0.001 * (f - 100);
}
inline double walkingZmpY(std::int64_t frame) {
  if (frame < 100) return 0.0;
  return ((frame - 100) / 25) % 2 == 0 ? 0.05 : -0.05;
}

}  // namespace rstep::test
