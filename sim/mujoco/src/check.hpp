// Range checks of the options (internal): one message format for every "mujoco.*" option.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "rstep/core/expected.hpp"

namespace rstep::mujoco::detail {

/// nullopt if value is finite and in [lo, hi] (or (lo, hi] if lo_open), else an Error naming
/// "mujoco.<name>", the value and the range with its unit.
inline std::optional<Error> checkRange(const std::string& name, double value, double lo, double hi,
                                       bool lo_open, const char* unit) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (ok) return std::nullopt;
  return Error{"mujoco." + name, formatValue(value),
               std::string("must be in ") + (lo_open ? "(" : "[") + formatValue(lo) + ", " +
                   formatValue(hi) + "] (" + unit + ")"};
}

}  // namespace rstep::mujoco::detail
