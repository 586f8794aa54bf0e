#include "sim/ik.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace agrl::sim {
namespace {

// A joint's range for starting points: its limits, or one turn either
// side of zero for a continuous joint.
void Range(const Joint& j, double* lo, double* hi) {
  *lo = std::isfinite(j.lower) ? j.lower : -M_PI;
  *hi = std::isfinite(j.upper) ? j.upper : M_PI;
}

// The radical inverse of i in base b: the Halton sequence's coordinate.
double Halton(int i, int b) {
  double f = 1, r = 0;
  for (; i > 0; i /= b) {
    f /= b;
    r += f * (i % b);
  }
  return r;
}

}  // namespace

TipChain::TipChain(const RobotModel& model, const Eigen::Isometry3d& base, std::vector<int> dofs,
                   int tip, const Eigen::Vector3d& tip_offset, Eigen::VectorXd rest,
                   const TableSpec* table)
    : model_(&model),
      base_(base),
      dofs_(std::move(dofs)),
      tip_(tip),
      offset_(tip_offset),
      rest_(std::move(rest)),
      table_(table) {
  const int pj = model.links[static_cast<size_t>(tip)].parent_joint;
  if (pj >= 0 && model.joints[static_cast<size_t>(pj)].type == JointType::kFixed) {
    hand_ = model.joints[static_cast<size_t>(pj)].parent;
    lever_ = (model.joints[static_cast<size_t>(pj)].origin * offset_).norm();
  }
  jfull_.resize(3, model.num_dofs);
  // Which links move only by turning about vertical axes (at the rest pose;
  // such a chain keeps its axes vertical in every pose).
  Poses(rest_);
  turns_only_.assign(model.links.size(), 0);
  turns_only_[static_cast<size_t>(model.root)] = 1;
  for (const Joint& j : model.joints) {
    bool vertical = j.type == JointType::kFixed;
    if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
      const Eigen::Vector3d axis = poses_[static_cast<size_t>(j.child)].linear() * j.axis;
      vertical = std::abs(std::abs(axis.z()) - 1.0) < 1e-9;
    }
    turns_only_[static_cast<size_t>(j.child)] =
        turns_only_[static_cast<size_t>(j.parent)] && vertical;
  }
  // Points of each link's geometry, at most 256 per link.
  hull_.resize(model.links.size());
  for (size_t l = 0; l < model.links.size(); ++l) {
    std::vector<const Shape*> shapes;
    for (const Shape& s : model.links[l].collisions) shapes.push_back(&s);
    if (shapes.empty())
      for (const Visual& v : model.links[l].visuals) shapes.push_back(&v.shape);
    size_t total = 0;
    for (const Shape* s : shapes) total += s->mesh.positions.size();
    const size_t stride = std::max<size_t>(1, total / 256);
    size_t k = 0;
    for (const Shape* s : shapes)
      for (const Eigen::Vector3f& p : s->mesh.positions)
        if (k++ % stride == 0) hull_[l].push_back(s->origin * p.cast<double>());
  }
}

void TipChain::Poses(const Eigen::VectorXd& q) const {
  ForwardKinematics(*model_, q.data(), base_, &poses_);
}

Eigen::Vector3d TipChain::TipAt() const { return poses_[static_cast<size_t>(tip_)] * offset_; }

Eigen::Vector3d TipChain::Tip(const Eigen::VectorXd& q) const {
  Poses(q);
  return TipAt();
}

double TipChain::Conditioning(const Eigen::VectorXd& q) const {
  Poses(q);
  PointJacobian(*model_, poses_, tip_, TipAt(), jfull_);
  Eigen::MatrixXd J(3, static_cast<int>(dofs_.size()));
  for (size_t k = 0; k < dofs_.size(); ++k) J.col(static_cast<int>(k)) = jfull_.col(dofs_[k]);
  return SingularValueRatio(J);
}

double SingularValueRatio(const Eigen::MatrixXd& J) {
  if (J.size() == 0) return 0.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const Eigen::VectorXd& s = svd.singularValues();
  return s.size() > 0 && s[0] > 0 ? s[s.size() - 1] / s[0] : 0.0;
}

double TipChain::Clearance(const Eigen::VectorXd& q) const {
  double low = std::numeric_limits<double>::infinity();
  if (table_ == nullptr) return low;
  Poses(q);
  const Eigen::Vector2d half = 0.5 * table_->size;
  for (size_t l = 0; l < hull_.size(); ++l) {
    if (turns_only_[l]) continue;
    for (const Eigen::Vector3d& p : hull_[l]) {
      const Eigen::Vector3d w = poses_[l] * p;
      if (std::abs(w.x() - table_->center.x()) <= half.x() &&
          std::abs(w.y() - table_->center.y()) <= half.y())
        low = std::min(low, w.z());
    }
  }
  return low;
}

int TipChain::AtLimit(const Eigen::VectorXd& q, double margin) const {
  for (size_t k = 0; k < dofs_.size(); ++k) {
    const Joint& j =
        model_->joints[static_cast<size_t>(model_->dof_joint[static_cast<size_t>(dofs_[k])])];
    const double v = q[dofs_[k]], m = std::min(margin, 0.1 * (j.upper - j.lower));
    if (v - j.lower < m || j.upper - v < m) return static_cast<int>(k);
  }
  return -1;
}

