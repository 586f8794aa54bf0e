#include "sim/model.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "base/printable.h"
#include "base/read_file.h"

namespace agrl::sim {

namespace fs = std::filesystem;

void TriangleMesh::Append(const TriangleMesh& o, const Eigen::Isometry3d& pose) {
  uint32_t base = static_cast<uint32_t>(positions.size());
  Eigen::Isometry3f p = pose.cast<float>();
  for (const auto& v : o.positions) positions.push_back(p * v);
  for (const auto& n : o.normals) normals.push_back((p.linear() * n).normalized());
  for (uint32_t i : o.indices) indices.push_back(base + i);
}

TriangleMesh MakeBox(const Eigen::Vector3d& size) {
  TriangleMesh m;
  Eigen::Vector3f h = (size / 2).cast<float>();
  // Six faces, four vertices each, outward normals.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      int u = (axis + 1) % 3, v = (axis + 2) % 3;
      uint32_t base = static_cast<uint32_t>(m.positions.size());
      const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        Eigen::Vector3f p;
        p[axis] = sign * h[axis];
        p[u] = c[0] * h[u];
        p[v] = c[1] * h[v];
        m.positions.push_back(p);
        m.normals.push_back(n);
      }
      if (sign > 0) {
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      } else {
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
    }
  }
  return m;
}

TriangleMesh MakeCylinder(double radius, double length, int segments) {
  TriangleMesh m;
  float r = static_cast<float>(radius), h = static_cast<float>(length / 2);
  for (int i = 0; i <= segments; ++i) {  // side
    float a =
        2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
    Eigen::Vector3f n(std::cos(a), std::sin(a), 0);
    m.positions.push_back(Eigen::Vector3f(r * n.x(), r * n.y(), -h));
    m.positions.push_back(Eigen::Vector3f(r * n.x(), r * n.y(), h));
    m.normals.push_back(n);
    m.normals.push_back(n);
  }
  for (uint32_t i = 0; i < static_cast<uint32_t>(segments); ++i) {
    uint32_t a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
  }
  for (int cap = -1; cap <= 1; cap += 2) {  // caps
    uint32_t centre = static_cast<uint32_t>(m.positions.size());
    Eigen::Vector3f n(0, 0, static_cast<float>(cap));
    m.positions.push_back(Eigen::Vector3f(0, 0, cap * h));
    m.normals.push_back(n);
    for (int i = 0; i <= segments; ++i) {
      float a =
          2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
      m.positions.push_back(Eigen::Vector3f(r * std::cos(a), r * std::sin(a), cap * h));
      m.normals.push_back(n);
    }
    for (uint32_t i = 0; i < static_cast<uint32_t>(segments); ++i) {
      uint32_t a = centre + 1 + i, b = centre + 2 + i;
      if (cap > 0) {
        m.indices.insert(m.indices.end(), {centre, a, b});
      } else {
        m.indices.insert(m.indices.end(), {centre, b, a});
      }
    }
  }
  return m;
}

