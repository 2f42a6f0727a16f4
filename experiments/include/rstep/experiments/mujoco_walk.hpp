// `rstep walk --plant mujoco`: the walking engine in closed loop with the simulated Nao in
// MuJoCo (rstep::mujoco::NaoSimulation), with force pulses on the torso, the pendulum, the
// beam, sensor noise, an optional video; the same log, summary and plots as the LIPM walk
// (walk.hpp) plus the multi-body truth (CoM height, torso tilt, contact CoP, joint angles).
//
// One control period, as docs/simulation.md prescribes: engine.step(request, sim.sensors()),
// then sim.step(command.angles); the run starts from sim.reset(engine.standingPose()), and the
// simulation is the robot profile's (mujoco::profileOptions), its sensor delay the profile's
// unless the options set one.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/experiments/walk.hpp"
#include "rstep/mujoco/model.hpp"
#include "rstep/mujoco/simulation.hpp"
#include "rstep/mujoco/video.hpp"

namespace rstep::experiments {

/// Standard deviations of the simulated sensors' Gaussian noise (mujoco::SimulationOptions);
/// nullopt: the robot profile's.
struct MujocoSensorNoise {
  std::optional<double> joint;          ///< encoders [rad], [0, 0.1]
  std::optional<double> body_angle;     ///< roll, pitch [rad], [0, 0.1]
  std::optional<double> gyro;           ///< [rad/s], [0, 1]
  std::optional<double> accelerometer;  ///< [m/s^2], [0, 5]
  std::optional<double> fsr;            ///< per FSR [N], [0, 5]
};

/// One closed-loop walk on the MuJoCo Nao. Defaults: forward at 0.1 m/s for 10 s.
struct MujocoWalkOptions {
  Eigen::Vector3d speed{0.1, 0.0, 0.0};  ///< request (vx [m/s], vy [m/s], vtheta [rad/s])
  double duration = 10.0;                ///< [s], (0, 3600]
  double start_time = 0.5;               ///< the walk request starts here [s]; standing before
  double stop_time = -1.0;               ///< the stop request [s]; < 0: never
  std::vector<mujoco::Push> pushes;      ///< force pulses on the torso (world frame), <= 64
  bool reactive = true;    ///< false switches Algorithm 1 off (whatever the parameters say)
  bool observer = true;    ///< false: no observer feedback (whatever the parameters say)
  std::uint64_t seed = 1;  ///< the simulation's noise
  /// Which Nao the simulation is: servos, latencies, sensor noise and delay, FSRs.
  mujoco::RobotProfile profile = mujoco::RobotProfile::kStiff;
  /// The simulated sensors' delay [frames]; nullopt: the profile's. The engine compensates its
  /// own sensors.delay_frames, which should be the same.
  std::optional<int> delay_frames;
  MujocoSensorNoise noise;
  /// The pendulum (mujoco::PendulumOptions defaults: 1 kg, 0.5 m) released as given.
  std::optional<mujoco::PendulumRelease> pendulum;
  std::optional<mujoco::BeamOptions> beam;  ///< a bar on the floor
  /// The model's leg torque limits / the description's (mujoco::ModelOptions::torque_scale,
  /// refused as "mujoco.torque_scale"); nullopt: the model's default.
  std::optional<double> torque_scale;
  /// Applied to the profile's options before the flags above (e.g. a --model file's keys,
  /// rstep::config::mujocoOptionsOverride); its error is the run's. Empty: none.
  std::function<std::optional<Error>(mujoco::SimulationOptions&)> model_override;
  /// Renders the run into this MP4 (needs an X display and ffmpeg; mujoco::VideoRecorder).
  std::optional<std::filesystem::path> video;
  mujoco::VideoOptions video_options;
  double after_fall = 1.0;  ///< the run goes on this long after a fall [s], [0, 60]
  bool log = true;          ///< keep the per-frame rows (false: the summary only)
  BalanceFactory balance;   ///< the engine's external balance controller; empty: none
};

/// Refuses options outside their ranges, naming the command-line flag ("--duration",
/// "--push[0].duration", "--pendulum.momentum", "--beam.x", ...), its value and the range.
/// The simulation's own options are checked by runMujocoWalk (mujoco::validate).
std::optional<Error> validate(const MujocoWalkOptions& options);

/// The engine parameter set shipped for a robot profile, a file of data/engine/
/// (docs/simulation.md, "Robot profiles"): mujoco_stiff.yaml, mujoco_real_nao.yaml,
/// mujoco_simrobot2016.yaml. The command line and the Python module take it when no parameters are
/// given.
const char* profileParameterFile(mujoco::RobotProfile profile) noexcept;

/// A sensor delay given for a walk (`--delay`): the simulated sensors' and the one the engine
/// compensates (sensors.delay_frames), both `frames`.
void setSensorDelay(int frames, MujocoWalkOptions& options, EngineParameters& parameters);

/// The engine parameters of the run: reactive and observer switched off when the options say.
EngineParameters walkParameters(const EngineParameters& parameters,
                                const MujocoWalkOptions& options);

/// The simulation's options for the run: the profile's, with the options' delay, noise,
/// pushes, pendulum, beam, checked: validate(options), then mujoco::validate ("mujoco.*").
Expected<mujoco::SimulationOptions> simulationOptions(const MujocoWalkOptions& options);

/// The multi-body truth of one frame beside its WalkRow.
struct MujocoFrame {
  double com_z = 0;                             ///< true CoM height [m]
  double com_velocity_z = 0;                    ///< [m/s]
  double torso_tilt = 0;                        ///< torso z axis from the vertical [rad]
  bool cop_valid = false;                       ///< a sole carries load (otherwise the CoP is NaN)
  std::array<double, kSideCount> sole_force{};  ///< normal force per sole [N]
  /// Each sole's true position [m] and pitch (its z axis tipped towards +x) [rad], world.
  std::array<Eigen::Vector3d, kSideCount> sole_true{};
  Eigen::Vector3d impulse_world = Eigen::Vector3d::Zero();  ///< push impulse applied so far
  JointAngles joints_true{};  ///< the simulation's exact joint angles [rad]
};

/// Whether the feet go where they are sent (before a fall): each step read a few frames after
/// the planned support foot changed, the commanded step (new sole minus old) against the true
/// one, and the load on the swing sole in single support.
struct StepRealisation {
  static constexpr int kSettleFrames = 5;      ///< frames after the change of support
  static constexpr double kLoadedForce = 5.0;  ///< a swing sole above this is loaded [N]
  int steps = 0;                               ///< steps read
  double shortfall_mean = 0;                   ///< mean |commanded - true step| [m]
  double shortfall_max = 0;                    ///< [m]
  double commanded_max = 0;                    ///< the longest commanded step [m]
  double swing_load_mean = 0;                  ///< mean swing-sole force in single support [N]
  double swing_loaded_fraction = 0;            ///< share of those frames above kLoadedForce
};

struct MujocoWalkSummary {
  /// fell, fall_time, steps, modified_steps, errors, average speed: as on the LIPM plant;
  /// fall_reason "tilt" or "body_contact".
  WalkSummary walk;
  std::string fall_body;  ///< the body whose contact was the fall ("" for a tilt)
  double max_tilt = 0;    ///< before a fall [rad]
  Eigen::Vector3d applied_impulse_world = Eigen::Vector3d::Zero();  ///< the pushes' [N s]
  std::vector<std::string> pushes;  ///< mujoco::describe() of each push
  mujoco::PendulumReport pendulum;
  int video_frames = 0;
  StepRealisation step_realisation;
};

struct MujocoWalkResult {
  MujocoWalkOptions options;        ///< as run: delay_frames and noise filled in from the profile
  std::vector<WalkRow> rows;        ///< the engine's signals and the truth (x, y) per frame;
                                    ///< zmp_true: the contact CoP; zmp/capture_outside: 0
  std::vector<MujocoFrame> frames;  ///< parallel to rows
  std::vector<Footstep> footsteps;
  FootOutline foot;
  MujocoWalkSummary summary;
};

/// Called after every control period with the time [s] (progress; may be empty).
using MujocoProgress = std::function<void(double time)>;

/// Runs the walk; stops after_fall seconds after a fall. Errors: bad options, bad parameters,
/// the simulation's options (mujoco.*), the video (mujoco.video.*).
Expected<MujocoWalkResult> runMujocoWalk(const RobotDescription& description,
                                         const EngineParameters& parameters,
                                         const MujocoWalkOptions& options,
                                         const MujocoProgress& progress = {});

/// summary.json's text: the LIPM walk's keys ("plant": "mujoco") and fall_body, max_tilt,
/// applied_impulse, push_descriptions, pendulum (or null), beam (or null), profile,
/// sensor_delay_frames, noise, video_frames.
std::string mujocoWalkSummaryJson(const MujocoWalkResult& result);

/// log.csv's columns (see writeMujocoWalkOutputs).
std::vector<Column> mujocoWalkLogColumns(const MujocoWalkResult& result);

/// log.csv (the LIPM walk's columns, then com_true_z, com_vel_true_z, torso_tilt, cop_valid,
/// sole_force_l/_r, sole_true_l/r_x/y/pitch, impulse_x/y, q_true_<Joint> (the simulation's angles),
/// fell, q_<Joint> (the command)), summary.json and the plots top, x, y in `dir` (created).
Expected<WalkOutputs> writeMujocoWalkOutputs(const MujocoWalkResult& result,
                                             const std::filesystem::path& dir,
                                             const std::optional<std::filesystem::path>& gnuplot);

/// "FELL at 3.61 s (tilt)" or "no fall", for a terminal.
std::string describeFall(const WalkSummary& summary, const std::string& fall_body = "");

}  // namespace rstep::experiments
