// A dense dual active-set QP solver (Goldfarb and Idnani 1983) on Eigen, with warm start from
// a guessed active set, for the MPC baseline (docs/mpc.md).
//
// Problem (n variables, me equality rows, mi inequality rows):
//
//     minimise    1/2 x' H x + g' x
//     subject to  Ae x  = be
//                 Ai x <= bi
//
// H must be symmetric positive definite (strictly convex QP: the optimum is unique).
//
// Method (Goldfarb and Idnani, Math. Programming 27, 1983): start from the unconstrained
// minimiser -H^-1 g, add the equalities, then repeatedly add the most violated inequality; each
// step keeps the current point the minimiser over the active set with non-negative multipliers
// (an "S-pair"), dropping active constraints whose multiplier would turn negative. With
// H = L L' the solver works on J = L^-T Q and the upper-triangular R of the QR factorisation of
// L^-1 N (N = active normals), updated by Givens rotations when a constraint is added or dropped.
// A violated constraint whose normal lies in the span of the active normals with no multiplier
// to decrease proves infeasibility (GI, step 2c case (i)).
//
// Warm start: the inequalities of a guessed active set (e.g. the previous solve's, mapped to the
// new problem) are added as if they were equalities; any of them whose multiplier comes out
// negative is removed and the guess rebuilt, so that the start is again an S-pair and the usual
// iterations finish the solve. A good guess ends the solve after one pass with no iteration.
//
// Real time: reserve() sizes the workspace; solve() then allocates nothing for problems up to
// that size (checked in tests/mpc), performs at most max_iterations additions or drops and
// reports why it stopped. No exceptions, no I/O.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace rstep::mpc {

/// Row-major so that a constraint's row is contiguous.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A QP with storage for up to its capacity: setSize() changes the sizes without allocating
/// when they fit the capacity (reserve()). Read and write the blocks through the accessors.
class QpProblem {
 public:
  QpProblem() = default;
  QpProblem(int n, int me, int mi) { setSize(n, me, mi); }

  /// Capacity; allocates when it grows.
  void reserve(int n, int me, int mi);
  /// New sizes (reserve()s more if needed); contents are unspecified until written.
  void setSize(int n, int me, int mi);

  [[nodiscard]] int variables() const noexcept { return n_; }
  [[nodiscard]] int equalities() const noexcept { return me_; }
  [[nodiscard]] int inequalities() const noexcept { return mi_; }

  auto hessian() noexcept { return h_.topLeftCorner(n_, n_); }
  auto gradient() noexcept { return g_.head(n_); }
  auto eqMatrix() noexcept { return ae_.topLeftCorner(me_, n_); }
  auto eqVector() noexcept { return be_.head(me_); }
  auto ineqMatrix() noexcept { return ai_.topLeftCorner(mi_, n_); }
  auto ineqVector() noexcept { return bi_.head(mi_); }
  [[nodiscard]] auto hessian() const noexcept { return h_.topLeftCorner(n_, n_); }
  [[nodiscard]] auto gradient() const noexcept { return g_.head(n_); }
  [[nodiscard]] auto eqMatrix() const noexcept { return ae_.topLeftCorner(me_, n_); }
  [[nodiscard]] auto eqVector() const noexcept { return be_.head(me_); }
  [[nodiscard]] auto ineqMatrix() const noexcept { return ai_.topLeftCorner(mi_, n_); }
  [[nodiscard]] auto ineqVector() const noexcept { return bi_.head(mi_); }

  /// Fills everything with zeros (H, g, the constraint rows and right-hand sides).
  void setZero() noexcept;

 private:
  int n_ = 0, me_ = 0, mi_ = 0;
  Eigen::MatrixXd h_;
  Eigen::VectorXd g_;
  RowMatrix ae_, ai_;
  Eigen::VectorXd be_, bi_;
};

enum class QpStatus : std::uint8_t {
  kOptimal,              ///< KKT conditions hold (to the tolerances)
  kInfeasible,           ///< the constraints admit no point (proved by the dual method)
  kIterationLimit,       ///< max_iterations reached: x() is NOT a solution
  kNotConvex,            ///< H is not positive definite (Cholesky failed)
  kDependentEqualities,  ///< the equality rows are linearly dependent
  kTooLarge,             ///< the problem exceeds the reserved capacity (nothing was solved)
  /// A constraint to add was numerically dependent on the active ones (|R| update below
  /// round-off): x() is NOT a solution.
  kDegenerate,
};

