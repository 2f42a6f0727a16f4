// Parameters declared once. Each parameter struct has a `visit(parameters, visitor)` next to it
// that lists every field with its key as the YAML file spells it, unit, allowed values and a
// one-line meaning (the default is the struct's initialiser). Validation (here), the YAML
// loader and writer and the generated parameter tables (rstep_config) are visitors of that list.
//
// A visitor provides:
//   section(key, meaning, f)      f() visits the fields of the named part ("preview", ...)
//   number(Field, double&)        a real number
//   integer(Field, int&)          an integer (the range's bounds are integers)
//   numbers(Field, Numbers)       a fixed-length list (std::array, Eigen vector, diagonal),
//                                 each entry checked and named on its own ("ql[2]")
//   flag(key, meaning, bool&)
//   choice(key, meaning, E&, names)  an enum whose values are 0..names.size()-1, by name
// and, for the structs that use them (the robot description):
//   text(key, meaning, std::string&)
//   point(Field, Numbers)         a point or direction, checked and named as a whole
//   optionalNumber(Field, std::optional<double>&)  a number that may be absent
// A repeated section (one map per joint, ...) is declared with visitEach(), which a visitor may
// take whole with each(key, meaning, names, count, placeholder, f) (the docs' tables do).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rstep/core/common/expected.hpp"

namespace rstep {

/// The values a declared number may take: from lo to hi, either end open or infinite. A range
/// may be computed from other fields (visit() sees the values of the struct it visits); `note`
/// then says in words what the bounds are, e.g. ">= 2 foot.inner, <= 2 lateral_distance".
struct Range {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  std::string_view note{};

  static constexpr Range finite(std::string_view note = {}) {
    return {-kInf, kInf, false, false, note};
  }
  static constexpr Range positive(std::string_view note = {}) {
    return {0, kInf, true, false, note};
  }
  static constexpr Range nonNegative(std::string_view note = {}) {
    return {0, kInf, false, false, note};
  }
  /// [lo, hi]
  static constexpr Range closed(double lo, double hi, std::string_view note = {}) {
    return {lo, hi, false, false, note};
  }
  /// (lo, hi]
  static constexpr Range leftOpen(double lo, double hi, std::string_view note = {}) {
    return {lo, hi, true, false, note};
  }
  /// (lo, hi)
  static constexpr Range open(double lo, double hi, std::string_view note = {}) {
    return {lo, hi, true, true, note};
  }
  [[nodiscard]] bool contains(double value) const noexcept;
};

/// One declared field: key (as in the file), unit ("" for a pure number), allowed values and
/// its meaning in a line.
struct Field {
  std::string_view key;
  std::string_view unit;
  Range range;
  std::string_view meaning;
};

/// A fixed-length run of numbers in memory: a std::array, an Eigen vector or a matrix's
/// diagonal (stride size + 1).
struct Numbers {
  double* data = nullptr;
  int size = 0;
  int stride = 1;
  [[nodiscard]] double& operator[](int i) const noexcept { return data[i * stride]; }
};

template <class Array>
Numbers numbersOf(Array& a) noexcept {
  return {a.data(), static_cast<int>(a.size()), 1};
}
template <class Square>
Numbers diagonalOf(Square& m) noexcept {
  return {m.data(), static_cast<int>(m.rows()), static_cast<int>(m.rows()) + 1};
}

/// "(x, y, z)": a point as messages print it.
std::string formatPoint(const Numbers& values);

/// The allowed values in words, as messages and the docs print them: "> 0", "in [0.05, 2]",
/// "in 1..16" (integers); "" for any finite value. The range's note is not included.
std::string describe(const Range& range, bool integer);

/// "<name> = <value>: must be finite and <range> (<unit>; <note>)" unless the range holds it.
std::optional<Error> checkNumber(std::string_view name, double value, const Range& range,
                                 std::string_view unit, bool integer = false);

/// "one of a, b, c" for a choice's names.
std::string listChoices(const std::string_view* names, std::size_t count);

/// The visitor that checks every declared value against its range (and every choice against
/// its names); keeps the first refusal, named with its dotted key.
class DeclaredRangeCheck {
 public:
  explicit DeclaredRangeCheck(std::string_view prefix) { path_.emplace_back(prefix); }

  template <class F>
  void section(std::string_view key, std::string_view /*meaning*/, F&& visit_fields) {
    path_.emplace_back(key);
    visit_fields();
    path_.pop_back();
  }
  void number(const Field& f, double& value);
  void integer(const Field& f, int& value);
  void numbers(const Field& f, Numbers values);
  void point(const Field& f, Numbers values);
  void optionalNumber(const Field& f, std::optional<double>& value);
  void flag(std::string_view, std::string_view, bool&) noexcept {}
  void text(std::string_view, std::string_view, std::string&) noexcept {}
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view, E& value,
              const std::array<std::string_view, N>& names) {
    const auto index = static_cast<std::size_t>(value);
    if (error || index < N) return;
    error = Error{name(key), std::to_string(index), "must be " + listChoices(names.data(), N)};
  }

  std::optional<Error> error;

 private:
  [[nodiscard]] std::string name(std::string_view key) const;
  std::vector<std::string_view> path_;
};

/// Declares the map `key` that holds one section per name (the joints of a chain by joint name,
/// ...), f(i) declaring the fields of the i-th. A visitor with an each() takes the repetition
/// whole (with `placeholder`, e.g. "<Joint>", standing for the names); the others visit a
/// section per name, without a meaning of its own.
template <class V, std::size_t N, class F>
void visitEach(V& v, std::string_view key, std::string_view meaning,
               const std::array<std::string_view, N>& names, std::string_view placeholder, F&& f) {
  if constexpr (requires { v.each(key, meaning, names.data(), N, placeholder, f); }) {
    v.each(key, meaning, names.data(), N, placeholder, f);
  } else {
    v.section(key, meaning, [&] {
      for (std::size_t i = 0; i < N; ++i) v.section(names[i], {}, [&] { f(i); });
    });
  }
}

/// The first declared field of `parameters` outside its range, named "<prefix>.<key>". The
/// checks between fields that no single range expresses stay in each validate().
template <class P>
std::optional<Error> checkDeclared(const P& parameters, std::string_view prefix) {
  P copy = parameters;  // visit() takes the fields by reference, for the loader
  DeclaredRangeCheck check(prefix);
  visit(copy, check);
  return check.error;
}

}  // namespace rstep
