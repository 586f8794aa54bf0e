// A URDF robot's world in Bullet (Featherstone btMultiBody built from our
// URDF model): velocity motors at 240 Hz under a 20 Hz control step, on the
// scene's table among its regions (which are not solid: the task decides
// what touching one means).

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "sim/ik.h"
#include "sim/world.h"

namespace agrl::sim {

namespace {

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
btQuaternion BtQ(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
btTransform BtT(const Eigen::Isometry3d& t) {
  return btTransform(BtQ(t.linear()), Bt(t.translation()));
}

class ArmWorld final : public World {
 public:
  explicit ArmWorld(const SceneSpec& scene) : scene_(scene), config_(scene.robot) {
    LoadOptions lo;
    lo.package_paths = config_.package_paths;
    lo.colors = config_.colors == "urdf"     ? ColorSource::kUrdf
                : config_.colors == "meshes" ? ColorSource::kMeshes
                                             : ColorSource::kDefault;
    model_ = LoadUrdf(config_.urdf, lo);
    tip_ = model_.FindLink(config_.tip);
    if (tip_ < 0) {
      std::string links;
      for (const Link& l : model_.links) links += (links.empty() ? "" : ", ") + l.name;
      throw SceneError(scene_.source + ": error: robot.tip: " + config_.urdf +
                       " has no link named '" + config_.tip + "' (its links: " + links + ")");
    }
    ResolveJoints();
    ComputeReach();
    if (config_.start_spread < 0) config_.start_spread = DerivedSpread();
    substeps_ = std::max(1, static_cast<int>(std::lround(config_.physics_hz / scene_.control_hz)));
    dt_ = 1.0 / config_.physics_hz;
    const int n = static_cast<int>(actuated_.size());
    for (int j = 0; j < n; ++j) obs_names_.push_back("j" + std::to_string(j));
    obs_keys_.push_back({"joint_pos", n});
    for (const auto& r : scene_.regions) {
      for (const char* a : {"_x", "_y", "_z"}) obs_names_.push_back(r.name + a);
      obs_keys_.push_back({r.name + "_rel", 3});
    }
    feature_names_ = SceneFeatureNames(scene_, n);
    centres_.assign(scene_.regions.size(), Eigen::Vector3d::Zero());
    q_ = home_full_;
    qd_.setZero(model_.num_dofs);
    cmd_.setZero(model_.num_dofs);
    BuildBullet();
    Reset(0);
  }

  std::string name() const override { return "arm"; }
  const SceneSpec& scene() const override { return scene_; }
  int observation_size() const override { return static_cast<int>(obs_names_.size()); }
  int action_size() const override { return static_cast<int>(actuated_.size()); }
  double action_limit() const override { return config_.max_joint_velocity; }
  const std::vector<std::string>& observation_names() const override { return obs_names_; }
  const std::vector<ObsKey>& observation_keys() const override { return obs_keys_; }
  const std::vector<std::string>& feature_names() const override { return feature_names_; }
  int step_count() const override { return step_; }
  int horizon() const override { return scene_.horizon; }
  double control_period() const override { return 1.0 / scene_.control_hz; }
  const RobotModel* model() const override { return &model_; }
  int tip_link() const override { return tip_; }
  Eigen::Vector3d tip_offset() const override { return config_.tip_offset; }
  void Configuration(std::vector<double>* q) const override {
    q->assign(q_.data(), q_.data() + q_.size());
  }
  const std::vector<int>& actuated_dofs() const override { return actuated_; }
  const std::vector<double>& home() const override { return home_; }
  Eigen::Isometry3d base() const override { return config_.base; }

  void Reset(uint64_t seed) override {
    rng_.seed(seed);
    internal::PlaceRegions(scene_, rng_, centres_.data(), &reach_);
    std::uniform_real_distribution<double> u(-config_.start_spread, config_.start_spread);
    q_ = home_full_;
    for (int attempt = 0;; ++attempt) {
      for (size_t i = 0; i < actuated_.size(); ++i) {
        const Joint& j = model_.joints[model_.dof_joint[actuated_[i]]];
        q_[actuated_[i]] = std::clamp(home_[i] + u(rng_), j.lower, j.upper);
      }
      ForwardKinematics(model_, q_.data(), config_.base, &poses_);
      if (gripper().z() >= config_.min_start_height && LinksAboveTable() &&
          !internal::InsideObstacle(scene_, centres_.data(), gripper()))
        break;
      if (attempt >= 100000)
        throw SceneError(
            scene_.source + ": error: no start configuration within robot.start_spread " +
            std::to_string(config_.start_spread) + " rad of robot.home puts the tip " +
            std::to_string(config_.min_start_height) +
            " m above the table, every moving link above it and the tip outside the obstacles");
    }
    qd_.setZero();
    step_ = 0;
    SetBulletState();
  }

  StepResult Step(const double* action) override {
    double limit = config_.max_joint_velocity;
    for (size_t i = 0; i < actuated_.size(); ++i) {
      double a = std::isfinite(action[i]) ? action[i] : 0.0;
      cmd_[actuated_[i]] = std::clamp(a, -limit, limit);
    }
    const int nd = model_.num_dofs;
    // Baxter's joint velocity servo runs at 1 kHz, far above our 20 Hz: the
    // commanded velocity takes effect at once (set on the multibody), and
    // the motors hold it against the arm's dynamic coupling in between.
    // Joints off the actuated list are commanded to rest: held where they are.
    for (int i = 0; i < nd; ++i) {
      const Joint& j = model_.joints[model_.dof_joint[i]];
      double q = mb_->getJointPos(link_of_dof_[i]);
      mb_->setJointVel(link_of_dof_[i],
                       std::clamp(cmd_[i], (j.lower - q) / dt_, (j.upper - q) / dt_));
    }
    for (int s = 0; s < substeps_; ++s) {
      for (int i = 0; i < nd; ++i) {
        // Keep inside the joint limits: no velocity that would cross one this substep.
        const Joint& j = model_.joints[model_.dof_joint[i]];
        double q = mb_->getJointPos(link_of_dof_[i]);
        double v = std::clamp(cmd_[i], (j.lower - q) / dt_, (j.upper - q) / dt_);
        motors_[i]->setVelocityTarget(v, 1.0);
      }
      world_->stepSimulation(dt_, 0, dt_);
      // The motors' iterative solve can overshoot a limit by a milliradian:
      // hold every joint inside its limits (a hard stop), then the mimic
      // joints at their leaders' positions.
      for (int i = 0; i < nd; ++i) {
        const Joint& j = model_.joints[model_.dof_joint[i]];
        double q = mb_->getJointPos(link_of_dof_[i]);
        if (q < j.lower || q > j.upper) {
          mb_->setJointPos(link_of_dof_[i], std::clamp(q, j.lower, j.upper));
          mb_->setJointVel(link_of_dof_[i], 0.0);
        }
      }
      if (!mimic_links_.empty()) HoldMimics();
    }
    ReadBulletState();
    ++step_;
    StepResult r;
    r.terminated = gripper().z() < scene_.table_margin;
    r.truncated = step_ >= scene_.horizon;
    return r;
  }

  void Observe(double* obs) const override {
    const int n = static_cast<int>(actuated_.size());
    for (int i = 0; i < n; ++i) obs[i] = q_[actuated_[i]];
    Eigen::Vector3d g = gripper();
    for (size_t d = 0; d < centres_.size(); ++d)
      for (int c = 0; c < 3; ++c) obs[n + 3 * d + c] = centres_[d][c] - g[c];
  }

  void Features(double* f) const override {
    const int n = static_cast<int>(actuated_.size());
    for (int i = 0; i < n; ++i) f[i] = q_[actuated_[i]];
    internal::WriteRegionFeatures(scene_, gripper(), centres_.data(), f + n);
  }

  Eigen::Vector3d gripper() const override {
    return config_.tip_offset.isZero(0) ? poses_[tip_].translation()
                                        : Eigen::Vector3d(poses_[tip_] * config_.tip_offset);
  }
  Eigen::Vector3d region(int i) const override { return centres_[static_cast<size_t>(i)]; }

  std::vector<double> SaveState() const override {
    std::vector<double> s;
    for (int d : actuated_) s.push_back(q_[d]);
    for (int d : actuated_) s.push_back(qd_[d]);
    for (const auto& c : centres_)
      for (int k = 0; k < 3; ++k) s.push_back(c[k]);
    s.push_back(step_);
    return s;
  }
  void RestoreState(const std::vector<double>& s) override {
    const size_t n = actuated_.size(), expected = 2 * n + 3 * centres_.size() + 1;
    if (s.size() != expected)
      throw SceneError(scene_.source + ": error: a state of this world has " +
                       std::to_string(expected) + " values (" + std::to_string(n) +
                       " joints, their velocities, " + std::to_string(centres_.size()) +
                       " region centres, the step), got " + std::to_string(s.size()) +
                       ": recorded in another scene?");
    q_ = home_full_;
    qd_.setZero();
    for (size_t i = 0; i < n; ++i) q_[actuated_[i]] = s[i], qd_[actuated_[i]] = s[n + i];
    for (size_t d = 0; d < centres_.size(); ++d)
      for (int c = 0; c < 3; ++c) centres_[d][c] = s[2 * n + 3 * d + c];
    step_ = static_cast<int>(s.back());
    ForwardKinematics(model_, q_.data(), config_.base, &poses_);
    SetBulletState();
  }

  SceneState Snapshot() const override {
    SceneState s;
    s.link_poses = poses_;
    s.gripper = gripper();
    s.regions = centres_;
    return s;
  }

  std::vector<Eigen::Isometry3d> PhysicsLinkPoses() const override {
    std::vector<Eigen::Isometry3d> out;
    for (size_t l = 0; l < model_.links.size(); ++l)
      out.push_back(BulletLinkPose(static_cast<int>(l)));
    return out;
  }

  // Bullet's own pose of a link frame.
  Eigen::Isometry3d BulletLinkPose(int link) const {
    int j = model_.links[link].parent_joint;
    btTransform com = j < 0 ? mb_->getBaseWorldTransform() : mb_->getLink(j).m_cachedWorldTransform;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    btQuaternion r = com.getRotation();
    t.linear() = Eigen::Quaterniond(r.w(), r.x(), r.y(), r.z()).toRotationMatrix();
    t.translation() =
        Eigen::Vector3d(com.getOrigin().x(), com.getOrigin().y(), com.getOrigin().z());
    if (!rotated_[static_cast<size_t>(link)]) return t * Eigen::Translation3d(-Com(link));
    return t * BodyFrame(link).inverse();
  }

  std::vector<Eigen::Matrix3d> PhysicsInertias() const override {
    std::vector<Eigen::Matrix3d> out;
    for (size_t l = 0; l < model_.links.size(); ++l) {
      int j = model_.links[l].parent_joint;
      if (j < 0) {
        out.push_back(Eigen::Matrix3d::Zero());  // the fixed base: no dynamics
        continue;
      }
      const btTransform& w = mb_->getLink(j).m_cachedWorldTransform;
      btQuaternion r = w.getRotation();
      Eigen::Matrix3d R = Eigen::Quaterniond(r.w(), r.x(), r.y(), r.z()).toRotationMatrix();
      const btVector3& d = mb_->getLink(j).m_inertiaLocal;
      out.push_back(R * Eigen::Vector3d(d.x(), d.y(), d.z()).asDiagonal() * R.transpose());
    }
    return out;
  }

  const Eigen::VectorXd& joint_velocities() const { return qd_; }

 private:
  Eigen::Vector3d Com(int link) const {
    return model_.links[link].mass > 0 ? model_.links[link].com : Eigen::Vector3d::Zero();
  }

  // Bullet's frame of a link: at its centre of mass, along the principal
  // axes of its inertia (Bullet takes a diagonal inertia); the link's own
  // axes when its inertia is already diagonal there (rotated_ false).
  Eigen::Isometry3d BodyFrame(int link) const {
    Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
    f.translation() = Com(link);
    f.linear() = principal_[static_cast<size_t>(link)];
    return f;
  }

  // The principal axes (a rotation, columns the axes) and moments of each
  // link's inertia about its COM.
  void PrincipalAxes() {
    const size_t n = model_.links.size();
    principal_.assign(n, Eigen::Matrix3d::Identity());
    moments_.assign(n, Eigen::Vector3d::Constant(1e-6));
    rotated_.assign(n, false);
    for (size_t l = 0; l < n; ++l) {
      const Link& k = model_.links[l];
      if (k.mass <= 0) continue;
      const Eigen::Matrix3d& I = k.inertia;
      if (I(0, 1) == 0 && I(0, 2) == 0 && I(1, 2) == 0 && I(1, 0) == 0 && I(2, 0) == 0 &&
          I(2, 1) == 0) {
        moments_[l] = I.diagonal();
        continue;
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (I + I.transpose()));
      Eigen::Matrix3d P = eig.eigenvectors();
      if (P.determinant() < 0) P.col(2) = -P.col(2);  // a rotation
      principal_[l] = P;
      moments_[l] = eig.eigenvalues();
      rotated_[l] = true;
    }
  }

  bool LinksAboveTable() const {
    // Every link origin that a joint moves stays above the table top.
    for (size_t l = 0; l < poses_.size(); ++l)
      if (!fixed_to_root_[l] && poses_[l].translation().z() < 0.03) return false;
    return true;
  }

  // The actuated dofs (by name, or the movable joints from the root to the
  // tip) and the home configuration of every dof.
  void ResolveJoints() {
    fixed_to_root_.assign(model_.links.size(), 0);
    fixed_to_root_[model_.root] = 1;
    for (const Joint& j : model_.joints)
      if (j.type == JointType::kFixed && fixed_to_root_[j.parent]) fixed_to_root_[j.child] = 1;
    if (config_.joints.empty()) {
      for (int l = tip_; model_.links[l].parent_joint >= 0;
           l = model_.joints[model_.links[l].parent_joint].parent)
        if (model_.joints[model_.links[l].parent_joint].dof >= 0)
          actuated_.insert(actuated_.begin(), model_.joints[model_.links[l].parent_joint].dof);
    } else {
      for (const std::string& name : config_.joints) {
        int j = model_.FindJoint(name);
        if (j < 0 || model_.joints[j].dof < 0) {
          std::string movable;
          for (const Joint& m : model_.joints)
            if (m.dof >= 0) movable += (movable.empty() ? "" : ", ") + m.name;
          throw SceneError(scene_.source + ": error: robot.joints: '" + name +
                           "' is not a movable joint of " + config_.urdf +
                           " (its movable joints: " + movable + ")");
        }
        if (std::find(actuated_.begin(), actuated_.end(), model_.joints[j].dof) != actuated_.end())
          throw SceneError(scene_.source + ": error: robot.joints: '" + name + "' is listed twice");
        actuated_.push_back(model_.joints[j].dof);
      }
    }
    if (actuated_.empty())
      throw SceneError(scene_.source + ": error: " + config_.urdf +
                       " has no movable joint between its root and '" + config_.tip +
                       "': nothing to actuate");
    auto mid = [](const Joint& j) {
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper)) return 0.0;
      return 0.5 * (j.lower + j.upper);
    };
    home_full_.setZero(model_.num_dofs);
    for (int d = 0; d < model_.num_dofs; ++d)
      home_full_[d] = mid(model_.joints[model_.dof_joint[d]]);
    if (!config_.home.empty() && config_.home.size() != actuated_.size())
      throw SceneError(scene_.source + ": error: robot.home has " +
                       std::to_string(config_.home.size()) + " values, the robot has " +
                       std::to_string(actuated_.size()) + " actuated joints");
    chain_ = std::make_unique<TipChain>(model_, config_.base, actuated_, tip_, config_.tip_offset,
                                        home_full_, &scene_.table);
    // The regions are checked first: a home above regions out of reach
    // cannot be found, and the region is what the message must name.
    Eigen::VectorXd given = home_full_;
    for (size_t i = 0; i < config_.home.size(); ++i) given[actuated_[i]] = config_.home[i];
    CheckReach(config_.home.empty() ? Eigen::VectorXd() : given);
    if (config_.home.empty()) config_.home = SolveHome();
    home_.resize(actuated_.size());
    for (size_t i = 0; i < actuated_.size(); ++i) {
      const Joint& j = model_.joints[model_.dof_joint[actuated_[i]]];
      double h = config_.home[i];
      if (h < j.lower || h > j.upper)
        throw SceneError(scene_.source + ": error: robot.home: " + std::to_string(h) +
                         " is outside the limits [" + std::to_string(j.lower) + ", " +
                         std::to_string(j.upper) + "] of joint " + j.name);
      home_[i] = h;
      home_full_[actuated_[i]] = h;
    }
  }

