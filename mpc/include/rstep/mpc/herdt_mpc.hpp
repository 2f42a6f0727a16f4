// Linear MPC with automatic footstep placement (Herdt, Perrin, Wieber et al., "Online walking
// motion generation with automatic foot step placement", Advanced Robotics 24, 2010), the
// baseline of the paper's timing comparison (section VI-B). docs/mpc.md states the formulation,
// every parameter and what is simplified; M1-M7 are its equation tags.
//
// Per horizontal axis, the CoM state xh = (c, c', c'') [m, m/s, m/s^2] is driven by the jerk u
// [m/s^3], held over each sampling period T (M1), the ZMP is z = c - (h/g) c''
// (M2). Over the horizon of N samples (M3; i = 1..N, j <= i):
//
//     C' = Pvs xh + Pvu U,   Pvs row i = (0, 1, iT),            Pvu[i,j] = (1 + 2(i-j)) T^2/2
//     Z  = Pzs xh + Pzu U,   Pzs row i = (1, iT, i^2T^2/2 - h/g),
//                            Pzu[i,j] = (1 + 3(i-j) + 3(i-j)^2) T^3/6 - T h/g
//
// Decision variables: v = (Ux (N), Fx (nf), Uy (N), Fy (nf)), the jerks and the ankle positions
// of the nf future support feet (world frame). Cost (M4, one term per axis):
//
//     alpha/2 |C' - C'ref|^2 + beta/2 |Z - Zc - S F|^2 + gamma/2 |U|^2
//
// with Zc the known support foot at each sample (0 where a future foot supports) and S the
// N x nf selection of the future foot supporting each sample. Constraints: the ZMP at each
// sample inside the support foot's rectangle minus a margin, in the foot's frame (4 rows per
// sample, M5), and each future foot inside the reachable polygon of the foot before it, in that
// foot's frame (one row per polygon edge, M6); the next foot is frozen (not optimised) once it
// lands within freeze_samples samples.
//
// Turning (M7, as Herdt et al.): the yaw of every future foot is decided before the QP, from the
// yaw rate request (the reference heading at its landing time, at most max_step_yaw from the
// foot before it), so the rotations of M5 and M6 are known numbers and the QP stays linear; the
// reference velocity is given in the heading frame and rotated by the reference heading at each
// sample. At yaw rate 0 every rotation is the identity and the problem is the straight one.
//
// Simplifications (docs/mpc.md): the feet's yaws are not optimised; the double support is a
// rectangle that
// slides from the previous foot to the new one (see double_support), the first step's is the
// bounding rectangle of both feet; the gait timing is fixed (step_period), as in Herdt et al.;
// a sample at a landing time belongs to the step that ends there.
//
// Size policies: kFixed keeps nf = previewed_steps variables and the same number of rows at
// every solve (a frozen foot becomes two equality rows, a foot the horizon does not reach is
// pulled to the middle of its reachable polygon, rows that do not apply are 0 <= 1), so the
// previous active set always maps onto the new problem; kVarying has exactly the feet the
// horizon reaches, so the size changes at stance changes and when a foot freezes, and (as the
// qpOASES hot start that the paper used) the warm start is dropped when it does.
//
// Solvers (MpcParameters::solver): kDense builds the condensed QP above and solves it with the
// dual active-set QpSolver; kRiccati builds the same problem stage by stage (riccati_ipm.hpp:
// the CoM state and the current and previous feet as the state, the jerks and the new feet as
// inputs) and solves it with the Riccati-recursion interior-point method RiccatiIpm. The
// optimum is the same (tests/mpc checks it); kRiccati always starts cold (`warm` is ignored)
// and costs O(N) per iteration instead of the dense O(n^3).
//
// Real time: create() sizes everything; solve() allocates nothing, throws nothing and does
// bounded work (QpSettings::max_iterations, RiccatiIpmSettings::max_iterations).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "rstep/core/common/expected.hpp"
#include "rstep/mpc/qp_solver.hpp"
#include "rstep/mpc/riccati_ipm.hpp"

