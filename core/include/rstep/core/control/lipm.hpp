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
///
/// Discretisation: the paper's eq. (4) is the explicit Euler step of c'' = w^2 (c - p),
/// w^2 = g / zc. LipmDiscretization::kExact is the exact step of the same continuous model
/// with the ZMP linear over the period (p' = u held), s = sinh(w dt), h = cosh(w dt):
///   A0 = [h  s/w  1-h;  w s  h  -w s;  0 0 1],   b = (dt - s/w, 1 - h, dt)
/// It matches a physical LIPM (e.g. sim::LipmPlant) without the Euler step's model error.
enum class LipmDiscretization : unsigned char { kEuler, kExact };

struct LipmModel {
  Eigen::Matrix3d a0;
  Eigen::Vector3d b;
  Eigen::RowVector3d c;
  Eigen::Matrix<double, 2, 3> cm;

  /// Builds the model; the caller has validated g > 0, zc > 0, dt > 0.
  static LipmModel make(double g, double zc, double dt,
                        LipmDiscretization discretization = LipmDiscretization::kEuler);
};

}  // namespace rstep
