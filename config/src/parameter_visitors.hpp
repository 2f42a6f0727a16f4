// Internal to rstep_config: the visitor of the parameter declarations
// (rstep/core/common/parameter_declaration.hpp) that reads YAML.
#pragma once

#include <charconv>
#include <string>
#include <string_view>
#include <vector>

#include "rstep/config/parameter_text.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "yaml_reader.hpp"

namespace rstep::config::detail {

/// Reads the declared keys of a YAML map into the struct; absent keys keep their value, unknown
/// keys are refused when a map is finished.
class YamlReadVisitor {
 public:
  explicit YamlReadVisitor(MapReader& root) : maps_{&root} {}

  template <class F>
  void section(std::string_view key, std::string_view /*meaning*/, F&& visit_fields) {
    std::optional<MapReader> map = current().optionalMap(key);
    if (!map) return;
    maps_.push_back(&*map);
    visit_fields();
    maps_.pop_back();
    map->finish();
  }
  void number(const Field& f, double& value) { current().set(f.key, f.unit, value); }
  void integer(const Field& f, int& value) { current().set(f.key, f.unit, value); }
  void numbers(const Field& f, Numbers values) {
    current().set(f.key, f.unit, values.data, values.size, values.stride);
  }
  void flag(std::string_view key, std::string_view, bool& value) { current().set(key, value); }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view, E& value,
              const std::array<std::string_view, N>& names) {
    const int index = current().choice(key, names.data(), N);
    if (index >= 0) value = static_cast<E>(index);
  }

 private:
  MapReader& current() { return *maps_.back(); }
  std::vector<MapReader*> maps_;
};

}  // namespace rstep::config::detail
