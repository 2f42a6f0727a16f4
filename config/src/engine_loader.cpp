#include "rstep/config/engine_loader.hpp"

#include "parameter_visitors.hpp"
#include "yaml_reader.hpp"

namespace rstep::config {
namespace {

using detail::Failure;
using detail::MapReader;
using detail::Source;

EngineParameters readEngine(MapReader root) {
  EngineParameters p;
  detail::YamlReadVisitor reader(root);
  visit(p, reader);
  root.finish();
  return p;
}

}  // namespace

Expected<EngineParameters> parseEngineParameters(std::string_view yaml, std::string_view source) {
  const Source src(source);
  YAML::Node root;
  if (auto e = detail::loadYaml(yaml, source, root)) return *e;
  try {
    if (root.IsNull()) return EngineParameters{};  // an empty file: every default
    EngineParameters parameters = readEngine(MapReader(src, root, ""));
    if (auto e = validate(parameters)) {
      const YAML::Node node = detail::nodeOf(root, e->parameter);
      if (node != root) e->value += " (" + src.where(node) + ")";
      return *e;
    }
    return parameters;
  } catch (const Failure& failure) {
    return failure.error;
  } catch (const YAML::Exception& e) {
    return Error{"file", std::string(source),
                 "could not be read as engine parameters (" + e.msg + ")"};
  }
}

std::string engineParametersYaml(const EngineParameters& parameters) {
  return "# The walking engine's parameters as `rstep config --defaults` (the library defaults)\n"
         "# or `rstep config --print FILE` writes them. Units SI. Every key is optional (an\n"
         "# absent key keeps the library default); an unknown key is refused. docs/parameters.md\n"
         "# gives each one's allowed values.\n" +
         declaredYaml(parameters);
}

std::string engineParametersMarkdown() {
  EngineParameters p;
  MarkdownVisitor tables;  // visit() names each part's section itself
  visit(p, tables);
  return tables.text();
}

Expected<EngineParameters> loadEngineParameters(const std::filesystem::path& path) {
  auto text = detail::readTextFile(path);
  if (!text) return text.error();
  return parseEngineParameters(*text, path.string());
}

}  // namespace rstep::config
