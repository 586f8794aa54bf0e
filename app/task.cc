#include "app/task.h"

#include <yaml-cpp/yaml.h>

#include "app/io.h"
#include "fsa/export.h"
#include "fsa/robustness.h"

namespace agrl::app {

namespace {
std::string Where(const std::string& path, const YAML::Mark& m) {
  return path + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}
}  // namespace

fsa::ParseResult ParseWithPredicates(const std::string& text, const fsa::PredicateTable& preds,
                                     const std::string& source_name) {
  fsa::ParseOptions o;
  o.predicates = &preds;
  fsa::ParseResult r = fsa::Parse(text, o);
  if (!r.ok()) {
    fsa::Source src;
    src.name = source_name;
    src.text = text;
    std::string msg = fsa::FormatDiagnostics(src, r.errors);
    msg.pop_back();
    throw InputError(msg);
  }
  return r;
}

Task LoadTask(const std::string& path, const std::vector<std::string>& features) {
  Task t;
  t.path = path;
  LoadPredicates(path, t.predicates.get());
  std::string text = ReadFile(path);
  YAML::Node root = YAML::Load(text);  // parses: LoadPredicates checked the syntax
  if (root["env"]) {
    t.env = root["env"].as<std::string>("");
    if (t.env != "arm" && t.env != "point")
      throw InputError(Where(path, root["env"].Mark()) + ": error: env is '" + t.env +
                       "', expected arm or point");
  }
  auto number = [&](const char* key, double def) {
    if (!root[key]) return def;
    try {
      return root[key].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(Where(path, root[key].Mark()) + ": error: '" + key + "' must be a number");
    }
  };
  double h = number("horizon", 100);
  if (h < 1 || h != static_cast<int>(h))
    throw InputError(Where(path, root["horizon"].Mark()) + ": error: horizon must be a positive integer");
  t.horizon = static_cast<int>(h);
  t.epsilon = number("epsilon", 0.05);
  if (YAML::Node sh = root["shaped"]) {
    try {
      if (sh["regions"]) t.shaped_regions = sh["regions"].as<std::vector<std::string>>();
      if (sh["ordered"]) t.shaped_ordered = sh["ordered"].as<bool>();
    } catch (const YAML::Exception&) {
      throw InputError(Where(path, sh.Mark()) +
                       ": error: 'shaped' must be {regions: [red, green, blue], ordered: true|false}");
    }
    for (const auto& r : t.shaped_regions) {
      bool known = false;
      for (const auto& f : features) known = known || f == "dist_" + r;
      if (!known)
        throw InputError(Where(path, sh.Mark()) + ": error: shaped region '" + r +
                         "' has no feature dist_" + r);
    }
  }
  if (!root["formula"] || !root["formula"].IsScalar())
    throw InputError(path + ": error: expected a 'formula' key with the task's formula");
  YAML::Node f = root["formula"];
  t.formula_text = f.Scalar();
  fsa::ParseOptions o;
  o.predicates = t.predicates.get();
  t.parsed = fsa::Parse(t.formula_text, o);
  std::vector<fsa::Diagnostic> errors = t.parsed.errors;
  if (t.parsed.ok()) errors = fsa::CheckFeatures(t.parsed.features, features);
  if (!errors.empty()) {
    fsa::Source src;
    src.name = path;
    src.text = t.formula_text;
    src.base_line = f.Mark().line + 1;
    src.base_column = f.Mark().column + 1;
    std::string msg = fsa::FormatDiagnostics(src, errors);
    msg.pop_back();
    throw InputError(msg);
  }
  return t;
}

std::string PredicatesJson(const fsa::PredicateTable& table) {
  std::string s = "{";
  bool first = true;
  for (const auto& n : table.names()) {
    s += (first ? "" : ", ") + fsa::JsonString(n) + ": " + fsa::JsonString(table.Find(n)->source->text);
    first = false;
  }
  return s + "}";
}

}  // namespace agrl::app
