// The ZMP/IP preview controller with observer for one horizontal axis (paper eqs. 5 and 8).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/frame_status.hpp"
#include "rstep/core/control/preview_buffer.hpp"
#include "rstep/core/control/preview_gains.hpp"

namespace rstep {

/// What the sensors say about one axis in a frame: measured CoM position and ZMP [m], in the
/// same (world) frame as the reference ZMP.
struct AxisMeasurement {
  double com = 0;
  double zmp = 0;
  /// Measured CoM velocity [m/s], used when has_velocity (an rstep addition): then
  /// e = L_v (y - xh) with y = (com, com_velocity, zmp) instead of eq. (8)'s L (y - Cm xh).
  double com_velocity = 0;
  bool has_velocity = false;
};

/// Signals of one frame of one axis, for the caller and for logging.
struct AxisFrame {
  std::int64_t frame = 0;                              ///< k, the frame this is
  Eigen::Vector3d observed = Eigen::Vector3d::Zero();  ///< xh[k] = (c, c', p) at frame start
  Eigen::Vector3d error = Eigen::Vector3d::Zero();     ///< e[k] = L (y - Cm xh[k]), eq. (8)
  double u = 0;                                        ///< ZMP rate u[k] [m/s], eq. (5)
  Eigen::Vector3d next = Eigen::Vector3d::Zero();      ///< xh[k+1]
  double reference_zmp = 0;     ///< p_ref[k+1], the target of next(2) [m] (kPreviewIncomplete: p)
  double integrated_error = 0;  ///< v[k+1] = sum of (C xh[i] - p_ref[i]) [m]
  [[nodiscard]] double targetCom() const { return next(0); }  ///< CoM to command [m]
};

/// Runs eq. (5) and eq. (8) for one axis. The gains are shared and must outlive the
/// controller (PreviewController owns them for both axes).
///
/// One frame k, in this order (that of the paper's published example):
///   1. observed = xh[k]
///   2. e = L (y - Cm xh[k])            (e = 0 without a valid measurement: open loop;
///                                         L_v (y - xh[k]) with a measured CoM velocity)
///   3. u = -Gi v - Gx xh[k] - sum_{j=1..N} Gd_j p_ref[k+j]
///   4. xh[k+1] = A0 xh[k] + e + b u
///   5. v += C xh[k+1] - p_ref[k+1]
///   6. p_ref[k+1] leaves the buffer; k := k + 1
/// Before frame k the buffer must hold p_ref[k+1..k+N] (previewReady()).
class AxisController {
 public:
  /// Binds the gains (which must outlive the controller) and allocates the preview buffer
  /// (capacity N + 1, one sample of slack); the state is reset to zero at frame 0.
  [[nodiscard]] static Expected<AxisController> create(const PreviewGains& gains);

  /// Sets the observed state, clears v and the buffer; the next frame to run is `frame`, so
  /// the first sample to push is that of frame + 1. Never allocates.
  void reset(const Eigen::Vector3d& state, std::int64_t frame) noexcept;

  /// Runs frame k. `measurement` may be null (open loop). Never allocates or throws.
  unsigned step(const AxisMeasurement* measurement, AxisFrame& out) noexcept;

  /// Replaces the observed state xh of the next frame (keeps v, the buffer and the frame), e.g.
  /// to hold the observed ZMP inside the support polygon when the real one saturates there.
  void setObservedState(const Eigen::Vector3d& state) noexcept { xh_ = state; }
  /// Adds delta to the integrated ZMP error v (anti-windup while the ZMP is held).
  void adjustIntegratedError(double delta) noexcept { v_ += delta; }

  [[nodiscard]] bool previewReady() const noexcept;
  [[nodiscard]] std::int64_t frame() const noexcept { return frame_; }
  [[nodiscard]] const Eigen::Vector3d& observedState() const noexcept { return xh_; }
  [[nodiscard]] double integratedError() const noexcept { return v_; }
  [[nodiscard]] PreviewBuffer& reference() noexcept { return buffer_; }
  [[nodiscard]] const PreviewBuffer& reference() const noexcept { return buffer_; }
  [[nodiscard]] const PreviewGains& gains() const noexcept { return *gains_; }

 private:
  AxisController() = default;

  const PreviewGains* gains_ = nullptr;
  PreviewBuffer buffer_;
  Eigen::Vector3d xh_ = Eigen::Vector3d::Zero();
  double v_ = 0;
  std::int64_t frame_ = 0;
};

}  // namespace rstep
