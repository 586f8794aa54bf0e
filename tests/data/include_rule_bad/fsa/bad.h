#pragma once
// An installed header must not name a third-party type.
#include <yaml-cpp/yaml.h>

YAML::Node ReadSomething();