  // The regions' area: the box around the fixed regions' centres and the
  // sample boxes (obstacles left out), and the height of its top.
  void RegionArea(Eigen::Vector3d* lo, Eigen::Vector3d* hi, double* top) const {
    *lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    *hi = -*lo;
    *top = 0;
    for (const RegionSpec& g : scene_.regions) {
      if (g.role == RegionRole::kObstacle) continue;
      const Eigen::Vector3d a = g.sampled ? g.sample_lo : g.at, b = g.sampled ? g.sample_hi : g.at;
      *lo = lo->cwiseMin(a);
      *hi = hi->cwiseMax(b);
      const double extent = g.shape == RegionShape::kDisk  ? 0.0
                            : g.shape == RegionShape::kBox ? 0.5 * g.size.z()
                                                           : g.radius;
      *top = std::max(*top, b.z() + extent);
    }
    if (!std::isfinite(lo->x())) {  // no region to go to: the table's middle
      *lo = *hi = Eigen::Vector3d(scene_.table.center.x(), scene_.table.center.y(), 0.0);
    }
  }

  // A home for a robot whose scene gives none: the tip above the middle of
  // the regions' area, at the first height that works (15 cm over their
  // top, then higher, then 12 cm), the gripper pointing down where the tip
  // hangs from a hand (else the tip alone), from the chain's starts in
  // order; the first pose that is clear of the table by 3 cm, away from
  // every joint limit and well conditioned is home.
  std::vector<double> SolveHome() const {
    Eigen::Vector3d lo, hi;
    double top;
    RegionArea(&lo, &hi, &top);
    const Eigen::Vector2d middle = 0.5 * (lo + hi).head<2>();
    const std::vector<Eigen::VectorXd> starts = chain_->Starts(25);
    double closest = std::numeric_limits<double>::infinity();
    for (bool down : {true, false}) {
      if (down && !chain_->has_hand()) continue;
      TipChain::Options o;
      o.point_down = down;
      for (double h : {0.15, 0.2, 0.25, 0.3, 0.12, 0.35, 0.4, 0.5}) {
        if (top + h < config_.min_start_height) continue;
        const Eigen::Vector3d target(middle.x(), middle.y(), top + h);
        for (const Eigen::VectorXd& s : starts) {
          TipChain::Solution sol = chain_->Solve(target, s, o);
          closest = std::min(closest, sol.error);
          if (!sol.converged || chain_->Clearance(sol.q) < 0.03 ||
              chain_->AtLimit(sol.q, 0.1) >= 0 || chain_->Conditioning(sol.q) < 0.1)
            continue;
          std::vector<double> home;
          for (int d : actuated_) home.push_back(sol.q[d]);
          return home;
        }
      }
    }
    char b[320];
    std::snprintf(b, sizeof b,
                  "robot.home is not given, and no pose puts the tip %.2f-%.2f m above the "
                  "regions' middle (%.3g, %.3g) within the joint limits, clear of the table and "
                  "away from singularities (closest %.3g m)",
                  0.12, 0.5, middle.x(), middle.y(), closest);
    throw SceneError(scene_.source + ": error: " + b + ": give robot.home");
  }

