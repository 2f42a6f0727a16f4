// The MPC baseline walking on the LIPM plant (sim::LipmPlant): a closed loop for `rstep walk
// --controller mpc` and for the timing experiment (docs/mpc.md, "Walking on the LIPM plant").
//
// Every plant period dt the loop
//   1. re-solves the MPC when a solve is due (every solve_period): the CoM state (c, c', c'')
//      per axis is taken from the plant (true position and velocity, c'' = g/h (c - z) with z
//      the ZMP commanded last, so that the ZMP stays continuous);
//   2. integrates the MPC's jerk plan over dt (M1) from that state and commands the
//      plant with the ZMP z = c - (h/g) c'' linear from the start to the end of the period;
//   3. gives the plant the support region of the MPC's step timeline for its fall test.
// A push changes the plant's state, the next solve sees it and moves the footsteps.
// The MPC's g and com_height are the plant's (g, zc): one model for both.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/mpc/herdt_mpc.hpp"
#include "rstep/sim/lipm_plant.hpp"

namespace rstep::mpc {

struct MpcWalkOptions {
  MpcParameters mpc{};
  sim::LipmPlantParameters plant{};  ///< dt = the loop period; seed overridden by `seed`
  double solve_period = 0.1;         ///< [s], a multiple of plant.dt, <= mpc.sampling_period
  bool warm_start = true;
  /// Requested CoM velocity (vx, vy) [m/s] in the heading frame (the world frame rotated by the
  /// integral of yaw_rate; the world frame when yaw_rate = 0), as `rstep walk --speed`.
  Eigen::Vector2d velocity{0.1, 0.0};
  double yaw_rate = 0;  ///< requested yaw rate [rad/s] (HerdtMpc::solve, M7)
  std::vector<sim::Push> pushes;
  std::uint64_t seed = 1;
  double duration = 8.0;  ///< [s], > 0
  /// > 0: a second MPC with the same parameters ("shadow") is solved every
  /// shadow_solve_period [s] (a multiple of plant.dt) on the same plant states and timed, its
  /// plan never applied. For timing the re-solve of a coarse problem at a higher rate, which
  /// cannot drive the plant itself (docs/mpc.md, "100 Hz").
  double shadow_solve_period = 0;
  /// Called after every solve with (time [s], solve number, duration [s]) if set; for
  /// progress output. Not called per plant frame.
  std::function<void(double, int, double)> on_progress;
};

/// Checks the options (and the MPC's and plant's parameters): the first refused one.
std::optional<Error> validate(const MpcWalkOptions& options);

/// One plant period.
struct MpcWalkFrame {
  double time = 0;                                               ///< [s] at the start of the period
  Eigen::Vector2d com_world = Eigen::Vector2d::Zero();           ///< [m]
  Eigen::Vector2d com_velocity_world = Eigen::Vector2d::Zero();  ///< [m/s]
  Eigen::Vector2d zmp_world = Eigen::Vector2d::Zero();           ///< commanded, period start [m]
  Eigen::Vector2d support_world = Eigen::Vector2d::Zero();       ///< support ankle [m]
  Eigen::Vector2d next_foot_world = Eigen::Vector2d::Zero();     ///< planned next landing [m]
  double support_yaw = 0;                                        ///< support foot [rad, world]
  double heading = 0;           ///< the MPC's reference heading at its last solve [rad, world]
  bool solved = false;          ///< the MPC was solved in this period
  double solve_time_s = 0;      ///< wall time of the solve (build + QP) [s]; 0 if not solved
  bool stance_changed = false;  ///< the first solve of a new step
  bool shadow_solved = false;   ///< the shadow MPC was solved in this period
  double shadow_solve_time_s = 0;
  bool shadow_stance_changed = false;
  QpStatus status = QpStatus::kOptimal;
  int iterations = 0;
  int variables = 0;
  int constraints = 0;
};

/// A landed footstep.
struct MpcFootstep {
  double time = 0;  ///< landing [s]
  int phase = 0;    ///< step index (odd: left foot)
  Eigen::Vector2d ankle_world = Eigen::Vector2d::Zero();
  double yaw = 0;  ///< [rad, world]
};

struct MpcWalkSummary {
  bool fell = false;
  double fall_time = -1;  ///< [s], < 0 if no fall
  int steps = 0;          ///< footsteps landed
  int solves = 0;
  int failed_solves = 0;  ///< not kOptimal (the previous plan was used)
  Eigen::Vector2d mean_velocity_world = Eigen::Vector2d::Zero();  ///< over the last 2 steps [m/s]
  double max_zmp_violation = 0;  ///< commanded ZMP outside the MPC's support region [m]
  double mean_solve_time_s = 0;
  double max_solve_time_s = 0;
};

struct MpcWalkResult {
  std::vector<MpcWalkFrame> frames;
  std::vector<MpcFootstep> footsteps;
  MpcWalkSummary summary;
};

/// Runs the closed loop for `duration` (or until the plant falls). Errors: invalid options.
Expected<MpcWalkResult> runMpcWalk(const MpcWalkOptions& options);

}  // namespace rstep::mpc