TriangleMesh MakeSphere(double radius, int rings, int segments) {
  TriangleMesh m;
  for (int i = 0; i <= rings; ++i) {
    double th = M_PI * i / rings;
    for (int j = 0; j <= segments; ++j) {
      double ph = 2 * M_PI * j / segments;
      Eigen::Vector3d n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      m.positions.push_back((radius * n).cast<float>());
      m.normals.push_back(n.cast<float>());
    }
  }
  uint32_t w = static_cast<uint32_t>(segments + 1);
  for (uint32_t i = 0; i < static_cast<uint32_t>(rings); ++i)
    for (uint32_t j = 0; j < static_cast<uint32_t>(segments); ++j) {
      uint32_t a = i * w + j, b = a + w;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

double Joint::Position(const std::vector<Joint>& joints, const double* q) const {
  if (dof >= 0) return q[dof];
  if (mimic >= 0)
    return mimic_multiplier * joints[static_cast<size_t>(mimic)].Position(joints, q) + mimic_offset;
  return 0.0;
}

namespace {
// The meshes of a file, read and checked (LoadMesh's rules), with the
// index of the assimp mesh each vertex and triangle came from.
struct LoadedMesh {
  TriangleMesh mesh;
  std::vector<unsigned> triangle_source;  // per triangle
  std::vector<int> material;              // per assimp mesh: its material, -1 default
  std::vector<Eigen::Vector4f> colors;    // per material
  std::vector<char> has_color;            // per material
  unsigned largest = 0;                   // the assimp mesh with the most faces
};
LoadedMesh ReadMesh(const std::string& path, const Eigen::Vector3d& scale);
}  // namespace

TriangleMesh LoadMesh(const std::string& path, const Eigen::Vector3d& scale,
                      Eigen::Vector4f* color) {
  LoadedMesh l = ReadMesh(path, scale);
  if (color != nullptr) {
    const int m = l.material[l.largest];
    if (m >= 0 && l.has_color[static_cast<size_t>(m)]) *color = l.colors[static_cast<size_t>(m)];
  }
  return std::move(l.mesh);
}

std::vector<MeshPart> LoadMeshParts(const std::string& path, const Eigen::Vector3d& scale) {
  LoadedMesh l = ReadMesh(path, scale);
  // One part per material, in the order the materials first appear.
  std::vector<int> part_of(l.colors.size() + 1, -1);
  std::vector<MeshPart> parts;
  std::vector<std::vector<int>> remap;  // per part: old vertex -> new
  for (size_t t = 0; t < l.triangle_source.size(); ++t) {
    const int m = l.material[l.triangle_source[t]];
    const size_t key = static_cast<size_t>(m + 1);
    if (part_of[key] < 0) {
      part_of[key] = static_cast<int>(parts.size());
      MeshPart p;
      if (m >= 0 && l.has_color[static_cast<size_t>(m)]) {
        p.rgba = l.colors[static_cast<size_t>(m)];
        p.has_color = true;
      }
      parts.push_back(std::move(p));
      remap.emplace_back(l.mesh.positions.size(), -1);
    }
    const size_t k = static_cast<size_t>(part_of[key]);
    MeshPart& p = parts[k];
    for (int i = 0; i < 3; ++i) {
      const uint32_t v = l.mesh.indices[3 * t + static_cast<size_t>(i)];
      int& to = remap[k][v];
      if (to < 0) {
        to = static_cast<int>(p.mesh.positions.size());
        p.mesh.positions.push_back(l.mesh.positions[v]);
        p.mesh.normals.push_back(l.mesh.normals[v]);
      }
      p.mesh.indices.push_back(static_cast<uint32_t>(to));
    }
  }
  return parts;
}

namespace {
LoadedMesh ReadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  {
    // The real reason a mesh cannot be read: missing, a directory, a loop
    // of links, a FIFO or a device, or larger than a mesh should be.
    int err = 0;
    const std::string why = base::RegularFileProblem(path, &err);
    if (err == ENOENT) throw ModelError(path + ": error: mesh file not found");
    if (!why.empty())
      throw ModelError(path + ": error: cannot read the mesh: " + why +
                       " (expected a mesh file: STL, OBJ, DAE, glTF)");
    std::error_code ec;
    if (fs::file_size(path, ec) > (uintmax_t{1} << 28))
      throw ModelError(path +
                       ": error: cannot read the mesh: it is larger than agrl reads "
                       "(256 MiB)");
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw ModelError(path + ": error: cannot read mesh: " +
                     (scene == nullptr ? importer.GetErrorString() : "no meshes in the file"));
  // assimp turns every COLLADA file y up (a Z_UP file is rotated by -90
  // degrees about x); URDF meshes are z up: turn them back.
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool y_up = ext == ".dae";
  auto up = [&](float x, float y, float z) {
    return y_up ? Eigen::Vector3f(x, -z, y) : Eigen::Vector3f(x, y, z);
  };
  LoadedMesh out;
  TriangleMesh& m = out.mesh;
  unsigned largest = 0, largest_faces = 0;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* mesh = scene->mMeshes[k];
    if (mesh->mNumFaces > largest_faces) largest = k, largest_faces = mesh->mNumFaces;
    out.material.push_back(
        mesh->mMaterialIndex < scene->mNumMaterials ? static_cast<int>(mesh->mMaterialIndex) : -1);
    uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw ModelError(path + ": error: vertex " + std::to_string(v) + " of mesh " +
                         std::to_string(k) + " is not finite (NaN or infinite coordinates)");
      Eigen::Vector3f pu = up(p.x, p.y, p.z);
      m.positions.push_back(Eigen::Vector3f(static_cast<float>(pu.x() * scale.x()),
                                            static_cast<float>(pu.y() * scale.y()),
                                            static_cast<float>(pu.z() * scale.z())));
      Eigen::Vector3f n(0, 0, 1);
      if (mesh->HasNormals()) {
        const aiVector3D& q = mesh->mNormals[v];
        n = up(q.x, q.y, q.z);
      }
      m.normals.push_back(n);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      for (int i = 0; i < 3; ++i) m.indices.push_back(base + face.mIndices[i]);
      out.triangle_source.push_back(k);
    }
  }
  if (m.indices.empty()) throw ModelError(path + ": error: the mesh has no triangles");
  out.largest = largest;
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    const aiMaterial* mat = scene->mMaterials[i];
    aiColor4D d;
    aiString name;
    mat->Get(AI_MATKEY_NAME, name);
    // assimp's stand-in for files without materials is "DefaultMaterial".
    const bool has = std::string(name.C_Str()) != AI_DEFAULT_MATERIAL_NAME &&
                     aiGetMaterialColor(mat, AI_MATKEY_COLOR_DIFFUSE, &d) == AI_SUCCESS;
    out.colors.push_back(has ? Eigen::Vector4f(d.r, d.g, d.b, d.a)
                             : Eigen::Vector4f(0.7f, 0.7f, 0.72f, 1.0f));
    out.has_color.push_back(has);
  }
  return out;
}
}  // namespace

