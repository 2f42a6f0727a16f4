// Seeds of the items of a campaign (trials, envelope cells), each a function of the campaign's
// seed and the item's index only, so that results do not depend on which thread or rank ran it.
#pragma once

#include <cstdint>

namespace rstep::experiments {

/// SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t splitMix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// The seed of item `index` of a campaign seeded with `seed`.
constexpr std::uint64_t derivedSeed(std::uint64_t seed, std::uint64_t index) noexcept {
  return splitMix64(splitMix64(seed) ^ index);
}

}  // namespace rstep::experiments
