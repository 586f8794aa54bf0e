#include "render/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace agrl::render {
namespace {

const char* kShadowVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_light_mvp;
void main() { gl_Position = u_light_mvp * vec4(a_pos, 1.0); }
)";
const char* kShadowFs = R"(#version 330 core
void main() {}
)";

const char* kMainVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal;
uniform mat4 u_view_proj;
uniform mat4 u_light_vp;
invariant gl_Position;  // static surfaces are drawn twice: the same depth both times
out vec3 v_pos;
out vec3 v_normal;
out vec4 v_light;
void main() {
  vec4 world = u_model * vec4(a_pos, 1.0);
  v_pos = world.xyz;
  v_normal = u_normal * a_normal;
  v_light = u_light_vp * world;
  gl_Position = u_view_proj * world;
}
)";

// Blinn-Phong with a hemisphere ambient and a 3x3 PCF shadow, in linear
// light; the exact sRGB curve on output.
const char* kMainFs = R"(#version 330 core
#extension GL_ARB_shader_image_load_store : require
// Depth-test before shading even though the receiver pass may discard.
layout(early_fragment_tests) in;
in vec3 v_pos;
in vec3 v_normal;
in vec4 v_light;
uniform vec3 u_albedo;
uniform float u_specular;
uniform float u_shininess;
uniform vec3 u_eye;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform vec3 u_sky;
uniform vec3 u_ground;
uniform int u_use_static;   // sample the static casters' shadow map
uniform int u_use_dynamic;  // sample the moving casters' shadow map
uniform int u_receiver;     // a static surface redrawn: only where a moving shadow falls
uniform sampler2DShadow u_shadow_static;
uniform sampler2DShadow u_shadow_dynamic;
uniform float u_texel;
out vec4 frag;
// The sRGB transfer curve by three square roots (Taylor's fit, within
// 0.002 of the exact curve): pow() costs llvmpipe three times as much.
vec3 to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  vec3 s1 = sqrt(c), s2 = sqrt(s1), s3 = sqrt(s2);
  return clamp(0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3, 0.0, 1.0);
}
// Four bilinear-filtered comparisons: a 3x3 texel PCF footprint.
float shadow(sampler2DShadow map, vec3 p, float bias) {
  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0) return 1.0;
  float sum = texture(map, vec3(p.xy + vec2(-0.5, -0.5) * u_texel, p.z - bias));
  sum += texture(map, vec3(p.xy + vec2(0.5, -0.5) * u_texel, p.z - bias));
  sum += texture(map, vec3(p.xy + vec2(-0.5, 0.5) * u_texel, p.z - bias));
  sum += texture(map, vec3(p.xy + vec2(0.5, 0.5) * u_texel, p.z - bias));
  return sum * 0.25;
}
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 l = normalize(-u_light_dir);
  float ndl = max(dot(n, l), 0.0);
  vec3 p = v_light.xyz * 0.5 + 0.5;  // orthographic: w = 1
  float bias = 0.0015 + 0.003 * (1.0 - ndl);
  float lit = 1.0;
  if (u_use_dynamic != 0) lit = shadow(u_shadow_dynamic, p, bias);
  if (u_receiver != 0 && lit > 0.999) discard;
  if (u_use_static != 0) lit = min(lit, shadow(u_shadow_static, p, bias));
  vec3 v = normalize(u_eye - v_pos);
  vec3 h = normalize(l + v);
  vec3 ambient = mix(u_ground, u_sky, 0.5 + 0.5 * n.z);
  // Schlick's rational form of pow(cos, shininess): no exp/log per pixel.
  float nh = max(dot(n, h), 0.0);
  float spec = ndl > 0.0 ? nh / (u_shininess - u_shininess * nh + nh) : 0.0;
  vec3 c = u_albedo * (ambient + u_light_color * ndl * lit) + u_specular * spec * lit * u_light_color;
  frag = vec4(to_srgb(c), 1.0);
}
)";

Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& up) {
  Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f s = f.cross(up).normalized();
  Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4f Perspective(float fovy_deg, float aspect, float n, float f) {
  float t = 1.0f / std::tan(fovy_deg * static_cast<float>(M_PI) / 360.0f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m;
}

Eigen::Matrix4f Ortho(float r, float n, float f) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = 1 / r;
  m(1, 1) = 1 / r;
  m(2, 2) = -2 / (f - n);
  m(2, 3) = -(f + n) / (f - n);
  return m;
}

GLuint Compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RenderError(std::string("render: shader does not compile: ") + log);
  }
  return s;
}

