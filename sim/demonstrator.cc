#include "sim/demonstrator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/ik.h"
#include "sim/jog.h"

namespace agrl::sim {
namespace {

// Minimum-jerk interpolation: s(tau) and its derivative for tau in [0, 1].
double MinJerk(double tau) { return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau); }
double MinJerkRate(double tau) { return 30 * tau * tau * (1 - tau) * (1 - tau); }

// Where the gripper goes to visit region i: above a disk's centre by
// `hover`, the centre of a sphere or a box.
Eigen::Vector3d Goal(const World& world, int i, const DemonstratorConfig& c) {
  const RegionSpec& r = world.scene().regions[static_cast<size_t>(i)];
  if (r.shape == RegionShape::kDisk) return world.region(i) + Eigen::Vector3d(0, 0, c.hover);
  return world.region(i);
}

// The height the gripper must pass at to go from p to goal over the
// regions in `avoid` (0: nothing in the way): a region is in the way when
// the horizontal segment p -> goal comes within its extent plus clearance.
double PassHeight(const World& world, const std::vector<int>& avoid, const Eigen::Vector3d& p,
                  const Eigen::Vector3d& goal, double clearance) {
  double need = 0;
  for (int i : avoid) {
    const RegionSpec& r = world.scene().regions[static_cast<size_t>(i)];
    Eigen::Vector3d c = world.region(i);
    double reach = r.shape == RegionShape::kBox ? 0.5 * r.size.head<2>().norm() : r.radius;
    double top = c.z() + (r.shape == RegionShape::kBox ? 0.5 * r.size.z() : r.radius);
    Eigen::Vector2d a = p.head<2>(), b = goal.head<2>(), x = c.head<2>();
    Eigen::Vector2d ab = b - a;
    double t =
        ab.squaredNorm() > 1e-12 ? std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    if ((a + t * ab - x).norm() < reach + clearance) need = std::max(need, top + clearance);
  }
  return need;
}

// How far p is from region i's surface (0 inside).
double Gap(const World& world, int i, const Eigen::Vector3d& p) {
  const RegionSpec& r = world.scene().regions[static_cast<size_t>(i)];
  const double d = RegionDistance(r, world.region(i) - p);
  return std::max(0.0, r.shape == RegionShape::kBox ? d : d - r.radius);
}

// Why a demonstration that ran out of steps did not get there, from its
// last state: a joint at a limit, the tip at a singularity (sigma_min /
// sigma_max of its Jacobian below 0.05), held up beside a region it
// avoids, or simply out of time.
DemoStop Diagnose(const World& world, const std::vector<int>& avoid, int* limit_joint) {
  const RobotModel* model = world.model();
  const Eigen::Vector3d p = world.gripper();
  for (int i : avoid) {
    const RegionSpec& r = world.scene().regions[static_cast<size_t>(i)];
    if ((world.region(i) - p).head<2>().norm() < r.BoundingRadius() + 0.06)
      return DemoStop::kObstacle;
  }
  if (model == nullptr) return DemoStop::kTimeout;
  std::vector<double> q;
  world.Configuration(&q);
  const std::vector<int>& dofs = world.actuated_dofs();
  for (size_t k = 0; k < dofs.size(); ++k) {
    const Joint& j =
        model->joints[static_cast<size_t>(model->dof_joint[static_cast<size_t>(dofs[k])])];
    const double v = q[static_cast<size_t>(dofs[k])],
                 m = std::min(0.01, 0.01 * (j.upper - j.lower));
    if (v - j.lower < m || j.upper - v < m) {
      *limit_joint = static_cast<int>(k);
      return DemoStop::kJointLimit;
    }
  }
  std::vector<Eigen::Isometry3d> poses;
  ForwardKinematics(*model, q.data(), world.base(), &poses);
  Eigen::MatrixXd full(3, model->num_dofs), J(3, static_cast<int>(dofs.size()));
  PointJacobian(*model, poses, world.tip_link(), p, full);
  for (size_t k = 0; k < dofs.size(); ++k) J.col(static_cast<int>(k)) = full.col(dofs[k]);
  if (J.cols() < 3 || SingularValueRatio(J) < 0.05) return DemoStop::kSingularity;
  return DemoStop::kTimeout;
}

struct Segment {
  Eigen::Vector3d from, to;
  double duration;
};

}  // namespace