  // The reach check (from `home`, when not empty, then the chain's
  // starts): each fixed region (a disk's point 2 cm above its centre, a
  // sphere's or box's centre, well inside) and each corner of each sample
  // box must be a point the tip reaches by IK within the joint limits, not
  // through the table. Obstacles are not visited and not checked.
  // ComputeReach: the sampling bound: the summed lengths of the links from the first actuated
  // joint to the tip (and the prismatic joints' travel), around that
  // joint's pivot, which a sample must be within.
  void CheckReach(const Eigen::VectorXd& home) const {
    for (const RegionSpec& g : scene_.regions) {
      if (g.role == RegionRole::kObstacle) continue;
      const Eigen::Vector3d lift(0, 0, g.shape == RegionShape::kDisk ? 0.02 : 0.0);
      // Reached when the tip gets within 1 cm of a disk's point, or 2 mm
      // inside a sphere or box (at least halfway to its centre).
      const double inside = g.shape == RegionShape::kSphere ? g.radius
                            : g.shape == RegionShape::kBox  ? 0.5 * g.size.minCoeff()
                                                            : 0.0;
      const double within = inside > 0 ? std::max(0.5 * inside, inside - 0.002) : 0.01;
      std::vector<Eigen::Vector3d> points;
      if (!g.sampled) {
        points.push_back(g.at + lift);
      } else {
        for (int c = 0; c < 8; ++c) {
          Eigen::Vector3d p((c & 1 ? g.sample_hi : g.sample_lo).x(),
                            (c & 2 ? g.sample_hi : g.sample_lo).y(),
                            (c & 4 ? g.sample_hi : g.sample_lo).z());
          if (std::find(points.begin(), points.end(), p + lift) == points.end())
            points.push_back(p + lift);
        }
      }
      for (const Eigen::Vector3d& p : points) {
        ReachResult r = ReachPoint(*chain_, p, home, -0.02, within);
        if (r.reached) continue;
        char b[320], where[96];
        std::snprintf(where, sizeof where, "(%.3g, %.3g, %.3g)", p.x(), p.y(), p.z());
        if (std::isfinite(r.closest))
          std::snprintf(b, sizeof b, "the tip comes no closer than %.3g m to %s", r.closest, where);
        else
          std::snprintf(b, sizeof b, "the tip reaches %s only through the table", where);
        throw SceneError(
            scene_.source + ": error: region '" + g.name + "'" +
            (g.sampled ? std::string(": its sample box's corner is out of reach: ")
                       : std::string(" is out of reach: ")) +
            b + " (IK within the joint limits, clear of the table): " +
            (g.sampled ? "shrink its sample box or move it closer" : "move it closer"));
      }
    }
  }

