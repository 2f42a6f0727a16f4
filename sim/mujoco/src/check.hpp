// Range checks of the options (internal): one message format for every "mujoco.*" option.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/parameter_declaration.hpp"

namespace rstep::mujoco::detail {

/// nullopt if value is finite and in [lo, hi] (or (lo, hi] if lo_open), else the core's refusal
/// (rstep::checkNumber) naming "mujoco.<name>", the value and the range with its unit.
inline std::optional<Error> checkRange(const std::string& name, double value, double lo, double hi,
                                       bool lo_open, const char* unit) {
  const std::string_view u(unit);
  return checkNumber("mujoco." + name, value, Range{lo, hi, lo_open, false, {}},
                     u == "1" ? std::string_view() : u);
}

}  // namespace rstep::mujoco::detail
