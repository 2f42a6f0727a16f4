// Errors reported at initialisation, and a value-or-error result type.
//
// Only initialisation code (gain computation, configuration checks) returns these: they hold
// std::string and may allocate. Nothing that runs per control frame creates an Error.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace rstep {

/// A refused parameter: its name, the value it had, and what is allowed.
struct Error {
  std::string parameter;  ///< dotted name as in docs/parameters.md, e.g. "preview.zc"
  std::string value;      ///< the offending value, printed
  std::string allowed;    ///< what is allowed, e.g. "> 0 (m)"

  /// "preview.zc = -0.1: must be > 0 (m)"
  [[nodiscard]] std::string message() const { return parameter + " = " + value + ": " + allowed; }
};

/// Formats a double for error messages with enough digits to be unambiguous.
std::string formatValue(double value);

/// Holds either a T or the Error that prevented computing it.
template <class T>
class Expected {
 public:
  Expected(T value) : storage_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : storage_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool hasValue() const { return storage_.index() == 0; }
  explicit operator bool() const { return hasValue(); }

  T& value() & { return std::get<0>(storage_); }
  const T& value() const& { return std::get<0>(storage_); }
  T&& value() && { return std::get<0>(std::move(storage_)); }
  [[nodiscard]] const Error& error() const { return std::get<1>(storage_); }

  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Error> storage_;
};

}  // namespace rstep