  void ComputeReach() {
    std::vector<int> chain;  // joints from the tip up to the first actuated one
    int first = -1;
    for (int l = tip_; model_.links[l].parent_joint >= 0;
         l = model_.joints[model_.links[l].parent_joint].parent) {
      const int j = model_.links[l].parent_joint;
      chain.push_back(j);
      if (model_.joints[j].dof >= 0 &&
          std::find(actuated_.begin(), actuated_.end(), model_.joints[j].dof) != actuated_.end())
        first = static_cast<int>(chain.size()) - 1;
    }
    chain.resize(static_cast<size_t>(first + 1));
    double r = config_.tip_offset.norm();
    for (int k = 0; k < first;
         ++k) {  // the joints below the first: their offsets from the one above
      const Joint& j = model_.joints[chain[static_cast<size_t>(k)]];
      r += j.origin.translation().norm();
      if (j.type == JointType::kPrismatic) r += std::max(std::abs(j.lower), std::abs(j.upper));
    }
    const Joint& j0 = model_.joints[chain[static_cast<size_t>(first)]];
    if (j0.type == JointType::kPrismatic) r += std::max(std::abs(j0.lower), std::abs(j0.upper));
    std::vector<Eigen::Isometry3d> poses;
    ForwardKinematics(model_, home_full_.data(), config_.base, &poses);
    reach_.centre = poses[static_cast<size_t>(j0.parent)] * j0.origin.translation();
    reach_.radius = r;
    reach_.joint = j0.name;
  }

