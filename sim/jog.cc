#include "sim/jog.h"

#include <Eigen/Dense>
#include <algorithm>

namespace agrl::sim {

TipJog::TipJog(const World& world, double damping, double gain) : damping_(damping), gain_(gain) {
  const int na = world.action_size();
  J_.resize(3, na);
  Jh_.resize(3, na);
  JJ_.resize(6, na);
  const RobotModel* model = world.model();
  if (model == nullptr) return;
  tip_ = world.tip_link();
  Jfull_.resize(3, model->num_dofs);
  int pj = model->links[tip_].parent_joint;
  if (pj >= 0 && model->joints[pj].type == JointType::kFixed) {
    hand_ = model->joints[pj].parent;
    lever_ = (model->joints[pj].origin * world.tip_offset()).norm();
  }
}

void TipJog::Action(const World& world, const Eigen::Vector3d& v, double* act) {
  const int na = world.action_size();
  const RobotModel* model = world.model();
  if (model == nullptr) {
    for (int k = 0; k < na; ++k) act[k] = v[k];
  } else {
    // Damped least squares on the actuated joints' columns of [tip; its
    // hand]: move the tip by v and keep the hand above it (the gripper
    // pointing down) when the tip hangs from the hand by a fixed joint;
    // the tip alone otherwise.
    world.Configuration(&config_);
    const std::vector<int>& dofs = world.actuated_dofs();
    ForwardKinematics(*model, config_.data(), world.base(), &poses_);
    Eigen::Vector3d ptip = world.tip_offset().isZero(0)
                               ? poses_[tip_].translation()
                               : Eigen::Vector3d(poses_[tip_] * world.tip_offset());
    PointJacobian(*model, poses_, tip_, ptip, Jfull_);
    for (int k = 0; k < na; ++k) J_.col(k) = Jfull_.col(dofs[static_cast<size_t>(k)]);
    Eigen::VectorXd qd;
    const std::vector<double>& target =
        static_cast<int>(posture_.size()) == na ? posture_ : world.home();
    const Eigen::Map<const Eigen::VectorXd> home(target.data(), na);
    Eigen::VectorXd q(na);
    for (int k = 0; k < na; ++k) q[k] = config_[static_cast<size_t>(dofs[static_cast<size_t>(k)])];
    if (lever_ > 0) {
      Eigen::Vector3d phand = poses_[hand_].translation();
      PointJacobian(*model, poses_, hand_, phand, Jfull_);
      for (int k = 0; k < na; ++k) Jh_.col(k) = Jfull_.col(dofs[static_cast<size_t>(k)]);
      Eigen::Vector3d up_err = (ptip + Eigen::Vector3d(0, 0, lever_)) - phand;
      Eigen::VectorXd e(6);
      e.head<3>() = v;
      e.tail<3>() = v + gain_ * up_err;
      JJ_ << J_, Jh_;
      Eigen::MatrixXd G =
          JJ_ * JJ_.transpose() + damping_ * damping_ * Eigen::MatrixXd::Identity(6, 6);
      qd = JJ_.transpose() * G.ldlt().solve(e);
      // Null space: drift towards the home posture, away from the limits.
      Eigen::MatrixXd N = Eigen::MatrixXd::Identity(na, na) - JJ_.transpose() * G.ldlt().solve(JJ_);
      qd += N.lazyProduct(
          0.5 * (home - q));  // coefficient by coefficient: the rounding the paper's runs had
    } else {
      Eigen::MatrixXd G =
          J_ * J_.transpose() + damping_ * damping_ * Eigen::MatrixXd::Identity(3, 3);
      qd = J_.transpose() * G.ldlt().solve(v);
      Eigen::MatrixXd N = Eigen::MatrixXd::Identity(na, na) - J_.transpose() * G.ldlt().solve(J_);
      qd += N * (0.5 * (home - q));
    }
    for (int k = 0; k < na; ++k) act[k] = qd[k];
  }
  double lim = world.action_limit();
  for (int k = 0; k < na; ++k) act[k] = std::clamp(act[k], -lim, lim);
}

Eigen::Vector3d TipJog::Tip(const World& world) {
  const RobotModel* model = world.model();
  if (model == nullptr) {
    std::vector<double> obs(static_cast<size_t>(world.observation_size()));
    world.Observe(obs.data());
    return Eigen::Vector3d(obs[0], obs[1], obs[2]);  // the point robot observes x, y, z first
  }
  world.Configuration(&config_);
  ForwardKinematics(*model, config_.data(), world.base(), &poses_);
  return world.tip_offset().isZero(0) ? poses_[tip_].translation()
                                      : Eigen::Vector3d(poses_[tip_] * world.tip_offset());
}

std::vector<double> TipJog::Joints(const World& world) {
  const int na = world.action_size();
  std::vector<double> q(static_cast<size_t>(na), 0.0);
  if (world.model() == nullptr) return q;
  world.Configuration(&config_);
  const std::vector<int>& dofs = world.actuated_dofs();
  for (int k = 0; k < na; ++k)
    q[static_cast<size_t>(k)] = config_[static_cast<size_t>(dofs[static_cast<size_t>(k)])];
  return q;
}

void TipJog::Hold(const World& world, const std::vector<double>& joints, double* act) {
  const int na = world.action_size();
  if (world.model() == nullptr || static_cast<int>(joints.size()) != na) {
    for (int k = 0; k < na; ++k) act[k] = 0;  // the point robot stands at zero velocity
    return;
  }
  const std::vector<double> q = Joints(world);
  const double lim = world.action_limit();
  for (int k = 0; k < na; ++k) {
    const size_t i = static_cast<size_t>(k);
    act[k] = std::clamp(gain_ * (joints[i] - q[i]), -lim, lim);
  }
}

}  // namespace agrl::sim
