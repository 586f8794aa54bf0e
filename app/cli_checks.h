#pragma once
// Validators for agrl's command-line numbers, with short messages that name
// the value and what was expected (CLI11's own print DBL_MAX in full).

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace agrl::app {

/// An integer count from `min` to `max`, written as 1000 or 1e3; rewritten
/// to digits for the option's integer parser. A value out of range says the
/// range in plain figures.
inline CLI::Validator Count(long long min, long long max = 2147483647) {
  return CLI::Validator(
      [min, max](std::string& v) -> std::string {
        char* end = nullptr;
        double x = std::strtod(v.c_str(), &end);
        const std::string range = std::to_string(min) + " to " + std::to_string(max);
        if (v.empty() || *end != '\0' || std::isnan(x))
          return "expected a whole number from " + range + ", got '" + v + "'";
        if (x < static_cast<double>(min) || x > static_cast<double>(max))
          return v + " is out of range: expected " + range;
        if (x != std::floor(x)) return "expected a whole number from " + range + ", got " + v;
        v = std::to_string(static_cast<long long>(x));
        return "";
      },
      "INT");
}

/// A seed: an integer in [0, 2^64 - 1], digits only (-1 would wrap to 2^64 - 1).
inline CLI::Validator Seed() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
          return "expected a seed: an integer from 0 to 18446744073709551615, got '" + v + "'";
        errno = 0;
        std::strtoull(v.c_str(), nullptr, 10);
        if (errno == ERANGE) return "expected a seed from 0 to 18446744073709551615, got " + v;
        return "";
      },
      "SEED");
}

}  // namespace agrl::app
