// The 2D ZMP/IP preview controller with observer and reactive stepping: both axes, their
// shared gains and Algorithm 1, in one object.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/control/axis_controller.hpp"
#include "rstep/core/control/preview_gains.hpp"
#include "rstep/core/control/step_modifier.hpp"

namespace rstep {

/// Anti-windup of the preview controller's integral action (an rstep addition to the paper).
/// While the ZMP is held at the edge of the support polygon the tracking error p - p_ref is the
/// saturation's, not a model error: integrated, it winds v up and the controller keeps asking
/// for the saturated ZMP after the need has passed (on the LIPM robot, a 1 N s push from the
/// front then fells the robot with or without reactive stepping).
enum class AntiWindup : std::uint8_t {
  kNone,       ///< v integrates the controller's unsaturated ZMP (the paper's equations)
  kHeldError,  ///< v integrates the held ZMP's error (what the feet realise)
  kFreeze,     ///< v does not change in a frame in which the ZMP of that axis is held
};
inline constexpr std::array<std::string_view, 3> kAntiWindupNames{"none", "held_error", "freeze"};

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
  [[nodiscard]] static Expected<PreviewController> create(const PreviewParameters& preview,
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

  /// After step(): the observer's ZMP of the next frame held at `held` (the point of the
  /// support polygon nearest the one step() gave; an rstep addition to the paper, which the
  /// real ZMP's saturation calls for), and the integral v adjusted by `anti_windup`. Updates
  /// `out` (the next state's ZMP, v) as if step() had produced it; returns which axes were
  /// held (bit 0: x, bit 1: y). `whole_state`: the frame's input u is replaced by the one that
  /// ends at the held ZMP, so that the CoM and its velocity follow the held ZMP too (with only
  /// the ZMP replaced they keep the acceleration of the ZMP asked for beyond the edge). Never
  /// allocates.
  unsigned holdZmp(const Eigen::Vector2d& held, AntiWindup anti_windup, ControllerFrame& out,
                   bool whole_state = false) noexcept;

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
  PreviewController(std::unique_ptr<const PreviewGains> gains, StepModifier modifier,
                    AxisController x, AxisController y) noexcept;

  std::unique_ptr<const PreviewGains> gains_;  // stable address: the axes point to it
  std::array<AxisController, 2> axes_;
  std::optional<StepModifier> modifier_;
};

}  // namespace rstep
