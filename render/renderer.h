#pragma once
// Offscreen rendering (OSMesa, OpenGL 3.3 core on llvmpipe: no display, no
// GPU) of a scene of coloured triangle meshes: per-fragment lighting, one
// shadow-casting key light, 4x MSAA, sRGB output. Links no physics.
// Frames: world, z up; metres. Colours: linear RGB in [0, 1].

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace agrl::render {

/// A render failure the user can act on (no context, bad size, ...).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// 8-bit RGB, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< width * height * 3
  uint8_t* row(int y) { return rgb.data() + static_cast<size_t>(y) * width * 3; }
  const uint8_t* row(int y) const { return rgb.data() + static_cast<size_t>(y) * width * 3; }
};

struct Mesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  ///< one per position
  std::vector<uint32_t> indices;         ///< triangles
};

struct Material {
  Eigen::Vector3f albedo{0.7f, 0.7f, 0.7f};  ///< linear RGB
  float specular = 0.25f;
  float shininess = 32.0f;
};

/// One mesh placed in the world.
struct Instance {
  int mesh = -1;                                           ///< from Renderer::AddMesh
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();  ///< mesh -> world
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();
  Material material;
  bool casts_shadow = true;
  /// Static instances (the table, the floor, the disks) are drawn into a
  /// cached layer that is reused while they, the camera and the light stay
  /// the same; each frame then shades only the moving instances and the
  /// part of the static ones their shadows can reach.
  bool is_static = false;
};

struct Camera {
  Eigen::Vector3f eye{2.05f, -1.25f, 1.3f};
  Eigen::Vector3f target{0.55f, 0.12f, 0.18f};
  Eigen::Vector3f up{0, 0, 1};
  float fov_y_degrees = 40;
  float near_plane = 0.05f, far_plane = 20;
};

struct Light {
  Eigen::Vector3f direction{-0.45f, 0.35f, -1.0f};  ///< towards which it shines
  Eigen::Vector3f color{1.55f, 1.5f, 1.42f};
  Eigen::Vector3f sky{0.30f, 0.32f, 0.36f};     ///< hemisphere ambient from above
  Eigen::Vector3f ground{0.10f, 0.09f, 0.08f};  ///< and from below
  /// The box the shadow map covers (world), centre and half size.
  Eigen::Vector3f shadow_center{0.5f, 0.1f, 0.0f};
  float shadow_radius = 1.6f;
};

struct Scene {
  std::vector<Instance> instances;
  Light light;
  Eigen::Vector3f background{0.86f, 0.88f, 0.91f};  ///< linear RGB
};

struct RendererOptions {
  int width = 640, height = 480;
  int samples = 4;        ///< MSAA
  int shadow_map = 2048;  ///< texels per side; 0 disables shadows
};

/// Where a world point lands in an image of the given size (pixels, x right,
/// y down), for a camera; behind the camera gives NaN.
Eigen::Vector2f ProjectToPixel(const Camera& camera, int width, int height,
                               const Eigen::Vector3f& p);

class Renderer {
 public:
  /// Creates the OSMesa context and framebuffers. RenderError when the size
  /// is not positive or no OpenGL 3.3 core context can be made.
  explicit Renderer(const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads a mesh once; returns its id for Instance::mesh.
  int AddMesh(const Mesh& mesh);
  /// Renders the scene; the same scene gives the same bytes.
  Image Render(const Scene& scene, const Camera& camera);
  /// Into an existing image (no allocation once it has the right size).
  void Render(const Scene& scene, const Camera& camera, Image* out);

  int width() const;
  int height() const;
  /// "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agrl::render
