// The shared parameter checks (validation.hpp).
#include "rstep/core/common/validation.hpp"

#include <cmath>

namespace rstep {

namespace {

Error refused(std::string_view name, double value, std::string_view allowed,
              std::string_view unit) {
  std::string text("must be finite and ");  // appended piece by piece (GCC 12 -Wrestrict)
  text.append(allowed).append(" (").append(unit).append(")");
  return Error{std::string(name), formatValue(value), text};
}

}  // namespace

Error valueError(std::string_view name, double value, std::string_view allowed) {
  return Error{std::string(name), formatValue(value), std::string(allowed)};
}

std::optional<Error> checkPositive(std::string_view name, double value, std::string_view unit) {
  if (std::isfinite(value) && value > 0) return std::nullopt;
  return refused(name, value, "> 0", unit);
}

std::optional<Error> checkNonNegative(std::string_view name, double value, std::string_view unit) {
  if (std::isfinite(value) && value >= 0) return std::nullopt;
  return refused(name, value, ">= 0", unit);
}

std::optional<Error> checkInRange(std::string_view name, double value, double lo, double hi,
                                  std::string_view unit) {
  if (std::isfinite(value) && value >= lo && value <= hi) return std::nullopt;
  std::string allowed("in [");
  allowed.append(formatValue(lo)).append(", ").append(formatValue(hi)).append("]");
  return refused(name, value, allowed, unit);
}

}  // namespace rstep