/// "optimal", "infeasible", ...
const char* toString(QpStatus status) noexcept;

struct QpSettings {
  int max_iterations = 1000;  ///< constraint additions plus drops per solve, >= 1
  /// An inequality counts as violated when bi - ai'x < -tol |ai| (|ai| Euclidean) [units of x].
  double feasibility_tolerance = 1e-10;
};

/// What one solve did.
struct QpInfo {
  QpStatus status = QpStatus::kOptimal;
  int iterations = 0;       ///< additions and drops after the warm-start pass
  int warm_start_kept = 0;  ///< guessed constraints that survived into the start
  int active = 0;           ///< active inequalities at the end
  double objective = 0;     ///< 1/2 x'Hx + g'x at x()
};

class QpSolver {
 public:
  explicit QpSolver(QpSettings settings = {}) : settings_(settings) {}

  /// Workspace for problems up to n variables and me + mi constraints; allocates.
  void reserve(int n, int me, int mi);

  /// Solves `problem`. With `warm_start` non-empty, those inequality indices (0..mi-1; others
  /// ignored) start as the active set guess. Allocation-free when the problem fits reserve().
  QpInfo solve(const QpProblem& problem, std::span<const int> warm_start = {}) noexcept;

  /// The last solve's point (meaningful for kOptimal only).
  [[nodiscard]] auto x() const noexcept { return x_.head(n_); }
  /// Multipliers of the last solve in the convention H x + g + Ae' lambda + Ai' mu = 0, mu >= 0
  /// (mu_i > 0 only for active rows).
  [[nodiscard]] auto eqMultipliers() const noexcept { return lambda_.head(me_); }
  [[nodiscard]] auto ineqMultipliers() const noexcept { return mu_.head(mi_); }
  /// The active inequality indices after the last solve (ascending order not guaranteed).
  [[nodiscard]] std::span<const int> activeSet() const noexcept {
    return {active_out_.data(), static_cast<std::size_t>(active_count_)};
  }
  [[nodiscard]] const QpSettings& settings() const noexcept { return settings_; }
  void setSettings(const QpSettings& settings) noexcept { settings_ = settings; }

 private:
  // GI building blocks (eiquadprog's layout: constraints n'x >= b).
  bool addConstraint() noexcept;  // Givens on d into J, d into R's column iq
  void deleteConstraint(int position) noexcept;
  void computeStep() noexcept;  // d = J' np, z = J2 d2, r = R^-1 d1
  void loadNormal(const QpProblem& p, int id) noexcept;
  [[nodiscard]] double slack(const QpProblem& p, int id) const noexcept;  // n'x - b
  QpStatus resetToEqualities(const QpProblem& p) noexcept;
  QpStatus startFromGuess(const QpProblem& p, std::span<const int> guess, int& kept) noexcept;
  void finish(const QpProblem& p, QpInfo& info) noexcept;

  QpSettings settings_;
  int n_ = 0, me_ = 0, mi_ = 0;
  int cap_n_ = 0, cap_me_ = 0, cap_mi_ = 0;
  int iq_ = 0;  // constraints in the active set (equalities first)
  double r_norm_ = 1;
  Eigen::MatrixXd chol_;  // L (lower) of H
  Eigen::MatrixXd j0_;    // L^-T, the start of J
  Eigen::MatrixXd j_;
  Eigen::MatrixXd r_;
  Eigen::VectorXd x_, x0_, z_, d_, rr_, u_, np_, s_, lambda_, mu_, row_norm_;
  Eigen::VectorXi active_;     // A: constraint ids; equality k as -(k+1), inequality i as i
  Eigen::VectorXi in_active_;  // per inequality: 1 if in A
  Eigen::VectorXi guess_ok_;   // per inequality, during the warm start
  std::vector<int> active_out_;
  int active_count_ = 0;
};

}  // namespace rstep::mpc