  // robot.start_spread when the scene gives none: the tip's spread around
  // home in proportion to the regions' area. Uniform joint offsets in
  // [-s, s] move the tip by about s |J|_F / sqrt(3) (J the tip's Jacobian
  // at home); the paper's 0.45 rad gives Baxter kSpreadPerArea of the
  // area's half diagonal, and every robot gets the same share.
  double DerivedSpread() const {
    Eigen::Vector3d lo, hi;
    double top;
    RegionArea(&lo, &hi, &top);
    const double half_diagonal = std::max(0.05, 0.5 * (hi - lo).head<2>().norm());
    std::vector<Eigen::Isometry3d> poses;
    ForwardKinematics(model_, home_full_.data(), config_.base, &poses);
    Eigen::MatrixXd J(3, model_.num_dofs);
    PointJacobian(model_, poses, tip_, poses[tip_] * config_.tip_offset, J);
    double frobenius = 0;
    for (int d : actuated_) frobenius += J.col(d).squaredNorm();
    frobenius = std::sqrt(frobenius);
    if (!(frobenius > 0)) return 0.45;
    return std::clamp(kSpreadPerArea * half_diagonal * std::sqrt(3.0) / frobenius, 0.05, 0.6);
  }
  static constexpr double kSpreadPerArea =
      0.749;  // Baxter's |J|_F 0.940 at home, area 0.35 x 0.55 m

