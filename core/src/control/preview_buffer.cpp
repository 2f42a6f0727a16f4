#include "rstep/core/control/preview_buffer.hpp"

#include <algorithm>
#include <string>

namespace rstep {

Expected<PreviewBuffer> PreviewBuffer::create(int capacity, std::int64_t first_frame) {
  if (capacity < 1) {
    return Error{"capacity", std::to_string(capacity), "must be an integer >= 1 (samples)"};
  }
  PreviewBuffer out;
  out.capacity_ = capacity;
  out.data_.assign(static_cast<std::size_t>(2 * capacity), 0.0);
  out.clear(first_frame);
  return out;
}

void PreviewBuffer::clear(std::int64_t first_frame) noexcept {
  head_ = 0;
  size_ = 0;
  front_frame_ = first_frame;
}

void PreviewBuffer::write(int index_from_front, double value) noexcept {
  int pos = head_ + index_from_front;
  if (pos >= capacity_) pos -= capacity_;
  data_[static_cast<std::size_t>(pos)] = value;
  data_[static_cast<std::size_t>(pos + capacity_)] = value;
}

bool PreviewBuffer::push(double value) noexcept {
  if (size_ == capacity_) return false;
  write(size_, value);
  ++size_;
  return true;
}

bool PreviewBuffer::pop() noexcept {
  if (size_ == 0) return false;
  head_ = head_ + 1 == capacity_ ? 0 : head_ + 1;
  --size_;
  ++front_frame_;
  return true;
}

int PreviewBuffer::add(std::int64_t from_frame, double amount) noexcept {
  // Compare before subtracting: a frame far beyond the window (or far before it) must neither
  // overflow nor wrap when narrowed.
  if (from_frame >= endFrame()) return 0;
  const int offset = from_frame <= front_frame_ ? 0 : static_cast<int>(from_frame - front_frame_);
  // The samples [offset, size) sit at [head + offset, head + size) of the mirrored storage;
  // the part below capacity has its copy capacity above, the part above it capacity below.
  // Four contiguous loops, which the compiler vectorises.
  double* d = data_.data();
  const int first = head_ + offset;
  const int last = head_ + size_;
  const int split = std::clamp(capacity_, first, last);
  for (int i = first; i < split; ++i) d[i] += amount;
  for (int i = first + capacity_; i < split + capacity_; ++i) d[i] += amount;
  for (int i = split; i < last; ++i) d[i] += amount;
  for (int i = split - capacity_; i < last - capacity_; ++i) d[i] += amount;
  return size_ - offset;
}

}  // namespace rstep
