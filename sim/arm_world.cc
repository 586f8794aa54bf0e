// The paper's arm world in Bullet (Featherstone btMultiBody built from our
// URDF model): velocity motors at 240 Hz under a 20 Hz control step.

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fsa/internal/check.h"
#include "sim/internal/disks.h"
#include "sim/world.h"

namespace agrl::sim {

Eigen::Matrix<double, 7, 1> ArmHome() {
  Eigen::Matrix<double, 7, 1> q;
  q << 0.252, -1.372, -0.055, 1.522, 0.011, 1.421, 0.0;
  return q;
}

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
  explicit ArmWorld(const ArmWorldConfig& c) : config_(c) {
    model_ = LoadUrdf(c.urdf);
    tip_ = model_.FindLink(c.tip_link);
    if (tip_ < 0)
      throw ModelError(c.urdf + ": error: no link named '" + c.tip_link +
                       "' (the gripper point, ArmWorldConfig::tip_link)");
    if (model_.num_dofs != 7)
      throw ModelError(c.urdf + ": error: the arm world needs 7 joints, the model has " +
                       std::to_string(model_.num_dofs));
    substeps_ = std::max(1, static_cast<int>(std::lround(c.physics_hz / c.control_hz)));
    dt_ = 1.0 / c.physics_hz;
    for (int j = 0; j < 7; ++j) obs_names_.push_back("j" + std::to_string(j));
    for (const auto& d : DiskNames())
      for (const char* a : {"_x", "_y", "_z"}) obs_names_.push_back(d + a);
    feature_names_ = internal::FeatureNames(7);
    q_.setZero(7);
    qd_.setZero(7);
    BuildBullet();
    Reset(0);
  }

  std::string name() const override { return "arm"; }
  int observation_size() const override { return 16; }
  int action_size() const override { return 7; }
  double action_limit() const override { return config_.max_joint_velocity; }
  const std::vector<std::string>& observation_names() const override { return obs_names_; }
  const std::vector<std::string>& feature_names() const override { return feature_names_; }
  int step_count() const override { return step_; }
  int horizon() const override { return config_.horizon; }
  double control_period() const override { return 1.0 / config_.control_hz; }
  const RobotModel* model() const override { return &model_; }
  int tip_link() const override { return tip_; }

  void Reset(uint64_t seed) override {
    rng_.seed(seed);
    internal::PlaceDisks(rng_, config_.disk_x, config_.disk_y, config_.min_disk_separation, disks_);
    const Eigen::Matrix<double, 7, 1> home = ArmHome();
    std::uniform_real_distribution<double> u(-config_.start_spread, config_.start_spread);
    for (int attempt = 0;; ++attempt) {
      for (int i = 0; i < 7; ++i) {
        const Joint& j = model_.joints[model_.dof_joint[i]];
        q_[i] = std::clamp(home[i] + u(rng_), j.lower, j.upper);
      }
      ForwardKinematics(model_, q_.data(), Eigen::Isometry3d::Identity(), &poses_);
      if (poses_[tip_].translation().z() >= config_.min_start_height && LinksAboveTable()) break;
      AGRL_CHECK(attempt < 100000, "no start configuration with the gripper above the table");
    }
    qd_.setZero();
    step_ = 0;
    SetBulletState();
  }

  StepResult Step(const double* action) override {
    double limit = config_.max_joint_velocity;
    for (int i = 0; i < 7; ++i) {
      double a = std::isfinite(action[i]) ? action[i] : 0.0;
      cmd_[i] = std::clamp(a, -limit, limit);
    }
    // Baxter's joint velocity servo runs at 1 kHz, far above our 20 Hz: the
    // commanded velocity takes effect at once (set on the multibody), and
    // the motors hold it against the arm's dynamic coupling in between.
    for (int i = 0; i < 7; ++i) {
      const Joint& j = model_.joints[model_.dof_joint[i]];
      double q = mb_->getJointPos(link_of_dof_[i]);
      mb_->setJointVel(link_of_dof_[i], std::clamp(cmd_[i], (j.lower - q) / dt_, (j.upper - q) / dt_));
    }
    for (int s = 0; s < substeps_; ++s) {
      for (int i = 0; i < 7; ++i) {
        // Keep inside the joint limits: no velocity that would cross one this substep.
        const Joint& j = model_.joints[model_.dof_joint[i]];
        double q = mb_->getJointPos(link_of_dof_[i]);
        double v = std::clamp(cmd_[i], (j.lower - q) / dt_, (j.upper - q) / dt_);
        motors_[i]->setVelocityTarget(v, 1.0);
      }
      world_->stepSimulation(dt_, 0, dt_);
      // The motors' iterative solve can overshoot a limit by a milliradian:
      // hold every joint inside its limits (a hard stop).
      for (int i = 0; i < 7; ++i) {
        const Joint& j = model_.joints[model_.dof_joint[i]];
        double q = mb_->getJointPos(link_of_dof_[i]);
        if (q < j.lower || q > j.upper) {
          mb_->setJointPos(link_of_dof_[i], std::clamp(q, j.lower, j.upper));
          mb_->setJointVel(link_of_dof_[i], 0.0);
        }
      }
    }
    ReadBulletState();
    ++step_;
    StepResult r;
    r.terminated = gripper().z() < config_.table_margin;
    r.truncated = step_ >= config_.horizon;
    return r;
  }

