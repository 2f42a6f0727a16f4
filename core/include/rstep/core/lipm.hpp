// The discrete 3D-LIPM of one horizontal axis (paper eqs. 1-4).
#pragma once

#include <Eigen/Core>

namespace rstep {

/// Per-axis cart-table model: state x = (c, c', p) = (CoM position [m], CoM velocity [m/s],
/// ZMP [m]), input u = ZMP rate [m/s], sampled with period dt.
///
///   x[k+1] = A0 x[k] + b u[k],  p[k] = C x[k]                              (2), (3)
///   A0 = [1 dt 0; g/zc*dt 1 -g/zc*dt; 0 0 1],  b = (0, 0, dt),  C = (0 0 1)  (4)
///
/// The observer measures y = Cm x with Cm = [1 0 0; 0 0 1] (CoM position and ZMP).
struct LipmModel {
  Eigen::Matrix3d a0;
  Eigen::Vector3d b;
  Eigen::RowVector3d c;
  Eigen::Matrix<double, 2, 3> cm;

  /// Builds the model; the caller has validated g > 0, zc > 0, dt > 0.
  static LipmModel make(double g, double zc, double dt);
};

}  // namespace rstep
