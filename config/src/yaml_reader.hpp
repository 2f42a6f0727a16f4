// Internal to rstep_config: reading YAML maps with errors that name the dotted key, its value
// and line, and what is allowed; unknown keys refused. Used by the robot and engine loaders.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "rstep/core/common/expected.hpp"

namespace rstep::config::detail {

// Thrown by the parser on the first problem, caught in parseRobotDescription: the loader runs
// at initialisation only, where exceptions are fine; nothing escapes this file.
struct Failure {
  Error error;
};

inline std::string dotted(const std::string& prefix, std::string_view key) {
  std::string out = prefix;
  if (!out.empty()) out += '.';
  out += key;
  return out;
}

class Source {
 public:
  explicit Source(std::string_view name) : name_(name) {}

  /// "<source> line N" for a node read from the text.
  [[nodiscard]] std::string where(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null() || mark.line < 0) return name_;
    return name_ + " line " + std::to_string(mark.line + 1);
  }

  /// The scalar (or a short form of the node) and where it is, for messages.
  [[nodiscard]] std::string shown(const YAML::Node& node) const {
    std::string text;
    if (node.IsScalar()) {
      text = "'" + node.Scalar() + "'";
    } else if (node.IsSequence()) {
      text = "a list of " + std::to_string(node.size());
    } else if (node.IsMap()) {
      text = "a map";
    } else {
      text = "(empty)";
    }
    return text + " (" + where(node) + ")";
  }

 private:
  std::string name_;
};

/// Reads one YAML map; remembers the keys read so that finish() can refuse unknown ones.
class MapReader {
 public:
  MapReader(const Source& source, YAML::Node node, std::string name)
      : source_(source), node_(std::move(node)), name_(std::move(name)) {
    if (!node_.IsMap()) {
      throw Failure{
          Error{name_.empty() ? "file" : name_, source_.shown(node_), "must be a map of keys"}};
    }
  }

  [[nodiscard]] const std::string& name() const { return name_; }

  /// Refuses a map without `key` ("(missing)", what it must be, the map's line); the key is
  /// then read with the optional readers below.
  void need(std::string_view key, std::string_view what) const {
    if (lookup(key).IsDefined()) return;
    const std::string parent = name_.empty() ? "the top level" : name_;
    throw Failure{Error{dotted(name_, key), "(missing)",
                        "required: " + std::string(what) + "; missing from " + parent + " (" +
                            source_.where(node_) + ")"}};
  }

  /// The value of an optional key (undefined if absent).
  YAML::Node optional(std::string_view key) {
    seen_.emplace_back(key);
    return lookup(key);
  }

