// Handling of an erroneous body orientation (paper section V-C, Fig. 4).
//
// The engine plans in the world frame as if the body were upright. When the IMU measures a body
// tilt phi = (roll, pitch), the robot has rotated about its support foot, and every foot target
// it commands is carried along by that rotation: a swing foot commanded at the planned pose
// would end up rotated by R(phi) about the support foot, towards the ground on one side.
//
// 1. While a foot is in the air, its target is rotated about the support foot's origin s by the
//    inverse of the body rotation, and the sole by the same rotation:
//
//        p_cmd = s + R(phi)^T (p - s),     R_cmd = R(phi)^T Rz(yaw)
//
//    so that after the body's rotation, R(phi) p_cmd-about-s = p and R(phi) R_cmd = Rz(yaw):
//    the foot is where it was planned and its sole is parallel to the ground.
//    R(phi) = Ry(pitch) Rx(roll) (roll about x, then pitch about y; the Nao's body angles).
// 2. After touchdown, the foot on the ground is given the desired angle (roll, pitch)
//
//        phi_df = phi_f gamma1^ts
//
//    phi_f: the last body angle measured while the foot was in the air, ts = 0, 1, 2, ...: the
//    frame within the support phase (0 = the touchdown frame). The body erects gradually.
// 3. At all times the CoM height is lowered while tilted:  zc' = zc - gamma2 |phi|, with
//    |phi| = sqrt(roll^2 + pitch^2) (the tilt's magnitude; gamma2 in m/rad).
//
// Parameters (the paper's values): gamma1 = 0.7 (0 < gamma1 < 1), gamma2 = 0.1 (>= 0).
// update() is noexcept, allocation-free and O(1).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/parameter_declaration.hpp"

namespace rstep {

struct OrientationParameters {
  double gamma1 = 0.7;  ///< decay per frame of the landed foot's angle, 0 < gamma1 < 1
  double gamma2 = 0.1;  ///< CoM lowering per radian of tilt [m/rad], >= 0
};

/// The declaration of every field (parameter_declaration.hpp).
template <class V>
void visit(OrientationParameters& p, V& v) {
  v.number({"gamma1", "", Range::open(0, 1), "decay per frame of the landed foot's angle"},
           p.gamma1);
  v.number({"gamma2", "m/rad", Range::nonNegative(), "CoM lowering per radian of tilt"}, p.gamma2);
}

/// Names the parameter ("orientation.gamma1", "orientation.gamma2") and its range.
std::optional<Error> validate(const OrientationParameters& parameters);

/// R(phi) = Ry(pitch) Rx(roll), phi = (roll, pitch) [rad].
Eigen::Matrix3d bodyRotation(const Eigen::Vector2d& body_angle) noexcept;

/// The (roll, pitch) whose bodyRotation() maps the vertical e_z onto the unit vector `z`.
Eigen::Vector2d tiltOf(const Eigen::Vector3d& z) noexcept;

/// The tilt (roll, pitch) about the world's axes that tilts the vertical as `tilt` about the axes
/// of a frame turned by `yaw` about the vertical does: an IMU's body angles are about the torso's
/// own axes (R = Rz(yaw) Ry(pitch) Rx(roll)), Fig. 1 and the orientation controller rotate
/// about the world's. Exact: the vertical Rz(yaw) bodyRotation(tilt) e_z, then the (roll, pitch)
/// whose bodyRotation maps e_z there. yaw = 0 returns `tilt` unchanged.
Eigen::Vector2d tiltInWorld(const Eigen::Vector2d& tilt, double yaw) noexcept;
/// The inverse: world-axes tilt to the tilt about the axes of a frame turned by `yaw`.
inline Eigen::Vector2d tiltInHeading(const Eigen::Vector2d& tilt_world, double yaw) noexcept {
  return tiltInWorld(tilt_world, -yaw);
}

/// Step 1: the commanded swing-foot pose that lands at `target_world` (sole origin) with heading
/// `yaw_world` and a sole parallel to the ground, when the body is tilted by `body_angle`
/// about `support_world` (the support foot's sole origin).
struct SwingFootCommand {
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_world = Eigen::Matrix3d::Identity();
};
SwingFootCommand compensateTilt(const Eigen::Vector3d& support_world,
                                const Eigen::Vector3d& target_world, double yaw_world,
                                const Eigen::Vector2d& body_angle) noexcept;

/// Step 2: phi_f gamma1^ts (ts < 0 counts as 0).
Eigen::Vector2d erectedFootAngle(const Eigen::Vector2d& phi_f, double gamma1,
                                 std::int64_t ts) noexcept;

/// Step 3: zc - gamma2 |phi|.
double loweredComHeight(double zc, double gamma2, const Eigen::Vector2d& body_angle) noexcept;

struct OrientationInput {
  bool foot_in_air = false;                                      ///< a swing foot is in the air now
  Eigen::Vector2d body_angle = Eigen::Vector2d::Zero();          ///< measured (roll, pitch) [rad]
  Eigen::Vector3d support_world = Eigen::Vector3d::Zero();       ///< support sole origin [m]
  Eigen::Vector3d swing_target_world = Eigen::Vector3d::Zero();  ///< planned swing sole [m]
  double swing_yaw_world = 0;                                    ///< planned heading [rad]
  double com_height = 0.26;                                      ///< zc [m]
};

struct OrientationOutput {
  /// The swing foot to command (compensated while in the air; the plan itself on the ground).
  SwingFootCommand swing;
  /// phi_df of the foot that landed last ((0, 0) before the first touchdown) [rad].
  Eigen::Vector2d landed_foot_angle = Eigen::Vector2d::Zero();
  double com_height = 0.26;  ///< zc' [m]
  std::int64_t ts = -1;      ///< frame within the support phase; -1 before the first touchdown
};

/// The two phases as a small per-frame system. A non-finite body angle is treated as (0, 0)
/// (the sensor layer already replaces it; this keeps NaN out regardless).
class OrientationController {
 public:
  OrientationController() noexcept = default;
  [[nodiscard]] static Expected<OrientationController> create(
      const OrientationParameters& parameters);

  /// One frame. The transition foot_in_air true -> false is the touchdown: phi_f := the last
  /// body angle of the air phase, ts := 0; every later ground frame ts += 1.
  OrientationOutput update(const OrientationInput& input) noexcept;
  void reset() noexcept;
  [[nodiscard]] const OrientationParameters& parameters() const noexcept { return parameters_; }

 private:
  explicit OrientationController(const OrientationParameters& parameters) noexcept
      : parameters_(parameters) {}
  OrientationParameters parameters_;
  bool was_in_air_ = false;
  Eigen::Vector2d last_air_angle_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d phi_f_ = Eigen::Vector2d::Zero();
  std::int64_t ts_ = -1;
};

}  // namespace rstep
