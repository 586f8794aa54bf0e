#pragma once
// A trajectory of named features: what robustness and automaton runs read.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "base/check.h"

namespace agrl::fsa {

/// Feature names x time steps. at(t, f) is feature f at step t. A trace
/// owns its values (an Eigen matrix, column f contiguous: one feature over
/// time) or views a caller's array with any strides (a NumPy array, a
/// row-major buffer), which must outlive it. Units are whatever the
/// features carry (metres for the arm's distances).
class Trace {
 public:
  Trace() = default;
  /// values is steps x features; its column count must equal names.size().
  Trace(std::vector<std::string> names, Eigen::MatrixXd values)
      : names_(std::move(names)), values_(std::move(values)) {
    AGRL_CHECK(static_cast<size_t>(values_.cols()) == names_.size(),
               "trace: one column per feature name");
    data_ = values_.data();
    rows_ = values_.rows();
    row_stride_ = 1;
    col_stride_ = values_.rows();
  }
  /// A view: feature f at step t is data[t * row_stride + f * col_stride]
  /// (strides in elements). No copy; `data` must outlive the trace.
  static Trace View(std::vector<std::string> names, const double* data, Eigen::Index steps,
                    Eigen::Index row_stride, Eigen::Index col_stride) {
    Trace t;
    t.names_ = std::move(names);
    t.data_ = data;
    t.rows_ = steps;
    t.row_stride_ = row_stride;
    t.col_stride_ = col_stride;
    return t;
  }
  Trace(const Trace& o) { *this = o; }
  Trace& operator=(const Trace& o) {
    if (this == &o) return *this;
    names_ = o.names_;
    values_ = o.values_;
    rows_ = o.rows_;
    row_stride_ = o.row_stride_;
    col_stride_ = o.col_stride_;
    data_ = o.owns() ? values_.data() : o.data_;
    return *this;
  }
  Trace(Trace&& o) noexcept { *this = std::move(o); }
  Trace& operator=(Trace&& o) noexcept {
    const bool owned = o.owns();
    names_ = std::move(o.names_);
    values_ = std::move(o.values_);
    rows_ = o.rows_;
    row_stride_ = o.row_stride_;
    col_stride_ = o.col_stride_;
    data_ = owned ? values_.data() : o.data_;
    return *this;
  }

  int num_steps() const { return static_cast<int>(rows_); }
  int num_features() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  double at(int step, int feature) const {
    return data_[step * row_stride_ + feature * col_stride_];
  }
  /// Feature f's first value; its values are row_stride() apart.
  const double* column(int feature) const { return data_ + feature * col_stride_; }
  Eigen::Index row_stride() const { return row_stride_; }
  /// The first `steps` steps (a view of this trace's values).
  Trace Prefix(int steps) const { return View(names_, data_, steps, row_stride_, col_stride_); }
  /// Column index of a feature, or -1.
  int FeatureIndex(std::string_view name) const {
    for (size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return static_cast<int>(i);
    return -1;
  }

 private:
  bool owns() const { return values_.size() > 0 && data_ == values_.data(); }
  std::vector<std::string> names_;
  Eigen::MatrixXd values_;
  const double* data_ = nullptr;
  Eigen::Index rows_ = 0, row_stride_ = 1, col_stride_ = 0;
};

}  // namespace agrl::fsa