GLuint Link(const char* vs, const char* fs) {
  GLuint p = glCreateProgram();
  GLuint v = Compile(GL_VERTEX_SHADER, vs), f = Compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw RenderError("render: shader program does not link");
  return p;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();  // bounds
};

GLuint MakeShadowTexture(int size) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size, size, 0, GL_DEPTH_COMPONENT,
               GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  return t;
}

// A framebuffer with multisampled RGBA8 colour and 24-bit depth.
void MakeMsaaTarget(const RendererOptions& o, GLuint* fbo, GLuint* color, GLuint* depth,
                    const char* what) {
  glGenFramebuffers(1, fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
  glGenRenderbuffers(1, color);
  glBindRenderbuffer(GL_RENDERBUFFER, *color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, o.samples, GL_RGBA8, o.width, o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *color);
  glGenRenderbuffers(1, depth);
  glBindRenderbuffer(GL_RENDERBUFFER, *depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, o.samples, GL_DEPTH_COMPONENT24, o.width,
                                   o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, *depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError(std::string("render: the ") + what + " framebuffer is incomplete");
}

// FNV-1a over raw bytes: the key of the static layer.
struct Hasher {
  uint64_t h = 1469598103934665603ULL;
  void Add(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
  template <class T>
  void Add(const T& v) {
    Add(&v, sizeof v);
  }
};

}  // namespace

Eigen::Vector2f ProjectToPixel(const Camera& c, int w, int h, const Eigen::Vector3f& p) {
  Eigen::Matrix4f vp =
      Perspective(c.fov_y_degrees, static_cast<float>(w) / h, c.near_plane, c.far_plane) *
      LookAt(c.eye, c.target, c.up);
  Eigen::Vector4f clip = vp * Eigen::Vector4f(p.x(), p.y(), p.z(), 1);
  if (clip.w() <= 0) return Eigen::Vector2f::Constant(std::nanf(""));
  Eigen::Vector2f ndc(clip.x() / clip.w(), clip.y() / clip.w());
  return Eigen::Vector2f((ndc.x() * 0.5f + 0.5f) * w, (1 - (ndc.y() * 0.5f + 0.5f)) * h);
}

struct Renderer::Impl {
  RendererOptions o;
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> osmesa_buffer;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;                      // shadow_tex: the moving casters
  GLuint static_shadow_tex = 0;                               // the static casters
  GLuint static_fbo = 0, static_color = 0, static_depth = 0;  // the cached static layer
  uint64_t static_key = 0;
  bool static_valid = false;
  GLuint main_prog = 0, shadow_prog = 0;
  std::vector<GpuMesh> meshes;
  std::vector<uint8_t> rgba;
  std::string description;

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(ctx, osmesa_buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw RenderError("render: OSMesaMakeCurrent failed");
  }

  GLint U(GLuint prog, const char* name) { return glGetUniformLocation(prog, name); }
};

Renderer::Renderer(const RendererOptions& o) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = o;
  if (o.width <= 0 || o.height <= 0 || o.width > 8192 || o.height > 8192)
    throw RenderError("render: frame size " + std::to_string(o.width) + "x" +
                      std::to_string(o.height) + " is invalid; expected 1..8192 on each side");
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (m.ctx == nullptr)
    throw RenderError(
        "render: cannot create an OSMesa OpenGL 3.3 core context (is Mesa's "
        "libosmesa6 installed, and GALLIUM_DRIVER unset or llvmpipe?)");
  m.osmesa_buffer.assign(4, 0);
  m.MakeCurrent();
  m.description = std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) +
                  ", " + reinterpret_cast<const char*>(glGetString(GL_RENDERER));

  // Multisampled colour + depth, and the single-sample target it resolves to.
  MakeMsaaTarget(o, &m.msaa_fbo, &m.msaa_color, &m.msaa_depth, "multisampled");
  glGenFramebuffers(1, &m.resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.resolve_fbo);
  glGenRenderbuffers(1, &m.resolve_color);
  glBindRenderbuffer(GL_RENDERBUFFER, m.resolve_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, o.width, o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.resolve_color);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("render: the resolve framebuffer is incomplete");

  // The static layer: the same formats as the main target.
  MakeMsaaTarget(o, &m.static_fbo, &m.static_color, &m.static_depth, "static-layer");

  if (o.shadow_map > 0) {
    m.shadow_tex = MakeShadowTexture(o.shadow_map);
    m.static_shadow_tex = MakeShadowTexture(o.shadow_map);
    glGenFramebuffers(1, &m.shadow_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, m.shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, m.shadow_tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("render: the shadow framebuffer is incomplete");
    m.shadow_prog = Link(kShadowVs, kShadowFs);
  }
  m.main_prog = Link(kMainVs, kMainFs);
  m.rgba.resize(static_cast<size_t>(o.width) * o.height * 4);
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  if (m.ctx == nullptr) return;
  OSMesaMakeCurrent(m.ctx, m.osmesa_buffer.data(), GL_UNSIGNED_BYTE, 1, 1);
  for (GpuMesh& g : m.meshes) {
    glDeleteBuffers(1, &g.vbo);
    glDeleteBuffers(1, &g.ibo);
    glDeleteVertexArrays(1, &g.vao);
  }
  glDeleteProgram(m.main_prog);
  if (m.shadow_prog) glDeleteProgram(m.shadow_prog);
  glDeleteFramebuffers(1, &m.msaa_fbo);
  glDeleteFramebuffers(1, &m.resolve_fbo);
  glDeleteRenderbuffers(1, &m.msaa_color);
  glDeleteRenderbuffers(1, &m.msaa_depth);
  glDeleteRenderbuffers(1, &m.resolve_color);
  if (m.shadow_fbo) glDeleteFramebuffers(1, &m.shadow_fbo);
  if (m.shadow_tex) glDeleteTextures(1, &m.shadow_tex);
  if (m.static_shadow_tex) glDeleteTextures(1, &m.static_shadow_tex);
  glDeleteFramebuffers(1, &m.static_fbo);
  glDeleteRenderbuffers(1, &m.static_color);
  glDeleteRenderbuffers(1, &m.static_depth);
  OSMesaDestroyContext(m.ctx);
}

int Renderer::width() const { return impl_->o.width; }
int Renderer::height() const { return impl_->o.height; }
std::string Renderer::description() const { return impl_->description; }

int Renderer::AddMesh(const Mesh& mesh) {
  Impl& m = *impl_;
  m.MakeCurrent();
  std::vector<float> interleaved;
  interleaved.reserve(mesh.positions.size() * 6);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Eigen::Vector3f& p = mesh.positions[i];
    Eigen::Vector3f n = i < mesh.normals.size() ? mesh.normals[i] : Eigen::Vector3f::UnitZ();
    interleaved.insert(interleaved.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
  }
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
               interleaved.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(uint32_t)), mesh.indices.data(),
               GL_STATIC_DRAW);
  g.count = static_cast<GLsizei>(mesh.indices.size());
  if (!mesh.positions.empty()) {
    g.lo = g.hi = mesh.positions[0];
    for (const auto& p : mesh.positions) g.lo = g.lo.cwiseMin(p), g.hi = g.hi.cwiseMax(p);
  }
  glBindVertexArray(0);
  m.meshes.push_back(g);
  return static_cast<int>(m.meshes.size()) - 1;
}

