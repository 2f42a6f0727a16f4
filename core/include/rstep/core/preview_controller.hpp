// The 2D ZMP/IP preview controller with observer and reactive stepping: both axes, their
// shared gains and Algorithm 1, in one object.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>

#include "rstep/core/axis_controller.hpp"
#include "rstep/core/expected.hpp"
#include "rstep/core/preview_gains.hpp"
#include "rstep/core/step_modifier.hpp"

namespace rstep {

/// Signals of one frame of the 2D controller.
struct ControllerFrame {
  std::array<AxisFrame, 2> axes{};  ///< x, y (world frame)
  Decision decision{};              ///< modifications decided (and applied) this frame
  unsigned status = kFrameOk;       ///< FrameStatus flags of both axes and the decision
};

/// Usage, once per frame k:
///   1. pushReference(p_ref[k+N]) (after the initial fill of p_ref[k+1..k+N]);
///   2. step(measurement, next steps, out);
///   3. move the footsteps of the plan by out.decision's amounts, so that reference samples
///      generated later already contain them (the buffered ones are shifted here).
///
/// create() computes the gains and allocates; reset(), pushReference() and step() never
/// allocate, never throw and do bounded work (O(N) per frame).
class PreviewController {
 public:
  static Expected<PreviewController> create(const PreviewParameters& preview,
                                            const StepModifierParameters& modifier);

  PreviewController(PreviewController&&) noexcept = default;
  PreviewController& operator=(PreviewController&&) noexcept = default;
  PreviewController(const PreviewController&) = delete;
  PreviewController& operator=(const PreviewController&) = delete;

  /// Observed states (c, c', p) per axis; the next frame to run is `frame`; clears the
  /// reference buffers, v and the step sums.
  void reset(const Eigen::Vector3d& state_x, const Eigen::Vector3d& state_y,
             std::int64_t frame) noexcept;

  /// Appends the reference ZMP (x, y) of the next frame not yet buffered. False when full.
  bool pushReference(double zmp_x, double zmp_y) noexcept;

  /// Runs one frame. `measurement` may be null (open loop); `steps` are the next steps for
  /// Algorithm 1 (may be empty). Decided modifications are applied to the buffers.
  unsigned step(const std::array<AxisMeasurement, 2>* measurement,
                std::span<const PlannedStep> steps, ControllerFrame& out) noexcept;

  [[nodiscard]] bool previewReady() const noexcept {
    return axes_[0].previewReady() && axes_[1].previewReady();
  }
  [[nodiscard]] const PreviewGains& gains() const noexcept { return *gains_; }
  [[nodiscard]] AxisController& axis(int i) noexcept { return axes_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const AxisController& axis(int i) const noexcept {
    return axes_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] StepModifier& modifier() noexcept { return *modifier_; }
  [[nodiscard]] const StepModifier& modifier() const noexcept { return *modifier_; }

 private:
  PreviewController() = default;

  std::unique_ptr<const PreviewGains> gains_;  // stable address: the axes point to it
  std::array<AxisController, 2> axes_{};
  std::optional<StepModifier> modifier_;
};

}  // namespace rstep
