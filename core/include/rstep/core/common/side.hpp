// Left and right: one enumeration for the whole library (feet, legs, arms, FSR arrays).
#pragma once

#include <cstddef>
#include <cstdint>

namespace rstep {

/// Which side of the robot. The value is the index of per-side arrays (left first);
/// sign() gives the side's lateral direction (left = +y).
enum class Side : std::uint8_t { kLeft, kRight };
inline constexpr std::size_t kSideCount = 2;

constexpr std::size_t index(Side side) noexcept { return static_cast<std::size_t>(side); }
/// +1 for the left side (+y), -1 for the right side.
constexpr double sign(Side side) noexcept { return side == Side::kLeft ? 1.0 : -1.0; }
/// The other side.
constexpr Side other(Side side) noexcept {
  return side == Side::kLeft ? Side::kRight : Side::kLeft;
}
/// The same as other() (kept for the planning code's wording).
constexpr Side opposite(Side side) noexcept { return other(side); }

}  // namespace rstep
