#include "rstep/mujoco/stance.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace rstep::mujoco {
Expected<JointAngles> standingPose(const NaoKinematics& kinematics, const StanceOptions& o) {
  if (auto e = checkDeclared(o, "stance")) return *e;
  constexpr double kHalfPi = std::numbers::pi / 2;
  JointAngles q{};
  q[index(Joint::kLShoulderPitch)] = kHalfPi;
  q[index(Joint::kRShoulderPitch)] = kHalfPi;
  q[index(Joint::kLShoulderRoll)] = 0.1;
  q[index(Joint::kRShoulderRoll)] = -0.1;
  q[index(Joint::kLElbowYaw)] = -kHalfPi;
  q[index(Joint::kRElbowYaw)] = kHalfPi;
  q[index(Joint::kLElbowRoll)] = -0.05;
  q[index(Joint::kRElbowRoll)] = 0.05;

  // Fixed point: the soles under the CoM; the CoM moves little with the legs, so a few
  // iterations converge to far below a micrometre.
  double sole_x = 0;
  double sole_z = -o.com_height;
  for (int it = 0; it < 30; ++it) {
    Eigen::Isometry3d left = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d right = Eigen::Isometry3d::Identity();
    left.translation() = Eigen::Vector3d(sole_x, 0.5 * o.foot_spacing, sole_z);
    right.translation() = Eigen::Vector3d(sole_x, -0.5 * o.foot_spacing, sole_z);
    const LegsIkResult ik = kinematics.solveLegs(Side::kLeft, left, right);
    if (!ik[Side::kLeft].reachable() || !ik[Side::kRight].reachable()) {
      return Error{"stance.com_height", formatValue(o.com_height),
                   "the legs cannot reach flat soles for this CoM height and offset"};
    }
    ik.writeTo(q);
    const Eigen::Vector3d com = kinematics.comInTorso(q);
    sole_x = com.x() - o.com_ahead;
    sole_z = com.z() - o.com_height;
  }
  return q;
}

}  // namespace rstep::mujoco