Image Renderer::Render(const Scene& scene, const Camera& camera) {
  Image img;
  Render(scene, camera, &img);
  return img;
}

namespace {

Eigen::Matrix4f ModelOf(const Instance& in) {
  Eigen::Matrix4f t = in.pose.matrix();
  t.block<3, 3>(0, 0) = t.block<3, 3>(0, 0) * in.scale.asDiagonal();
  return t;
}

}  // namespace

void Renderer::Render(const Scene& scene, const Camera& camera, Image* out) {
  Impl& m = *impl_;
  m.MakeCurrent();
  const int w = m.o.width, h = m.o.height;
  for (const Instance& in : scene.instances)
    if (in.mesh < 0 || in.mesh >= static_cast<int>(m.meshes.size()))
      throw RenderError("render: instance refers to mesh " + std::to_string(in.mesh) +
                        ", which was not added");
  const bool shadows = m.o.shadow_map > 0;

  // Light: orthographic from far along -direction, covering the shadow box.
  const Light& L = scene.light;
  Eigen::Vector3f dir = L.direction.normalized();
  Eigen::Vector3f up =
      std::fabs(dir.z()) > 0.9f ? Eigen::Vector3f::UnitY() : Eigen::Vector3f::UnitZ();
  Eigen::Matrix4f light_vp = Ortho(L.shadow_radius, 0.1f, 8.0f) *
                             LookAt(L.shadow_center - dir * 4.0f, L.shadow_center, up);
  Eigen::Matrix4f view = LookAt(camera.eye, camera.target, camera.up);
  Eigen::Matrix4f proj = Perspective(camera.fov_y_degrees, static_cast<float>(w) / h,
                                     camera.near_plane, camera.far_plane);
  Eigen::Matrix4f vp = proj * view;

  auto shadow_pass = [&](GLuint tex, bool static_casters) {
    glBindFramebuffer(GL_FRAMEBUFFER, m.shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, tex, 0);
    glViewport(0, 0, m.o.shadow_map, m.o.shadow_map);
    glDisable(GL_SCISSOR_TEST);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(m.shadow_prog);
    GLint u_mvp = m.U(m.shadow_prog, "u_light_mvp");
    for (const Instance& in : scene.instances) {
      if (!in.casts_shadow || in.is_static != static_casters) continue;
      Eigen::Matrix4f mvp = light_vp * ModelOf(in);
      glUniformMatrix4fv(u_mvp, 1, GL_FALSE, mvp.data());
      glBindVertexArray(m.meshes[in.mesh].vao);
      glDrawElements(GL_TRIANGLES, m.meshes[in.mesh].count, GL_UNSIGNED_INT, nullptr);
    }
  };
  // Draws the static or the moving instances with the main shader.
  auto draw = [&](bool statics, bool use_static, bool use_dynamic, bool receiver) {
    GLuint p = m.main_prog;
    glUseProgram(p);
    glUniformMatrix4fv(m.U(p, "u_view_proj"), 1, GL_FALSE, vp.data());
    glUniformMatrix4fv(m.U(p, "u_light_vp"), 1, GL_FALSE, light_vp.data());
    glUniform3fv(m.U(p, "u_eye"), 1, camera.eye.data());
    glUniform3fv(m.U(p, "u_light_dir"), 1, dir.data());
    glUniform3fv(m.U(p, "u_light_color"), 1, L.color.data());
    glUniform3fv(m.U(p, "u_sky"), 1, L.sky.data());
    glUniform3fv(m.U(p, "u_ground"), 1, L.ground.data());
    glUniform1i(m.U(p, "u_use_static"), shadows && use_static);
    glUniform1i(m.U(p, "u_use_dynamic"), shadows && use_dynamic);
    glUniform1i(m.U(p, "u_receiver"), receiver);
    glUniform1f(m.U(p, "u_texel"), shadows ? 1.0f / m.o.shadow_map : 0.0f);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, m.static_shadow_tex);
    glUniform1i(m.U(p, "u_shadow_static"), 0);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, m.shadow_tex);
    glUniform1i(m.U(p, "u_shadow_dynamic"), 1);
    GLint u_model = m.U(p, "u_model"), u_normal = m.U(p, "u_normal"), u_albedo = m.U(p, "u_albedo"),
          u_spec = m.U(p, "u_specular"), u_shin = m.U(p, "u_shininess");
    // Meshes from files may wind either way: draw both faces.
    glDisable(GL_CULL_FACE);
    for (const Instance& in : scene.instances) {
      if (in.is_static != statics) continue;
      Eigen::Matrix4f model = ModelOf(in);
      Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose();
      glUniformMatrix4fv(u_model, 1, GL_FALSE, model.data());
      glUniformMatrix3fv(u_normal, 1, GL_FALSE, normal.data());
      glUniform3fv(u_albedo, 1, in.material.albedo.data());
      glUniform1f(u_spec, in.material.specular);
      glUniform1f(u_shin, in.material.shininess);
      glBindVertexArray(m.meshes[in.mesh].vao);
      glDrawElements(GL_TRIANGLES, m.meshes[in.mesh].count, GL_UNSIGNED_INT, nullptr);
    }
  };
  auto srgb = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  };

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);

  // 1. The static layer, when the static instances, the camera or the light changed.
  Hasher key;
  key.Add(camera);
  key.Add(L);
  key.Add(scene.background);
  size_t num_static = 0;
  for (const Instance& in : scene.instances) {
    if (!in.is_static) continue;
    ++num_static;
    key.Add(in.mesh);
    key.Add(in.pose.matrix());
    key.Add(in.scale);
    key.Add(in.material);
    key.Add(in.casts_shadow);
  }
  if (!m.static_valid || key.h != m.static_key) {
    if (shadows) shadow_pass(m.static_shadow_tex, true);
    glBindFramebuffer(GL_FRAMEBUFFER, m.static_fbo);
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(srgb(scene.background.x()), srgb(scene.background.y()), srgb(scene.background.z()),
                 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw(true, true, false, false);
    m.static_key = key.h;
    m.static_valid = true;
  }

  // 2. The moving casters' shadow map.
  if (shadows) shadow_pass(m.shadow_tex, false);

  // 3. The frame: the static layer, then the moving instances.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.static_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.msaa_fbo);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo);
  glViewport(0, 0, w, h);
  draw(false, true, true, false);

  // 4. Static surfaces again where the moving casters' shadows can fall:
  //    the screen box of their bounds swept along the light to the lowest
  //    static surface; fragments outside a moving shadow are discarded.
  if (shadows && num_static > 0) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    float floor_z = 1e9f;
    bool any = false;
    for (const Instance& in : scene.instances) {
      const GpuMesh& g = m.meshes[in.mesh];
      Eigen::Matrix4f model = ModelOf(in);
      for (int c = 0; c < 8; ++c) {
        Eigen::Vector3f corner((c & 1) ? g.hi.x() : g.lo.x(), (c & 2) ? g.hi.y() : g.lo.y(),
                               (c & 4) ? g.hi.z() : g.lo.z());
        Eigen::Vector3f wc = (model * corner.homogeneous()).head<3>();
        if (in.is_static) {
          floor_z = std::min(floor_z, wc.z());
        } else if (in.casts_shadow) {
          lo = lo.cwiseMin(wc);
          hi = hi.cwiseMax(wc);
          any = true;
        }
      }
    }
    if (any && dir.z() < -1e-3f) {
      float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
      bool behind = false;
      for (int c = 0; c < 16; ++c) {
        Eigen::Vector3f p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                          (c & 4) ? hi.z() : lo.z());
        if (c & 8) p += dir * ((floor_z - p.z()) / dir.z());  // swept to the lowest surface
        Eigen::Vector4f clip = vp * p.homogeneous();
        if (clip.w() <= 1e-4f) {
          behind = true;
          break;
        }
        float sx = (clip.x() / clip.w() * 0.5f + 0.5f) * w,
              sy = (clip.y() / clip.w() * 0.5f + 0.5f) * h;
        x0 = std::min(x0, sx), y0 = std::min(y0, sy), x1 = std::max(x1, sx), y1 = std::max(y1, sy);
      }
      int ix0 = 0, iy0 = 0, ix1 = w, iy1 = h;
      if (!behind) {
        ix0 = std::clamp(static_cast<int>(std::floor(x0)) - 2, 0, w);
        iy0 = std::clamp(static_cast<int>(std::floor(y0)) - 2, 0, h);
        ix1 = std::clamp(static_cast<int>(std::ceil(x1)) + 2, 0, w);
        iy1 = std::clamp(static_cast<int>(std::ceil(y1)) + 2, 0, h);
      }
      if (ix1 > ix0 && iy1 > iy0) {
        glEnable(GL_SCISSOR_TEST);
        glScissor(ix0, iy0, ix1 - ix0, iy1 - iy0);
        glDepthMask(GL_FALSE);
        draw(true, true, true, true);
        glDepthMask(GL_TRUE);
        glDisable(GL_SCISSOR_TEST);
      }
    }
  }

  // 5. Resolve the samples, read back, flip to top-down.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolve_fbo);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, m.rgba.data());
  out->width = w;
  out->height = h;
  out->rgb.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    const uint8_t* src = m.rgba.data() + static_cast<size_t>(h - 1 - y) * w * 4;
    uint8_t* dst = out->row(y);
    for (int x = 0; x < w; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw RenderError("render: OpenGL error " + std::to_string(err));
}

}  // namespace agrl::render