  void BuildBullet() {
    collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    solver_ = std::make_unique<btMultiBodyConstraintSolver>();
    world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), collision_config_.get());
    // Baxter runs in gravity-compensation mode: the arm's controller cancels
    // gravity, so the simulated arm has none.
    world_->setGravity(btVector3(0, 0, 0));
    world_->getSolverInfo().m_numIterations = config_.solver_iterations;

    // The table: a static box whose top is z = 0.
    const TableSpec& t = scene_.table;
    table_shape_ = std::make_unique<btBoxShape>(btVector3(t.size.x() / 2, t.size.y() / 2, 0.05));
    table_ = std::make_unique<btCollisionObject>();
    table_->setCollisionShape(table_shape_.get());
    table_->setWorldTransform(
        btTransform(btQuaternion::getIdentity(), btVector3(t.center.x(), t.center.y(), -0.05)));
    world_->addCollisionObject(table_.get(), 2, 1);

    const int n = static_cast<int>(model_.joints.size());
    const Link& root = model_.links[model_.root];
    mb_ = std::make_unique<btMultiBody>(n, std::max(root.mass, 1e-3), btVector3(1e-4, 1e-4, 1e-4),
                                        /*fixedBase=*/true, /*canSleep=*/false);
    // Bullet's base frame is the root link's centre of mass.
    PrincipalAxes();
    rotated_[static_cast<size_t>(model_.root)] =
        false;  // the fixed base has no dynamics: its COM frame
    principal_[static_cast<size_t>(model_.root)].setIdentity();
    mb_->setBaseWorldTransform(BtT(config_.base * Eigen::Translation3d(Com(model_.root))));
    link_of_dof_.assign(model_.num_dofs, -1);
    for (int i = 0; i < n; ++i) {
      const Joint& j = model_.joints[i];
      const Link& child = model_.links[j.child];
      double mass = child.mass > 0 ? child.mass : 1e-3;
      Eigen::Vector3d inertia = moments_[static_cast<size_t>(j.child)].cwiseMax(1e-6);
      btQuaternion rot_parent_to_this = BtQ(j.origin.linear().transpose());
      btVector3 parent_com_to_pivot = Bt(j.origin.translation() - Com(j.parent));
      btVector3 pivot_to_com = Bt(Com(j.child));
      Eigen::Vector3d axis = j.axis;
      if (rotated_[static_cast<size_t>(j.parent)] || rotated_[static_cast<size_t>(j.child)]) {
        // Bullet's frames are the links' principal-axes frames: the joint's
        // rotation, offsets and axis expressed in them.
        const Eigen::Matrix3d& Pp = principal_[static_cast<size_t>(j.parent)];
        const Eigen::Matrix3d& Pc = principal_[static_cast<size_t>(j.child)];
        rot_parent_to_this = BtQ(Pc.transpose() * j.origin.linear().transpose() * Pp);
        parent_com_to_pivot = Bt(Pp.transpose() * (j.origin.translation() - Com(j.parent)));
        pivot_to_com = Bt(Pc.transpose() * Com(j.child));
        axis = Pc.transpose() * j.axis;
      }
      int parent = model_.links[j.parent].parent_joint;  // -1 for the base
      switch (j.type) {
        case JointType::kRevolute:
        case JointType::kContinuous:
          mb_->setupRevolute(i, mass, Bt(inertia), parent, rot_parent_to_this, Bt(axis),
                             parent_com_to_pivot, pivot_to_com, true);
          break;
        case JointType::kPrismatic:
          mb_->setupPrismatic(i, mass, Bt(inertia), parent, rot_parent_to_this, Bt(axis),
                              parent_com_to_pivot, pivot_to_com, true);
          break;
        case JointType::kFixed:
          mb_->setupFixed(i, mass, Bt(inertia), parent, rot_parent_to_this, parent_com_to_pivot,
                          pivot_to_com, true);
          break;
      }
      if (j.dof >= 0) link_of_dof_[j.dof] = i;
      if (j.mimic >= 0) mimic_links_.push_back(i);
    }
    mb_->finalizeMultiDof();
    mb_->setLinearDamping(0);
    mb_->setAngularDamping(0);
    mb_->setHasSelfCollision(false);
    world_->addMultiBody(mb_.get());