Trajectory Demonstrate(World& world, uint64_t seed, RegionChooser& chooser,
                       const DemonstratorConfig& c) {
  std::mt19937_64 rng(seed ^ 0x5deece66dULL);
  world.Reset(seed);
  const int no = world.observation_size(), na = world.action_size();
  const int nf = static_cast<int>(world.feature_names().size());
  std::vector<double> obs(no), feat(nf), act(na);
  std::vector<std::vector<double>> O, A, S, F;
  auto record_state = [&] {
    world.Observe(obs.data());
    world.Features(feat.data());
    O.push_back(obs);
    F.push_back(feat);
    S.push_back(world.SaveState());
  };
  record_state();
  chooser.Reset(feat.data());

  std::uniform_real_distribution<double> u01(0, 1);
  const double speed = 1.0 + c.speed_variation * (2 * u01(rng) - 1);
  const double dt = world.control_period();
  // Per-visit time so that three visits take about mean_duration (the last
  // ends on arrival, before its descent and dwell are over: 2.4, measured).
  const double visit_time = c.mean_duration / 2.4 * speed;
  TipJog jog(world, c.damping, c.gain);
  std::vector<int> avoid;
  Eigen::Vector3d noise = Eigen::Vector3d::Zero();
  std::normal_distribution<double> gauss(0, 1);

  int current = -1;
  double closest = std::numeric_limits<double>::infinity();
  bool table = false;
  std::vector<Segment> plan;
  double t_plan = 0, plan_length = 0;
  bool finished = false;
  for (int step = 0; step < c.max_steps; ++step) {
    int target = chooser.Choose(rng);
    if (target < 0) {
      finished = true;
      break;
    }
    if (target != current) closest = std::numeric_limits<double>::infinity();
    if (c.feedback) {
      current = target;
    } else if (target != current) {
      // Up and over to the new disk, then down into it, minimum jerk.
      current = target;
      Eigen::Vector3d p = world.gripper();
      Eigen::Vector3d goal = Goal(world, target, c);
      double lift = std::max({p.z(), goal.z(), c.travel_height * (0.8 + 0.4 * u01(rng))});
      chooser.Avoid(&avoid);
      double pass = avoid.empty() ? 0.0 : PassHeight(world, avoid, p, goal, c.clearance);
      lift = std::max(lift, pass);
      Eigen::Vector3d above = goal;
      above.z() = lift;
      double travel = visit_time - c.dwell;
      plan = {{p, above, 0.7 * travel}, {above, goal, 0.3 * travel}, {goal, goal, c.dwell}};
      if (pass > 0) {  // straight up first, then over what is in the way
        Eigen::Vector3d up = p;
        up.z() = lift;
        plan = {{p, up, 0.25 * travel},
                {up, above, 0.45 * travel},
                {above, goal, 0.3 * travel},
                {goal, goal, c.dwell}};
      }
      t_plan = 0;
      plan_length = 0;
      for (const Segment& s : plan) plan_length += s.duration;
    }
    // Reference position and velocity at t_plan (timed plans only).
    Eigen::Vector3d ref = world.gripper(), ref_v = Eigen::Vector3d::Zero();
    if (!plan.empty()) ref = plan.back().to;
    double t = t_plan;
    for (const Segment& s : plan) {
      if (t <= s.duration) {
        double tau = s.duration > 0 ? t / s.duration : 1.0;
        ref = s.from + (s.to - s.from) * MinJerk(tau);
        ref_v = (s.to - s.from) * MinJerkRate(tau) / std::max(s.duration, 1e-9);
        break;
      }
      t -= s.duration;
    }
    t_plan = std::min(t_plan + dt, plan_length);
    // Smooth noise: an Ornstein-Uhlenbeck velocity perturbation.
    for (int k = 0; k < 3; ++k)
      noise[k] += -noise[k] * dt * 2.0 + c.noise * std::sqrt(dt) * 2.0 * gauss(rng);
    Eigen::Vector3d v;
    if (c.feedback) {
      // Aim at the hover point, lifted by up to travel_height while far from
      // it horizontally; saturate the speed.
      Eigen::Vector3d p = world.gripper(), goal = Goal(world, current, c);
      double horizontal = (goal - p).head<2>().norm();
      Eigen::Vector3d aim =
          goal + Eigen::Vector3d(0, 0, std::min(c.travel_height, 0.5 * horizontal));
      chooser.Avoid(&avoid);
      if (!avoid.empty()) {
        // Over what is in the way: aim above it, and climb before moving on
        // while lower than that.
        double pass = PassHeight(world, avoid, p, goal, c.clearance);
        if (pass > 0) {
          aim.z() = std::max(aim.z(), pass + 0.02);
          if (p.z() < pass) aim.head<2>() = p.head<2>() + 0.2 * (aim.head<2>() - p.head<2>());
        }
      }
      v = c.feedback_gain * (aim - p);
      double cruise = c.cruise_speed * speed;
      if (v.norm() > cruise) v *= cruise / v.norm();
      // Keep moving until the region is entered: a clone of a demonstration
      // that slows to ~0 at the aim point stalls at the region's boundary.
      const double floor_speed = std::min(c.min_speed * speed, cruise);
      if (v.norm() > 1e-9 && v.norm() < floor_speed) v *= floor_speed / v.norm();
      v += noise;
    } else {
      v = ref_v + c.gain * (ref - world.gripper()) + noise;
    }

    jog.Action(world, v, act.data());
    A.push_back(act);
    StepResult r = world.Step(act.data());
    record_state();
    closest = std::min(closest, Gap(world, current, world.gripper()));
    chooser.Observe(feat.data());
    if (r.terminated) {
      table = true;
      break;
    }
  }
  Trajectory tr;
  tr.finished = finished;
  if (!finished) {
    tr.target = current;
    tr.closest = current >= 0 ? closest : 0.0;
    chooser.Avoid(&avoid);
    tr.stop = table ? DemoStop::kTable : Diagnose(world, avoid, &tr.limit_joint);
  }
  auto to_matrix = [](const std::vector<std::vector<double>>& rows, int cols) {
    Eigen::MatrixXd m(static_cast<int>(rows.size()), cols);
    for (size_t i = 0; i < rows.size(); ++i)
      for (int j = 0; j < cols; ++j) m(static_cast<int>(i), j) = rows[i][j];
    return m;
  };
  tr.observations = to_matrix(O, no);
  tr.actions = to_matrix(A, na);
  tr.states = to_matrix(S, static_cast<int>(S[0].size()));
  tr.features = to_matrix(F, nf);
  return tr;
}

const char* DemoStopName(DemoStop stop) {
  switch (stop) {
    case DemoStop::kNone:
      return "finished";
    case DemoStop::kTimeout:
      return "timeout";
    case DemoStop::kJointLimit:
      return "joint limit";
    case DemoStop::kTable:
      return "table";
    case DemoStop::kObstacle:
      return "obstacle";
    case DemoStop::kSingularity:
      return "singularity";
  }
  return "?";
}

void ReplayStates(World& world, const Eigen::MatrixXd& states,
                  const std::function<void(int step, const World& w)>& visit) {
  std::vector<double> s(static_cast<size_t>(states.cols()));
  for (int t = 0; t < states.rows(); ++t) {
    for (int k = 0; k < states.cols(); ++k) s[k] = states(t, k);
    world.RestoreState(s);
    visit(t, world);
  }
}

}  // namespace agrl::sim