namespace rstep::mpc {

enum class SizePolicy : std::uint8_t { kFixed, kVarying };

const char* toString(SizePolicy policy) noexcept;

/// Which solver HerdtMpc uses (see the file comment).
enum class MpcSolver : std::uint8_t { kDense, kRiccati };

const char* toString(MpcSolver solver) noexcept;

/// Sole rectangle around the ankle of the left foot [m]; the right foot is its mirror image.
struct FootRectangle {
  double front = 0.104;  ///< ankle to toe
  double back = 0.054;   ///< ankle to heel
  double inner = 0.044;  ///< ankle to the inner edge
  double outer = 0.044;  ///< ankle to the outer edge
};

/// Every parameter (docs/mpc.md has the table with units, defaults and ranges).
struct MpcParameters {
  static constexpr int kMaxPolygonVertices = 8;
  double g = 9.81;               ///< gravity [m/s^2], > 0
  double com_height = 0.26;      ///< h [m], > 0
  double sampling_period = 0.1;  ///< T [s], in [0.001, 1]
  int horizon = 16;              ///< N samples, in [1, 400]
  double step_period = 0.8;      ///< one step (landing to landing) [s], >= 2 T
  SizePolicy size_policy = SizePolicy::kFixed;
  /// kFixed: variable feet per problem; >= the most steps that start in the horizon,
  /// ceil(N T / step_period), and <= 8.
  int previewed_steps = 2;
  double alpha = 1.0;              ///< velocity tracking weight [1/(m/s)^2 units], >= 0
  double beta = 1e-6;              ///< ZMP centring weight, > 0 (makes the feet's Hessian definite)
  double gamma = 1e-5;             ///< jerk weight, > 0
  FootRectangle foot{};            ///< each > 0
  double zmp_margin = 0.01;        ///< [m], >= 0 and < half the foot's length and width
  double lateral_distance = 0.05;  ///< initial |y| of each ankle [m], > 0
  /// Reachable polygon of the landing ankle in the support ankle's frame, for a left foot
  /// landing beside the right one (x forward, y to the left, i.e. outward); mirrored for a
  /// right foot. Convex, counter-clockwise, 3..kMaxPolygonVertices vertices, non-empty.
  std::vector<Eigen::Vector2d> reachable{
      {-0.08, 0.09}, {0.13, 0.09}, {0.13, 0.16}, {0.06, 0.22}, {-0.08, 0.22}};
  /// Double support at the start of each step after the first [s], in [0, step_period / 2]:
  /// the ZMP region moves from the previous foot's rectangle to the new one's (its centre and
  /// edges interpolated linearly in time, a convex subset of the two feet's hull). With
  /// T = 0.1 s and 0.1 s it only acts between samples (the plant's fall test uses the hull).
  double double_support = 0.1;
  int freeze_samples = 2;  ///< freeze the next foot when it lands within this many samples
  /// Largest yaw of a foot relative to the foot before it [rad], in [0, 1.5] (M7).
  double max_step_yaw = 0.5;
  QpSettings qp{};
  MpcSolver solver = MpcSolver::kDense;
  RiccatiIpmSettings ipm{};  ///< kRiccati only
};

/// The first refused parameter as "mpc.<name> = <value>: <allowed>".
std::optional<Error> validate(const MpcParameters& parameters);

/// M3 for one axis (see the file comment).
struct PredictionMatrices {
  Eigen::MatrixXd pvs, pvu, pzs, pzu;
};
PredictionMatrices predictionMatrices(int horizon, double sampling_period, double height_over_g);

/// One axis's CoM state (c, c', c'') after `duration` [s] of constant jerk [m/s^3] (M1 with
/// T = duration).
Eigen::Vector3d integrateJerk(const Eigen::Vector3d& state, double jerk, double duration) noexcept;

/// A rectangle [m]: the bounds in the world frame rotated by `yaw` [rad] about `pivot` [m, world]
/// (a foot's sole: the pivot is its ankle).
struct Rectangle {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  double yaw = 0;
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();
  /// The corners in the world frame, counter-clockwise from (x_min, y_min).
  [[nodiscard]] std::array<Eigen::Vector2d, 4> corners() const noexcept;
};

/// Where the ZMP may be at a time: the support foot's rectangle, and during a double support
/// (the first double_support seconds of a step) also the previous support foot's: the region
/// is then the convex hull of the two.
struct SupportRegion {
  Rectangle current;
  Rectangle previous;  ///< = current outside a double support
  bool double_support = false;
};

/// What one solve() did.
struct MpcSolveInfo {
  /// kRiccati: status, iterations (IPM iterations), active (rows with slack < multiplier) and
  /// objective, the dense QP's objective 1/2 v'Hv + g'v at the solution (as for kDense).
  QpInfo qp;
  bool stance_changed = false;  ///< the first solve in a new step
  bool warm = false;            ///< a warm start was passed to the solver
  bool next_frozen = false;     ///< the next foot was not optimised
  int phase = 0;                ///< step index (0: the initial double support)
  int variables = 0;
  int equalities = 0;
  int inequalities = 0;
  int variable_feet = 0;  ///< future feet optimised (nf)
};

class HerdtMpc {
 public:
  [[nodiscard]] static Expected<HerdtMpc> create(const MpcParameters& parameters);

