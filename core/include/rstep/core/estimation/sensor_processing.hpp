// Sensors in, measured state out (paper Fig. 1 and section II-B; docs/sensors.md).
//
// Per frame, SensorProcessor::process takes the robot's SensorFrame and what the engine
// commanded (SensorContext: foot poses, which feet should carry weight, the target CoM and the
// expected ZMP of this frame) and returns the measured CoM and ZMP for the observer:
//
// - Measured ZMP: the centre of pressure of the FSRs, each FSR placed at its position in the
//   sole frame of the *commanded* foot pose (the authors' robot code), both feet weighted by
//   their forces (so double support and an early touchdown are handled by the same formula):
//       cop = sum_i F_i (f + Rz(yaw_f) r_i) / sum_i F_i
// - Measured CoM (paper Fig. 1): the target CoM rotated about a ground pivot by the IMU's body
//   angles, R(phi) = Ry(pitch) Rx(roll):  c_tilt = q + R(phi) (c_target - q). The pivot q is the
//   support foot's sole origin (the paper's Fig. 1; midpoint of the loaded feet in double
//   support) or the ground point under the target CoM (the authors' robot code: "under the
//   torso"), see ComPivot.
// - Or the CoM from the legs (com_source = kinematics, an rstep addition): the commanded position
//   of the loaded sole plus the CoM relative to it from the measured joint angles and the IMU
//   (LegMeasurement, computed by the engine).
// - Measured CoM velocity (an rstep addition, for engine.feedback = velocity): the rate of the
//   tilted CoM relative to the target, R(phi) (w x (c_target - q)) with the gyro's roll and pitch
//   rates w, added to this frame's target velocity (delayed like the CoM).
// - Delay: the sensors describe the robot d frames ago (d = delay_frames, about 3 on the Nao).
//   Both measurements are therefore compared with the targets of d frames earlier (a ring
//   buffer of past targets), and the difference is applied to this frame's target:
//       com = c_target[k] + (c_tilt(c_target[k-d]) - c_target[k-d])
//       zmp = p_expected[k] + (cop(feet[k-d]) - p_expected[k-d])
//   Until d frames exist, the oldest stored frame is used (flag kHistoryShort).
//
// Checks and fallbacks, per input (joint angles, body angles, gyroscope, accelerometer, each
// foot's FSRs, a loaded foot reading no load, the timestamp, the engine's own context): an
// invalid value is replaced by the last valid one, or its channel is dropped for the frame;
// docs/sensors.md has the table, MeasuredState::flags says what happened. A missing channel
// means the observer runs open loop on it (axisMeasurement() substitutes the observer's own
// estimate, so that channel's innovation is 0). Nothing non-finite ever leaves process();
// process() is noexcept, allocation-free and O(delay + joints).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <numbers>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/foot_pose.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "rstep/core/control/axis_controller.hpp"
#include "rstep/core/robot/nao_kinematics.hpp"
#include "rstep/core/robot/robot_description.hpp"

