// The observer's corrections since a delayed measurement's frame (an rstep addition to the
// paper, which assumes measurements of the current frame).
//
// The sensors of frame k describe frame k - d. SensorProcessor compares them with the estimate
// frame k - d had then; but the corrections e_j of frames k-d .. k-1 (eq. 8) already moved the
// estimate by part of what the measurement shows. Carried back to frame k - d through the
// model, xh[j+1] = A0 xh[j] + e_j + b u_j, they sum to
//     since = sum_{i=1..d} A0^-(d-i+1) e_{k-i},
// so that A0^-d xh[k] - (the inputs' part) = xh[k-d] + since. Subtracting `since` from the
// measurement compares it with the corrected estimate of frame k - d; without it every
// correction counts d + 1 times and the delayed loop oscillates.
//
// Fixed size (at most SensorParameters::kMaxDelay frames), allocation-free; a default-constructed
// one compensates no delay (d = 0: since() is zero).
#pragma once

#include <Eigen/Core>
#include <array>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/estimation/sensor_processing.hpp"

namespace rstep {

class DelayCompensation {
 public:
  static constexpr int kCapacity = SensorParameters::kMaxDelay;

  /// Delay d in 0..kCapacity frames (refused naming sensors.delay_frames) and the model's A0
  /// (finite and invertible, refused naming "a0"); nothing recorded yet.
  [[nodiscard]] static Expected<DelayCompensation> create(const Eigen::Matrix3d& a0,
                                                          int delay_frames);
  /// Forgets every recorded correction.
  void reset() noexcept;
  /// Records this frame's corrections e (per axis, x and y); the oldest is dropped.
  void record(const std::array<Eigen::Vector3d, 2>& e) noexcept;
  /// sum_{i=1..d} A0^-(d-i+1) e_{k-i} of one axis (0 = x, 1 = y); zero when d = 0.
  [[nodiscard]] Eigen::Vector3d since(int axis) const noexcept;
  [[nodiscard]] int delayFrames() const noexcept { return delay_; }

 private:
  int delay_ = 0;
  std::array<std::array<Eigen::Vector3d, kCapacity>, 2> corrections_{};
  int next_ = 0;  // slot of the next record; the newest is next_ - 1
  std::array<Eigen::Matrix3d, kCapacity + 1> a0_inverse_powers_{};  // A0^-i, i = 0..kCapacity
};

}  // namespace rstep