  void Observe(double* obs) const override {
    for (int i = 0; i < 7; ++i) obs[i] = q_[i];
    Eigen::Vector3d g = gripper();
    for (int d = 0; d < kNumDisks; ++d)
      for (int c = 0; c < 3; ++c) obs[7 + 3 * d + c] = disks_[d][c] - g[c];
  }

  void Features(double* f) const override {
    for (int i = 0; i < 7; ++i) f[i] = q_[i];
    internal::WriteDiskFeatures(gripper(), disks_, f + 7);
  }

  Eigen::Vector3d gripper() const override { return poses_[tip_].translation(); }
  Eigen::Vector3d disk(int i) const override { return disks_[i]; }

  std::vector<double> SaveState() const override {
    std::vector<double> s;
    for (int i = 0; i < 7; ++i) s.push_back(q_[i]);
    for (int i = 0; i < 7; ++i) s.push_back(qd_[i]);
    for (int d = 0; d < kNumDisks; ++d)
      for (int c = 0; c < 3; ++c) s.push_back(disks_[d][c]);
    s.push_back(step_);
    return s;
  }
  void RestoreState(const std::vector<double>& s) override {
    AGRL_CHECK(s.size() == 24, "arm state has 24 values");
    for (int i = 0; i < 7; ++i) q_[i] = s[i], qd_[i] = s[7 + i];
    for (int d = 0; d < kNumDisks; ++d)
      for (int c = 0; c < 3; ++c) disks_[d][c] = s[14 + 3 * d + c];
    step_ = static_cast<int>(s[23]);
    ForwardKinematics(model_, q_.data(), Eigen::Isometry3d::Identity(), &poses_);
    SetBulletState();
  }

  SceneState Scene() const override {
    SceneState s;
    s.link_poses = poses_;
    s.gripper = gripper();
    for (int d = 0; d < kNumDisks; ++d) s.disks[d] = disks_[d];
    s.disk_radius = config_.disk_radius;
    return s;
  }

  std::vector<Eigen::Isometry3d> PhysicsLinkPoses() const override {
    std::vector<Eigen::Isometry3d> out;
    for (size_t l = 0; l < model_.links.size(); ++l) out.push_back(BulletLinkPose(static_cast<int>(l)));
    return out;
  }

