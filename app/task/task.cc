#include "app/task/task.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "app/task/internal/yaml.h"
#include "app/task/io.h"
#include "app/task/scene_file.h"
#include "app/task/worlds.h"
#include "base/printable.h"
#include "fsa/export.h"
#include "fsa/robustness.h"

namespace agrl::task {

namespace {
std::string Where(const std::string& path, const YAML::Mark& m) { return YamlWhere(path, m); }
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

namespace {

// Refuses a key a task file does not have (with a hint for a scene's keys).
void CheckTaskKeys(const std::string& path, const YAML::Node& root) {
  static const std::vector<std::string> keys = {"scene",   "env",        "horizon", "epsilon",
                                                "formula", "predicates", "shaped"};
  for (const auto& kv : root) {
    std::string k = kv.first.Scalar();
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
      std::string list;
      for (const auto& v : keys) list += (list.empty() ? "" : ", ") + v;
      std::string hint =
          k == "robot" || k == "regions" || k == "table" || k == "urdf" || k == "obstacles"
              ? " (a scene's key: put it under scene:, or in a scene file that scene: names)"
              : "";
      throw InputError(Where(path, kv.first.Mark()) + ": error: unknown key '" +
                       base::Printable(k, 60) + "' (expected one of: " + list + ")" + hint);
    }
  }
}

// The scene: a file relative to the task file, inline, or the paper's.
void LoadTaskScene(const std::string& path, const YAML::Node& root, Task* t) {
  std::error_code ec;
  const std::string dir = std::filesystem::path(path).parent_path().string();
  if (YAML::Node sc = root["scene"]) {
    if (sc.IsScalar()) {
      std::string file = sc.Scalar();
      if (!std::filesystem::path(file).is_absolute())
        file = (std::filesystem::path(dir) / file).string();
      if (!std::filesystem::exists(file, ec))
        throw InputError(Where(path, sc.Mark()) + ": error: scene: " + base::Printable(file) +
                         " does not exist");
      t->scene = LoadSceneFile(file);
      t->scene_yaml = ReadFile(file);
    } else if (sc.IsMap()) {
      t->scene = ParseScene(sc, path, dir);
      YAML::Emitter e;
      e << sc;
      t->scene_yaml = e.c_str();
    } else {
      throw InputError(Where(path, sc.Mark()) +
                       ": error: scene: expected a scene file or a mapping");
    }
  } else {
    t->scene = sim::PaperScene(sim::RobotSpec::Type::kUrdf, PaperArmUrdf());
  }
}

// horizon and epsilon, checked.
void LoadTaskNumbers(const std::string& path, const YAML::Node& root, Task* t) {
  auto number = [&](const char* key, double def) {
    if (!root[key]) return def;
    const YAML::Node& n = root[key];
    char* end = nullptr;
    double v = n.IsScalar() ? std::strtod(n.Scalar().c_str(), &end) : 0;
    if (!n.IsScalar() || n.Scalar().empty() || end != n.Scalar().c_str() + n.Scalar().size() ||
        !std::isfinite(v))
      throw InputError(
          Where(path, n.Mark()) + ": error: '" + key + "' must be a finite number, got '" +
          (n.IsScalar() ? n.Scalar() : std::string("a ") + (n.IsMap() ? "mapping" : "list")) + "'");
    return v;
  };
  double h = number("horizon", 100);
  if (h < 1 || h > 1e7 || h != static_cast<int>(h))
    throw InputError(Where(path, root["horizon"].Mark()) +
                     ": error: horizon must be a positive integer (steps)");
  t->horizon = static_cast<int>(h);
  t->scene.horizon = t->horizon;
  t->epsilon = number("epsilon", 0.05);
  if (!(t->epsilon > 0))
    throw InputError(Where(path, root["epsilon"].Mark()) +
                     ": error: epsilon must be positive (m), got " + root["epsilon"].Scalar());
}

// The shaped baseline's regions: the task's shaped: entry, else the scene's
// targets in order.
void LoadShapedRegions(const std::string& path, const YAML::Node& root, Task* t) {
  if (YAML::Node sh = root["shaped"]) {
    t->shaped_regions.clear();
    try {
      if (sh["regions"]) t->shaped_regions = sh["regions"].as<std::vector<std::string>>();
      if (sh["ordered"]) t->shaped_ordered = sh["ordered"].as<bool>();
    } catch (const YAML::Exception&) {
      throw InputError(
          Where(path, sh.Mark()) +
          ": error: 'shaped' must be {regions: [red, green, blue], ordered: true|false}");
    }
    for (const auto& r : t->shaped_regions)
      if (t->scene.FindRegion(r) < 0)
        throw InputError(Where(path, sh.Mark()) + ": error: shaped region '" + r +
                         "' is not a region of the scene");
  } else {
    // The baseline's default: the scene's target regions, in order.
    t->shaped_regions.clear();
    for (const sim::RegionSpec& r : t->scene.regions)
      if (r.role == sim::RegionRole::kTarget) t->shaped_regions.push_back(r.name);
  }
}

// The formula, parsed with the task's predicates; its errors located in the file.
void LoadTaskFormula(const std::string& path, const YAML::Node& root, Task* t) {
  if (!root["formula"] || !root["formula"].IsScalar())
    throw InputError(path + ": error: expected a 'formula' key with the task's formula");
  YAML::Node f = root["formula"];
  t->formula_text = f.Scalar();
  if (!f.Tag().empty() && f.Tag() != "?" && f.Tag() != "!")
    throw InputError(Where(path, f.Mark()) + ": error: YAML read '" + f.Tag() +
                     "' as a tag: a formula that starts with '!' must be quoted, e.g. formula: \"" +
                     f.Tag() + " " + t->formula_text + "\"");
  fsa::ParseOptions o;
  o.predicates = t->predicates.get();
  t->parsed = fsa::Parse(t->formula_text, o);
  if (!t->parsed.ok()) {
    fsa::Source src;
    src.name = path;
    src.text = t->formula_text;
    src.base_line = f.Mark().line + 1;
    src.base_column = f.Mark().column + 1;
    std::string msg = fsa::FormatDiagnostics(src, t->parsed.errors);
    msg.pop_back();
    throw InputError(msg);
  }
  t->formula_line = f.Mark().line + 1;
  t->formula_column = f.Mark().column + 1;
}

}  // namespace

Task LoadTask(const std::string& path, const std::string& env_override) {
  Task t;
  t.path = path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": error: a directory, expected a task file (YAML)");
  YAML::Node root = ReadYaml(path);
  if (!root.IsMap())
    throw InputError(path + ":1:1: error: a task file is a mapping with at least a 'formula' key");
  CheckTaskKeys(path, root);
  if (root["predicates"]) LoadPredicates(path, t.predicates.get());
  LoadTaskScene(path, root, &t);
  std::string env = t.scene.robot.type == sim::RobotSpec::Type::kPoint ? "point" : "arm";
  if (root["env"]) {
    env = root["env"].as<std::string>("");
    if (env != "arm" && env != "point")
      throw InputError(Where(path, root["env"].Mark()) + ": error: env is '" + env +
                       "', expected arm or point");
  }
  if (!env_override.empty()) env = env_override;
  t.env = env;
  t.scene = WithEnv(t.scene, env);
  LoadTaskNumbers(path, root, &t);
  // Every region not defined by the task is a predicate of its own name.
  for (const sim::RegionSpec& r : t.scene.regions) {
    if (t.predicates->Find(r.name) != nullptr) continue;
    std::vector<fsa::Diagnostic> d = t.predicates->Define(
        r.name, fsa::Source{t.scene.source + " (region " + r.name + ")", sim::DefaultPredicate(r)});
    if (!d.empty()) throw InputError(fsa::FormatDiagnostics(fsa::Source{}, d));
  }
  LoadShapedRegions(path, root, &t);
  LoadTaskFormula(path, root, &t);
  return t;
}

