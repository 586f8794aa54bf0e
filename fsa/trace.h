#pragma once
// A trajectory of named features: what robustness and automaton runs read.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "base/check.h"

namespace agrl::fsa {

/// Feature names x time steps. values(t, f) is feature f at step t; column f
/// is contiguous (one feature over time). Units are whatever the features
/// carry (metres for the arm's distances).
class Trace {
 public:
  Trace() = default;
  /// values is steps x features; its column count must equal names.size().
  Trace(std::vector<std::string> names, Eigen::MatrixXd values)
      : names_(std::move(names)), values_(std::move(values)) {
    AGRL_CHECK(static_cast<size_t>(values_.cols()) == names_.size(),
               "trace: one column per feature name");
  }

  int num_steps() const { return static_cast<int>(values_.rows()); }
  int num_features() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  const Eigen::MatrixXd& values() const { return values_; }
  double at(int step, int feature) const { return values_(step, feature); }
  /// Column index of a feature, or -1.
  int FeatureIndex(std::string_view name) const {
    for (size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return static_cast<int>(i);
    return -1;
  }

 private:
  std::vector<std::string> names_;
  Eigen::MatrixXd values_;
};

}  // namespace agrl::fsa
