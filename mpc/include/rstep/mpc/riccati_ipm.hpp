// A structure-exploiting solver for the Herdt et al. (2010) MPC QP (docs/mpc.md, "The structured
// solver"): a primal-dual interior-point method (Mehrotra predictor-corrector) whose Newton step
// is an unconstrained linear-quadratic problem over the stages, solved by a Riccati recursion.
//
// Stage-wise form of the same QP that HerdtMpc builds densely (same cost, same constraints, so
// the same optimum). Stage k = 0..N-1 takes the state x_k to x_{k+1} = sample k:
//
//     x = (cx, cx', cx'', cy, cy', cy'', Fx, Fy, Px, Py)      (kNx = 10)
//
// with F the ankle of the current support foot and P the one before it (for the double
// support). Inputs: the jerks (ux, uy) at every stage, and at a stage where a new step with an
// unknown foot starts (kVariableFoot) also that foot (Nx, Ny):
//
//     c-blocks: (c, c', c'')+ = Ad (c, c', c'') + bd u               (M1, per axis)
//     feet:     kNone: F+ = F, P+ = P;  kVariableFoot: F+ = N, P+ = F;  kKnownFoot: F+ = known, P+
//     = F
//
// Per sample i (state x_{i+1}), per axis, with the centre m = l F + (1 - l) P (l = lambda_i,
// the double support's weight of the new foot) and the ZMP z = c - (h/g) c'' (M2):
//
//     cost   alpha/2 (c' - vref_i)^2 + beta/2 (z - m)^2   (+ gamma/2 u^2 per stage)    (M4)
//     rows   lo_i <= R_i' (z - m) <= hi_i                                             (M5)
//
// with R_i the known rotation of the support foot's frame (M7; the identity when walking
// straight, then each row has one axis), and at a kVariableFoot stage the reachability rows
// n_e . (N - F) <= r_e (the polygon mirrored in y for a right foot, moved outward by the
// stage's shift and rotated by the yaw of the foot before, M6). The x and y axes are coupled
// only by the rows.
//
// Each IPM iteration factorises the stage Hessians (cost + barrier) once by the backward
// Riccati recursion (P_k = Qbar - Sbar' Rbar^-1 Sbar) and solves twice (predictor, corrector):
// O(N) work with 10 x 10 matrices, exploiting the block structure of the dynamics. The iterates
// satisfy the dynamics exactly (a rollout, updated by steps that satisfy them); slacks carry the
// inequalities (infeasible start). Stops when the mean complementarity, the primal residual of
// the inequalities and the dual residual (with the costates of the dynamics) are all below the
// tolerances.
//
// Real time: reserve() sizes everything; solve() allocates nothing, throws nothing and stops
// after max_iterations.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "rstep/mpc/qp_solver.hpp"

namespace rstep::mpc {

struct RiccatiIpmSettings {
  int max_iterations = 60;  ///< IPM iterations per solve, >= 1
  /// Mean s'lambda at the solution, > 0 (the duality gap is this times the rows, ~650 at 100 Hz).
  double complementarity = 1e-12;
  double primal = 1e-10;  ///< max inequality residual [m], > 0
  /// Max stationarity residual (jerk and foot inputs), relative to max(1, largest multiplier),
  /// > 0. Not tighter: the residual of the Newton steps grows as the barrier Hessian's condition
  /// (1 / complementarity) at the last iterations.
  double dual = 1e-8;
};

enum class StageStep : std::uint8_t { kNone, kVariableFoot, kKnownFoot };

/// The problem, filled by HerdtMpc (see the file comment); reserve() before filling.
struct StageProblem {
  static constexpr int kNx = 10;
  static constexpr int kMaxEdges = 8;
  using State = Eigen::Matrix<double, kNx, 1>;

  int horizon = 0;  ///< N
  double sampling_period = 0.1;
  double h_over_g = 0.0;
  double alpha = 1.0, beta = 1e-6, gamma = 1e-5;
  State x0 = State::Zero();
  std::vector<StageStep> step;  ///< per stage k = 0..N-1
  /// kKnownFoot: the ankle; kVariableFoot: the initial guess of the new foot.
  std::vector<Eigen::Vector2d> foot;
  std::vector<double> mirror;  ///< kVariableFoot: +1 for a left foot, -1 for a right one
  /// kVariableFoot: (cos, sin) of the yaw of the foot before, and the polygon's outward shift [m].
  std::vector<Eigen::Vector2d> reach_rotation;
  std::vector<double> reach_shift;
  std::vector<double> lambda;                 ///< per sample i = 0..N-1: weight of F in the centre
  std::vector<Eigen::Vector2d> velocity_ref;  ///< per sample: reference c' [m/s, world]
  std::vector<Eigen::Vector2d> rotation;      ///< per sample: (cos, sin) of the rows' frame
  std::vector<Eigen::Vector2d> lo, hi;        ///< per sample: bounds of R' (z - m) (x, y) [m]
  int edges = 0;
  std::array<Eigen::Vector3d, kMaxEdges> reach{};  ///< (nx, ny, r) of the left foot's polygon