TipChain::Solution TipChain::Solve(const Eigen::Vector3d& target, const Eigen::VectorXd& start,
                                   const Options& o) const {
  const int n = static_cast<int>(dofs_.size());
  const bool down = o.point_down && lever_ > 0;
  const int rows = down ? 6 : 3;
  Solution s;
  s.q = start;
  auto clamp = [&](Eigen::VectorXd* q) {
    for (int d : dofs_) {
      const Joint& j =
          model_->joints[static_cast<size_t>(model_->dof_joint[static_cast<size_t>(d)])];
      (*q)[d] = std::clamp((*q)[d], j.lower, j.upper);
    }
  };
  clamp(&s.q);
  Eigen::MatrixXd J(rows, n), G(rows, rows);
  Eigen::VectorXd e(rows), dq(n);
  for (int it = 0; it <= o.iterations; ++it) {
    Poses(s.q);
    const Eigen::Vector3d p = TipAt();
    e.head<3>() = target - p;
    s.error = e.head<3>().norm();
    double err = s.error;
    if (down) {
      const Eigen::Vector3d hand = poses_[static_cast<size_t>(hand_)].translation();
      const Eigen::Vector3d up = p + Eigen::Vector3d(0, 0, lever_) - hand;
      e.tail<3>() = e.head<3>() + up;
      err = std::max(err, up.norm());
    }
    if (err < o.tolerance) {
      s.converged = true;
      return s;
    }
    if (it == o.iterations) break;
    PointJacobian(*model_, poses_, tip_, p, jfull_);
    for (int k = 0; k < n; ++k) J.block(0, k, 3, 1) = jfull_.col(dofs_[static_cast<size_t>(k)]);
    if (down) {
      PointJacobian(*model_, poses_, hand_, poses_[static_cast<size_t>(hand_)].translation(),
                    jfull_);
      for (int k = 0; k < n; ++k) J.block(3, k, 3, 1) = jfull_.col(dofs_[static_cast<size_t>(k)]);
    }
    G = J * J.transpose();
    G.diagonal().array() += 0.05 * 0.05;
    dq = J.transpose() * G.ldlt().solve(e);
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > 0.3) dq *= 0.3 / biggest;  // rad (or m) per iteration
    for (int k = 0; k < n; ++k) s.q[dofs_[static_cast<size_t>(k)]] += dq[k];
    clamp(&s.q);
  }
  return s;
}

std::vector<Eigen::VectorXd> TipChain::Starts(int count) const {
  const int n = static_cast<int>(dofs_.size());
  std::vector<double> lo(static_cast<size_t>(n)), hi(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k)
    Range(model_->joints[static_cast<size_t>(
              model_->dof_joint[static_cast<size_t>(dofs_[static_cast<size_t>(k)])])],
          &lo[static_cast<size_t>(k)], &hi[static_cast<size_t>(k)]);
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd mid = rest_;
  for (int k = 0; k < n; ++k)
    mid[dofs_[static_cast<size_t>(k)]] =
        0.5 * (lo[static_cast<size_t>(k)] + hi[static_cast<size_t>(k)]);
  out.push_back(mid);
  // Shoulder, elbow and wrist (the joints after the first) up or down.
  const int first = n >= 4 ? 1 : 0, last = std::min(n, first + 3);
  const int flips = 1 << (last - first);
  for (int m = 0; m < flips; ++m) {
    Eigen::VectorXd q = mid;
    for (int k = first; k < last; ++k) {
      const double quarter = 0.25 * (hi[static_cast<size_t>(k)] - lo[static_cast<size_t>(k)]);
      q[dofs_[static_cast<size_t>(k)]] += (m >> (k - first) & 1) ? -quarter : quarter;
    }
    out.push_back(q);
  }
  static const int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  for (int i = 1; static_cast<int>(out.size()) < count; ++i) {
    Eigen::VectorXd q = mid;
    for (int k = 0; k < n; ++k)
      q[dofs_[static_cast<size_t>(k)]] =
          lo[static_cast<size_t>(k)] +
          (hi[static_cast<size_t>(k)] - lo[static_cast<size_t>(k)]) * Halton(i, kPrimes[k % 16]);
    out.push_back(q);
  }
  out.resize(static_cast<size_t>(std::max(count, 1)));
  return out;
}

ReachResult ReachPoint(const TipChain& chain, const Eigen::Vector3d& target,
                       const Eigen::VectorXd& first, double clearance, double within) {
  std::vector<Eigen::VectorXd> starts;
  if (first.size() > 0) starts.push_back(first);
  for (Eigen::VectorXd& s : chain.Starts(25)) starts.push_back(std::move(s));
  ReachResult r;
  r.closest = std::numeric_limits<double>::infinity();
  TipChain::Options o;
  o.tolerance = 2e-3;
  for (const Eigen::VectorXd& s : starts) {
    TipChain::Solution sol = chain.Solve(target, s, o);
    const bool clear = chain.Clearance(sol.q) >= clearance;
    // Through the table does not count as an approach.
    if (clear && sol.error < r.closest) {
      r.closest = sol.error;
      r.q = sol.q;
    }
    if (clear && sol.error <= within) {
      r.reached = true;
      return r;
    }
  }
  return r;
}

}  // namespace agrl::sim
