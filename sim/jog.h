#pragma once
// Cartesian jog of a robot's tip: a velocity of the gripper in the world
// frame turned into an action. The point robot takes it as it is; a URDF
// robot gets joint velocities by damped least squares on the Jacobian of
// the tip (and of its hand, kept straight above the tip when a fixed joint
// holds the tip, so the gripper points down), with a null-space drift
// towards a posture: the robot's home unless SetPosture gives another (the
// pose where teleoperation last stopped). The scripted demonstrator and
// teleoperation both move the robot through it; Hold keeps the joints
// where they are.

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

  /// The posture the null-space term drifts towards (actuated joints'
  /// angles, size world.action_size()); empty: the robot's home.
  void SetPosture(std::vector<double> posture) { posture_ = std::move(posture); }
  /// Where the tip is now (world frame; the point robot's position).
  Eigen::Vector3d Tip(const World& world);
  /// The actuated joints' angles now (size world.action_size()).
  std::vector<double> Joints(const World& world);
  /// The action that keeps the actuated joints at `joints` (a proportional
  /// pull, `gain` 1/s, clipped to the action limit): zero jog holds still.
  void Hold(const World& world, const std::vector<double>& joints, double* action);

 private:
  double damping_, gain_;
  std::vector<double> posture_;
  int tip_ = -1, hand_ = -1;
  double lever_ = 0;
  Eigen::MatrixXd J_, Jh_, JJ_, Jfull_;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<double> config_;
};

}  // namespace agrl::sim