  std::optional<double> optionalNumber(std::string_view key, std::string_view unit) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return std::nullopt;
    return toNumber(child, dotted(name_, key), unit);
  }

  // Optional keys that override a default (the engine parameters): absent keys keep it.
  void set(std::string_view key, std::string_view unit, double& target) {
    if (auto v = optionalNumber(key, unit)) target = *v;
  }
  void set(std::string_view key, std::string_view unit, int& target) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return;
    const double v = toNumber(child, dotted(name_, key), unit);
    if (v != static_cast<double>(static_cast<long long>(v)) || v < -1e9 || v > 1e9) {
      throw Failure{Error{dotted(name_, key), source_.shown(child), "must be an integer"}};
    }
    target = static_cast<int>(v);
  }
  void set(std::string_view key, std::string& target) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return;
    if (!child.IsScalar()) {
      throw Failure{Error{dotted(name_, key), source_.shown(child), "must be a text"}};
    }
    target = child.Scalar();
  }
  void set(std::string_view key, bool& target) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return;
    if (child.IsScalar() && (child.Scalar() == "true" || child.Scalar() == "false")) {
      target = child.Scalar() == "true";
      return;
    }
    throw Failure{Error{dotted(name_, key), source_.shown(child), "must be true or false"}};
  }
  /// An optional list of `size` numbers written to data[i * stride].
  void set(std::string_view key, std::string_view unit, double* data, int size, int stride) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return;
    const std::string name = dotted(name_, key);
    if (!child.IsSequence() || child.size() != static_cast<std::size_t>(size)) {
      throw Failure{Error{name, source_.shown(child),
                          "must be a list of " + std::to_string(size) + " numbers (" +
                              std::string(unit.empty() ? "-" : unit) + ")"}};
    }
    for (int i = 0; i < size; ++i) {
      data[i * stride] =
          toNumber(child[static_cast<std::size_t>(i)], name + "[" + std::to_string(i) + "]", unit);
    }
  }
  /// An optional text that must be one of `choices`; returns its index, or -1 if absent.
  int choice(std::string_view key, const std::string_view* choices, std::size_t count) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return -1;
    std::string allowed = "must be one of";
    for (std::size_t i = 0; i < count; ++i) {
      if (child.IsScalar() && child.Scalar() == choices[i]) return static_cast<int>(i);
      allowed += (i ? ", " : " ") + std::string(choices[i]);
    }
    throw Failure{Error{dotted(name_, key), source_.shown(child), allowed}};
  }
  /// An optional sub-map.
  std::optional<MapReader> optionalMap(std::string_view key) {
    const YAML::Node child = optional(key);
    if (!child.IsDefined()) return std::nullopt;
    return MapReader(source_, child, dotted(name_, key));
  }

  /// Refuses keys that were not read.
  void finish() const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();
      bool known = false;
      for (const std::string& s : seen_) known = known || s == key;
      if (known) continue;
      std::string allowed = "unknown key; allowed here: ";
      for (std::size_t i = 0; i < seen_.size(); ++i) allowed += (i ? ", " : "") + seen_[i];
      throw Failure{Error{dotted(name_, key), "(" + source_.where(entry.first) + ")", allowed}};
    }
  }

 private:
  [[nodiscard]] YAML::Node lookup(std::string_view key) const {
    const YAML::Node& map = node_;  // const: a lookup must never insert
    return map[std::string(key)];
  }

  double toNumber(const YAML::Node& node, const std::string& name, std::string_view unit) const {
    if (node.IsScalar()) {
      std::string text = node.Scalar();
      if (!text.empty() && text.front() == '+') text.erase(0, 1);
      double value = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, value);
      if (ec == std::errc() && ptr == end && !text.empty()) return value;
    }
    throw Failure{Error{name, source_.shown(node), "must be a number (" + std::string(unit) + ")"}};
  }

  const Source& source_;
  YAML::Node node_;
  std::string name_;
  std::vector<std::string> seen_;
};

/// The node of a dotted name (as far as it exists), for the line of a validation error.
// (YAML::Node assignment writes through to the referenced node: reset() rebinds instead.)
inline YAML::Node nodeOf(const YAML::Node& root, const std::string& name) {
  YAML::Node node;
  node.reset(root);
  std::size_t begin = 0;
  while (begin < name.size()) {
    std::size_t end = name.find_first_of(".[", begin);
    if (end == std::string::npos) end = name.size();
    const std::string key = name.substr(begin, end - begin);
    const YAML::Node& map = node;
    if (!map.IsMap() || !map[key].IsDefined()) break;
    node.reset(map[key]);
    if (end < name.size() && name[end] == '[') break;
    begin = end + 1;
  }
  return node;
}

/// Parses YAML text into a node, or the error naming the source, line and column.
inline std::optional<Error> loadYaml(std::string_view yaml, std::string_view source,
                                     YAML::Node& root) {
  try {
    root.reset(YAML::Load(std::string(yaml)));
  } catch (const YAML::Exception& e) {
    std::string where(source);
    if (!e.mark.is_null()) {
      where += " line " + std::to_string(e.mark.line + 1) + ", column " +
               std::to_string(e.mark.column + 1);
    }
    return Error{"file", where, "must be valid YAML (" + e.msg + ")"};
  }
  return std::nullopt;
}

/// The whole file as text, or the error naming it and the system's reason.
inline Expected<std::string> readTextFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int code = errno;
    return Error{"file", path.string(),
                 std::string("must be a readable file (") +
                     (code ? std::strerror(code) : "cannot open") + ")"};
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Error{"file", path.string(), "must be a readable file (read error)"};
  return text.str();
}

}  // namespace rstep::config::detail
