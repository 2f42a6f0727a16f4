#include "rstep/core/preview_controller.hpp"

namespace rstep {

Expected<PreviewController> PreviewController::create(const PreviewParameters& preview,
                                                      const StepModifierParameters& modifier) {
  auto gains = computePreviewGains(preview);
  if (!gains) return gains.error();
  PreviewController out;
  out.gains_ = std::make_unique<const PreviewGains>(std::move(gains).value());
  auto step_modifier = StepModifier::create(modifier, *out.gains_);
  if (!step_modifier) return step_modifier.error();
  out.modifier_.emplace(std::move(step_modifier).value());
  for (auto& axis : out.axes_) axis.initialize(*out.gains_);
  return out;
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
  out.decision = modifier_->decide(now, {out.axes[0].error, out.axes[1].error}, steps);
  out.status |= out.decision.status;
  for (int i = 0; i < out.decision.count; ++i) {
    const Modification& m = out.decision.items[static_cast<std::size_t>(i)];
    axes_[static_cast<std::size_t>(m.axis)].reference().add(m.from_frame, m.amount);
  }
  return out.status;
}

}  // namespace rstep
