#include "rstep/core/control/lipm.hpp"

#include <cmath>

namespace rstep {

LipmModel LipmModel::make(double g, double zc, double dt, LipmDiscretization discretization) {
  LipmModel m;
  const double w2 = g / zc;  // omega^2 of the pendulum [1/s^2]
  if (discretization == LipmDiscretization::kExact) {
    // c(t) = p0 + u t + (c0 - p0) cosh(w t) + ((v0 - u) / w) sinh(w t), p(t) = p0 + u t.
    const double w = std::sqrt(w2);
    const double s = std::sinh(w * dt);
    const double h = std::cosh(w * dt);
    m.a0 << h, s / w, 1.0 - h,  //
        w * s, h, -w * s,       //
        0.0, 0.0, 1.0;
    m.b << dt - s / w, 1.0 - h, dt;
  } else {
    // Eq. (4): Euler discretisation of c'' = g/zc (c - p), with p integrated from u.
    m.a0 << 1.0, dt, 0.0,        //
        w2 * dt, 1.0, -w2 * dt,  //
        0.0, 0.0, 1.0;
    m.b << 0.0, 0.0, dt;
  }
  m.c << 0.0, 0.0, 1.0;
  m.cm << 1.0, 0.0, 0.0,  //
      0.0, 0.0, 1.0;
  return m;
}

}  // namespace rstep
