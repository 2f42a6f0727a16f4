// A future step as Algorithm 1 sees it: what the planner hands the step modifier.
#pragma once

#include <array>
#include <cstdint>

namespace rstep {

/// A future step as the step modifier sees it.
struct PlannedStep {
  std::int64_t id = 0;                     ///< stable identity of the step while it is planned
  std::int64_t begin_frame = 0;            ///< T_k: the frame from which its reference ZMP applies
  std::array<bool, 2> veto{false, false};  ///< (x, y): the caller forbids modifying it now
};

}  // namespace rstep
