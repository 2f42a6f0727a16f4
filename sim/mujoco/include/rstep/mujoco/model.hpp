// The Nao in MuJoCo 2.2.2: an MJCF model generated from the robot description (the one source
// of truth shared with NaoKinematics), and loading it.
//
// Layout of the generated model (docs/simulation.md has the details and every option):
// - world frame: x forward, y left, z up; the floor is the plane z = 0.
// - body "torso" with a free joint; its frame is the torso frame of robot_description.hpp.
//   Every link is a body whose frame sits at its joint's point with no rotation in the zero
//   pose, so the description's joint axes and link CoMs are used as given (right side mirrored
//   with mirrored(): roll/yaw joints keep the axis and negate the range, so the MuJoCo joint
//   angle is the Nao's angle on both sides).
// - names: joints as kJointNames (e.g. "LKneePitch"), bodies "torso", "<L|R>_<link>" (e.g.
//   "L_thigh"), "neck", "head"; sole sites "L_sole"/"R_sole" (sole frame), FSR sites
//   "L_fsr_front_left", ...; IMU site "imu"; sole geoms "L_sole_geom"/"R_sole_geom".
// - each link has an explicit <inertial>: the description's mass at its CoM, with the
//   diagonal inertia of a uniform box of the link's size (linkBoxSize(), documented).
// - the two HipYawPitch joints are coupled by a joint equality (RHipYawPitch = LHipYawPitch)
//   and only LHipYawPitch has an actuator (one motor).
// - a servo on every joint but RHipYawPitch (ServoModel): a position servo of one stiffness
//   (kPosition), position servos fitted per joint to a second-order step response
//   (kSecondOrder), or velocity servos (kVelocity); ctrlrange = joint range, forcerange = the
//   torque limit; joint damping and armature model the gearbox.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "rstep/core/robot/nao_kinematics.hpp"
#include "rstep/core/robot/robot_description.hpp"

struct mjModel_;
struct mjData_;

