// Fixed-capacity window of the reference ZMP of one axis, indexed by absolute frame.
#pragma once

#include <cstdint>
#include <vector>

#include "rstep/core/common/expected.hpp"

namespace rstep {

/// Holds the reference ZMP p_ref for consecutive frames [frontFrame(), endFrame()).
///
/// Samples enter at the end (push), leave at the front (pop), and future samples can be
/// shifted from a given frame on (the step modification of Theorem 1). Storage is mirrored
/// (each sample is written twice, at i and i + capacity) so that the window from the front is
/// always one contiguous array: the preview sum of eq. (5) is then a plain dot product.
///
/// All storage is allocated by create(); push, pop, add and the accessors never allocate,
/// never throw, and are O(1) except add, which is O(size()). A default-constructed buffer has
/// capacity 0 (push refuses every sample).
class PreviewBuffer {
 public:
  /// An empty buffer with room for `capacity` samples (>= 1, refused naming "capacity"); the
  /// first sample pushed will be that of `first_frame`.
  [[nodiscard]] static Expected<PreviewBuffer> create(int capacity, std::int64_t first_frame = 0);

  /// Empties the buffer; the next sample pushed is that of `first_frame`. Never allocates.
  void clear(std::int64_t first_frame) noexcept;

  /// Appends the sample of frame endFrame(). Returns false (and stores nothing) when full.
  bool push(double value) noexcept;
  /// Drops the front sample. Returns false when empty.
  bool pop() noexcept;
  /// Adds `amount` to every stored sample of frame >= from_frame; returns how many changed.
  int add(std::int64_t from_frame, double amount) noexcept;

  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] int capacity() const noexcept { return capacity_; }
  [[nodiscard]] bool full() const noexcept { return size_ == capacity_; }
  [[nodiscard]] std::int64_t frontFrame() const noexcept { return front_frame_; }
  [[nodiscard]] std::int64_t endFrame() const noexcept { return front_frame_ + size_; }
  [[nodiscard]] bool contains(std::int64_t frame) const noexcept {
    return frame >= front_frame_ && frame < endFrame();
  }
  /// The sample of `frame`; the caller checks contains(frame).
  [[nodiscard]] double at(std::int64_t frame) const noexcept {
    return data_[static_cast<std::size_t>(head_ + (frame - front_frame_))];
  }
  /// The stored samples, front first, as one contiguous array of size() values.
  [[nodiscard]] const double* data() const noexcept { return data_.data() + head_; }

 private:
  void write(int index_from_front, double value) noexcept;

  std::vector<double> data_;  // 2 * capacity_, mirrored
  int capacity_ = 0;
  int head_ = 0;  // position of the front sample in [0, capacity_)
  int size_ = 0;
  std::int64_t front_frame_ = 0;
};

}  // namespace rstep