namespace rstep {

/// One frame of the robot's sensors.
struct SensorFrame {
  JointAngles joint_angles{};                                         ///< by Joint [rad]
  Eigen::Vector2d body_angle = Eigen::Vector2d::Zero();               ///< IMU (roll, pitch) [rad]
  Eigen::Vector3d gyro_torso = Eigen::Vector3d::Zero();               ///< angular velocity [rad/s]
  Eigen::Vector3d accelerometer_torso{0.0, 0.0, 9.80665};             ///< [m/s^2]
  std::array<std::array<double, kFsrCount>, kSideCount> fsr_force{};  ///< by Side, Fsr [N]
  double timestamp = 0;                                               ///< [s]
};

/// Which point the target CoM is rotated about to model the body tilt.
enum class ComPivot : std::uint8_t {
  kSupportFoot,  ///< the support foot's sole origin (paper Fig. 1); loaded feet's midpoint in DS
  kUnderCom,     ///< the ground point under the target CoM (the authors' robot code)
};

/// Which tilt the measured CoM (Fig. 1) and the orientation controller use.
enum class TiltSource : std::uint8_t {
  kTorso,  ///< the IMU's body angles as they are (the paper)
  /// The support sole's tilt: the IMU's body angles composed with the leg's forward kinematics
  /// of the measured joint angles (an rstep addition, docs/sensors.md). Compliant or lagging
  /// joints tilt the torso against the legs without the robot tipping; this tilt only shows
  /// the robot rotating about its foot, which is what Fig. 1 models.
  kSupportSole,
};

/// Where the measured CoM comes from.
enum class ComSource : std::uint8_t {
  kTilt,  ///< the target CoM rotated by the body tilt about a pivot (the paper's Fig. 1)
  /// The legs' kinematics (an rstep addition, docs/sensors.md): the whole-body CoM of the
  /// measured joint angles relative to the loaded sole, turned by the IMU's torso tilt, from
  /// the commanded position of that sole (LegMeasurement). It also sees the joints yielding
  /// under a push, which on compliant servos moves the CoM without tilting anything; its rate
  /// is the measured CoM velocity (instead of the gyro's).
  kKinematics,
};

/// docs/sensors.md has the table (name, unit, default, range).
struct SensorParameters {
  static constexpr int kMaxDelay = 32;  ///< capacity of the target history [frames]
  int delay_frames = 3;                 ///< sensor delay d, 0..kMaxDelay [frames]
  ComPivot pivot = ComPivot::kSupportFoot;
  TiltSource tilt_source = TiltSource::kTorso;
  ComSource com_source = ComSource::kTilt;
  /// First-order low-pass filters of the measurement residuals (measured - expected of frame
  /// k-d), time constants [s], >= 0; 0: off (the paper). An rstep addition (docs/sensors.md).
  double com_filter_time = 0.0;
  double zmp_filter_time = 0.0;
  /// The same for the measured CoM velocity's residual (the gyro's part), [s], >= 0; 0: off.
  double velocity_filter_time = 0.0;
  double control_period = 0.01;                    ///< [s], > 0 (timestamp fallback)
  double max_joint_angle = std::numbers::pi;       ///< [rad], > 0
  double max_body_angle = 0.5 * std::numbers::pi;  ///< [rad], in (0, pi]; beyond: lying down
  int max_hold_frames = 10;                        ///< body angles held at most [frames], >= 0
  double max_angular_velocity = 500.0 * std::numbers::pi / 180.0;  ///< gyro range [rad/s], > 0
  double max_acceleration = 2.0 * 9.80665;  ///< accelerometer range [m/s^2], > 0
  double max_fsr_force = 50.0;              ///< one FSR [N], > 0
  double min_foot_load = 1.0;  ///< a foot below this total [N] reads as "all zero", >= 0
};

inline constexpr std::array<std::string_view, 2> kComPivotNames{"support_foot", "under_com"};
inline constexpr std::array<std::string_view, 2> kTiltSourceNames{"torso", "support_sole"};
inline constexpr std::array<std::string_view, 2> kComSourceNames{"tilt", "kinematics"};

/// The declaration of every field (parameter_declaration.hpp).
template <class V>
void visit(SensorParameters& p, V& v) {
  v.integer({"delay_frames", "frames", Range::closed(0, SensorParameters::kMaxDelay),
             "sensor delay d: the measurements describe frame k-d"},
            p.delay_frames);
  v.choice("pivot", "the point the target CoM is rotated about by the body angles (Fig. 1)",
           p.pivot, kComPivotNames);
  v.choice("tilt_source",
           "the tilt of the measured CoM: the IMU's (the paper) or the support sole's (rstep)",
           p.tilt_source, kTiltSourceNames);
  v.choice(
      "com_source",
      "the measured CoM: the target tilted by the body angles (Fig. 1) or the legs' kinematics "
      "(rstep)",
      p.com_source, kComSourceNames);
  v.number({"com_filter_time", "s", Range::closed(0, 10),
            "low-pass time constant of the CoM residual; 0: off (rstep)"},
           p.com_filter_time);
  v.number({"zmp_filter_time", "s", Range::closed(0, 10),
            "low-pass time constant of the ZMP residual; 0: off (rstep)"},
           p.zmp_filter_time);
  v.number({"velocity_filter_time", "s", Range::closed(0, 10),
            "low-pass time constant of the measured CoM velocity residual; 0: off (rstep)"},
           p.velocity_filter_time);
  v.number({"control_period", "s", Range::positive(), "timestamp fallback step; equals preview.dt"},
           p.control_period);
  v.number({"max_joint_angle", "rad", Range::positive(),
            "a joint angle beyond this is invalid (its last value is used)"},
           p.max_joint_angle);
  v.number({"max_body_angle", "rad", Range::leftOpen(0, 3.141592653589793, "upper bound pi"),
            "a body angle beyond this is invalid (lying down)"},
           p.max_body_angle);
  v.integer({"max_hold_frames", "frames", Range::nonNegative(),
             "invalid body angles are held this long, then no CoM is measured"},
            p.max_hold_frames);
  v.number({"max_angular_velocity", "rad/s", Range::positive(), "gyroscope range"},
           p.max_angular_velocity);
  v.number({"max_acceleration", "m/s^2", Range::positive(), "accelerometer range"},
           p.max_acceleration);
  v.number({"max_fsr_force", "N", Range::positive(), "range of one FSR"}, p.max_fsr_force);
  v.number({"min_foot_load", "N", Range::nonNegative(),
            "a loaded foot reading less than this in all is left out of the ZMP"},
           p.min_foot_load);
}

/// Names the parameter ("sensors.delay_frames", ...) and its range.
std::optional<Error> validate(const SensorParameters& parameters);

/// What the engine commanded this frame (its own values; world frame).
struct SensorContext {
  std::array<FootPose, kSideCount> foot_world{};                 ///< commanded sole poses, by Side
  std::array<bool, kSideCount> loaded{true, true};               ///< should carry weight, by Side
  Eigen::Vector3d target_com_world{0.0, 0.0, 0.26};              ///< this frame's target CoM [m]
  Eigen::Vector2d expected_zmp_world = Eigen::Vector2d::Zero();  ///< this frame's ZMP [m]
  /// This frame's target CoM velocity [m/s] (for the measured CoM velocity).
  Eigen::Vector2d target_com_velocity_world = Eigen::Vector2d::Zero();
};

/// The CoM measured by the legs (ComSource::kKinematics), computed by the caller from this
/// frame's sensors: the whole-body CoM of the measured joint angles relative to the origin of
/// the sole that carries the weight, in world-aligned axes (the IMU's tilt and the torso's
/// heading applied). The processor adds the commanded position of that sole of frame k-d.
struct LegMeasurement {
  Side sole = Side::kLeft;
  Eigen::Vector3d com_from_sole_world = Eigen::Vector3d::Zero();  ///< [m]
  bool valid = false;  ///< false (e.g. a joint angle not finite): the tilt model is used
};

/// Flags of one frame (bit set = it happened).
enum SensorFlag : std::uint32_t {
  kSensorsOk = 0,
  kJointAngleInvalid = 1u << 0,     ///< at least one joint angle replaced by its last value
  kBodyAngleInvalid = 1u << 1,      ///< body angles replaced by the last valid ones
  kBodyAngleStale = 1u << 2,        ///< held longer than max_hold_frames: no CoM
  kGyroInvalid = 1u << 3,           ///< gyroscope replaced by its last value
  kAccelerometerInvalid = 1u << 4,  ///< accelerometer replaced by its last value
  kFsrInvalidLeft = 1u << 5,        ///< left FSRs out of range or not finite: foot left out
  kFsrInvalidRight = 1u << 6,
  kFootUnloadedLeft = 1u << 7,  ///< the left foot should carry weight but reads < min_foot_load
  kFootUnloadedRight = 1u << 8,
  kZmpPartial = 1u << 9,     ///< a foot that should carry weight was left out of the CoP
  kNoZmp = 1u << 10,         ///< no usable FSRs: no ZMP (observer open loop on that channel)
  kNoCom = 1u << 11,         ///< no CoM (stale body angles or bad context)
  kBadTimestamp = 1u << 12,  ///< timestamp replaced by previous + control_period
  kBadContext = 1u << 13,    ///< the engine's own values were not finite
  kHistoryShort = 1u << 14,  ///< fewer than d past frames: the oldest one was used
};

constexpr SensorFlag fsrInvalidFlag(Side side) {
  return side == Side::kLeft ? kFsrInvalidLeft : kFsrInvalidRight;
}
constexpr SensorFlag footUnloadedFlag(Side side) {
  return side == Side::kLeft ? kFootUnloadedLeft : kFootUnloadedRight;
}

/// The measured state of one frame. Every number is finite.
struct MeasuredState {
  Eigen::Vector2d com_world = Eigen::Vector2d::Zero();  ///< delay-compensated CoM [m]
  Eigen::Vector2d zmp_world = Eigen::Vector2d::Zero();  ///< delay-compensated ZMP [m]
  bool com_valid = false;
  bool zmp_valid = false;
  /// Delay-compensated CoM velocity [m/s] (an rstep addition): this frame's target velocity
  /// plus the rate at which the body tilt of frame k-d moves the tilted CoM, from the gyro:
  /// R(phi) (w x (c_target - q)), w = (w_roll, w_pitch, 0) (the yaw rate is the plan's);
  /// with com_source = kinematics the rate of the legs' CoM residual instead. Valid when the
  /// gyro (the legs), the body angles and the context are.
  Eigen::Vector2d com_velocity_world = Eigen::Vector2d::Zero();
  bool com_velocity_valid = false;
  /// The measured CoM of frame k-d, before the delay compensation and the filter: c_tilt, or
  /// the legs' CoM with com_source = kinematics [m].
  Eigen::Vector3d com_tilted_world = Eigen::Vector3d::Zero();
  Eigen::Vector2d cop_world = Eigen::Vector2d::Zero();   ///< raw CoP (of frame k-d) [m]
  std::array<double, kSideCount> foot_load{};            ///< sum of valid FSRs [N] (0 if invalid)
  Eigen::Vector2d body_angle = Eigen::Vector2d::Zero();  ///< used (roll, pitch) [rad]
  JointAngles joint_angles{};                            ///< checked [rad]
  Eigen::Vector3d gyro_torso = Eigen::Vector3d::Zero();  ///< checked [rad/s]
  Eigen::Vector3d accelerometer_torso = Eigen::Vector3d::Zero();  ///< checked [m/s^2]
  double timestamp = 0;                                           ///< checked [s]
  std::uint32_t flags = kSensorsOk;                               ///< SensorFlag bits

