// PreviewBuffer: a fixed-capacity window of p_ref indexed by absolute frame, contiguous from the
// front (mirrored storage), with add(from_frame) for the step modification.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <limits>

#include "rstep/core/control/preview_buffer.hpp"

namespace rstep {
namespace {

// Checks every accessor against a std::deque model of the same window [front, front + size).
void expectMatches(const PreviewBuffer& buffer, const std::deque<double>& model,
                   std::int64_t front) {
  const auto size = static_cast<std::int64_t>(model.size());
  ASSERT_EQ(buffer.size(), static_cast<int>(size));
  ASSERT_EQ(buffer.frontFrame(), front);
  ASSERT_EQ(buffer.endFrame(), front + size);
  EXPECT_EQ(buffer.full(), buffer.size() == buffer.capacity());
  EXPECT_FALSE(buffer.contains(front - 1));
  EXPECT_FALSE(buffer.contains(front + size));
  const double* data = buffer.data();
  for (std::int64_t i = 0; i < size; ++i) {
    const double expected = model[static_cast<std::size_t>(i)];
    ASSERT_TRUE(buffer.contains(front + i));
    ASSERT_EQ(buffer.at(front + i), expected) << "at(" << front + i << ")";
    ASSERT_EQ(data[i], expected) << "data()[" << i << "]";
  }
}

TEST(PreviewBuffer, StartsEmptyAtTheGivenFrame) {
  PreviewBuffer b = PreviewBuffer::create(5, 10).value();
  EXPECT_EQ(b.capacity(), 5);
  EXPECT_EQ(b.size(), 0);
  EXPECT_FALSE(b.full());
  EXPECT_EQ(b.frontFrame(), 10);
  EXPECT_EQ(b.endFrame(), 10);
  EXPECT_FALSE(b.contains(10));
  EXPECT_FALSE(b.pop()) << "pop on empty";
  EXPECT_EQ(b.frontFrame(), 10) << "a failed pop does not advance the frame";
  EXPECT_EQ(b.add(0, 1.0), 0);
}

TEST(PreviewBuffer, PushUntilFullThenRefuses) {
  PreviewBuffer b = PreviewBuffer::create(4, 100).value();
  std::deque<double> model;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(b.push(0.1 * i));
    model.push_back(0.1 * i);
    expectMatches(b, model, 100);
  }
  EXPECT_TRUE(b.full());
  EXPECT_FALSE(b.push(42.0)) << "push on full";
  expectMatches(b, model, 100);  // nothing stored, nothing overwritten
}

TEST(PreviewBuffer, PopDropsTheFrontAndAdvancesTheFrame) {
  PreviewBuffer b = PreviewBuffer::create(3, -2).value();  // frames may be negative
  ASSERT_TRUE(b.push(1.0));
  ASSERT_TRUE(b.push(2.0));
  ASSERT_TRUE(b.push(3.0));
  EXPECT_TRUE(b.pop());
  expectMatches(b, {2.0, 3.0}, -1);
  EXPECT_TRUE(b.push(4.0));  // the freed slot is reused, at frame 2
  expectMatches(b, {2.0, 3.0, 4.0}, -1);
  EXPECT_TRUE(b.pop());
  EXPECT_TRUE(b.pop());
  EXPECT_TRUE(b.pop());
  EXPECT_FALSE(b.pop());
  expectMatches(b, {}, 2);
}

TEST(PreviewBuffer, DataStaysContiguousAcrossManyWrapArounds) {
  constexpr int kCapacity = 7;
  PreviewBuffer b = PreviewBuffer::create(kCapacity, 1).value();
  std::deque<double> model;
  std::int64_t front = 1;
  double next = 0.0;
  // Irregular push/pop pattern: the head passes the end of the storage hundreds of times.
  for (int cycle = 0; cycle < 2000; ++cycle) {
    const int pushes = 1 + (cycle * 5) % 7;
    const int pops = 1 + (cycle * 3) % 6;
    for (int i = 0; i < pushes; ++i) {
      const bool stored = b.push(next);
      ASSERT_EQ(stored, model.size() < static_cast<std::size_t>(kCapacity));
      if (stored) model.push_back(next);
      next += 1.0;
    }
    expectMatches(b, model, front);
    for (int i = 0; i < pops; ++i) {
      ASSERT_EQ(b.pop(), !model.empty());
      if (!model.empty()) {
        model.pop_front();
        ++front;
      }
    }
    expectMatches(b, model, front);
  }
}

TEST(PreviewBuffer, AddShiftsExactlyTheSamplesFromTheFrameOn) {
  constexpr int kCapacity = 6;
  PreviewBuffer b = PreviewBuffer::create(kCapacity, 0).value();
  std::deque<double> model;
  std::int64_t front = 0;
  for (int cycle = 0; cycle < 40; ++cycle) {  // at every head position, twice over
    while (b.push(0.25 * static_cast<double>(b.endFrame()))) {
      model.push_back(0.25 * static_cast<double>(front + static_cast<int>(model.size())));
    }
    const std::int64_t end = front + static_cast<std::int64_t>(model.size());
    for (std::int64_t from = front - 2; from <= end + 2; ++from) {
      const double amount = 0.001 * static_cast<double>(from - front + 3);
      const int changed = b.add(from, amount);
      const std::int64_t first = std::max(from, front);
      EXPECT_EQ(changed, static_cast<int>(std::max<std::int64_t>(end - first, 0)))
          << "from " << from;
      for (std::int64_t f = first; f < end; ++f) {
        model[static_cast<std::size_t>(f - front)] += amount;
      }
      expectMatches(b, model, front);
    }
    ASSERT_TRUE(b.pop());
    model.pop_front();
    ++front;
  }
}

// A from_frame far beyond the window changes nothing, one far before it changes everything
// (regression: add() once narrowed from_frame - frontFrame() to int before comparing it with
// size(), so 2^32 wrapped to 0 and 2^32 - 1 to -1, a write before the storage).
TEST(PreviewBuffer, AddFarBeyondTheWindowChangesNothing) {
  PreviewBuffer b = PreviewBuffer::create(4, 0).value();
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(b.push(1.0));
  for (std::int64_t from :
       {std::int64_t{1} << 32, (std::int64_t{1} << 32) - 1, (std::int64_t{1} << 32) + 2,
        std::int64_t{5} << 40, std::numeric_limits<std::int64_t>::max()}) {
    EXPECT_EQ(b.add(from, 0.5), 0) << "from " << from;
    expectMatches(b, {1.0, 1.0, 1.0, 1.0}, 0);
  }
  for (std::int64_t from :
       {-(std::int64_t{1} << 32) + 1, std::numeric_limits<std::int64_t>::min()}) {
    EXPECT_EQ(b.add(from, 0.5), 4) << "from " << from;
  }
  expectMatches(b, {2.0, 2.0, 2.0, 2.0}, 0);
}

TEST(PreviewBuffer, ClearEmptiesAndRebases) {
  PreviewBuffer b = PreviewBuffer::create(3, 0).value();
  ASSERT_TRUE(b.push(1.0));
  ASSERT_TRUE(b.push(2.0));
  ASSERT_TRUE(b.pop());
  b.clear(500);
  expectMatches(b, {}, 500);
  EXPECT_EQ(b.capacity(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(b.push(7.0 + i));
  EXPECT_FALSE(b.push(10.0));
  expectMatches(b, {7.0, 8.0, 9.0}, 500);
}

TEST(PreviewBuffer, CapacityOneWorks) {
  PreviewBuffer b = PreviewBuffer::create(1, 3).value();
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(b.push(static_cast<double>(i)));
    ASSERT_FALSE(b.push(-1.0));
    expectMatches(b, {static_cast<double>(i)}, 3 + i);
    EXPECT_EQ(b.add(3 + i, 0.5), 1);
    expectMatches(b, {static_cast<double>(i) + 0.5}, 3 + i);
    ASSERT_TRUE(b.pop());
  }
}

TEST(PreviewBuffer, ACapacityBelowOneIsRefusedAndADefaultBufferHoldsNothing) {
  for (const int capacity : {0, -3}) {
    auto refused = PreviewBuffer::create(capacity);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().parameter, "capacity");
  }
  PreviewBuffer empty;
  EXPECT_EQ(empty.capacity(), 0);
  EXPECT_TRUE(empty.full());
  EXPECT_FALSE(empty.push(1.0));
  EXPECT_FALSE(empty.pop());
  EXPECT_EQ(empty.add(0, 1.0), 0);
}

}  // namespace
}  // namespace rstep
