#include "rstep/core/control/step_modifier.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rstep {

namespace {
// A step within this of its bound is full (AtBound::kFill): no sub-micrometre moves every frame.
constexpr double kFullStep = 1e-6;
}  // namespace

std::optional<Error> validate(const StepModifierParameters& p, int preview) {
  if (auto e = checkDeclared(p, "step_modifier")) return e;
  const std::string window = "2.." + std::to_string(preview + 1) +
                             " (frames; Ge(t0) exists for "
                             "t0 = 2..N+1)";
  if (p.min_lead < 2 || p.min_lead > preview + 1) {
    return Error{"step_modifier.min_lead", std::to_string(p.min_lead), "must be in " + window};
  }
  const int max_lead = p.max_lead == 0 ? preview - 1 : p.max_lead;
  if (max_lead < p.min_lead || max_lead > preview + 1) {
    return Error{
        "step_modifier.max_lead", std::to_string(p.max_lead),
        "must be 0 (= N - 1) or in min_lead.." + std::to_string(preview + 1) + " (frames)"};
  }
  return std::nullopt;
}

Expected<StepModifier> StepModifier::create(const StepModifierParameters& parameters,
                                            const PreviewGains& gains) {
  if (auto e = validate(parameters, gains.preview())) return *e;
  return StepModifier(parameters, gains);
}

StepModifier::StepModifier(const StepModifierParameters& parameters, const PreviewGains& gains)
    : parameters_(parameters),
      gains_(&gains),
      max_lead_(parameters.max_lead == 0 ? gains.preview() - 1 : parameters.max_lead) {}

double StepModifier::sum(std::int64_t step_id, int axis) const noexcept {
  for (int i = 0; i < tracked_; ++i) {
    if (tracked_steps_[static_cast<std::size_t>(i)].id == step_id) {
      return tracked_steps_[static_cast<std::size_t>(i)].sum[static_cast<std::size_t>(axis)];
    }
  }
  return 0.0;
}

Decision StepModifier::decide(std::int64_t now, const std::array<Eigen::Vector3d, 2>& e,
                              std::span<const PlannedStep> steps) noexcept {
  Decision decision;
  const int considered = static_cast<int>(
      std::min<std::size_t>(steps.size(), static_cast<std::size_t>(parameters_.kmax)));

  // The timeline must be ordered, with distinct ids, or the sums cannot follow the steps.
  for (int k = 1; k < considered; ++k) {
    const auto& prev = steps[static_cast<std::size_t>(k - 1)];
    const auto& step = steps[static_cast<std::size_t>(k)];
    if (step.begin_frame < prev.begin_frame) decision.status |= kBadTimeline;
    for (int j = 0; j < k; ++j) {
      if (steps[static_cast<std::size_t>(j)].id == step.id) decision.status |= kBadTimeline;
    }
  }
  if (decision.status != 0) return decision;

  // Carry s_k over for steps still planned; a step that left the timeline has landed.
  std::array<Tracked, StepModifierParameters::kMaxSteps> next;  // only [0, considered) used
  for (int k = 0; k < considered; ++k) {
    const std::int64_t id = steps[static_cast<std::size_t>(k)].id;
    next[static_cast<std::size_t>(k)] = Tracked{id, {sum(id, 0), sum(id, 1)}};
  }
  std::copy_n(next.begin(), considered, tracked_steps_.begin());
  tracked_ = considered;

  if (!parameters_.enabled) return decision;
  if (!e[0].allFinite() || !e[1].allFinite()) {
    decision.status |= kBadError;
    return decision;
  }

  for (int axis = 0; axis < 2; ++axis) {
    const auto ax = static_cast<std::size_t>(axis);
    if (e[ax].isZero(0.0)) continue;
    for (int k = 0; k < considered; ++k) {
      const auto& step = steps[static_cast<std::size_t>(k)];
      const std::int64_t t0 = step.begin_frame - now;
      if (t0 > max_lead_) break;  // beyond the preview: no later one fits
      if (t0 < parameters_.min_lead || step.veto[ax]) continue;      // too close or vetoed: defer
      const double m = gains_->ge(static_cast<int>(t0)).dot(e[ax]);  // Theorem 1, eq. (26)
      if (std::abs(m) <= parameters_.dead_band) break;  // a small error: the controller's
      double& s = tracked_steps_[static_cast<std::size_t>(k)].sum[ax];
      double amount = m;
      if (std::abs(s + m) > parameters_.mmax(axis)) {
        if (parameters_.at_bound == AtBound::kDefer) continue;  // too large for step k: defer
        // kFill: what is left of the bound in m's direction; a full step defers.
        amount = std::copysign(parameters_.mmax(axis), m) - s;
        if (amount * m <= 0 || std::abs(amount) < kFullStep) continue;
      }
      s += amount;
      decision.items[static_cast<std::size_t>(decision.count++)] =
          Modification{step.id, k, axis, static_cast<int>(t0), step.begin_frame, amount, m};
      break;
    }
  }
  return decision;
}

}  // namespace rstep