  // Bullet's own pose of a link frame.
  Eigen::Isometry3d BulletLinkPose(int link) const {
    int j = model_.links[link].parent_joint;
    btTransform com = j < 0 ? mb_->getBaseWorldTransform() : mb_->getLink(j).m_cachedWorldTransform;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    btQuaternion r = com.getRotation();
    t.linear() = Eigen::Quaterniond(r.w(), r.x(), r.y(), r.z()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(com.getOrigin().x(), com.getOrigin().y(), com.getOrigin().z());
    return t * Eigen::Translation3d(-Com(link));
  }

  const Eigen::VectorXd& joint_velocities() const { return qd_; }

 private:
  Eigen::Vector3d Com(int link) const {
    return model_.links[link].mass > 0 ? model_.links[link].com : Eigen::Vector3d::Zero();
  }

  bool LinksAboveTable() const {
    // Every link origin beyond the shoulder stays above the table top.
    for (size_t l = 2; l < poses_.size(); ++l)
      if (poses_[l].translation().z() < 0.03) return false;
    return true;
  }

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
    table_shape_ = std::make_unique<btBoxShape>(btVector3(0.6, 0.8, 0.05));
    table_ = std::make_unique<btCollisionObject>();
    table_->setCollisionShape(table_shape_.get());
    table_->setWorldTransform(btTransform(btQuaternion::getIdentity(), btVector3(0.75, 0.1, -0.05)));
    world_->addCollisionObject(table_.get(), 2, 1);

    const int n = static_cast<int>(model_.joints.size());
    const Link& root = model_.links[model_.root];
    mb_ = std::make_unique<btMultiBody>(n, std::max(root.mass, 1e-3), btVector3(1e-4, 1e-4, 1e-4),
                                        /*fixedBase=*/true, /*canSleep=*/false);
    mb_->setBaseWorldTransform(btTransform::getIdentity());
    link_of_dof_.assign(model_.num_dofs, -1);
    for (int i = 0; i < n; ++i) {
      const Joint& j = model_.joints[i];
      const Link& child = model_.links[j.child];
      double mass = child.mass > 0 ? child.mass : 1e-3;
      Eigen::Vector3d inertia = Eigen::Vector3d::Constant(1e-6);
      if (child.mass > 0) inertia = child.inertia.diagonal();
      inertia = inertia.cwiseMax(1e-6);
      btQuaternion rot_parent_to_this = BtQ(j.origin.linear().transpose());
      btVector3 parent_com_to_pivot = Bt(j.origin.translation() - Com(j.parent));
      btVector3 pivot_to_com = Bt(Com(j.child));
      int parent = model_.links[j.parent].parent_joint;  // -1 for the base
      switch (j.type) {
        case JointType::kRevolute:
        case JointType::kContinuous:
          mb_->setupRevolute(i, mass, Bt(inertia), parent, rot_parent_to_this, Bt(j.axis),
                             parent_com_to_pivot, pivot_to_com, true);
          break;
        case JointType::kPrismatic:
          mb_->setupPrismatic(i, mass, Bt(inertia), parent, rot_parent_to_this, Bt(j.axis),
                              parent_com_to_pivot, pivot_to_com, true);
          break;
        case JointType::kFixed:
          mb_->setupFixed(i, mass, Bt(inertia), parent, rot_parent_to_this, parent_com_to_pivot,
                          pivot_to_com, true);
          break;
      }
      if (j.dof >= 0) link_of_dof_[j.dof] = i;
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
          case ShapeType::kBox: shape = std::make_unique<btBoxShape>(Bt(s.size / 2)); break;
          case ShapeType::kCylinder:
            shape = std::make_unique<btCylinderShapeZ>(btVector3(s.size[0], s.size[0], s.size[1] / 2));
            break;
          case ShapeType::kSphere: shape = std::make_unique<btSphereShape>(s.size[0]); break;
          case ShapeType::kMesh: {
            auto hull = std::make_unique<btConvexHullShape>();
            for (const auto& p : s.mesh.positions) hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
            hull->recalcLocalAabb();
            shape = std::move(hull);
            break;
          }
        }
        // Shapes are placed relative to the link's COM frame.
        Eigen::Isometry3d local = Eigen::Translation3d(-Com(link)) * s.origin;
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

  void SetBulletState() {
    for (int i = 0; i < 7; ++i) {
      mb_->setJointPos(link_of_dof_[i], q_[i]);
      mb_->setJointVel(link_of_dof_[i], qd_[i]);
    }
    mb_->clearForcesAndTorques();
    mb_->clearVelocities();
    for (int i = 0; i < 7; ++i) mb_->setJointVel(link_of_dof_[i], qd_[i]);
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
    for (int i = 0; i < 7; ++i) {
      q_[i] = mb_->getJointPos(link_of_dof_[i]);
      qd_[i] = mb_->getJointVel(link_of_dof_[i]);
    }
    ForwardKinematics(model_, q_.data(), Eigen::Isometry3d::Identity(), &poses_);
  }

 public:
  // Members in creation order; destroyed in reverse.
  ArmWorldConfig config_;
  RobotModel model_;
  int tip_ = -1;
  int substeps_ = 12;
  double dt_ = 1.0 / 240;
  std::vector<std::string> obs_names_, feature_names_;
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
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors_;
  std::vector<int> link_of_dof_;
  btAlignedObjectArray<btQuaternion> scratch_q_;
  btAlignedObjectArray<btVector3> scratch_m_;

  std::mt19937_64 rng_;
  Eigen::Vector3d disks_[kNumDisks];
  Eigen::VectorXd q_, qd_;
  double cmd_[7] = {0, 0, 0, 0, 0, 0, 0};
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

std::unique_ptr<World> MakeArmWorld(const ArmWorldConfig& config) {
  return std::make_unique<ArmWorld>(config);
}

}  // namespace agrl::sim
