// The observer's corrections since a delayed measurement's frame (delay_compensation.hpp).
#include "rstep/core/control/delay_compensation.hpp"

#include <Eigen/LU>
#include <string>

namespace rstep {

Expected<DelayCompensation> DelayCompensation::create(const Eigen::Matrix3d& a0, int delay_frames) {
  if (delay_frames < 0 || delay_frames > kCapacity) {
    return Error{"sensors.delay_frames", std::to_string(delay_frames),
                 "must be an integer in [0, " + std::to_string(kCapacity) + "] (frames)"};
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(a0);
  if (!a0.allFinite() || !lu.isInvertible()) {
    return Error{"a0", "a singular or non-finite matrix", "must be finite and invertible"};
  }
  DelayCompensation out;
  out.delay_ = delay_frames;
  const Eigen::Matrix3d a0_inverse = a0.inverse();  // closed form; the LU only checks
  out.a0_inverse_powers_[0].setIdentity();
  for (std::size_t i = 1; i < out.a0_inverse_powers_.size(); ++i) {
    out.a0_inverse_powers_[i] = a0_inverse * out.a0_inverse_powers_[i - 1];
  }
  out.reset();
  return out;
}

void DelayCompensation::reset() noexcept {
  for (auto& axis : corrections_) axis.fill(Eigen::Vector3d::Zero());
  next_ = 0;
}

void DelayCompensation::record(const std::array<Eigen::Vector3d, 2>& e) noexcept {
  for (std::size_t axis = 0; axis < 2; ++axis) {
    corrections_[axis][static_cast<std::size_t>(next_)] = e[axis];
  }
  next_ = (next_ + 1) % kCapacity;
}

Eigen::Vector3d DelayCompensation::since(int axis) const noexcept {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto& ring = corrections_[axis == 0 ? 0 : 1];
  for (int i = 1; i <= delay_; ++i) {  // e_{k-i} moved xh[k-i+1]: back to k-d is d - i + 1 steps
    const int slot = (next_ - i + 2 * kCapacity) % kCapacity;
    sum += a0_inverse_powers_[static_cast<std::size_t>(delay_ - i + 1)] *
           ring[static_cast<std::size_t>(slot)];
  }
  return sum;
}

}  // namespace rstep