  /// Standing: feet at (0, +-lateral_distance) in the world, time 0, the initial double
  /// support, no warm start.
  void reset() noexcept { reset(true); }
  /// The same with the first support foot (phase 1) chosen: the left one or the right one (a
  /// walking engine whose first step is the left foot's).
  void reset(bool first_support_left) noexcept;
  /// Where the support foot of step `phase` (>= 1, not after the current step's next one)
  /// really stands [m, world] and its yaw [rad]: known from now on (not optimised). For a plant
  /// whose feet land within their own limits rather than exactly where the MPC planned them.
  void setLandedFoot(int phase, const Eigen::Vector2d& ankle, double yaw) noexcept;
  /// The yaw [rad, world] that the foot of a future step `phase` (> the current step, within
  /// the ring) will have, decided by the caller (a walking engine's own plan) instead of M7's
  /// rule; kept until that step is over.
  void setPlannedYaw(int phase, double yaw) noexcept;

  /// Solves the MPC at `time` [s since reset, non-decreasing] for the CoM states (x and y
  /// axes, world frame, each (c, c', c'')), the reference CoM velocity [m/s] in the heading
  /// frame (the world frame rotated by heading(); the world frame while no yaw rate was
  /// requested) and the yaw rate request [rad/s] (M7). `warm`: start from the previous active
  /// set (mapped onto this problem; ignored by kVarying when the size changed). On a status
  /// other than kOptimal the previous plan is kept.
  MpcSolveInfo solve(double time, const Eigen::Vector3d& state_x, const Eigen::Vector3d& state_y,
                     const Eigen::Vector2d& velocity_ref, bool warm, double yaw_rate = 0) noexcept;

  /// The jerk (x, y) [m/s^3] of the last good plan at `time` (held per sample; 0 past it).
  [[nodiscard]] Eigen::Vector2d jerkAt(double time) const noexcept;
  /// The support region at `time` (both feet's rectangle in step 0) [m, world].
  [[nodiscard]] SupportRegion supportAt(double time) const noexcept;
  /// The ankle that supports step `phase` (>= 1) if known or planned [m, world]; the
  /// initial stance's centre for phase 0.
  [[nodiscard]] Eigen::Vector2d plannedFoot(int phase) const noexcept;
  [[nodiscard]] int phaseAt(double time) const noexcept;
  /// The yaw of the foot of step `phase` [rad, world] (decided at the last solve if not landed).
  [[nodiscard]] double plannedYaw(int phase) const noexcept;
  /// The reference heading at the last solve [rad, world]: the integral of the yaw rate requests.
  [[nodiscard]] double heading() const noexcept { return heading_; }
  /// Ankle of the support foot of the current step [m, world].
  [[nodiscard]] Eigen::Vector2d supportFoot() const noexcept { return plannedFoot(phase_); }
  [[nodiscard]] const MpcParameters& parameters() const noexcept { return p_; }
  [[nodiscard]] const QpProblem& problem() const noexcept { return qp_; }
  [[nodiscard]] const QpSolver& solver() const noexcept { return solver_; }
  [[nodiscard]] const PredictionMatrices& prediction() const noexcept { return pm_; }
  /// kRiccati: the stage-wise problem of the last solve and its solver.
  [[nodiscard]] const StageProblem& stageProblem() const noexcept { return stage_; }
  [[nodiscard]] const RiccatiIpm& ipm() const noexcept { return ipm_; }

  /// The dense QP of the last solve's instance (built now if the solver is kRiccati), e.g. to
  /// check the structured solution against the dense solver. Allocation-free.
  const QpProblem& denseProblem() noexcept;
  /// The last good plan as the dense QP's variables (Ux, Fx, Uy, Fy) of the last instance.
  void planAsQpVariables(Eigen::VectorXd& v) const;

