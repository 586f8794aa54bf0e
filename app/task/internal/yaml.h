#pragma once
// YAML inside the wings of app/ (not installed: no installed header names a
// yaml-cpp type). Files read with located errors ("FILE:LINE:COL: error:
// ..." for a syntax error, a clear message for a missing file or a
// directory), and the two parsers that work on a node: a scene's and the
// training options'.

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/task/run_config.h"
#include "sim/scene.h"

namespace agrl::task {

/// "FILE:LINE:COL" of a mark (1-based).
std::string YamlWhere(const std::string& path, const YAML::Mark& mark);

/// Reads and parses a YAML file; InputError otherwise.
YAML::Node ReadYaml(const std::string& path);

/// Parses a scene from `node`, a mapping read from `file` (relative paths
/// in it are relative to `base_dir`). InputError on any problem.
sim::SceneSpec ParseScene(const YAML::Node& node, const std::string& file,
                          const std::string& base_dir);

/// Applies a YAML map of option: value to `c`; each refusal (unknown key,
/// wrong type, out of range) is an InputError at "FILE:LINE:COL". Keys in
/// `refused` (key -> why) are refused by name. The keys set go into `set`.
void ApplyConfig(const YAML::Node& map, const std::string& file, RunConfig* c,
                 std::set<std::string>* set = nullptr,
                 const std::vector<std::pair<std::string, std::string>>& refused = {});

}  // namespace agrl::task