int RobotModel::FindLink(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}
int RobotModel::FindJoint(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  return -1;
}

namespace {

// urdfdom reports parse errors through console_bridge: keep the last one.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (first_error.empty()) first_error = text;
      last_error = text;
    }
  }
  std::string first_error, last_error;
};

Eigen::Isometry3d ToIso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

std::string ResolveMesh(const std::string& urdf_path, const std::string& filename,
                        const LoadOptions& options, const std::string& link) {
  const std::string package = "package://";
  const std::string file = "file://";
  if (filename.rfind(package, 0) == 0) {
    std::string rest = filename.substr(package.size());
    // package://NAME/PATH names a file inside a package directory: a path
    // that climbs out of it (.. past its top) or is absolute is refused.
    const fs::path lexical = fs::path(rest).lexically_normal();
    if (rest.empty() || fs::path(rest).is_absolute() || lexical.empty() || *lexical.begin() == "..")
      throw ModelError(urdf_path + ": error: link '" + base::Printable(link) + "': mesh '" +
                       base::Printable(filename) +
                       "' climbs out of its package directory (package://PACKAGE/PATH names a "
                       "file inside a package path)");
    for (const auto& dir : options.package_paths) {
      fs::path candidate = fs::path(dir) / rest;
      std::error_code ec;
      if (fs::exists(candidate, ec)) return candidate.string();
    }
    std::string searched;
    for (const auto& d : options.package_paths) searched += " " + d;
    throw ModelError(urdf_path + ": error: link '" + link + "': mesh '" + filename +
                     "' not found in the package path (" +
                     (searched.empty() ? std::string(" none given") : searched) + " )");
  }
  std::string f = filename.rfind(file, 0) == 0 ? filename.substr(file.size()) : filename;
  fs::path p(f);
  if (p.is_relative()) p = fs::path(urdf_path).parent_path() / p;
  return p.string();
}

