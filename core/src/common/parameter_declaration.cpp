// Validation from the declarations (parameter_declaration.hpp).
#include "rstep/core/common/parameter_declaration.hpp"

#include <cmath>

namespace rstep {

bool Range::contains(double value) const noexcept {
  if (!std::isfinite(value)) return false;
  if (lo_open ? !(value > lo) : !(value >= lo)) return false;
  return hi_open ? value < hi : value <= hi;
}

std::string describe(const Range& r, bool integer) {
  const bool has_lo = std::isfinite(r.lo);
  const bool has_hi = std::isfinite(r.hi);
  std::string text;
  if (has_lo && has_hi) {
    if (integer) return "in " + formatValue(r.lo) + ".." + formatValue(r.hi);
    text = "in ";
    text += r.lo_open ? '(' : '[';
    text.append(formatValue(r.lo)).append(", ").append(formatValue(r.hi));
    text += r.hi_open ? ')' : ']';
  } else if (has_lo) {
    text = (r.lo_open ? "> " : ">= ") + formatValue(r.lo);
  } else if (has_hi) {
    text = (r.hi_open ? "< " : "<= ") + formatValue(r.hi);
  }
  return text;
}

std::optional<Error> checkNumber(std::string_view name, double value, const Range& range,
                                 std::string_view unit, bool integer) {
  if (range.contains(value)) return std::nullopt;
  std::string allowed(integer ? "must be an integer" : "must be finite");
  const std::string bounds = describe(range, integer);
  if (!bounds.empty()) allowed.append(integer ? " " : " and ").append(bounds);
  if (!unit.empty() || !range.note.empty()) {
    allowed.append(" (").append(unit);
    if (!unit.empty() && !range.note.empty()) allowed.append("; ");
    allowed.append(range.note).append(")");
  }
  return Error{std::string(name), formatValue(value), allowed};
}

std::string formatPoint(const Numbers& values) {
  std::string text = "(";
  for (int i = 0; i < values.size; ++i) text.append(i ? ", " : "").append(formatValue(values[i]));
  return text + ")";
}

std::string listChoices(const std::string_view* names, std::size_t count) {
  std::string text = "one of ";
  for (std::size_t i = 0; i < count; ++i) text.append(i ? ", " : "").append(names[i]);
  return text;
}

std::string DeclaredRangeCheck::name(std::string_view key) const {
  std::string out;
  for (std::string_view part : path_) {
    if (part.empty()) continue;
    out.append(out.empty() ? "" : ".").append(part);
  }
  return out.append(out.empty() ? "" : ".").append(key);
}

void DeclaredRangeCheck::number(const Field& f, double& value) {
  if (!error) error = checkNumber(name(f.key), value, f.range, f.unit);
}

void DeclaredRangeCheck::integer(const Field& f, int& value) {
  if (!error) error = checkNumber(name(f.key), value, f.range, f.unit, true);
}

void DeclaredRangeCheck::numbers(const Field& f, Numbers values) {
  for (int i = 0; i < values.size && !error; ++i) {
    std::string key(f.key);
    key.append("[").append(std::to_string(i)).append("]");
    error = checkNumber(name(key), values[i], f.range, f.unit);
  }
}

void DeclaredRangeCheck::point(const Field& f, Numbers values) {
  for (int i = 0; i < values.size && !error; ++i) {
    if (auto e = checkNumber(name(f.key), values[i], f.range, f.unit)) {
      e->value = formatPoint(values);
      error = std::move(e);
    }
  }
}

void DeclaredRangeCheck::optionalNumber(const Field& f, std::optional<double>& value) {
  if (value && !error) error = checkNumber(name(f.key), *value, f.range, f.unit);
}

}  // namespace rstep
