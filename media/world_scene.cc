#include <cmath>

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
  const sim::TableSpec& t = world.scene().table;
  int top = renderer->AddMesh(ToRender(sim::MakeBox({t.size.x(), t.size.y(), 0.04})));
  fixed_.push_back(Part{top, -1,
                        Eigen::Isometry3d(Eigen::Translation3d(t.center.x(), t.center.y(), -0.02)),
                        Mat(0.50f, 0.36f, 0.23f, 0.06f, 12)});
  int leg = renderer->AddMesh(ToRender(sim::MakeBox({0.05, 0.05, 0.71})));
  const double lx = t.size.x() / 2 - 0.05, ly = t.size.y() / 2 - 0.05;
  for (double x : {t.center.x() - lx, t.center.x() + lx})
    for (double y : {t.center.y() - ly, t.center.y() + ly})
      fixed_.push_back(Part{leg, -1, Eigen::Isometry3d(Eigen::Translation3d(x, y, -0.395)),
                            Mat(0.25f, 0.2f, 0.16f)});
  int floor = renderer->AddMesh(ToRender(sim::MakeBox({8, 8, 0.02})));
  fixed_.push_back(
      Part{floor, -1,
           Eigen::Isometry3d(Eigen::Translation3d(t.center.x() - 0.25, t.center.y() - 0.1, -0.76)),
           Mat(0.55f, 0.56f, 0.58f, 0.02f, 8)});
  // The regions: a disk lies flat on the table; a target sphere or box is
  // drawn as an outline (the gripper enters it and stays visible); an
  // obstacle is solid, with a dark frame along its edges.
  int disk_mesh = -1, sphere_mesh = -1, cube_mesh = -1;
  auto disk = [&] {
    return disk_mesh >= 0
               ? disk_mesh
               : disk_mesh = renderer->AddMesh(ToRender(sim::MakeCylinder(1.0, 1.0, 64)));
  };
  auto sphere = [&] {
    return sphere_mesh >= 0
               ? sphere_mesh
               : sphere_mesh = renderer->AddMesh(ToRender(sim::MakeSphere(1.0, 24, 48)));
  };
  auto cube = [&] {
    return cube_mesh >= 0 ? cube_mesh
                          : cube_mesh = renderer->AddMesh(ToRender(sim::MakeBox({1, 1, 1})));
  };
  const std::vector<sim::RegionSpec>& rs = world.scene().regions;
  for (size_t i = 0; i < rs.size(); ++i) {
    const sim::RegionSpec& r = rs[i];
    const int ri = static_cast<int>(i);
    const render::Material m = Mat(r.color.x(), r.color.y(), r.color.z(), 0.1f, 16);
    const render::Material frame =
        Mat(r.color.x() * 0.25f, r.color.y() * 0.25f, r.color.z() * 0.25f, 0.1f, 16);
    const double bar = 0.006;
    // An outline is one mesh (its bars or beads merged) drawn once: a
    // target sphere or box costs about what a disk costs (media_bench's
    // BM_RegionShapes), not a draw of a full mesh per bead.
    auto box_edges = [&](const Eigen::Vector3d& size, const render::Material& mat) {
      sim::TriangleMesh edges;
      for (int axis = 0; axis < 3; ++axis)
        for (int a = -1; a <= 1; a += 2)
          for (int b = -1; b <= 1; b += 2) {
            Eigen::Vector3d at = Eigen::Vector3d::Zero();
            int u = (axis + 1) % 3, v = (axis + 2) % 3;
            at[u] = a * size[u] / 2;
            at[v] = b * size[v] / 2;
            Eigen::Vector3d sc = Eigen::Vector3d::Constant(bar);
            sc[axis] = size[axis] + bar;
            edges.Append(sim::MakeBox(sc), Eigen::Isometry3d(Eigen::Translation3d(at)));
          }
      regions_.push_back(RegionPart{renderer->AddMesh(ToRender(edges)), ri,
                                    Eigen::Isometry3d::Identity(), Eigen::Vector3f::Ones(), mat,
                                    false});
    };
    switch (r.shape) {
      case sim::RegionShape::kDisk:
        regions_.push_back(RegionPart{
            disk(), ri, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.002)),
            Eigen::Vector3f(static_cast<float>(r.radius), static_cast<float>(r.radius), 0.004f),
            r.role == sim::RegionRole::kObstacle ? frame : m, false});
        if (r.role ==
            sim::RegionRole::kObstacle)  // a dark disk with the colour inside: a warning ring
          regions_.push_back(RegionPart{disk(), ri,
                                        Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.003)),
                                        Eigen::Vector3f(static_cast<float>(0.7 * r.radius),
                                                        static_cast<float>(0.7 * r.radius), 0.004f),
                                        m, false});
        break;
      case sim::RegionShape::kSphere:
        if (r.role == sim::RegionRole::kObstacle) {
          regions_.push_back(RegionPart{sphere(), ri, Eigen::Isometry3d::Identity(),
                                        Eigen::Vector3f::Constant(static_cast<float>(r.radius)), m,
                                        true});
        } else {
          // Three great circles of small beads, and a small core: one mesh.
          const sim::TriangleMesh bead = sim::MakeSphere(bar, 4, 8);
          sim::TriangleMesh outline = sim::MakeSphere(0.15 * r.radius, 12, 24);
          for (int axis = 0; axis < 3; ++axis)
            for (int k = 0; k < 48; ++k) {
              double a = 2 * M_PI * k / 48;
              Eigen::Vector3d at = Eigen::Vector3d::Zero();
              at[(axis + 1) % 3] = r.radius * std::cos(a);
              at[(axis + 2) % 3] = r.radius * std::sin(a);
              outline.Append(bead, Eigen::Isometry3d(Eigen::Translation3d(at)));
            }
          regions_.push_back(RegionPart{renderer->AddMesh(ToRender(outline)), ri,
                                        Eigen::Isometry3d::Identity(), Eigen::Vector3f::Ones(), m,
                                        false});
        }
        break;
      case sim::RegionShape::kBox:
        if (r.role == sim::RegionRole::kObstacle) {
          regions_.push_back(
              RegionPart{cube(), ri, Eigen::Isometry3d::Identity(), r.size.cast<float>(), m, true});
          box_edges(r.size + Eigen::Vector3d::Constant(0.004), frame);
        } else {
          box_edges(r.size, m);
        }
        break;
    }
  }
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
  for (const RegionPart& p : regions_) {
    render::Instance in;
    in.mesh = p.mesh;
    in.pose =
        (Eigen::Translation3d(s.regions[static_cast<size_t>(p.region)]) * p.local).cast<float>();
    in.scale = p.scale;
    in.material = p.material;
    in.casts_shadow = p.casts_shadow;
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