  [[nodiscard]] bool has(SensorFlag flag) const noexcept { return (flags & flag) != 0; }
  /// The observer's measurement of one axis (0 = x, 1 = y). A missing channel is replaced by
  /// the observer's own estimate (`observed_com`, `observed_zmp`): zero innovation on it.
  [[nodiscard]] AxisMeasurement axisMeasurement(int axis, double observed_com,
                                                double observed_zmp) const noexcept;
};

class SensorProcessor {
 public:
  /// Checks the parameters and the FSR positions (finite) of the left foot (the right foot's are
  /// mirrored).
  [[nodiscard]] static Expected<SensorProcessor> create(const SensorParameters& parameters,
                                                        const FootDescription& feet);

  /// One frame; `out` is fully overwritten. `legs` is read with com_source = kinematics (and
  /// may be null otherwise, or when the legs measured nothing: then the tilt model is used).
  void process(const SensorFrame& frame, const SensorContext& context, MeasuredState& out,
               const LegMeasurement* legs = nullptr) noexcept;
  /// Forgets the history and every last valid value.
  void reset() noexcept;

  [[nodiscard]] const SensorParameters& parameters() const noexcept { return parameters_; }
  /// The FSR position (x, y) of one foot in its sole frame [m] (right: mirrored).
  [[nodiscard]] const Eigen::Vector2d& fsrPosition(Side side, Fsr fsr) const noexcept {
    return fsr_[index(side)][index(fsr)];
  }

