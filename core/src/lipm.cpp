#include "rstep/core/lipm.hpp"

namespace rstep {

LipmModel LipmModel::make(double g, double zc, double dt) {
  LipmModel m;
  const double w2 = g / zc;  // omega^2 of the pendulum [1/s^2]
  // Eq. (4): Euler discretisation of c'' = g/zc (c - p), with p integrated from u.
  m.a0 << 1.0, dt, 0.0,        //
      w2 * dt, 1.0, -w2 * dt,  //
      0.0, 0.0, 1.0;
  m.b << 0.0, 0.0, dt;
  m.c << 0.0, 0.0, 1.0;
  m.cm << 1.0, 0.0, 0.0,  //
      0.0, 0.0, 1.0;
  return m;
}

}  // namespace rstep