Shape MakeShape(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
                const std::string& urdf_path, const LoadOptions& options, const std::string& link,
                Eigen::Vector4f* color = nullptr) {
  if (!g) throw ModelError(urdf_path + ": error: link '" + link + "' has geometry without a shape");
  Shape s;
  s.origin = ToIso(origin);
  switch (g->type) {
    case urdf::Geometry::BOX: {
      auto* b = static_cast<const urdf::Box*>(g.get());
      s.type = ShapeType::kBox;
      s.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      s.mesh = MakeBox(s.size);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      auto* c = static_cast<const urdf::Cylinder*>(g.get());
      s.type = ShapeType::kCylinder;
      s.size = Eigen::Vector3d(c->radius, c->length, 0);
      s.mesh = MakeCylinder(c->radius, c->length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      auto* sp = static_cast<const urdf::Sphere*>(g.get());
      s.type = ShapeType::kSphere;
      s.size = Eigen::Vector3d(sp->radius, 0, 0);
      s.mesh = MakeSphere(sp->radius);
      break;
    }
    case urdf::Geometry::MESH: {
      auto* m = static_cast<const urdf::Mesh*>(g.get());
      s.type = ShapeType::kMesh;
      s.scale = Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z);
      s.mesh_file = ResolveMesh(urdf_path, m->filename, options, link);
      try {
        s.mesh = LoadMesh(s.mesh_file, s.scale, color);
      } catch (const ModelError& e) {
        throw ModelError(std::string(e.what()) + " (mesh of link '" + link + "' in " + urdf_path +
                         ")");
      }
      break;
    }
  }
  return s;
}

}  // namespace

