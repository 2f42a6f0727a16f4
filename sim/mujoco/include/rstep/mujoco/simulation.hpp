// The simulated Nao: the MuJoCo model of model.hpp driven at the control period by joint
// commands, with the robot's sensors (SensorFrame), disturbances and fall detection.
//
// One control period (step()): for each physics step of ModelOptions::timestep (control_period
// / timestep of them), the servo targets move towards the command (at most max_speed * dt per
// physics step when limit_speed), the active force pulses are written to the torso's
// xfrc_applied, the pendulum is held, released or caught, mj_step runs, and the fall criterion
// is checked. Then the sensors are sampled (sensors() returns them delay_frames periods later).
//
// Sensors (docs/simulation.md): joint encoders quantised to encoder_resolution; body angles
// (roll, pitch) of the IMU's orientation, R = Rz(yaw) Ry(pitch) Rx(roll); gyro and
// accelerometer of the IMU site (the accelerometer reads +g upwards at rest); FSRs: each sole's
// contact forces reduced to its normal force and centre of pressure, shared among the four FSRs
// by bilinear weights over their quadrilateral, so the FSRs' CoP equals the contact CoP (a CoP
// outside the quadrilateral reads on its border, as real FSRs would). Gaussian noise (seeded
// std::mt19937_64, a fixed number of draws per frame) is added to every channel (to the
// encoders before quantisation).
//
// Fall criterion: the torso's z axis tilts more than fall_tilt from the vertical, or a robot
// geom other than a sole touches the floor or the beam. The first such physics step's time is
// the fall time; the simulation keeps running after a fall.
//
// Deterministic: the same options (seed included) and commands give the same SensorFrames.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/side.hpp"
#include "rstep/core/estimation/sensor_processing.hpp"
#include "rstep/core/robot/nao_kinematics.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/mujoco/model.hpp"

namespace rstep::mujoco {

/// A horizontal (or any) force on the torso, constant over [start, start + duration).
/// visit(Push&, V&) declares start and duration; |force_world| <= 1000 N is checked apart.
struct Push {
  double start = 0;                                       ///< [s] since reset()
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();  ///< [N], |F| <= 1000
  double duration = 0.1;                                  ///< [s]

