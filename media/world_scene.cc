#include "media/internal/parts.h"

namespace agrl::media::internal {
namespace {

render::Mesh ToRender(const sim::TriangleMesh& m) {
  render::Mesh r;
  r.positions = m.positions;
  r.normals = m.normals;
  r.indices = m.indices;
  return r;
}

render::Material Mat(float r, float g, float b, float spec = 0.2f, float shin = 24) {
  render::Material m;
  m.albedo = Eigen::Vector3f(r, g, b);
  m.specular = spec;
  m.shininess = shin;
  return m;
}

}  // namespace

WorldScene::WorldScene(render::Renderer* renderer, const sim::World& world) {
  if (const sim::RobotModel* model = world.model()) {
    // Links that only fixed joints connect to the root never move.
    fixed_links_.assign(model->links.size(), 0);
    fixed_links_[model->root] = 1;
    for (const sim::Joint& j : model->joints)
      if (j.type == sim::JointType::kFixed && fixed_links_[j.parent]) fixed_links_[j.child] = 1;
    for (size_t l = 0; l < model->links.size(); ++l) {
      for (const sim::Visual& v : model->links[l].visuals) {
        int mesh = renderer->AddMesh(ToRender(v.shape.mesh));
        robot_.push_back(Part{mesh, static_cast<int>(l), v.shape.origin,
                              Mat(v.rgba.x(), v.rgba.y(), v.rgba.z(), 0.35f, 48)});
      }
    }
  } else {
    point_mesh_ = renderer->AddMesh(ToRender(sim::MakeSphere(0.02, 16, 32)));
  }
  // The table (top at z = 0, as in sim), its legs and the floor.
  int top = renderer->AddMesh(ToRender(sim::MakeBox({1.2, 1.6, 0.04})));
  fixed_.push_back(Part{top, -1, Eigen::Isometry3d(Eigen::Translation3d(0.75, 0.1, -0.02)),
                        Mat(0.50f, 0.36f, 0.23f, 0.06f, 12)});
  int leg = renderer->AddMesh(ToRender(sim::MakeBox({0.05, 0.05, 0.71})));
  for (double x : {0.2, 1.3})
    for (double y : {-0.65, 0.85})
      fixed_.push_back(Part{leg, -1, Eigen::Isometry3d(Eigen::Translation3d(x, y, -0.395)),
                            Mat(0.25f, 0.2f, 0.16f)});
  int floor = renderer->AddMesh(ToRender(sim::MakeBox({8, 8, 0.02})));
  fixed_.push_back(Part{floor, -1, Eigen::Isometry3d(Eigen::Translation3d(0.5, 0, -0.76)),
                        Mat(0.55f, 0.56f, 0.58f, 0.02f, 8)});
  disk_mesh_ = renderer->AddMesh(ToRender(sim::MakeCylinder(1.0, 1.0, 64)));
}

void WorldScene::Fill(const sim::SceneState& s, render::Scene* scene) const {
  // Near to far (robot, disks, table, floor): early depth tests skip the
  // hidden fragments, which is most of llvmpipe's work.
  scene->instances.clear();
  for (const Part& p : robot_) {
    render::Instance in;
    in.mesh = p.mesh;
    in.pose = (s.link_poses[p.link] * p.local).cast<float>();
    in.material = p.material;
    in.is_static = fixed_links_[p.link];  // bolted to the world: cached with the table
    scene->instances.push_back(in);
  }
  if (point_mesh_ >= 0) {
    render::Instance in;
    in.mesh = point_mesh_;
    in.pose = Eigen::Isometry3f(Eigen::Translation3f(s.gripper.cast<float>()));
    in.material = Mat(0.95f, 0.6f, 0.05f, 0.5f, 64);
    scene->instances.push_back(in);
  }
  for (int d = 0; d < sim::kNumDisks; ++d) {
    render::Instance in;
    in.mesh = disk_mesh_;
    in.pose = Eigen::Isometry3f(Eigen::Translation3f(s.disks[d].cast<float>() + Eigen::Vector3f(0, 0, 0.002f)));
    in.scale = Eigen::Vector3f(static_cast<float>(s.disk_radius), static_cast<float>(s.disk_radius), 0.004f);
    Eigen::Vector4f c = sim::DiskColor(d);
    in.material = Mat(c.x(), c.y(), c.z(), 0.1f, 16);
    in.casts_shadow = false;
    in.is_static = true;
    scene->instances.push_back(in);
  }
  for (size_t i = 0; i < fixed_.size(); ++i) {
    const Part& p = fixed_[i];
    render::Instance in;
    in.mesh = p.mesh;
    in.pose = p.local.cast<float>();
    in.material = p.material;
    in.casts_shadow = i + 1 < fixed_.size();  // the floor only receives
    in.is_static = true;
    scene->instances.push_back(in);
  }
}

}  // namespace agrl::media::internal