RobotModel LoadUrdf(const std::string& path, const LoadOptions& options) {
  std::string text;
  int err = 0;
  if (const std::string problem = base::RegularFileProblem(path, &err); !problem.empty())
    throw ModelError(path + ": error: cannot read the URDF file" +
                         (err == ENOENT ? std::string() : ": " + problem),
                     err);
  if (std::string why = base::ReadRegularFile(path, &text); !why.empty())
    throw ModelError(path + ": error: " + why);
  urdf::ModelInterfaceSharedPtr urdf;
  {
    static std::mutex mu;  // console_bridge's handler is global
    std::lock_guard<std::mutex> lock(mu);
    CaptureHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf = urdf::parseURDF(text);
    console_bridge::restorePreviousOutputHandler();
    if (!urdf)
      throw ModelError(path + ": error: not a valid URDF" +
                       (handler.last_error.empty() ? std::string() : ": " + handler.last_error));
    // urdfdom reports some bad values (a mass "nan", a malformed inertia)
    // as errors yet returns a model without them: refused here.
    if (!handler.first_error.empty())
      throw ModelError(path + ": error: not a valid URDF: " + handler.first_error);
  }
  RobotModel model;
  model.name = urdf->getName();
  model.source = path;
  // Links in a depth-first order from the root, so joints come out topological.
  std::map<std::string, int> link_index;
  std::function<void(const urdf::LinkConstSharedPtr&)> add =
      [&](const urdf::LinkConstSharedPtr& l) {
        Link link;
        link.name = l->name;
        if (l->inertial) {
          const urdf::Inertial& in = *l->inertial;
          if (!std::isfinite(in.mass) || in.mass < 0)
            throw ModelError(path + ": error: link '" + base::Printable(l->name) + "': mass " +
                             std::to_string(in.mass) + " is not a finite number >= 0 (kg)");
          for (double v : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
            if (!std::isfinite(v))
              throw ModelError(path + ": error: link '" + base::Printable(l->name) +
                               "': its inertia has a value that is not a finite number");
          if (in.ixx < 0 || in.iyy < 0 || in.izz < 0)
            throw ModelError(path + ": error: link '" + base::Printable(l->name) +
                             "': its inertia's diagonal (ixx, iyy, izz) must be >= 0");
          link.mass = l->inertial->mass;
          link.com = ToIso(l->inertial->origin).translation();
          Eigen::Matrix3d I;
          I << l->inertial->ixx, l->inertial->ixy, l->inertial->ixz, l->inertial->ixy,
              l->inertial->iyy, l->inertial->iyz, l->inertial->ixz, l->inertial->iyz,
              l->inertial->izz;
          Eigen::Matrix3d R = ToIso(l->inertial->origin).linear();
          link.inertia = R * I * R.transpose();  // to link axes
        }
        for (const auto& v : l->visual_array) {
          Visual vis;
          vis.shape = MakeShape(v->geometry, v->origin, path, options, l->name, &vis.rgba);
          urdf::MaterialSharedPtr mat = v->material;
          if (!mat && !v->material_name.empty()) mat = urdf->getMaterial(v->material_name);
          // A material that only names a texture has urdfdom's colour (0, 0, 0, 1): no colour.
          const bool urdf_color =
              mat && (mat->texture_filename.empty() || mat->color.r != 0 || mat->color.g != 0 ||
                      mat->color.b != 0 || mat->color.a != 1);
          const bool mesh_colors = vis.shape.type == ShapeType::kMesh &&
                                   (options.colors == ColorSource::kMeshes ||
                                    (options.colors == ColorSource::kDefault && !urdf_color));
          if (mesh_colors) {
            std::vector<MeshPart> parts = LoadMeshParts(vis.shape.mesh_file, vis.shape.scale);
            bool any = false;
            for (const MeshPart& p : parts) any = any || p.has_color;
            if (any) {  // a visual per material of the file, in its colour
              for (MeshPart& p : parts) {
                Visual part;
                part.shape = vis.shape;
                part.shape.mesh = std::move(p.mesh);
                part.rgba =
                    p.has_color || !urdf_color
                        ? p.rgba
                        : Eigen::Vector4f(mat->color.r, mat->color.g, mat->color.b, mat->color.a);
                link.visuals.push_back(std::move(part));
              }
              continue;
            }
          }
          if (urdf_color)
            vis.rgba = Eigen::Vector4f(mat->color.r, mat->color.g, mat->color.b, mat->color.a);
          link.visuals.push_back(std::move(vis));
        }
        for (const auto& c : l->collision_array)
          link.collisions.push_back(MakeShape(c->geometry, c->origin, path, options, l->name));
        int index = static_cast<int>(model.links.size());
        link_index[l->name] = index;
        model.links.push_back(std::move(link));
        for (const auto& child : l->child_links) {
          const urdf::JointConstSharedPtr& uj = child->parent_joint;
          Joint j;
          j.name = uj->name;
          j.parent = index;
          j.origin = ToIso(uj->parent_to_joint_origin_transform);
          Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
          switch (uj->type) {
            case urdf::Joint::REVOLUTE:
              j.type = JointType::kRevolute;
              break;
            case urdf::Joint::CONTINUOUS:
              j.type = JointType::kContinuous;
              break;
            case urdf::Joint::PRISMATIC:
              j.type = JointType::kPrismatic;
              break;
            case urdf::Joint::FIXED:
              j.type = JointType::kFixed;
              break;
            default:
              throw ModelError(
                  path + ": error: joint '" + uj->name +
                  "' is floating or planar; expected revolute, continuous, prismatic or "
                  "fixed");
          }
          if (j.type != JointType::kFixed) {
            if (axis.norm() < 1e-9)
              throw ModelError(path + ": error: joint '" + uj->name + "' has a zero axis");
            j.axis = axis.normalized();
            if (j.type == JointType::kContinuous) {
              j.lower = -std::numeric_limits<double>::infinity();
              j.upper = std::numeric_limits<double>::infinity();
            } else if (uj->limits) {
              j.lower = uj->limits->lower;
              j.upper = uj->limits->upper;
              if (!(j.lower <= j.upper))
                throw ModelError(path + ": error: joint '" + uj->name + "' has lower limit " +
                                 std::to_string(j.lower) + " above upper limit " +
                                 std::to_string(j.upper));
            }
            if (uj->limits) {
              j.velocity = uj->limits->velocity;
              j.effort = uj->limits->effort;
            }
            if (uj->mimic) {
              j.mimic = -2;  // resolved below, once every joint is known
            } else {
              j.dof = model.num_dofs++;
            }
          }
          size_t joint_index = model.joints.size();
          model.joints.push_back(j);
          add(child);
          model.joints[joint_index].child = link_index[child->name];
          model.links[link_index[child->name]].parent_joint = static_cast<int>(joint_index);
        }
      };
  add(urdf->getRoot());
  model.root = 0;
  for (Joint& j : model.joints) {
    if (j.mimic != -2) continue;
    const urdf::JointConstSharedPtr uj = urdf->getJoint(j.name);
    j.mimic = model.FindJoint(uj->mimic->joint_name);
    if (j.mimic < 0)
      throw ModelError(path + ": error: joint '" + j.name + "' mimics '" + uj->mimic->joint_name +
                       "', which is not a joint of the model");
    if (model.joints[j.mimic].dof < 0 && model.joints[j.mimic].mimic < 0)
      throw ModelError(path + ": error: joint '" + j.name + "' mimics '" + uj->mimic->joint_name +
                       "', which does not move");
    j.mimic_multiplier = uj->mimic->multiplier;
    j.mimic_offset = uj->mimic->offset;
  }
  for (const Joint& j : model.joints)
    for (int k = j.mimic, hops = 0; k >= 0; k = model.joints[k].mimic)
      if (++hops > static_cast<int>(model.joints.size()))
        throw ModelError(path + ": error: joint '" + j.name + "': its <mimic> chain is a cycle");
  model.dof_joint.assign(model.num_dofs, -1);
  for (size_t i = 0; i < model.joints.size(); ++i)
    if (model.joints[i].dof >= 0) model.dof_joint[model.joints[i].dof] = static_cast<int>(i);
  return model;
}

void ForwardKinematics(const RobotModel& model, const double* q, const Eigen::Isometry3d& base,
                       std::vector<Eigen::Isometry3d>* poses) {
  poses->resize(model.links.size());
  (*poses)[model.root] = base;
  for (const Joint& j : model.joints) {
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.dof >= 0) {
      if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
        motion.linear() = Eigen::AngleAxisd(q[j.dof], j.axis).toRotationMatrix();
      } else if (j.type == JointType::kPrismatic) {
        motion.translation() = q[j.dof] * j.axis;
      }
    } else if (j.mimic >= 0) {
      const double x = j.Position(model.joints, q);
      if (j.type == JointType::kPrismatic) {
        motion.translation() = x * j.axis;
      } else {
        motion.linear() = Eigen::AngleAxisd(x, j.axis).toRotationMatrix();
      }
    }
    (*poses)[j.child] = (*poses)[j.parent] * j.origin * motion;
  }
}

void PointJacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& poses, int link,
                   const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> jac) {
  jac.setZero();
  // Walk from the link to the root; each movable joint moves the point.
  for (int l = link; model.links[l].parent_joint >= 0;) {
    const Joint& j = model.joints[model.links[l].parent_joint];
    if (j.dof >= 0) {
      const Eigen::Isometry3d& child = poses[j.child];
      Eigen::Vector3d axis = child.linear() * j.axis;
      if (j.type == JointType::kPrismatic) {
        jac.col(j.dof).head<3>() = axis;
      } else {
        jac.col(j.dof).head<3>() = axis.cross(point - child.translation());
      }
    } else if (j.mimic >= 0) {
      // A mimic joint moves the point with its leader's dof, scaled.
      int lead = j.mimic;
      double scale = j.mimic_multiplier;
      while (model.joints[lead].dof < 0)
        scale *= model.joints[lead].mimic_multiplier, lead = model.joints[lead].mimic;
      const Eigen::Isometry3d& child = poses[j.child];
      Eigen::Vector3d axis = child.linear() * j.axis;
      Eigen::Vector3d d = j.type == JointType::kPrismatic
                              ? axis
                              : Eigen::Vector3d(axis.cross(point - child.translation()));
      jac.col(model.joints[lead].dof).head<3>() += scale * d;
    }
    l = j.parent;
  }
}

}  // namespace agrl::sim