namespace rstep::mujoco {

/// A 5 mm x 5 mm bar lying on the floor (paper experiment E).
/// Declared in visit(BeamOptions&, V&) below.
struct BeamOptions {
  Eigen::Vector2d center_world = Eigen::Vector2d(0.15, 0.0);  ///< [m]
  double yaw = 0.0;                                           ///< bar axis from world y [rad]
  double length = 1.0;                                        ///< [m]
  double width = 0.005;                                       ///< cross-section side [m]
};

/// A pendulum on a hinge that can hit the chest (paper experiment D). The bob is a sphere at
/// the end of a massless rod; its pivot is a mocap body placed when the pendulum is released
/// (NaoSimulation::releasePendulum). Declared in visit(PendulumOptions&, V&) below.
struct PendulumOptions {
  double mass = 1.0;     ///< bob mass [kg]
  double length = 0.5;   ///< pivot to bob centre [m]
  double radius = 0.04;  ///< bob radius [m]
};

/// How a motor follows its target (docs/simulation.md, "Servos").
enum class ServoModel : std::uint8_t {
  /// torque = kp (target - q) - damping q', |torque| <= torque_scale max_torque.
  kPosition,
  /// Position servo whose kp and damping are fitted per joint so that the joint, moving its
  /// own links (torso held, zero pose, the other joints holding), follows a step of its target
  /// as the second-order system 1 / (T^2 s^2 + 2 zeta T s + 1): kp = I / T^2 with I the
  /// joint's inertia identified from its simulated step response, the damping corrected until
  /// the response's matches 2 zeta / T (jointServos()). |torque| <= stiffness stall_torque.
  kSecondOrder,
  /// Velocity servo: the motor drives the joint speed towards gain (target - q) with the
  /// damping velocity_servo_damping, |torque| <= the caps (SimRobot's ODE motors).
  kVelocity,
};

/// Options of the generated model. docs/simulation.md has the table (unit, default, range).
struct ModelOptions {
  double timestep = 0.001;  ///< physics step [s], [0.0002, 0.01]
  ServoModel servo = ServoModel::kPosition;
  double kp = 150.0;                       ///< kPosition: servo stiffness [N m/rad], (0, 1000]
  double damping = 1.5;                    ///< joint damping [N m s/rad], [0, 100]
  double armature = 0.003;                 ///< reflected rotor inertia [kg m^2], [0, 1]
  double frictionloss = 0.0;               ///< joint dry friction [N m], [0, 10]
  double foot_friction = 1.0;              ///< sliding friction of soles, floor, beam, [0.05, 5]
  double torque_scale = 3.0;               ///< servo torque limit / the description's max_torque,
                                           ///< [0.1, 10]
  double arm_head_max_torque = 1.5;        ///< torque limit where the description has none [N m],
                                           ///< (0, 100]
  double servo_time_constant = 0.025;      ///< kSecondOrder: T [s], [0.005, 0.1]
  double servo_damping_ratio = 0.8;        ///< kSecondOrder: zeta, [0.3, 2]
  double stiffness = 0.8;                  ///< kSecondOrder: torque limit / stall_torque, (0, 1]
  double velocity_servo_gain = 20.0;       ///< kVelocity: target speed / error [1/s], (0, 200]
  double velocity_servo_damping = 10.0;    ///< kVelocity: torque / speed error [N m s/rad],
                                           ///< (0, 1000]
  double velocity_servo_pitch_cap = 16.0;  ///< kVelocity: leg pitch joints [N m], (0, 100]
  double velocity_servo_roll_cap = 24.0;   ///< kVelocity: HipYawPitch, rolls [N m], (0, 100]
  /// Contact softness, MuJoCo's solref (time constant [s], damping ratio): [2 timestep, 1],
  /// [0.1, 5].
  double contact_time_constant = 0.02;
  double contact_damping_ratio = 1.0;
  std::optional<BeamOptions> beam;
  std::optional<PendulumOptions> pendulum;
};

inline constexpr std::array<std::string_view, 3> kServoModelNames{"position", "second_order",
                                                                  "velocity"};

/// What the options are, as the docs' table heads them.
inline constexpr std::string_view kModelOptionsMeaning =
    "options of the generated model (ModelOptions)";

/// The declaration of every option but the beam and the pendulum (declared on their own below:
/// both are optional) (parameter_declaration.hpp).
template <class V>
void visit(ModelOptions& o, V& v) {
  v.number(
      {"timestep", "s", Range::closed(0.0002, 0.01), "physics step; divides the control period"},
      o.timestep);
  v.choice("servo", "how a motor follows its target (see the robot profiles)", o.servo,
           kServoModelNames);
  v.number({"kp", "N m/rad", Range::leftOpen(0, 1000), "position: servo stiffness (every motor)"},
           o.kp);
  v.number({"damping", "N m s/rad", Range::closed(0, 100), "joint damping (every robot joint)"},
           o.damping);
  v.number({"armature", "kg m^2", Range::closed(0, 1), "reflected rotor inertia (every joint)"},
           o.armature);
  v.number({"frictionloss", "N m", Range::closed(0, 10), "joint dry friction"}, o.frictionloss);
  v.number({"foot_friction", "", Range::closed(0.05, 5),
            "sliding friction of soles, floor and beam (MuJoCo takes the larger of two)"},
           o.foot_friction);
  v.number({"torque_scale", "", Range::closed(0.1, 10),
            "position: leg motors' torque limit / the description's max_torque"},
           o.torque_scale);
  v.number({"arm_head_max_torque", "N m", Range::leftOpen(0, 100),
            "torque limit of the arm and head motors"},
           o.arm_head_max_torque);
  v.number({"servo_time_constant", "s", Range::closed(0.005, 0.1),
            "second_order: T of the fitted step response"},
           o.servo_time_constant);
  v.number({"servo_damping_ratio", "", Range::closed(0.3, 2), "second_order: its damping ratio"},
           o.servo_damping_ratio);
  v.number({"stiffness", "", Range::leftOpen(0, 1),
            "second_order: torque limit / the description's stall_torque"},
           o.stiffness);
  v.number({"velocity_servo_gain", "1/s", Range::leftOpen(0, 200),
            "velocity: target speed per rad of error"},
           o.velocity_servo_gain);
  v.number({"velocity_servo_damping", "N m s/rad", Range::leftOpen(0, 1000),
            "velocity: torque per rad/s of speed error (MuJoCo kv)"},
           o.velocity_servo_damping);
  v.number({"velocity_servo_pitch_cap", "N m", Range::leftOpen(0, 100),
            "velocity: torque limit of HipPitch, KneePitch, AnklePitch"},
           o.velocity_servo_pitch_cap);
  v.number({"velocity_servo_roll_cap", "N m", Range::leftOpen(0, 100),
            "velocity: torque limit of HipYawPitch, HipRoll, AnkleRoll"},
           o.velocity_servo_roll_cap);
  v.number({"contact_time_constant", "s", Range::closed(2 * o.timestep, 1, "from 2 timestep"),
            "MuJoCo solref of every geom: time constant"},
           o.contact_time_constant);
  v.number({"contact_damping_ratio", "", Range::closed(0.1, 5),
            "MuJoCo solref of every geom: damping ratio"},
           o.contact_damping_ratio);
}

/// What the beam's and the pendulum's options are, as the docs' tables head them.
inline constexpr std::string_view kBeamOptionsMeaning = "the beam on the floor (BeamOptions)";
inline constexpr std::string_view kPendulumOptionsMeaning = "the pendulum (PendulumOptions)";

template <class V>
void visit(BeamOptions& b, V& v) {
  v.point({"center_world", "m", Range::closed(-10, 10), "centre of the bar, world (x, y)"},
          numbersOf(b.center_world));
  v.number({"yaw", "rad", Range::closed(-std::numbers::pi, std::numbers::pi, "-pi to pi"),
            "bar axis from world y (0: across the walking direction)"},
           b.yaw);
  v.number({"length", "m", Range::leftOpen(0, 10), "length of the bar"}, b.length);
  v.number({"width", "m", Range::closed(0.001, 0.1), "side of its square cross-section"}, b.width);
}

template <class V>
void visit(PendulumOptions& p, V& v) {
  v.number({"mass", "kg", Range::leftOpen(0, 20), "the bob's mass"}, p.mass);
  v.number({"length", "m", Range::closed(0.1, 3), "pivot to the bob's centre (massless rod)"},
           p.length);
  v.number({"radius", "m", Range::closed(0.005, 0.2), "the bob's radius"}, p.radius);
}

/// Names the option ("mujoco.kp", "mujoco.beam.length", ...), its value and range, or nullopt.
std::optional<Error> validate(const ModelOptions& options);

/// A joint's servo as the model has it (kPosition, kSecondOrder) or drives it (kVelocity).
struct JointServo {
  double kp = 0;            ///< [N m/rad] (kVelocity: gain x damping)
  double damping = 0;       ///< joint damping [N m s/rad]
  double torque_limit = 0;  ///< [N m]
  double inertia = 0;       ///< kSecondOrder: the joint's identified inertia [kg m^2]
};
using JointServos = std::array<JointServo, kJointCount>;

/// The servos of every joint (RHipYawPitch: its damping; the motor is LHipYawPitch's, whose kp
/// moves both joints). kSecondOrder fits them by simulating step responses of the leg joints
/// (about 0.6 s, once per description and options: cached); arm and head joints take the mass
/// matrix's diagonal. Preconditions as naoMjcf's.
JointServos jointServos(const RobotDescription& description, const ModelOptions& options);

/// The MJCF text of the Nao for MuJoCo 2.2.2. Preconditions: validate(description) and
/// validate(options) pass (create() of NaoSimulation checks both).
std::string naoMjcf(const RobotDescription& description, const ModelOptions& options);

/// The torso's collision box in the torso frame (centre, half sides) [m]: the pendulum aims at
/// its surface.
inline const Eigen::Vector3d kTorsoBoxCenter{-0.01, 0.0, 0.03};
inline const Eigen::Vector3d kTorsoBoxHalf{0.05, 0.07, 0.09};

/// The box whose uniform-density inertia a link gets (full side lengths x, y, z) [m].
Eigen::Vector3d linkBoxSize(std::string_view link);

struct ModelDeleter {
  void operator()(mjModel_* model) const noexcept;
};
struct DataDeleter {
  void operator()(mjData_* data) const noexcept;
};
using ModelPtr = std::unique_ptr<mjModel_, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData_, DataDeleter>;

/// Compiles MJCF text with mj_loadXML (through a virtual file, nothing written to disk).
/// Error: parameter "mujoco.model", MuJoCo's message.
Expected<ModelPtr> loadMjcf(const std::string& xml);

/// A fresh mjData for a model (never null: MuJoCo aborts on allocation failure).
DataPtr makeData(const mjModel_* model);

}  // namespace rstep::mujoco