 private:
  static constexpr int kMaxFeet = 8;
  static constexpr int kMaxPhases = kMaxFeet + 2;
  explicit HerdtMpc(const MpcParameters& parameters);
  [[nodiscard]] bool isLeft(int phase) const noexcept { return (phase % 2 == 1) == first_left_; }
  [[nodiscard]] Rectangle footRectangle(int phase, const Eigen::Vector2d& ankle) const noexcept;
  [[nodiscard]] int variableOf(int phase) const noexcept;
  [[nodiscard]] Eigen::Vector2d reachCentre(int phase) const noexcept;
  [[nodiscard]] double reachShift(int phase) const noexcept;
  void planYaws(int first, double time) noexcept;  // M7, the feet from step `first` on
  void layout(double time) noexcept;               // the gait over the horizon, for both solvers
  void build(double time, const Eigen::Vector3d& sx, const Eigen::Vector3d& sy) noexcept;
  void buildStages(const Eigen::Vector3d& sx, const Eigen::Vector3d& sy) noexcept;
  void solveStages(double time, const Eigen::Vector3d& sx, const Eigen::Vector3d& sy,
                   MpcSolveInfo& info) noexcept;
  void mapWarmStart(double time) noexcept;

  MpcParameters p_;
  PredictionMatrices pm_;
  Eigen::MatrixXd quu_;  // alpha Pvu'Pvu + beta Pzu'Pzu + gamma I (constant)
  int edges_ = 0;
  Eigen::Matrix<double, Eigen::Dynamic, 3> reach_rows_;  // (nx, ny, rhs) of the left polygon
  Eigen::Vector2d reach_centre_ = Eigen::Vector2d::Zero();
  QpProblem qp_;
  QpSolver solver_;
  StageProblem stage_;
  RiccatiIpm ipm_;

  // Gait: known (landed or frozen) and planned ankles of the steps, by phase, in a ring.
  int phase_ = 0;
  bool started_ = false;
  std::array<Eigen::Vector2d, 64> feet_{};  // by phase % 64
  std::array<double, 64> yaw_{};            // [rad], by phase % 64 (M7)
  double heading_ = 0;                      // reference heading at heading_time_ [rad]
  double heading_time_ = 0;
  bool first_left_ = true;            // phase 1's support is the left foot
  double yaw_rate_ = 0;               // the last request [rad/s]
  std::array<bool, 64> known_{};      // landed, initial or frozen: not optimised any more
  std::array<bool, 64> planned_{};    // a solve has placed it
  std::array<bool, 64> yaw_given_{};  // setPlannedYaw: yaw_ is the caller's
  Eigen::Vector2d initial_left_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d initial_right_ = Eigen::Vector2d::Zero();

  // The current problem's layout.
  int nf_ = 0;
  int first_var_phase_ = 0;  // phase supported by variable foot 0
  Eigen::VectorXi sample_phase_;
  Eigen::VectorXd lambda_;
  Eigen::Matrix<int, Eigen::Dynamic, 2> var_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> weight_, zc_, zmp_lo_, zmp_hi_;
  Eigen::Matrix<double, Eigen::Dynamic, 2> rot_;   // (cos, sin) of the ZMP rows' frame
  Eigen::Matrix<double, Eigen::Dynamic, 2> vref_;  // reference CoM velocity [m/s, world]
  std::array<bool, kMaxFeet> reached_{};  // a sample of the horizon stands on variable foot j
  int equalities_ = 0;                    // kFixed: 2 per pinned variable foot
  double last_time_ = 0;                  // the last solve's instance
  Eigen::Vector3d last_sx_ = Eigen::Vector3d::Zero(), last_sy_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd e_, w_;  // scratch (N)
  double solve_time_ = 0;
  Eigen::VectorXd plan_u_x_, plan_u_y_;  // the last good jerks
  double plan_time_ = 0;
  bool has_plan_ = false;

  // Warm start: keys of the previous active rows and the mapped indices.
  std::vector<std::int64_t> row_keys_;     // per row of the current problem
  std::vector<std::int64_t> active_keys_;  // of the previous solve
  int active_key_count_ = 0;
  std::vector<int> guess_;
  int guess_count_ = 0;
  int last_n_ = -1, last_me_ = -1, last_mi_ = -1;
};

}  // namespace rstep::mpc
