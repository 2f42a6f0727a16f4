// The decision procedure that bounds and defers the closed-form step modification
// (paper Algorithm 1, with Theorem 1's m = Ge(t0) e, eq. 26).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/frame_status.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "rstep/core/control/planned_step.hpp"
#include "rstep/core/control/preview_gains.hpp"

namespace rstep {

/// What Algorithm 1 does with an amount that would take a step past its bound mmax.
enum class AtBound : std::uint8_t {
  kDefer,  ///< the step takes nothing, the next of kmax may (the paper)
  kFill,   ///< the step takes what fits up to its bound; a full step defers (rstep)
};
inline constexpr std::array<std::string_view, 2> kAtBoundNames{"defer", "fill"};

/// Parameters of Algorithm 1. docs/parameters.md has units, defaults and ranges.
struct StepModifierParameters {
  static constexpr int kMaxSteps = 16;  ///< upper bound of kmax (fixed storage)

  bool enabled = true;  ///< lunges on; off: nothing is ever modified (e.g. near obstacles)
  int kmax = 1;         ///< how many future steps may absorb an error, 1..kMaxSteps
  Eigen::Vector2d mmax{0.05, 0.02};  ///< bound of |s_k| per step and axis (x, y) [m], >= 0
  /// Window of t0 = T_k - now in which step k may absorb (Ge(t0) exists for 2..N+1).
  /// Defaults: the published example's 3 < t0 < N. max_lead = 0 means N - 1.
  int min_lead = 4;
  int max_lead = 0;
  /// An amount |m| = |Ge(t0) e| at or below this is not applied [m], >= 0: the controller
  /// absorbs such errors as the paper's controller without Algorithm 1 does. 0: every error
  /// moves steps (the paper). An rstep addition against steady observer errors (docs/engine.md).
  double dead_band = 0.0;
  /// A large error (a push) asks a step for more than mmax at once: the paper defers it, so
  /// the step takes nothing; kFill moves the step to its bound (docs/engine.md, an rstep addition).
  AtBound at_bound = AtBound::kDefer;
};

/// The declaration of every field (parameter_declaration.hpp). The window's bounds depend on
/// the preview length N: validate() checks them with it.
template <class V>
void visit(StepModifierParameters& p, V& v) {
  v.flag("enabled", "reactive stepping (Algorithm 1) on; off: no step is ever modified", p.enabled);
  v.integer({"kmax", "steps", Range::closed(1, StepModifierParameters::kMaxSteps),
             "how many future steps may absorb an error"},
            p.kmax);
  v.numbers({"mmax", "m", Range::nonNegative(),
             "bound of the total modification |s_k| of one step (x, y)"},
            numbersOf(p.mmax));
  v.integer({"min_lead", "frames", Range::closed(2, 10001, "2..N+1"),
             "a step absorbs only if it begins at least this many frames ahead (t0 >= min_lead)"},
            p.min_lead);
  v.integer({"max_lead", "frames", Range::closed(0, 10001, "0 (= N - 1), or min_lead..N+1"),
             "a step further ahead than this does not absorb (0: N - 1)"},
            p.max_lead);
  v.number({"dead_band", "m", Range::closed(0, 1),
            "amounts |Ge(t0) e| at or below this are not applied (0: the paper; rstep)"},
           p.dead_band);
  v.choice("at_bound",
           "an amount that would take |s_k| past mmax: deferred to a later step (the paper), or "
           "the step filled up to its bound (rstep)",
           p.at_bound, kAtBoundNames);
}

/// One modification decided by Algorithm 1.
struct Modification {
  std::int64_t step_id = 0;
  int step_index = 0;           ///< k: 0 = the next step
  int axis = 0;                 ///< 0 = x, 1 = y
  int t0 = 0;                   ///< T_k - now
  std::int64_t from_frame = 0;  ///< T_k
  double amount = 0;            ///< m = Ge(t0) e [m]; the step and all later ones move by it
  double wanted = 0;  ///< Ge(t0) e before filling to the bound (AtBound::kFill), else = amount
};

/// The modifications of one frame: at most one per axis.
struct Decision {
  std::array<Modification, 2> items{};
  int count = 0;
  unsigned status = 0;  ///< FrameStatus flags (kBadTimeline, kBadError)
};

/// Algorithm 1, per frame and axis:
///
///   k := 0
///   while k < kmax and k < number of planned steps:
///     t0 := T_k - now
///     if t0 > max_lead: stop                    (too far ahead for the preview)
///     if t0 < min_lead or vetoed(k, axis): k := k + 1; continue   (defer)
///     m := Ge(t0) e
///     if |s_k + m| > mmax: k := k + 1; continue (too large for this step: defer)
///     decide m for step k;  s_k += m;  stop
///
/// s_k is kept per step id and forgotten when the step leaves the timeline (it landed).
/// Fixed storage, O(kmax^2) per frame, never allocates or throws.
class StepModifier {
 public:
  /// Checks the parameters against the gains (the window must fit 2..N+1).
  [[nodiscard]] static Expected<StepModifier> create(const StepModifierParameters& parameters,
                                                     const PreviewGains& gains);

  /// Decides the modifications of frame `now` for the observer errors e (x, y) of that frame.
  /// `steps` are the next steps, ordered by begin_frame, first the one that begins when the
  /// current swing foot lands. Updates s_k; does not touch any reference buffer.
  Decision decide(std::int64_t now, const std::array<Eigen::Vector3d, 2>& e,
                  std::span<const PlannedStep> steps) noexcept;

  /// Forgets every s_k.
  void reset() noexcept { tracked_ = 0; }
  void setEnabled(bool enabled) noexcept { parameters_.enabled = enabled; }

  /// s_k of a step (0 when not tracked).
  [[nodiscard]] double sum(std::int64_t step_id, int axis) const noexcept;
  [[nodiscard]] const StepModifierParameters& parameters() const noexcept { return parameters_; }

 private:
  StepModifier(const StepModifierParameters& parameters, const PreviewGains& gains);

  struct Tracked {
    std::int64_t id = 0;
    std::array<double, 2> sum{0.0, 0.0};
  };

  StepModifierParameters parameters_;
  const PreviewGains* gains_ = nullptr;
  int max_lead_ = 0;  // resolved
  std::array<Tracked, StepModifierParameters::kMaxSteps> tracked_steps_{};
  int tracked_ = 0;
};

/// Refuses parameters that do not fit the gains (N): names the parameter and the range.
std::optional<Error> validate(const StepModifierParameters& parameters, int preview);

}  // namespace rstep
