#pragma once
// YAML files read with located errors: "FILE:LINE:COL: error: ..." for a
// syntax error, and a clear message for a missing file or a directory.

#include <yaml-cpp/yaml.h>

#include <string>

namespace agrl::app {

/// "FILE:LINE:COL" of a mark (1-based).
std::string YamlWhere(const std::string& path, const YAML::Mark& mark);

/// Reads and parses a YAML file; InputError otherwise.
YAML::Node ReadYaml(const std::string& path);

}  // namespace agrl::app
