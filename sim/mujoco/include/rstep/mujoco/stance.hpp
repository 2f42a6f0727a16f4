// A fixed standing pose for the simulated Nao: bent knees, both soles flat and parallel, the
// centre of mass at a given height above the soles (used by tests, benchmarks and as the start
// pose of runs without a walking engine).
#pragma once

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "rstep/core/robot/nao_kinematics.hpp"

namespace rstep::mujoco {

/// Declared in visit() below.
struct StanceOptions {
  double com_height = 0.26;     ///< CoM above the soles [m]
  double com_ahead = 0.01;      ///< CoM ahead of the soles' origins (ankles) [m]
  double foot_spacing = 0.100;  ///< distance between the soles' origins, y [m]
};

template <class V>
void visit(StanceOptions& o, V& v) {
  v.number({"com_height", "m", Range::closed(0.18, 0.30), "CoM above the soles"}, o.com_height);
  v.number(
      {"com_ahead", "m", Range::closed(-0.05, 0.08), "CoM ahead of the soles' origins (ankles)"},
      o.com_ahead);
  v.number({"foot_spacing", "m", Range::closed(0.06, 0.2), "between the soles' origins, y"},
           o.foot_spacing);
}

/// The arms hang down (ShoulderPitch 90 deg, ShoulderRoll 0.1 rad outwards, ElbowYaw -+90 deg,
/// ElbowRoll 0.05 rad bent), the head straight; the legs from NaoKinematics::solveLegs for flat
/// soles at -+foot_spacing/2, iterated (fixed point) until the whole-body CoM is com_height above
/// and com_ahead ahead of the soles' origins, the torso upright. Error if an option is out of
/// range (named "stance.<key>") or the legs cannot reach.
Expected<JointAngles> standingPose(const NaoKinematics& kinematics,
                                   const StanceOptions& options = {});

}  // namespace rstep::mujoco