 private:
  SensorProcessor(const SensorParameters& parameters, const FootDescription& feet) noexcept;

  struct Past {
    std::array<FootPose, kSideCount> foot_world{};
    std::array<bool, kSideCount> loaded{true, true};
    Eigen::Vector3d target_com_world = Eigen::Vector3d::Zero();
    Eigen::Vector2d expected_zmp_world = Eigen::Vector2d::Zero();
  };

  Eigen::Vector2d filtered(const Eigen::Vector2d& residual, double time_constant,
                           Eigen::Vector2d& state, bool& have) const noexcept;
  // The stages of process(): inputs checked (returns whether the body angles are usable), the
  // history, the ZMP, the CoM and its velocity.
  bool checkInputs(const SensorFrame& frame, MeasuredState& out, std::uint32_t& flags) noexcept;
  const Past& pushHistory(const SensorContext& context, std::uint32_t& flags) noexcept;
  void measureZmp(const SensorFrame& frame, const SensorContext& context, const Past& past,
                  MeasuredState& out, std::uint32_t& flags) noexcept;
  [[nodiscard]] Eigen::Vector3d pivotOf(const Past& past) const noexcept;
  void measureCom(const SensorContext& context, const Past& past, const LegMeasurement* legs,
                  bool body_angle_usable, MeasuredState& out, std::uint32_t& flags) noexcept;

  SensorParameters parameters_;
  std::array<std::array<Eigen::Vector2d, kFsrCount>, kSideCount> fsr_{};
  std::array<Past, SensorParameters::kMaxDelay + 1> history_{};
  int history_next_ = 0;   // slot of the next push
  int history_count_ = 0;  // stored frames, <= kMaxDelay + 1

  JointAngles last_joints_{};
  Eigen::Vector2d last_body_angle_ = Eigen::Vector2d::Zero();
  int body_angle_held_ = 0;
  Eigen::Vector3d last_gyro_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_accelerometer_{0.0, 0.0, 9.80665};
  double last_timestamp_ = 0;
  bool have_timestamp_ = false;
  Eigen::Vector2d last_com_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d last_zmp_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_residual_ = Eigen::Vector2d::Zero();  ///< filtered [m]
  Eigen::Vector2d zmp_residual_ = Eigen::Vector2d::Zero();  ///< filtered [m]
  bool have_com_residual_ = false;
  bool have_zmp_residual_ = false;
  Eigen::Vector2d velocity_residual_ = Eigen::Vector2d::Zero();  ///< filtered [m/s]
  bool have_velocity_residual_ = false;
  // The legs' CoM residual of the last frame (unfiltered) and its sole, for its rate.
  Eigen::Vector2d last_leg_residual_ = Eigen::Vector2d::Zero();
  Side last_leg_sole_ = Side::kLeft;
  bool have_leg_residual_ = false;
};

}  // namespace rstep
