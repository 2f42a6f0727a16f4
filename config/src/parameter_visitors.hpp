// Internal to rstep_config: the visitor of the parameter declarations
// (rstep/core/common/parameter_declaration.hpp) that reads YAML.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rstep/config/parameter_text.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "yaml_reader.hpp"

namespace rstep::config::detail {

/// Which keys a file must hold: the engine's parameters may leave any key at its default; a
/// robot description must give every one (but the declared optional numbers).
enum class Keys : std::uint8_t { kOptional, kRequired };

/// Reads the declared keys of a YAML map into the struct; with Keys::kOptional absent keys keep
/// their value. Unknown keys are refused when a map is finished.
class YamlReadVisitor {
 public:
  explicit YamlReadVisitor(MapReader& root, Keys keys = Keys::kOptional)
      : maps_{&root}, keys_(keys) {}

  template <class F>
  void section(std::string_view key, std::string_view /*meaning*/, F&& visit_fields) {
    need(key, "a map");
    std::optional<MapReader> map = current().optionalMap(key);
    if (!map) return;
    maps_.push_back(&*map);
    visit_fields();
    maps_.pop_back();
    map->finish();
  }
  void number(const Field& f, double& value) {
    need(f.key, "a number (" + unitOf(f) + ")");
    current().set(f.key, f.unit, value);
  }
  void optionalNumber(const Field& f, std::optional<double>& value) {
    value = current().optionalNumber(f.key, f.unit);
  }
  void integer(const Field& f, int& value) {
    need(f.key, "an integer (" + unitOf(f) + ")");
    current().set(f.key, f.unit, value);
  }
  void numbers(const Field& f, Numbers values) {
    need(f.key, "a list of " + std::to_string(values.size) + " numbers (" + unitOf(f) + ")");
    current().set(f.key, f.unit, values.data, values.size, values.stride);
  }
  void point(const Field& f, Numbers values) { numbers(f, values); }
  void text(std::string_view key, std::string_view, std::string& value) {
    need(key, "a text");
    current().set(key, value);
  }
  void flag(std::string_view key, std::string_view, bool& value) {
    need(key, "true or false");
    current().set(key, value);
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view, E& value,
              const std::array<std::string_view, N>& names) {
    need(key, listChoices(names.data(), N));
    const int index = current().choice(key, names.data(), N);
    if (index >= 0) value = static_cast<E>(index);
  }

 private:
  static std::string unitOf(const Field& f) { return f.unit.empty() ? "-" : std::string(f.unit); }
  void need(std::string_view key, const std::string& what) {
    if (keys_ == Keys::kRequired) current().need(key, what);
  }
  MapReader& current() { return *maps_.back(); }
  std::vector<MapReader*> maps_;
  Keys keys_;
};

}  // namespace rstep::config::detail