  [[nodiscard]] Eigen::Vector3d impulseWorld() const { return force_world * duration; }
  /// Horizontal direction of the force, atan2(Fy, Fx) [rad]: pi is a push from the front
  /// (towards -x, the robot tips over its heels).
  [[nodiscard]] double azimuth() const { return std::atan2(force_world.y(), force_world.x()); }
};

template <class V>
void visit(Push& p, V& v) {
  v.number({"start", "s", Range::closed(0, 1e6), "since reset()"}, p.start);
  v.number({"duration", "s", Range::leftOpen(0, 10), "the force is constant over it"}, p.duration);
}

/// "20 N for 0.5 s towards azimuth 180 deg (from the front): impulse 10 N s".
std::string describe(const Push& push);

/// When and how the pendulum (ModelOptions::pendulum) is released. Declared below; the
/// momentum is further bounded by what a release from the top gives the pendulum.
struct PendulumRelease {
  double time = 1.0;                  ///< release time [s] since reset()
  double momentum = 1.13;             ///< bob momentum when it touches the chest [N s]
  double azimuth = std::numbers::pi;  ///< direction of the bob's velocity at the hit [rad];
                                      ///< pi: from the front, towards -x
  double hit_height = 0.05;           ///< hit point above the torso origin [m]
};

template <class V>
void visit(PendulumRelease& r, V& v) {
  v.number({"time", "s", Range::closed(0, 1e6), "release time since reset()"}, r.time);
  v.number({"momentum", "N s", Range::positive("at most what a release from the top gives"),
            "the bob's momentum when it touches the chest"},
           r.momentum);
  v.number({"azimuth", "rad", Range::closed(-std::numbers::pi, std::numbers::pi, "-pi to pi"),
            "direction of the bob's velocity at the hit (pi: from the front, towards -x)"},
           r.azimuth);
  v.number({"hit_height", "m", Range::closed(-0.05, 0.12), "hit point above the torso origin"},
           r.hit_height);
}

/// What the pendulum did.
struct PendulumReport {
  bool released = false;
  std::optional<double> hit_time;  ///< first contact with the robot [s]
  double momentum_at_hit = 0;      ///< bob momentum at first contact [N s]
  double impulse_on_robot = 0;     ///< |integral of the contact force| over the hit [N s]
};

/// Options of the simulation; visit() below declares the scalar ones, docs/simulation.md has
/// the table.
struct SimulationOptions {
  ModelOptions model;
  int delay_frames = 0;          ///< sensor delay [control periods]
  int command_delay_frames = 0;  ///< a command reaches the servos this late [periods]
  bool fsr = true;               ///< false: the FSRs read 0 N (a robot without FSR data)
  std::uint64_t seed = 1;
  double joint_noise = 0.0;                 ///< encoder noise std [rad]
  double body_angle_noise = 0.0;            ///< [rad]
  double gyro_noise = 0.0;                  ///< [rad/s]
  double accelerometer_noise = 0.0;         ///< [m/s^2]
  double fsr_noise = 0.0;                   ///< [N]
  bool limit_speed = true;                  ///< servo targets move at most max_speed (leg joints)
  double fall_tilt = std::numbers::pi / 4;  ///< [rad]
  std::vector<Push> pushes;                 ///< at most 64
  std::optional<PendulumRelease> pendulum_release;  ///< needs model.pendulum
};

inline constexpr std::string_view kSimulationOptionsMeaning =
    "options of the simulation (SimulationOptions)";
inline constexpr std::string_view kPendulumReleaseMeaning =
    "the pendulum's release (PendulumRelease)";

/// The declaration of the options but the model, the seed (any), the pushes (each a Push) and
/// the pendulum's release (a PendulumRelease).
template <class V>
void visit(SimulationOptions& o, V& v) {
  v.integer({"delay_frames", "frames", Range::closed(0, SensorParameters::kMaxDelay),
             "sensors() returns the frame this many control periods old"},
            o.delay_frames);
  v.integer({"command_delay_frames", "frames", Range::closed(0, 10),
             "a command reaches the servos this many step()s later"},
            o.command_delay_frames);
  v.flag("fsr", "false: every FSR reads 0 N (a robot without FSR data)", o.fsr);
  v.number({"joint_noise", "rad", Range::closed(0, 0.1),
            "std of the encoders' Gaussian noise (before quantisation)"},
           o.joint_noise);
  v.number({"body_angle_noise", "rad", Range::closed(0, 0.1), "std, roll and pitch"},
           o.body_angle_noise);
  v.number({"gyro_noise", "rad/s", Range::closed(0, 1), "std, per axis"}, o.gyro_noise);
  v.number({"accelerometer_noise", "m/s^2", Range::closed(0, 5), "std, per axis"},
           o.accelerometer_noise);
  v.number({"fsr_noise", "N", Range::closed(0, 5), "std, per FSR (the result clamped to >= 0)"},
           o.fsr_noise);
  v.flag("limit_speed", "servo targets of the leg joints move at most max_speed", o.limit_speed);
  v.number({"fall_tilt", "rad", Range::leftOpen(0, std::numbers::pi / 2, "pi/2"),
            "the fall criterion's tilt"},
           o.fall_tilt);
}

/// Names the option ("mujoco.delay_frames", ...), its value and range, or nullopt.
std::optional<Error> validate(const SimulationOptions& options);

/// Robot profiles: which Nao the simulation is (docs/simulation.md, "Robot profiles").
enum class RobotProfile : std::uint8_t {
  kStiff,         ///< stiff position servos, exact sensors without delay (the first model)
  kRealNao,       ///< the real Nao's identified joints, motors, latencies and sensor noise
  kSimRobot2016,  ///< the paper's simulator: velocity servos, 10 ms step, no FSR data
};
inline constexpr std::array<RobotProfile, 3> kRobotProfiles{
    RobotProfile::kStiff, RobotProfile::kRealNao, RobotProfile::kSimRobot2016};
/// "stiff", "real_nao", "simrobot2016".
std::string_view name(RobotProfile profile);
/// The profile of a name; Error "mujoco.profile" naming the known ones.
Expected<RobotProfile> parseRobotProfile(std::string_view text);
/// The options of a profile (no pushes, pendulum or beam; seed 1).
SimulationOptions profileOptions(RobotProfile profile);

enum class FallReason : std::uint8_t { kNone, kTilt, kBodyContact };
/// "tilt", "body_contact" ("" for kNone), as summary.json spells them.
std::string_view name(FallReason reason);

class NaoSimulation {
 public:
  /// Checks the description (with NaoKinematics::create), the options, and builds the model.
  /// reset() with the zero pose has been done.
  [[nodiscard]] static Expected<NaoSimulation> create(const RobotDescription& description,
                                                      const SimulationOptions& options);

