// Visitors of the parameter declarations (rstep/core/common/parameter_declaration.hpp) that write
// text: the parameters as YAML (every key, its value, unit and meaning) and the docs' tables
// (key, unit, default, allowed values, meaning). For any struct with a visit().
#pragma once

#include <array>
#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rstep/core/common/parameter_declaration.hpp"

namespace rstep::config {

/// The shortest text that reads back as the same double ("0.3", "1e-10", "100").
inline std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// A text as a double-quoted YAML scalar.
inline std::string yamlQuoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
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
  void point(const Field& f, Numbers values) { entry(f, listOf(values)); }
  void optionalNumber(const Field& f, std::optional<double>& value) {
    if (value) entry(f, shortest(*value));
  }
  void flag(std::string_view key, std::string_view meaning, bool& value) {
    line(std::string(key) + ": " + (value ? "true" : "false"), std::string(meaning));
  }
  void text(std::string_view key, std::string_view meaning, std::string& value) {
    line(std::string(key) + ": " + yamlQuoted(value), std::string(meaning));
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
    if (!comment.empty()) {
      if (out.size() < 30) out.resize(30, ' ');
      out.append("  # ").append(comment);
    }
    text_.append(out).append("\n");
  }

  int indent_ = 0;
  std::string text_;
};

/// Writes a Markdown table per section (key, unit, default, allowed values, meaning), a nested
/// section's under its dotted key. Defaults::kNone leaves out the default column, for a file
/// whose every value is its own (the robot description); its top-level keys get a table of
/// their own titled `top_title`.
class MarkdownVisitor {
 public:
  enum class Defaults : std::uint8_t { kShown, kNone };
  explicit MarkdownVisitor(Defaults defaults = Defaults::kShown, std::string top_title = {})
      : defaults_(defaults) {
    tables_.push_back({std::move(top_title), {}});
  }

  template <class F>
  void section(std::string_view key, std::string_view meaning, F&& visit_fields) {
    path_.emplace_back(key);
    open(meaning);
    visit_fields();
    open_.pop_back();
    path_.pop_back();
  }
  /// A repeated section (visitEach) as one table, `placeholder` standing for the names.
  template <class F>
  void each(std::string_view key, std::string_view meaning, const std::string_view* names,
            std::size_t count, std::string_view placeholder, F&& visit_fields) {
    std::string title(meaning);
    title.append("; `").append(placeholder).append("` is one of ");
    for (std::size_t i = 0; i < count; ++i) title.append(i ? ", " : "").append(names[i]);
    path_.emplace_back(key);
    section(placeholder, title, [&] { visit_fields(std::size_t{0}); });
    path_.pop_back();
  }
  void number(const Field& f, double& value) { row(f, shortest(value), describe(f.range, false)); }
  void integer(const Field& f, int& value) {
    row(f, std::to_string(value), describe(f.range, true));
  }
  void numbers(const Field& f, Numbers values) { row(f, listOf(values), describe(f.range, false)); }
  void point(const Field& f, Numbers values) { numbers(f, values); }
  void optionalNumber(const Field& f, std::optional<double>& value) {
    const std::string allowed = describe(f.range, false);
    row(f, value ? shortest(*value) : "-", (allowed.empty() ? "finite" : allowed) + ", or absent");
  }
  void text(std::string_view key, std::string_view meaning, std::string& value) {
    cells(key, "-", value, "a text", meaning);
  }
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

  /// The tables with rows, in the order their sections were declared.
  [[nodiscard]] std::string text() const {
    std::string out;
    for (const Table& t : tables_) {
      if (t.rows.empty()) continue;
      out.append("### ").append(t.title).append("\n\n");
      out.append(defaults_ == Defaults::kShown
                     ? "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n"
                     : "| key | unit | allowed | meaning |\n|---|---|---|---|\n");
      out.append(t.rows).append("\n");
    }
    return out;
  }

 private:
  struct Table {
    std::string title;
    std::string rows;
  };

  void open(std::string_view meaning) {
    std::string key = prefix();
    key.pop_back();  // its trailing dot
    tables_.push_back({"`" + key + "`: " + std::string(meaning), {}});
    open_.push_back(tables_.size() - 1);
  }
  [[nodiscard]] std::string prefix() const {
    std::string out;
    for (const std::string& part : path_) out.append(part).append(".");
    return out;
  }
  void row(const Field& f, const std::string& value, std::string allowed) {
    if (allowed.empty()) allowed = "finite";
    if (!f.range.note.empty()) allowed.append(" (").append(f.range.note).append(")");
    cells(f.key, f.unit.empty() ? "-" : std::string(f.unit), value, allowed, f.meaning);
  }
  void cells(std::string_view key, const std::string& unit, const std::string& value,
             const std::string& allowed, std::string_view meaning) {
    std::string& rows = tables_[open_.empty() ? 0 : open_.back()].rows;
    rows.append("| `").append(prefix()).append(key).append("` | ").append(unit).append(" | ");
    if (defaults_ == Defaults::kShown) rows.append(value).append(" | ");
    rows.append(allowed).append(" | ").append(meaning).append(" |\n");
  }

  Defaults defaults_;
  std::vector<Table> tables_;      // [0]: the top-level keys
  std::vector<std::size_t> open_;  // the tables of the sections being visited
  std::vector<std::string> path_;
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
