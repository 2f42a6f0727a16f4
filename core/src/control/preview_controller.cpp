#include "rstep/core/control/preview_controller.hpp"

#include <utility>

namespace rstep {

Expected<PreviewController> PreviewController::create(const PreviewParameters& preview,
                                                      const StepModifierParameters& modifier) {
  auto computed = computePreviewGains(preview);
  if (!computed) return computed.error();
  auto gains = std::make_unique<const PreviewGains>(std::move(computed).value());
  auto step_modifier = StepModifier::create(modifier, *gains);
  if (!step_modifier) return step_modifier.error();
  auto x = AxisController::create(*gains);
  if (!x) return x.error();
  auto y = AxisController::create(*gains);
  if (!y) return y.error();
  return PreviewController(std::move(gains), std::move(step_modifier).value(), std::move(x).value(),
                           std::move(y).value());
}

PreviewController::PreviewController(std::unique_ptr<const PreviewGains> gains,
                                     StepModifier modifier, AxisController x,
                                     AxisController y) noexcept
    : gains_(std::move(gains)), axes_{std::move(x), std::move(y)} {
  modifier_.emplace(std::move(modifier));
}

void PreviewController::reset(const Eigen::Vector3d& state_x, const Eigen::Vector3d& state_y,
                              std::int64_t frame) noexcept {
  axes_[0].reset(state_x, frame);
  axes_[1].reset(state_y, frame);
  modifier_->reset();
}

bool PreviewController::pushReference(double zmp_x, double zmp_y) noexcept {
  if (axes_[0].reference().full() || axes_[1].reference().full()) return false;
  axes_[0].reference().push(zmp_x);
  axes_[1].reference().push(zmp_y);
  return true;
}

unsigned PreviewController::step(const std::array<AxisMeasurement, 2>* measurement,
                                 std::span<const PlannedStep> steps,
                                 ControllerFrame& out) noexcept {
  const std::int64_t now = axes_[0].frame();
  out.status = kFrameOk;
  for (std::size_t i = 0; i < 2; ++i) {
    out.status |= axes_[i].step(measurement ? &(*measurement)[i] : nullptr, out.axes[i]);
  }
  out.decision = Decision{};
  if (out.status & kPreviewIncomplete) return out.status;

  // Algorithm 1 on this frame's observer errors; the shift acts from u[k+1] on (Theorem 1).
  // Without steps nothing is decided, and the running sums s_k stay for a caller that runs
  // the modifier itself (the engine's authors' structure): an empty list would forget them.
  if (steps.empty()) return out.status;
  out.decision = modifier_->decide(now, {out.axes[0].error, out.axes[1].error}, steps);
  out.status |= out.decision.status;
  for (int i = 0; i < out.decision.count; ++i) {
    const Modification& m = out.decision.items[static_cast<std::size_t>(i)];
    axes_[static_cast<std::size_t>(m.axis)].reference().add(m.from_frame, m.amount);
  }
  return out.status;
}

unsigned PreviewController::holdZmp(const Eigen::Vector2d& held, AntiWindup anti_windup,
                                    ControllerFrame& out, bool whole_state) noexcept {
  unsigned axes_held = 0;
  for (int axis = 0; axis < 2; ++axis) {
    AxisController& a = axes_[static_cast<std::size_t>(axis)];
    AxisFrame& f = out.axes[static_cast<std::size_t>(axis)];
    Eigen::Vector3d xh = a.observedState();
    // v[k+1] = v[k] + xh[k+1](2) - p_ref[k+1] was added with the unsaturated ZMP.
    const bool axis_held = held(axis) != xh(2);
    if (anti_windup == AntiWindup::kHeldError) {
      a.adjustIntegratedError(held(axis) - xh(2));
    } else if (anti_windup == AntiWindup::kFreeze && axis_held) {
      a.adjustIntegratedError(f.reference_zmp - xh(2));
    }
    if (axis_held) axes_held |= 1u << axis;
    const Eigen::Vector3d& b = gains_->model.b;
    if (whole_state && axis_held && b(2) != 0.0) {
      // xh[k+1] = A0 xh[k] + e + b u (8) with the u that ends at the held ZMP.
      const double du = (held(axis) - xh(2)) / b(2);
      xh += b * du;
      f.u += du;
      f.next = xh;
    }
    xh(2) = held(axis);
    a.setObservedState(xh);
    f.next(2) = held(axis);
    f.integrated_error = a.integratedError();
  }
  return axes_held;
}

}  // namespace rstep
