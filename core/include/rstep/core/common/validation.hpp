// The checks every parameter validation uses: one wording for each kind of range, so that
// every refusal reads "<name> = <value>: must be finite and > 0 (unit)" and the like.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "rstep/core/common/expected.hpp"

namespace rstep {

/// The refusal of a number with its own wording of what is allowed.
Error valueError(std::string_view name, double value, std::string_view allowed);
/// "must be finite and > 0 (unit)" unless value > 0.
std::optional<Error> checkPositive(std::string_view name, double value, std::string_view unit);
/// "must be finite and >= 0 (unit)" unless value >= 0.
std::optional<Error> checkNonNegative(std::string_view name, double value, std::string_view unit);
/// "must be finite and in [lo, hi] (unit)" unless lo <= value <= hi.
std::optional<Error> checkInRange(std::string_view name, double value, double lo, double hi,
                                  std::string_view unit);

}  // namespace rstep