  NaoSimulation(NaoSimulation&&) noexcept;
  NaoSimulation& operator=(NaoSimulation&&) noexcept;
  ~NaoSimulation();

  /// Time 0; the robot at `joint_angles` (RHipYawPitch := LHipYawPitch; clamped to the ranges),
  /// at rest, the lower sole flat on the floor with yaw 0 (both soles, if they are parallel),
  /// the soles' midpoint above the world origin. Servo targets = joint_angles. Noise restarts
  /// from the seed; the delay line holds this state (see sensors()).
  void reset(const JointAngles& joint_angles);

  /// One control period with the command (RHipYawPitch ignored: LHipYawPitch drives both;
  /// hands ignored; clamped to the joint ranges).
  void step(const JointAngles& command);

  /// The sensors, delay_frames periods old. Before time delay_frames * period they are those
  /// of reset() (the robot stood still before time 0), timestamped from -delay_frames *
  /// period, so timestamps always increase by one period per step.
  [[nodiscard]] const SensorFrame& sensors() const noexcept;

  // --- Ground truth (world frame) -------------------------------------------------------------
  [[nodiscard]] double time() const noexcept;
  [[nodiscard]] Eigen::Vector3d comWorld() const noexcept;          ///< whole robot [m]
  [[nodiscard]] Eigen::Vector3d comVelocityWorld() const noexcept;  ///< [m/s]
  [[nodiscard]] Eigen::Isometry3d torsoWorld() const noexcept;
  [[nodiscard]] Eigen::Isometry3d soleWorld(Side side) const noexcept;
  /// Exact joint angles by Joint (hands: last command) [rad].
  [[nodiscard]] JointAngles jointAngles() const noexcept;
  /// Contact CoP of both soles on the ground (world, z = the contacts' mean) [m]; nullopt
  /// without load.
  [[nodiscard]] std::optional<Eigen::Vector3d> copWorld() const noexcept;
  /// Normal force on each sole [N], by Side.
  [[nodiscard]] std::array<double, kSideCount> soleForce() const noexcept;
  /// Names of the robot's bodies touching the floor or the beam now.
  [[nodiscard]] std::vector<std::string> bodiesOnGround() const;

  // --- Falls -------------------------------------------------------------------------------------
  [[nodiscard]] bool fallen() const noexcept { return fall_time_.has_value(); }
  [[nodiscard]] std::optional<double> fallTime() const noexcept { return fall_time_; }
  [[nodiscard]] FallReason fallReason() const noexcept { return fall_reason_; }
  /// The body whose contact was the fall (empty for a tilt).
  [[nodiscard]] const std::string& fallBody() const noexcept { return fall_body_; }
  /// Tilt of the torso's z axis from the vertical [rad].
  [[nodiscard]] double torsoTilt() const noexcept;

