// `rstep walk --plant lipm`: the walking engine in closed loop with the 3D-LIPM robot
// (sim::LipmRobot), a per-frame log of every internal signal, a summary and plots.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/core/robot/robot_description.hpp"
#include "rstep/experiments/configuration.hpp"
#include "rstep/experiments/report.hpp"
#include "rstep/sim/lipm_plant.hpp"

namespace rstep::experiments {

/// One closed-loop walk. Defaults: walking forward at 0.1 m/s for 10 s.
struct WalkOptions {
  Eigen::Vector3d speed{0.1, 0.0, 0.0};  ///< request (vx [m/s], vy [m/s], vtheta [rad/s])
  double duration = 10.0;                ///< [s], (0, 3600]
  double start_time = 0.5;               ///< the walk request starts here [s]; standing before
  /// When the request switches to stop (the robot stops and stands); < 0: never.
  double stop_time = -1.0;
  std::vector<sim::Push> pushes;  ///< world frame
  bool reactive = true;           ///< false switches Algorithm 1 off (whatever the parameters say)
  bool observer = true;    ///< false runs the observer open loop (whatever the parameters say)
  std::uint64_t seed = 1;  ///< plant noise
  Eigen::Vector2d com_noise_std = Eigen::Vector2d::Zero();   ///< [m]
  Eigen::Vector2d zmp_noise_std = Eigen::Vector2d::Zero();   ///< [m]
  Eigen::Vector2d gyro_noise_std = Eigen::Vector2d::Zero();  ///< roll, pitch rates [rad/s]
  int delay_frames = 0;  ///< plant sensor delay, compensated by the engine (sensors.delay_frames)
  double after_fall = 1.0;  ///< the run goes on this long after a fall [s], [0, 60]
  bool log = true;          ///< keep the per-frame rows (false: the summary and footsteps only)
  BalanceFactory balance;   ///< the engine's external balance controller; empty: none
};

/// Refuses options outside their ranges (names "--duration", "--push[i]", ...).
std::optional<Error> validate(const WalkOptions& options);

/// One row of the log: the frame's signals and the plant's true state.
struct WalkRow {
  EngineSignals signals;
  Eigen::Vector2d com_true = Eigen::Vector2d::Zero();  ///< plant CoM [m]
  Eigen::Vector2d com_velocity_true = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_true = Eigen::Vector2d::Zero();  ///< plant ZMP [m]
  double zmp_outside = 0;  ///< distance of the ZMP outside the support polygon [m]
  double capture_outside = 0;
  bool fell = false;
  JointAngles joints{};
};

struct WalkSummary {
  bool fell = false;
  double fall_time = -1;    ///< [s], < 0: no fall
  std::string fall_reason;  ///< "", "zmp_outside", "capture_point_outside"
  double duration = 0;      ///< simulated [s]
  int steps = 0;            ///< touchdowns
  std::int64_t modified_steps = 0;
  double max_zmp_error = 0;  ///< max |p of xh[k+1] - p_ref[k+1]| before a fall [m]
  double max_com_error = 0;  ///< max |observed CoM - true CoM| [m]
  Eigen::Vector3d average_speed = Eigen::Vector3d::Zero();  ///< over the walking part, world
  int ik_clamped_frames = 0;
  int nonfinite_frames = 0;
};

struct WalkResult {
  WalkOptions options;
  std::vector<WalkRow> rows;
  std::vector<Footstep> footsteps;  ///< every landing of the run (final positions), in order
  FootOutline foot;                 ///< the robot's sole outline (for the plots)
  WalkSummary summary;
};

/// Runs the walk; stops after_fall seconds after a fall. Errors: bad options, parameters.
Expected<WalkResult> runLipmWalk(const RobotDescription& description,
                                 const EngineParameters& parameters, const WalkOptions& options);

/// log.csv, summary.json, top.png (feet, ZMP, CoM from above), x.png and y.png (over time) in
/// `dir` (created). Plots are skipped (script and data kept) without gnuplot.
struct WalkOutputs {
  std::vector<std::filesystem::path> files;
  bool plots_rendered = false;
};
Expected<WalkOutputs> writeWalkOutputs(const WalkResult& result, const std::filesystem::path& dir,
                                       const std::optional<std::filesystem::path>& gnuplot);

/// summary.json's text.
std::string walkSummaryJson(const WalkResult& result);
/// log.csv's columns (walkLogColumns below with the LIPM's zmp_outside and capture_outside).
std::vector<Column> walkLogColumns(const WalkResult& result);

// ---------------------------------------------------------------------------------------------
// Shared by the walks on every plant (the LIPM robot here, the MuJoCo Nao in mujoco_walk.hpp).

/// The request of time t: walk at `speed` over [start_time, stop_time) (stop_time < 0: never),
/// stand otherwise.
WalkRequest walkRequestAt(const Eigen::Vector3d& speed, double start_time, double stop_time,
                          double t);

/// Accumulates a WalkSummary frame by frame (touchdowns, average speed over the walking part,
/// the largest errors before a fall, flagged frames). The fall itself is the plant's to set.
class WalkSummaryTracker {
 public:
  /// After engine.step() of the frame at time t (dt the control period), with its row (the
  /// plant's true state of that frame; row.fell: the plant has fallen by the end of it).
  void observe(const WalkingEngine& engine, const WalkRow& row, double t, double dt, bool walking);
  /// At the end of the run.
  void finish(const WalkingEngine& engine);

  WalkSummary summary;
  std::vector<Footstep> footsteps;  ///< every landing, in order

 private:
  std::int64_t last_landing_id_ = -1;
  Eigen::Vector2d walk_start_com_ = Eigen::Vector2d::Zero();
  double walk_start_yaw_ = 0;
  double walk_start_ = -1;
};

/// A plant's own log.csv column: name and the value of row i.
struct RowColumn {
  std::string name;
  std::function<double(std::size_t)> value;
};

/// log.csv's columns: the engine's signals and the true state of every row, then `plant`'s
/// columns, then fell and the 26 commanded joint angles q_<Joint>.
std::vector<Column> walkLogColumns(std::span<const WalkRow> rows, std::span<const RowColumn> plant);

/// The top view (feet, reference and true ZMP, CoM) and the x and y plots over time, with
/// `markers` (pushes, fall) on the latter.
std::vector<LinePlot> walkPlots(std::span<const WalkRow> rows, std::span<const Footstep> footsteps,
                                const FootOutline& foot, const std::vector<Marker>& markers);

/// Writes log.csv, summary.json and the plots (top, x, y) in `dir` (created).
Expected<WalkOutputs> writeWalkFiles(const std::filesystem::path& dir, std::span<const Column> log,
                                     const std::string& summary_json,
                                     const std::vector<LinePlot>& plots,
                                     const std::optional<std::filesystem::path>& gnuplot);

/// summary.json's members common to every plant, in order (the plant adds its own after).
JsonObject walkSummaryObject(const WalkSummary& summary, std::string_view plant,
                             const Eigen::Vector3d& requested_speed, bool reactive, bool observer,
                             std::uint64_t seed, std::size_t pushes);

}  // namespace rstep::experiments