    // Colliders: one compound per link with its collision shapes.
    auto make_compound = [&](int link) -> btCompoundShape* {
      const Link& l = model_.links[link];
      if (l.collisions.empty()) return nullptr;
      auto compound = std::make_unique<btCompoundShape>();
      for (const Shape& s : l.collisions) {
        std::unique_ptr<btCollisionShape> shape;
        switch (s.type) {
          case ShapeType::kBox:
            shape = std::make_unique<btBoxShape>(Bt(s.size / 2));
            break;
          case ShapeType::kCylinder:
            shape =
                std::make_unique<btCylinderShapeZ>(btVector3(s.size[0], s.size[0], s.size[1] / 2));
            break;
          case ShapeType::kSphere:
            shape = std::make_unique<btSphereShape>(s.size[0]);
            break;
          case ShapeType::kMesh: {
            auto hull = std::make_unique<btConvexHullShape>();
            for (const auto& p : s.mesh.positions)
              hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
            hull->recalcLocalAabb();
            shape = std::move(hull);
            break;
          }
        }
        // Shapes are placed relative to the link's COM frame.
        Eigen::Isometry3d local = rotated_[static_cast<size_t>(link)]
                                      ? BodyFrame(link).inverse() * s.origin
                                      : Eigen::Translation3d(-Com(link)) * s.origin;
        compound->addChildShape(BtT(local), shape.get());
        shapes_.push_back(std::move(shape));
      }
      btCompoundShape* raw = compound.get();
      shapes_.push_back(std::move(compound));
      return raw;
    };
    if (btCompoundShape* c = make_compound(model_.root)) {
      auto col = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), -1);
      col->setCollisionShape(c);
      col->setWorldTransform(mb_->getBaseWorldTransform());
      world_->addCollisionObject(col.get(), 1, 0);  // the pedestal touches nothing
      mb_->setBaseCollider(col.get());
      colliders_.push_back(std::move(col));
    }
    for (int i = 0; i < n; ++i) {
      btCompoundShape* c = make_compound(model_.joints[i].child);
      if (c == nullptr) continue;
      auto col = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), i);
      col->setCollisionShape(c);
      world_->addCollisionObject(col.get(), 1, 2);  // arm links collide with the table only
      mb_->getLink(i).m_collider = col.get();
      colliders_.push_back(std::move(col));
    }
    for (int d = 0; d < model_.num_dofs; ++d) {
      auto motor = std::make_unique<btMultiBodyJointMotor>(mb_.get(), link_of_dof_[d], 0.0,
                                                           config_.motor_max_impulse);
      world_->addMultiBodyConstraint(motor.get());
      motors_.push_back(std::move(motor));
    }
  }

  // Mimic joints follow their leaders (Bullet has no such constraint on a
  // multibody's own joints): set after every physics step.
  void HoldMimics() {
    for (int i = 0; i < model_.num_dofs; ++i) mimic_q_[i] = mb_->getJointPos(link_of_dof_[i]);
    for (int link : mimic_links_) {
      mb_->setJointPos(link, model_.joints[link].Position(model_.joints, mimic_q_.data()));
      mb_->setJointVel(link, 0.0);
    }
  }

  void SetBulletState() {
    for (int i = 0; i < model_.num_dofs; ++i) {
      mb_->setJointPos(link_of_dof_[i], q_[i]);
      mb_->setJointVel(link_of_dof_[i], qd_[i]);
    }
    mimic_q_.resize(model_.num_dofs);
    if (!mimic_links_.empty()) HoldMimics();
    mb_->clearForcesAndTorques();
    mb_->clearVelocities();
    for (int i = 0; i < model_.num_dofs; ++i) mb_->setJointVel(link_of_dof_[i], qd_[i]);
    scratch_q_.resize(mb_->getNumLinks() + 1);
    scratch_m_.resize(mb_->getNumLinks() + 1);
    mb_->forwardKinematics(scratch_q_, scratch_m_);
    mb_->updateCollisionObjectWorldTransforms(scratch_q_, scratch_m_);
    // Forget contacts and warm starts: a reset must not depend on history.
    btOverlappingPairCache* pairs = broadphase_->getOverlappingPairCache();
    for (auto& c : colliders_)
      if (c->getBroadphaseHandle() != nullptr)
        pairs->cleanProxyFromPairs(c->getBroadphaseHandle(), dispatcher_.get());
    if (table_->getBroadphaseHandle() != nullptr)
      pairs->cleanProxyFromPairs(table_->getBroadphaseHandle(), dispatcher_.get());
    solver_->reset();
  }

  void ReadBulletState() {
    mb_->forwardKinematics(scratch_q_, scratch_m_);  // refresh Bullet's cached link poses
    for (int i = 0; i < model_.num_dofs; ++i) {
      q_[i] = mb_->getJointPos(link_of_dof_[i]);
      qd_[i] = mb_->getJointVel(link_of_dof_[i]);
    }
    ForwardKinematics(model_, q_.data(), config_.base, &poses_);
  }

 public:
  // Members in creation order; destroyed in reverse.
  SceneSpec scene_;
  RobotSpec config_;
  RobotModel model_;
  int tip_ = -1;
  std::vector<int> actuated_;        // model dof of each action component
  std::vector<double> home_;         // of the actuated joints
  Eigen::VectorXd home_full_;        // of every dof
  std::vector<char> fixed_to_root_;  // per link
  int substeps_ = 12;
  double dt_ = 1.0 / 240;
  std::vector<std::string> obs_names_, feature_names_;
  std::vector<ObsKey> obs_keys_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btBoxShape> table_shape_;
  std::unique_ptr<btCollisionObject> table_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::unique_ptr<btMultiBody> mb_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<Eigen::Matrix3d> principal_;  // by link: Bullet's frame's axes in the link's
  std::vector<Eigen::Vector3d> moments_;    // by link: principal moments of inertia
  std::vector<bool> rotated_;               // by link: principal_ is not the identity
  internal::Reach reach_;
  std::unique_ptr<TipChain> chain_;  // IK over the actuated joints
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors_;
  std::vector<int> link_of_dof_;
  std::vector<int> mimic_links_;  // Bullet links (= joint indices) of mimic joints
  std::vector<double> mimic_q_;   // scratch: every dof's position
  btAlignedObjectArray<btQuaternion> scratch_q_;
  btAlignedObjectArray<btVector3> scratch_m_;

  std::mt19937_64 rng_;
  std::vector<Eigen::Vector3d> centres_;
  Eigen::VectorXd q_, qd_, cmd_;  // every dof
  std::vector<Eigen::Isometry3d> poses_;
  int step_ = 0;

  ~ArmWorld() override {
    // Remove from the world before the objects go.
    for (auto& m : motors_) world_->removeMultiBodyConstraint(m.get());
    for (auto& c : colliders_) world_->removeCollisionObject(c.get());
    world_->removeMultiBody(mb_.get());
    world_->removeCollisionObject(table_.get());
  }
};

}  // namespace

std::unique_ptr<World> MakeArmWorld(const SceneSpec& scene) {
  return std::make_unique<ArmWorld>(scene);
}

}  // namespace agrl::sim
