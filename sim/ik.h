#pragma once
// Inverse kinematics of a robot's tip point: damped least squares on the
// actuated joints, inside their limits, from starting configurations tried
// in a fixed order. The arm world builds two things on it: the reach check
// of a scene's regions (a region is reachable when some start brings the
// tip to it, within the limits and clear of the table) and the home pose of
// a robot whose scene gives none. Deterministic: same model, same answer.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/model.h"
#include "sim/scene.h"

namespace agrl::sim {

/// The kinematic chain IK solves over.
/// sigma_min / sigma_max of a Jacobian (0 when it is zero).
double SingularValueRatio(const Eigen::MatrixXd& J);

class TipChain {
 public:
  /// `dofs`: the unknowns (model dofs, in action order); every other dof
  /// stays at its value in `rest` (size model.num_dofs). `table`: links
  /// must stay above its top (nullptr: no table).
  TipChain(const RobotModel& model, const Eigen::Isometry3d& base, std::vector<int> dofs, int tip,
           const Eigen::Vector3d& tip_offset, Eigen::VectorXd rest, const TableSpec* table);

  const RobotModel& model() const { return *model_; }
  const std::vector<int>& dofs() const { return dofs_; }
  const Eigen::VectorXd& rest() const { return rest_; }
  /// Where the tip is at configuration q (every dof).
  Eigen::Vector3d Tip(const Eigen::VectorXd& q) const;
  /// sigma_min / sigma_max of the tip's 3 x dofs Jacobian at q: 0 at a
  /// singularity, 1 when the tip moves alike in every direction.
  double Conditioning(const Eigen::VectorXd& q) const;
  /// The lowest point of the moving links' collision geometry (visual
  /// geometry for links without any) over the table's top, minus that
  /// top's height 0; +inf when nothing that moves is over the table.
  /// Links that only turn about vertical axes are left out (a base that
  /// stands on the table turns in place).
  double Clearance(const Eigen::VectorXd& q) const;
  /// The joint (index into dofs()) within `margin` (at most a tenth of its
  /// range) of one of its limits, or -1.
  int AtLimit(const Eigen::VectorXd& q, double margin) const;
  /// Whether the tip hangs from its parent link by a fixed joint: then the
  /// hand can be kept straight above the tip (the gripper pointing down).
  bool has_hand() const { return lever_ > 0; }

  struct Options {
    bool point_down = false;  ///< also keep the hand straight above the tip (has_hand())
    int iterations = 400;
    double tolerance = 1e-3;  ///< m, on the tip (and the hand)
  };
  struct Solution {
    Eigen::VectorXd q;  ///< every dof
    double error = 0;   ///< m: the tip's distance to the target at q
    bool converged = false;
  };
  /// Damped least squares from `start` (every dof), each step clamped into
  /// the limits.
  Solution Solve(const Eigen::Vector3d& target, const Eigen::VectorXd& start,
                 const Options& options) const;

  /// Starting configurations, in the order they are tried: mid-range, the
  /// eight combinations of the first three joints a quarter of their range
  /// either side of it (shoulder and elbow up or down), then a Halton set.
  std::vector<Eigen::VectorXd> Starts(int count) const;

 private:
  void Poses(const Eigen::VectorXd& q) const;
  Eigen::Vector3d TipAt() const;

  const RobotModel* model_;
  Eigen::Isometry3d base_;
  std::vector<int> dofs_;
  int tip_, hand_ = -1;
  Eigen::Vector3d offset_;
  double lever_ = 0;
  Eigen::VectorXd rest_;
  const TableSpec* table_;
  std::vector<char> turns_only_;                    // per link: moved only about vertical axes
  std::vector<std::vector<Eigen::Vector3d>> hull_;  // per link: sampled geometry points
  mutable std::vector<Eigen::Isometry3d> poses_;
  mutable Eigen::MatrixXd jfull_;
};

/// What the reach check found for one point.
struct ReachResult {
  bool reached = false;
  /// m: the tip's closest approach over every start, clear of the table
  /// (+inf when every approach went through it).
  double closest = 0;
  Eigen::VectorXd q;  ///< the configuration of that approach
};

/// Whether the tip can be within `within` (m) of `target`: within the
/// limits, clear of the table by `clearance`, from the first start that
/// gets there (`first`, when not empty, is tried before chain.Starts()).
ReachResult ReachPoint(const TipChain& chain, const Eigen::Vector3d& target,
                       const Eigen::VectorXd& first = {}, double clearance = 0.0,
                       double within = 0.01);

}  // namespace agrl::sim