  // --- Disturbances ------------------------------------------------------------------------------
  /// Adds a force pulse (checked like SimulationOptions::pushes; its start may be in the past
  /// only by less than one period: it then starts at the next physics step).
  std::optional<Error> addPush(const Push& push);
  [[nodiscard]] const std::vector<Push>& pushes() const noexcept { return pushes_; }
  /// Impulse actually applied so far by the pushes (sum of F dt) [N s].
  [[nodiscard]] const Eigen::Vector3d& appliedImpulseWorld() const noexcept {
    return applied_impulse_;
  }
  [[nodiscard]] const PendulumReport& pendulum() const noexcept { return pendulum_report_; }

  // --- The MuJoCo model (for rendering and tests) ----------------------------------------------
  [[nodiscard]] const mjModel_* model() const noexcept { return model_.get(); }
  [[nodiscard]] const mjData_* data() const noexcept { return data_.get(); }
  [[nodiscard]] const SimulationOptions& options() const noexcept { return options_; }
  [[nodiscard]] const NaoKinematics& kinematics() const noexcept { return kinematics_; }
  [[nodiscard]] int substeps() const noexcept { return substeps_; }

 private:
  NaoSimulation(NaoKinematics kinematics, const SimulationOptions& options);
  std::optional<Error> build();
  void physicsStep();
  /// The actuator's control of a joint: its target (position servos) or its target speed.
  [[nodiscard]] double servoControl(std::size_t joint) const noexcept;
  void updatePendulum(double t);
  void release();
  void checkFall();
  SensorFrame measure();
  void record(const SensorFrame& frame);
  [[nodiscard]] bool isRobotGeom(int geom) const noexcept;
  [[nodiscard]] bool isGround(int geom) const noexcept;
  void soleLoad(Side side, double& force, Eigen::Vector2d& cop_sole) const noexcept;

  enum class PendulumState : std::uint8_t { kIdle, kHeld, kSwinging, kCaught };

  NaoKinematics kinematics_;
  SimulationOptions options_;
  ModelPtr model_;
  DataPtr data_;
  int substeps_ = 10;

  // Ids into the model.
  int torso_body_ = -1;
  std::array<int, kJointCount> qpos_adr_{};  ///< by Joint, -1 for the hands
  std::array<int, kJointCount> dof_adr_{};
  std::array<int, kJointCount> actuator_{};     ///< by Joint, -1 without actuator
  std::array<int, kJointCount> joint_id_{};     ///< by Joint, -1 for the hands
  std::array<double, kJointCount> max_step_{};  ///< max target change per physics step [rad]
  std::array<int, kSideCount> sole_geom_{};
  std::array<int, kSideCount> sole_site_{};
  int imu_site_ = -1;
  int accelerometer_adr_ = -1, gyro_adr_ = -1, orientation_adr_ = -1, com_velocity_adr_ = -1;
  int floor_geom_ = -1, beam_geom_ = -1, bob_geom_ = -1;
  int pendulum_qpos_ = -1, pendulum_dof_ = -1, pendulum_mocap_ = -1;
  std::int64_t step_count_ = 0;  ///< physics steps since reset()

  JointAngles command_{};  ///< the command the servos follow now (after the command delay)
  JointAngles target_{};
  std::vector<JointAngles> commands_;  ///< ring of command_delay_frames + 1 commands
  int commands_next_ = 0;
  std::vector<Push> pushes_;
  Eigen::Vector3d applied_impulse_ = Eigen::Vector3d::Zero();

  PendulumState pendulum_state_ = PendulumState::kIdle;
  double pendulum_hold_angle_ = 0;
  double pendulum_last_contact_ = 0;   ///< [s]
  double pendulum_release_angle_ = 0;  ///< [rad]
  double pendulum_speed_before_ = 0;   ///< hinge speed before the last physics step [rad/s]
  Eigen::Vector3d pendulum_impulse_ = Eigen::Vector3d::Zero();
  PendulumReport pendulum_report_;

  std::optional<double> fall_time_;
  FallReason fall_reason_ = FallReason::kNone;
  std::string fall_body_;

  std::mt19937_64 rng_;
  std::vector<SensorFrame> history_;  ///< ring of delay_frames + 1
  int history_next_ = 0;
  int history_count_ = 0;
};

}  // namespace rstep::mujoco
