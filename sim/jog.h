#pragma once
// Cartesian jog of a robot's tip: a velocity of the gripper in the world
// frame turned into an action. The point robot takes it as it is; a URDF
// robot gets joint velocities by damped least squares on the Jacobian of
// the tip (and of its hand, kept straight above the tip when a fixed joint
// holds the tip, so the gripper points down), with a null-space drift
// towards the home posture. The scripted demonstrator and teleoperation
// both move the robot through it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "sim/world.h"

namespace agrl::sim {

class TipJog {
 public:
  /// `damping`: the DLS lambda; `gain` (1/s): how fast the hand returns
  /// above the tip.
  TipJog(const World& world, double damping, double gain);

  /// The action (size world.action_size(), clipped to the action limit)
  /// that moves the tip at `velocity` (m/s) from the world's current state.
  void Action(const World& world, const Eigen::Vector3d& velocity, double* action);

 private:
  double damping_, gain_;
  int tip_ = -1, hand_ = -1;
  double lever_ = 0;
  Eigen::MatrixXd J_, Jh_, JJ_, Jfull_;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<double> config_;
};

}  // namespace agrl::sim
