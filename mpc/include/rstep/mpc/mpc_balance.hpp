// The MPC (HerdtMpc) as the walking engine's external balance controller
// (rstep::BalanceController): the engine's estimate of the CoM state in, the CoM of the next
// frame and the landings of the next steps out. The engine's pattern generator keeps the gait
// timing; the MPC is given the same timing (step period, double support, first support foot)
// and its time origin is placed so that its steps land at the plan's landings:
//
//   MPC phase 0 (both feet)  = the frames before the plan's first single support minus its
//                              double support, phase 1 = the first support foot's step,
//   MPC phase p >= 2         = the plan's landing at L1 + (p - 2) step frames (L1: first landing).
//
// Before phase 0 and once the plan stands again after walking the controller is not active (the
// preview controller stands the robot). Each frame the plan's landed foot is handed to the MPC
// where it really is (the plan clamps moves to its kinematic limits), the MPC solves from the
// estimate, its first jerk is integrated over one frame and its next feet become the plan's
// landings. docs/mpc.md, "On the MuJoCo Nao".
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "rstep/core/engine/walking_engine.hpp"
#include "rstep/mpc/herdt_mpc.hpp"

namespace rstep::mpc {

/// The MPC's defaults on the engine: the structured solver on a 1 s horizon sampled at the
/// engine's 10 ms (100 samples), re-solved every frame, the ZMP centring weight beta = 1.
MpcParameters defaultMpcBalanceParameters();

/// The wall time of the solves of a walk (steady clock), by a fixed histogram (no allocation
/// per solve): 10 us bins up to 50 ms, longer ones in the last bin.
struct MpcSolveStatistics {
  static constexpr int kBins = 5000;
  static constexpr double kBin = 1e-5;  ///< [s]
  std::int64_t solves = 0;
  std::int64_t failed = 0;  ///< status other than optimal (the last plan was kept)
  double total_s = 0;
  double max_s = 0;
  std::array<std::int32_t, kBins> histogram{};
  void add(double seconds, bool ok) noexcept;
  /// The q-quantile (nearest rank, the bin's upper edge) [s]; 0 without solves.
  [[nodiscard]] double quantile(double q) const noexcept;
  [[nodiscard]] double mean() const noexcept {
    return solves > 0 ? total_s / static_cast<double>(solves) : 0.0;
  }
};

/// What the engine's own parameters do not fix.
struct MpcBalanceOptions {
  /// Solver, weights, margins, horizon and sampling; g, com_height, step_period,
  /// double_support, foot, lateral_distance, reachable and max_step_yaw are taken from the
  /// engine's parameters, previewed_steps raised to what the horizon needs.
  MpcParameters mpc = defaultMpcBalanceParameters();
  /// Where to count the solves' times (shared with the caller, who reads it after the walk);
  /// null: not timed.
  std::shared_ptr<MpcSolveStatistics> statistics;
};

class MpcBalance final : public BalanceController {
 public:
  explicit MpcBalance(MpcBalanceOptions options = {});
  std::optional<Error> initialize(const EngineParameters& parameters) override;
  void reset() noexcept override;
  void step(const BalanceInput& input, BalanceOutput& output) noexcept override;

  /// The MPC (after initialize()).
  [[nodiscard]] const HerdtMpc* mpc() const noexcept { return mpc_ ? &*mpc_ : nullptr; }
  /// The last solve (zero before any).
  [[nodiscard]] const MpcSolveInfo& lastSolve() const noexcept { return info_; }
  /// The parameters the MPC runs with (after initialize()).
  [[nodiscard]] const MpcParameters& parameters() const noexcept { return parameters_; }

 private:
  MpcBalanceOptions options_;
  MpcParameters parameters_;
  std::optional<HerdtMpc> mpc_;
  double dt_ = 0.01;
  int step_frames_ = 0;
  int double_support_frames_ = 0;
  double h_over_g_ = 0;
  // The walk in progress: the MPC's time origin and frame.
  bool started_ = false;
  std::int64_t first_landing_ = 0;                    // L1
  std::int64_t origin_ = 0;                           // frame of MPC time 0
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();  // MPC frame origin [m, world]
  double yaw_ = 0;                                    // MPC frame heading [rad, world]
  MpcSolveInfo info_;
};

/// A factory for the engine (experiments, the program); `statistics` as in MpcBalanceOptions.
std::unique_ptr<BalanceController> makeMpcBalance(
    MpcSolver solver, std::shared_ptr<MpcSolveStatistics> statistics = nullptr);

}  // namespace rstep::mpc
