// Running the rstep program (RSTEP_BINARY) from a test through the shell, and reading what it
// wrote: files, lines, and a tiny JSON reader.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "temp_dir.hpp"

namespace rstep::test {

namespace fs = std::filesystem;

// The published example's ZMP reference in the shared data (../shared), when it is there.
inline const std::string kPublishedFile = RSTEP_SHARED_DIR "/data/lipm_example/zmp_ref.csv";

// A PATH without gnuplot (and without anything else: rstep needs nothing from PATH).
inline const std::string kNoGnuplot = "PATH=/nonexistent-rstep-test ";

inline std::string quote(const std::string& word) {
  std::string out = "'";
  for (const char ch : word) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

inline std::string readFile(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) out.push_back(line);
  return out;
}

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

// Runs `rstep <arguments>` (arguments as shell words), with `environment` assignments first.
inline Outcome rstep(const std::string& arguments, const std::string& environment = "") {
  const TempDir capture;
  const fs::path out = capture / "stdout", err = capture / "stderr";
  const std::string command = environment + quote(RSTEP_BINARY) + " " + arguments + " >" +
                              quote(out.string()) + " 2>" + quote(err.string());
  const int status = std::system(command.c_str());
  Outcome run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = readFile(out);
  run.err = readFile(err);
  return run;
}

// ---------------------------------------------------------------------------------------------
// A tiny JSON reader, enough to check what rstep writes (objects, arrays, numbers, strings).

struct Json {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  double number = 0;
  std::string string;
  std::vector<Json> items;        // array elements, or object values
  std::vector<std::string> keys;  // object keys, parallel to items

  [[nodiscard]] const Json* find(const std::string& key) const {
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == key) return &items[i];
    }
    return nullptr;
  }
  const Json& operator[](const std::string& key) const {
    static const Json missing;
    const Json* j = find(key);
    return j ? *j : missing;
  }
};

class JsonReader {
 public:
  explicit JsonReader(std::string text) : text_(std::move(text)) {}

  // The document, or nothing (with `error()` set) when it is not valid JSON.
  std::optional<Json> read() {
    Json j;
    if (!value(j)) return std::nullopt;
    skip();
    if (pos_ != text_.size()) {
      fail("trailing text");
      return std::nullopt;
    }
    return j;
  }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  bool fail(const std::string& what) {
    error_ = what + " at offset " + std::to_string(pos_);
    return false;
  }
  void skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool eat(char ch) {
    skip();
    if (pos_ >= text_.size() || text_[pos_] != ch) return false;
    ++pos_;
    return true;
  }
  bool literal(const std::string& word) {
    if (text_.compare(pos_, word.size(), word) != 0) return false;
    pos_ += word.size();
    return true;
  }
  bool string(std::string& out) {
    if (!eat('"')) return fail("expected a string");
    for (; pos_ < text_.size() && text_[pos_] != '"'; ++pos_) {
      if (text_[pos_] != '\\') {
        out += text_[pos_];
      } else if (++pos_ < text_.size() && text_[pos_] == 'u') {
        // rstep escapes only control characters this way
        out += static_cast<char>(std::stoi(text_.substr(pos_ + 1, 4), nullptr, 16));
        pos_ += 4;
      } else if (pos_ < text_.size()) {
        const char e = text_[pos_];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
      }
    }
    return eat('"') || fail("unterminated string");
  }
  bool container(Json& j, bool object) {
    j.kind = object ? Json::kObject : Json::kArray;
    ++pos_;
    if (eat(object ? '}' : ']')) return true;
    do {
      if (object) {
        j.keys.emplace_back();
        if (!string(j.keys.back())) return false;
        if (!eat(':')) return fail("expected ':'");
      }
      j.items.emplace_back();
      if (!value(j.items.back())) return false;
    } while (eat(','));
    return eat(object ? '}' : ']') || fail("unclosed object or array");
  }
  bool value(Json& j) {
    skip();
    if (pos_ >= text_.size()) return fail("end of text");
    const char ch = text_[pos_];
    if (ch == '{' || ch == '[') return container(j, ch == '{');
    if (ch == '"') {
      j.kind = Json::kString;
      return string(j.string);
    }
    if (literal("null")) return true;
    for (const bool value : {true, false}) {  // number: 1 for true, 0 for false
      if (literal(value ? "true" : "false")) {
        j.kind = Json::kBool;
        j.number = value ? 1 : 0;
        return true;
      }
    }
    const char* begin = text_.c_str() + pos_;
    char* end = nullptr;
    j.number = std::strtod(begin, &end);
    if (end == begin) return fail("bad value");
    j.kind = Json::kNumber;
    pos_ += static_cast<std::size_t>(end - begin);
    return true;
  }

  std::string text_;
  std::size_t pos_ = 0;
  std::string error_;
};

inline Json parseJson(const std::string& text) {
  JsonReader reader(text);
  auto j = reader.read();
  if (!j) ADD_FAILURE() << "not JSON: " << reader.error() << "\n" << text.substr(0, 400);
  return j.value_or(Json{});
}

// Every element an array of `width` numbers.
inline void expectRowsOf(const Json& j, std::size_t rows, std::size_t width,
                         const std::string& name) {
  ASSERT_EQ(j.kind, Json::kArray) << name;
  ASSERT_EQ(j.items.size(), rows) << name;
  for (const Json& row : j.items) {
    ASSERT_EQ(row.kind, Json::kArray) << name;
    ASSERT_EQ(row.items.size(), width) << name;
    for (const Json& v : row.items) EXPECT_EQ(v.kind, Json::kNumber) << name;
  }
}

// Runs `rstep <command> <case> --out <out>` for every case: each exits with 2, says on one line
// of stderr what it names, and writes nothing at `out`.
inline void expectRefused(const std::string& command,
                          const std::vector<std::pair<std::string, std::string>>& cases,
                          const fs::path& out) {
  for (const auto& [args, named] : cases) {
    const Outcome r = rstep(command + " " + args + " --out " + quote(out));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output written for " << args;
  }
}

}  // namespace rstep::test