void CheckTaskFeatures(const Task& t, const std::vector<std::string>& features) {
  std::vector<fsa::Diagnostic> errors = fsa::CheckFeatures(t.parsed.features, features);
  if (errors.empty()) return;
  fsa::Source src;
  src.name = t.path;
  src.text = t.formula_text;
  src.base_line = t.formula_line;
  src.base_column = t.formula_column;
  std::string msg = fsa::FormatDiagnostics(src, errors);
  msg.pop_back();
  throw InputError(msg);
}

Task LoadTask(const std::string& path, const std::vector<std::string>& features) {
  Task t = LoadTask(path);
  CheckTaskFeatures(t, features);
  return t;
}

TaskWorld LoadTaskWorld(const std::string& path, const std::string& env, int horizon) {
  TaskWorld tw;
  tw.task = LoadTask(path, env);
  sim::SceneSpec scene = tw.task.scene;
  if (horizon > 0) scene.horizon = horizon;
  tw.world = WorldOf(scene);
  CheckTaskFeatures(tw.task, tw.world->feature_names());
  return tw;
}

std::string PredicatesJson(const fsa::PredicateTable& table) {
  std::string s = "{";
  bool first = true;
  for (const auto& n : table.names()) {
    s += (first ? "" : ", ") + fsa::JsonString(n) + ": " +
         fsa::JsonString(table.Find(n)->source->text);
    first = false;
  }
  return s + "}";
}

}  // namespace agrl::task
