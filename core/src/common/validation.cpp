// The shared parameter checks (validation.hpp): thin names for the declarations' one check
// (parameter_declaration.hpp), so that every refusal has the same wording.
#include "rstep/core/common/validation.hpp"

#include "rstep/core/common/parameter_declaration.hpp"

namespace rstep {

Error valueError(std::string_view name, double value, std::string_view allowed) {
  return Error{std::string(name), formatValue(value), std::string(allowed)};
}

std::optional<Error> checkPositive(std::string_view name, double value, std::string_view unit) {
  return checkNumber(name, value, Range::positive(), unit);
}

std::optional<Error> checkNonNegative(std::string_view name, double value, std::string_view unit) {
  return checkNumber(name, value, Range::nonNegative(), unit);
}

std::optional<Error> checkInRange(std::string_view name, double value, double lo, double hi,
                                  std::string_view unit) {
  return checkNumber(name, value, Range::closed(lo, hi), unit);
}

}  // namespace rstep