  void reserve(int horizon);
};

struct RiccatiIpmInfo {
  QpStatus status = QpStatus::kOptimal;  ///< kOptimal, kIterationLimit, kNotConvex, kTooLarge
  int iterations = 0;
  double cost = 0;  ///< the stage-wise cost at the solution (with its constant terms)
  double complementarity = 0, primal_residual = 0, dual_residual = 0;
  int active = 0;  ///< rows whose slack is below their multiplier (a measure, not a set)
};

class RiccatiIpm {
 public:
  static constexpr int kNx = StageProblem::kNx;
  using State = StageProblem::State;
  using Input = Eigen::Vector4d;  ///< (ux, uy, Nx, Ny); the feet only at kVariableFoot stages

  explicit RiccatiIpm(RiccatiIpmSettings settings = {}) : settings_(settings) {}

  /// Workspace for horizons up to `horizon`; allocates.
  void reserve(int horizon);
  /// Solves `problem` from a cold start. Allocation-free when it fits reserve().
  RiccatiIpmInfo solve(const StageProblem& problem) noexcept;

  /// The last solve's trajectory: x_k (k = 0..N) and u_k (k = 0..N-1).
  [[nodiscard]] const State& state(int k) const noexcept { return x_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const Input& input(int k) const noexcept { return u_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const RiccatiIpmSettings& settings() const noexcept { return settings_; }

 private:
  using Mat10 = Eigen::Matrix<double, kNx, kNx>;
  using Mat4x10 = Eigen::Matrix<double, 4, kNx>;
  struct Rows {  // one group of inequality rows: slacks, multipliers, residuals, steps
    using Vector = Eigen::Matrix<double, StageProblem::kMaxEdges, 1>;
    Vector s, l, rp, rc, ds, dl, ds_aff, dl_aff;
  };

  void rollout(const StageProblem& p) noexcept;
  [[nodiscard]] double zmpValue(const StageProblem& p, int i, int axis,
                                const State& x) const noexcept;  // d_a . x
  void residuals(const StageProblem& p) noexcept;                // rp of every row
  [[nodiscard]] double dualResidual(const StageProblem& p) noexcept;
  [[nodiscard]] double cost(const StageProblem& p) const noexcept;
  bool factor(const StageProblem& p) noexcept;
  template <int NU>
  bool factorStage(const StageProblem& p, int k, const Mat10& next, Mat10* out) noexcept;
  void stageGradient(const StageProblem& p, int k, bool eta, State& q, Input& r) const noexcept;
  void solveNewton(const StageProblem& p) noexcept;  // dx_, du_, then ds, dl of every row
  void complementarityTarget(const StageProblem& p, bool corrector, double sigma_mu) noexcept;
  [[nodiscard]] double maxStep(const StageProblem& p) const noexcept;
  template <class F>
  void forEachRows(const StageProblem& p, F&& f) noexcept;  // f(Rows&, rows in it)
  template <class F>
  void forEachRows(const StageProblem& p, F&& f) const noexcept;

  RiccatiIpmSettings settings_;
  Eigen::Matrix3d ad_ = Eigen::Matrix3d::Identity();  // M1 over one sampling period
  Eigen::Vector3d bd_ = Eigen::Vector3d::Zero();
  int cap_ = 0;
  int n_ = 0;
  int rows_ = 0;  // inequality rows of the current problem
  std::vector<State> x_, dx_;
  std::vector<Input> u_, du_;
  std::vector<Rows> zmp_;           // per sample: rows (x up, x down, y up, y down) in 0..3
  std::vector<Rows> reach_;         // per stage (used at kVariableFoot stages)
  std::vector<Mat4x10> k_;          // feedback K_k (top NU rows)
  std::vector<Eigen::Matrix4d> l_;  // Cholesky factor of Rbar_k (top-left NU x NU)
  std::vector<Input> kff_;
};

}  // namespace rstep::mpc
