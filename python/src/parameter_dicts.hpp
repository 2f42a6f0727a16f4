// Dicts read and written by visitors of the parameter declarations
// (rstep/core/common/parameter_declaration.hpp): every key, check and message is the parameter
// file's. Internal to the Python module.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "rstep/core/common/parameter_declaration.hpp"

namespace rstep::python {

inline std::string shown(const py::handle& value) { return py::repr(value).cast<std::string>(); }

/// Reads the declared keys of nested dicts into the struct; absent keys keep their value,
/// unknown keys are refused ("<name> = (unknown key): unknown key; allowed here: ...").
class DictReadVisitor {
 public:
  DictReadVisitor(const py::dict& root, std::string prefix) {
    levels_.push_back({root, std::move(prefix), {}});
  }

  template <class F>
  void section(std::string_view key, std::string_view /*meaning*/, F&& visit_fields) {
    const py::object child = take(key);
    if (!child) return;
    if (!py::isinstance<py::dict>(child)) {
      throw py::value_error(Error{name(key), shown(child), "must be a dict"}.message());
    }
    levels_.push_back({child.cast<py::dict>(), name(key), {}});
    visit_fields();
    finish();
    levels_.pop_back();
  }
  void number(const Field& f, double& value) {
    if (const py::object v = take(f.key)) value = toNumber(v, name(f.key), f.unit);
  }
  void integer(const Field& f, int& value) {
    const py::object v = take(f.key);
    if (!v) return;
    if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v)) {
      throw py::value_error(Error{name(f.key), shown(v), "must be an integer"}.message());
    }
    const auto n = v.cast<long long>();
    if (n < -1000000000LL || n > 1000000000LL) {
      throw py::value_error(Error{name(f.key), shown(v), "must be an integer"}.message());
    }
    value = static_cast<int>(n);
  }
  void numbers(const Field& f, Numbers values) {
    const py::object v = take(f.key);
    if (!v) return;
    const std::string n = name(f.key);
    if (py::isinstance<py::str>(v) || !py::isinstance<py::sequence>(v) ||
        py::len(v) != static_cast<std::size_t>(values.size)) {
      throw py::value_error(Error{n, shown(v),
                                  "must be a list of " + std::to_string(values.size) +
                                      " numbers (" + std::string(f.unit.empty() ? "-" : f.unit) +
                                      ")"}
                                .message());
    }
    const auto list = v.cast<py::sequence>();
    for (int i = 0; i < values.size; ++i) {
      values[i] =
          toNumber(list[static_cast<std::size_t>(i)], n + "[" + std::to_string(i) + "]", f.unit);
    }
  }
  void flag(std::string_view key, std::string_view, bool& value) {
    const py::object v = take(key);
    if (!v) return;
    if (!py::isinstance<py::bool_>(v)) {
      throw py::value_error(Error{name(key), shown(v), "must be True or False"}.message());
    }
    value = v.cast<bool>();
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view, E& value,
              const std::array<std::string_view, N>& names) {
    const py::object v = take(key);
    if (!v) return;
    if (py::isinstance<py::str>(v)) {
      const auto text = v.cast<std::string>();
      for (std::size_t i = 0; i < N; ++i) {
        if (text == names[i]) {
          value = static_cast<E>(i);
          return;
        }
      }
    }
    throw py::value_error(
        Error{name(key), shown(v), "must be " + listChoices(names.data(), N)}.message());
  }

  /// Refuses the keys of the current dict that were not read.
  void finish() const {
    const Level& level = levels_.back();
    for (const auto& [key, value] : level.dict) {
      const auto text = py::str(key).cast<std::string>();
      bool known = false;
      for (const std::string& s : level.seen) known = known || s == text;
      if (known) continue;
      std::string allowed = "unknown key; allowed here: ";
      for (std::size_t i = 0; i < level.seen.size(); ++i) {
        allowed += (i ? ", " : "") + level.seen[i];
      }
      throw py::value_error(Error{name(text), "(unknown key)", allowed}.message());
    }
  }

 private:
  struct Level {
    py::dict dict;
    std::string name;
    std::vector<std::string> seen;
  };

  [[nodiscard]] std::string name(std::string_view key) const {
    const std::string& prefix = levels_.back().name;
    return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
  }
  // The value of a key of the current dict (null when absent); the key counts as known.
  py::object take(std::string_view key) {
    Level& level = levels_.back();
    level.seen.emplace_back(key);
    const py::str k{std::string(key)};
    return level.dict.contains(k) ? py::reinterpret_borrow<py::object>(level.dict[k])
                                  : py::object();
  }
  static double toNumber(const py::handle& v, const std::string& name, std::string_view unit) {
    if (!py::isinstance<py::bool_>(v) && !py::isinstance<py::str>(v)) {
      try {
        return v.cast<double>();
      } catch (const py::cast_error&) {
      }
    }
    throw py::value_error(
        Error{name, shown(v), "must be a number (" + std::string(unit) + ")"}.message());
  }

  std::vector<Level> levels_;
};

/// Writes the declared keys into nested dicts (numbers as float, lists, choices by name).
class DictWriteVisitor {
 public:
  DictWriteVisitor() { dicts_.emplace_back(); }

  template <class F>
  void section(std::string_view key, std::string_view /*meaning*/, F&& visit_fields) {
    dicts_.emplace_back();
    visit_fields();
    py::dict done = dicts_.back();
    dicts_.pop_back();
    put(key, done);
  }
  void number(const Field& f, double& value) { put(f.key, py::float_(value)); }
  void integer(const Field& f, int& value) { put(f.key, py::int_(value)); }
  void numbers(const Field& f, Numbers values) {
    py::list list;
    for (int i = 0; i < values.size; ++i) list.append(values[i]);
    put(f.key, list);
  }
  void flag(std::string_view key, std::string_view, bool& value) { put(key, py::bool_(value)); }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view, E& value,
              const std::array<std::string_view, N>& names) {
    put(key, py::str(std::string(names[static_cast<std::size_t>(value)])));
  }

  [[nodiscard]] py::dict result() const { return dicts_.front(); }

 private:
  void put(std::string_view key, const py::object& value) {
    dicts_.back()[py::str(std::string(key))] = value;
  }
  std::vector<py::dict> dicts_;
};

/// A declared struct from a dict (absent keys: `defaults`' values), keys named "<prefix>.<key>"
/// in errors; the struct's own validate() is the caller's.
template <class P>
P readDeclared(const py::dict& dict, std::string_view prefix, P defaults = {}) {
  DictReadVisitor reader(dict, std::string(prefix));
  visit(defaults, reader);
  reader.finish();
  return defaults;
}

/// A declared struct as a dict.
template <class P>
py::dict declaredDict(const P& parameters) {
  P copy = parameters;  // visit() takes the fields by reference
  DictWriteVisitor writer;
  visit(copy, writer);
  return writer.result();
}

}  // namespace rstep::python
