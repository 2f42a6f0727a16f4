// Visitors of the parameter declarations (rstep/core/common/parameter_declaration.hpp) that write
// text: the parameters as YAML (every key, its value, unit and meaning) and the docs' tables
// (key, unit, default, allowed values, meaning). For any struct with a visit().
#pragma once

#include <array>
#include <charconv>
#include <string>
#include <string_view>

#include "rstep/core/common/parameter_declaration.hpp"

namespace rstep::config {

/// The shortest text that reads back as the same double ("0.3", "1e-10", "100").
inline std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

inline std::string listOf(const Numbers& values) {
  std::string text = "[";
  for (int i = 0; i < values.size; ++i) text.append(i ? ", " : "").append(shortest(values[i]));
  return text + "]";
}

/// Writes every declared key with its value, unit and meaning as a YAML comment.
class YamlWriteVisitor {
 public:
  template <class F>
  void section(std::string_view key, std::string_view meaning, F&& visit_fields) {
    line(std::string(key) + ":", std::string(meaning));
    indent_ += 2;
    visit_fields();
    indent_ -= 2;
  }
  void number(const Field& f, double& value) { entry(f, shortest(value)); }
  void integer(const Field& f, int& value) { entry(f, std::to_string(value)); }
  void numbers(const Field& f, Numbers values) { entry(f, listOf(values)); }
  void flag(std::string_view key, std::string_view meaning, bool& value) {
    line(std::string(key) + ": " + (value ? "true" : "false"), std::string(meaning));
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view meaning, E& value,
              const std::array<std::string_view, N>& names) {
    std::string options;
    for (std::size_t i = 0; i < N; ++i) options.append(i ? " | " : "").append(names[i]);
    line(std::string(key) + ": " + std::string(names[static_cast<std::size_t>(value)]),
         options + ": " + std::string(meaning));
  }

  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  void entry(const Field& f, const std::string& value) {
    std::string comment(f.unit);
    if (!comment.empty()) comment += ", ";
    line(std::string(f.key) + ": " + value, comment.append(f.meaning));
  }
  void line(const std::string& content, const std::string& comment) {
    std::string out(static_cast<std::size_t>(indent_), ' ');
    out += content;
    if (out.size() < 30) out.resize(30, ' ');
    text_.append(out).append("  # ").append(comment).append("\n");
  }

  int indent_ = 0;
  std::string text_;
};

/// Writes a Markdown table per section: key, unit, default, allowed values, meaning.
class MarkdownVisitor {
 public:
  template <class F>
  void section(std::string_view key, std::string_view meaning, F&& visit_fields) {
    text_.append("### `").append(key).append("`: ").append(meaning).append("\n\n");
    text_.append("| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n");
    prefix_ = std::string(key) + ".";
    visit_fields();
    text_.append("\n");
  }
  void number(const Field& f, double& value) { row(f, shortest(value), false); }
  void integer(const Field& f, int& value) { row(f, std::to_string(value), true); }
  void numbers(const Field& f, Numbers values) { row(f, listOf(values), false); }
  void flag(std::string_view key, std::string_view meaning, bool& value) {
    cells(key, "-", value ? "true" : "false", "true, false", meaning);
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::string_view meaning, E& value,
              const std::array<std::string_view, N>& names) {
    std::string options;
    for (std::size_t i = 0; i < N; ++i) options.append(i ? ", " : "").append(names[i]);
    cells(key, "-", std::string(names[static_cast<std::size_t>(value)]), options, meaning);
  }

  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  void row(const Field& f, const std::string& value, bool integer) {
    std::string allowed = describe(f.range, integer);
    if (allowed.empty()) allowed = "finite";
    if (!f.range.note.empty()) allowed.append(" (").append(f.range.note).append(")");
    cells(f.key, f.unit.empty() ? "-" : std::string(f.unit), value, allowed, f.meaning);
  }
  void cells(std::string_view key, const std::string& unit, const std::string& value,
             const std::string& allowed, std::string_view meaning) {
    text_.append("| `").append(prefix_).append(key).append("` | ").append(unit).append(" | ");
    text_.append(value).append(" | ").append(allowed).append(" | ").append(meaning).append(" |\n");
  }

  std::string prefix_;
  std::string text_;
};

/// The YAML text of a struct's declared fields (a copy is visited).
template <class P>
std::string declaredYaml(const P& parameters) {
  P copy = parameters;
  YamlWriteVisitor writer;
  visit(copy, writer);
  return writer.text();
}

/// The Markdown table of a struct's declared fields, its keys under `prefix` ("mujoco").
template <class P>
std::string declaredTable(const P& parameters, std::string_view prefix, std::string_view meaning) {
  P copy = parameters;
  MarkdownVisitor tables;
  tables.section(prefix, meaning, [&] { visit(copy, tables); });
  return tables.text();
}

}  // namespace rstep::config
