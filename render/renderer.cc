#include "render/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <chrono>
#include <cstdio>
static double NowMs(){return std::chrono::duration<double,std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();}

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
uniform int u_shadows;
uniform sampler2DShadow u_shadow_map;
uniform float u_texel;
out vec4 frag;
// The sRGB transfer curve by three square roots (Taylor's fit, within
// 0.002 of the exact curve): pow() costs llvmpipe three times as much.
vec3 to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  vec3 s1 = sqrt(c), s2 = sqrt(s1), s3 = sqrt(s2);
  return clamp(0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3, 0.0, 1.0);
}
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 l = normalize(-u_light_dir);
  vec3 v = normalize(u_eye - v_pos);
  vec3 h = normalize(l + v);
  float ndl = max(dot(n, l), 0.0);
  float lit = 1.0;
  if (u_shadows != 0) {
    vec3 p = v_light.xyz * 0.5 + 0.5;  // orthographic: w = 1
    float bias = 0.0015 + 0.003 * (1.0 - ndl);
    // Four bilinear-filtered comparisons: a 3x3 texel PCF footprint.
    float sum = 0.0;
    sum += texture(u_shadow_map, vec3(p.xy + vec2(-0.5, -0.5) * u_texel, p.z - bias));
    sum += texture(u_shadow_map, vec3(p.xy + vec2(0.5, -0.5) * u_texel, p.z - bias));
    sum += texture(u_shadow_map, vec3(p.xy + vec2(-0.5, 0.5) * u_texel, p.z - bias));
    sum += texture(u_shadow_map, vec3(p.xy + vec2(0.5, 0.5) * u_texel, p.z - bias));
    lit = (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0) ? 1.0 : sum * 0.25;
  }
  vec3 ambient = mix(u_ground, u_sky, 0.5 + 0.5 * n.z);
  // Schlick's rational form of pow(cos, shininess): no exp/log per pixel.
  float nh = max(dot(n, h), 0.0);
  float spec = ndl > 0.0 ? nh / (u_shininess - u_shininess * nh + nh) : 0.0;
  vec3 c = u_albedo * (ambient + u_light_color * ndl * lit) + u_specular * spec * lit * u_light_color;
  frag = vec4(to_srgb(c), 1.0);
}
)";

Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up) {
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
};

}  // namespace

Eigen::Vector2f ProjectToPixel(const Camera& c, int w, int h, const Eigen::Vector3f& p) {
  Eigen::Matrix4f vp = Perspective(c.fov_y_degrees, static_cast<float>(w) / h, c.near_plane, c.far_plane) *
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
  GLuint shadow_fbo = 0, shadow_tex = 0;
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
  const int attribs[] = {OSMESA_FORMAT,        OSMESA_RGBA,         OSMESA_DEPTH_BITS, 24,
                         OSMESA_STENCIL_BITS,  0,                   OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE,       OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3,            0};
  m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (m.ctx == nullptr)
    throw RenderError("render: cannot create an OSMesa OpenGL 3.3 core context (is Mesa's "
                      "libosmesa6 installed, and GALLIUM_DRIVER unset or llvmpipe?)");
  m.osmesa_buffer.assign(4, 0);
  m.MakeCurrent();
  m.description = std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) +
                  ", " + reinterpret_cast<const char*>(glGetString(GL_RENDERER));

  // Multisampled colour + depth, and the single-sample target it resolves to.
  glGenFramebuffers(1, &m.msaa_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo);
  glGenRenderbuffers(1, &m.msaa_color);
  glBindRenderbuffer(GL_RENDERBUFFER, m.msaa_color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, o.samples, GL_RGBA8, o.width, o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.msaa_color);
  glGenRenderbuffers(1, &m.msaa_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, m.msaa_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, o.samples, GL_DEPTH_COMPONENT24, o.width, o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.msaa_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("render: the multisampled framebuffer is incomplete");
  glGenFramebuffers(1, &m.resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.resolve_fbo);
  glGenRenderbuffers(1, &m.resolve_color);
  glBindRenderbuffer(GL_RENDERBUFFER, m.resolve_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, o.width, o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.resolve_color);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("render: the resolve framebuffer is incomplete");

  if (o.shadow_map > 0) {
    glGenTextures(1, &m.shadow_tex);
    glBindTexture(GL_TEXTURE_2D, m.shadow_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, o.shadow_map, o.shadow_map, 0,
                 GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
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
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  g.count = static_cast<GLsizei>(mesh.indices.size());
  glBindVertexArray(0);
  m.meshes.push_back(g);
  return static_cast<int>(m.meshes.size()) - 1;
}

Image Renderer::Render(const Scene& scene, const Camera& camera) {
  Image img;
  Render(scene, camera, &img);
  return img;
}

void Renderer::Render(const Scene& scene, const Camera& camera, Image* out) {
  Impl& m = *impl_;
  m.MakeCurrent();
  const int w = m.o.width, h = m.o.height;
  auto model_of = [](const Instance& in) {
    Eigen::Matrix4f t = in.pose.matrix();
    t.block<3, 3>(0, 0) = t.block<3, 3>(0, 0) * in.scale.asDiagonal();
    return t;
  };
  for (const Instance& in : scene.instances)
    if (in.mesh < 0 || in.mesh >= static_cast<int>(m.meshes.size()))
      throw RenderError("render: instance refers to mesh " + std::to_string(in.mesh) +
                        ", which was not added");

  // Light: orthographic from far along -direction, covering the shadow box.
  const Light& L = scene.light;
  Eigen::Vector3f dir = L.direction.normalized();
  Eigen::Vector3f up = std::fabs(dir.z()) > 0.9f ? Eigen::Vector3f::UnitY() : Eigen::Vector3f::UnitZ();
  Eigen::Matrix4f light_view = LookAt(L.shadow_center - dir * 4.0f, L.shadow_center, up);
  Eigen::Matrix4f light_vp = Ortho(L.shadow_radius, 0.1f, 8.0f) * light_view;

  double t0 = NowMs();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  if (m.o.shadow_map > 0) {
    glBindFramebuffer(GL_FRAMEBUFFER, m.shadow_fbo);
    glViewport(0, 0, m.o.shadow_map, m.o.shadow_map);
    glClear(GL_DEPTH_BUFFER_BIT);
    glDisable(GL_CULL_FACE);  // thin and open meshes cast shadows too
    glUseProgram(m.shadow_prog);
    GLint u_mvp = m.U(m.shadow_prog, "u_light_mvp");
    for (const Instance& in : scene.instances) {
      if (!in.casts_shadow) continue;
      Eigen::Matrix4f mvp = light_vp * model_of(in);
      glUniformMatrix4fv(u_mvp, 1, GL_FALSE, mvp.data());
      glBindVertexArray(m.meshes[in.mesh].vao);
      glDrawElements(GL_TRIANGLES, m.meshes[in.mesh].count, GL_UNSIGNED_INT, nullptr);
    }
    glEnable(GL_CULL_FACE);
  }

  glFinish(); double t1 = NowMs();
  glBindFramebuffer(GL_FRAMEBUFFER, m.msaa_fbo);
  glViewport(0, 0, w, h);
  Eigen::Vector3f bg = scene.background;
  auto srgb = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  };
  glClearColor(srgb(bg.x()), srgb(bg.y()), srgb(bg.z()), 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(m.main_prog);
  Eigen::Matrix4f view = LookAt(camera.eye, camera.target, camera.up);
  Eigen::Matrix4f proj = Perspective(camera.fov_y_degrees, static_cast<float>(w) / h, camera.near_plane,
                                     camera.far_plane);
  Eigen::Matrix4f vp = proj * view;
  GLuint p = m.main_prog;
  glUniformMatrix4fv(m.U(p, "u_view_proj"), 1, GL_FALSE, vp.data());
  // Shadow lookups map clip space [-1, 1] to the texture.
  glUniformMatrix4fv(m.U(p, "u_light_vp"), 1, GL_FALSE, light_vp.data());
  glUniform3fv(m.U(p, "u_eye"), 1, camera.eye.data());
  glUniform3fv(m.U(p, "u_light_dir"), 1, dir.data());
  glUniform3fv(m.U(p, "u_light_color"), 1, L.color.data());
  glUniform3fv(m.U(p, "u_sky"), 1, L.sky.data());
  glUniform3fv(m.U(p, "u_ground"), 1, L.ground.data());
  glUniform1i(m.U(p, "u_shadows"), m.o.shadow_map > 0 ? 1 : 0);
  glUniform1f(m.U(p, "u_texel"), m.o.shadow_map > 0 ? 1.0f / m.o.shadow_map : 0.0f);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, m.shadow_tex);
  glUniform1i(m.U(p, "u_shadow_map"), 0);
  GLint u_model = m.U(p, "u_model"), u_normal = m.U(p, "u_normal"), u_albedo = m.U(p, "u_albedo"),
        u_spec = m.U(p, "u_specular"), u_shin = m.U(p, "u_shininess");
  for (const Instance& in : scene.instances) {
    Eigen::Matrix4f model = model_of(in);
    Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose();
    glUniformMatrix4fv(u_model, 1, GL_FALSE, model.data());
    glUniformMatrix3fv(u_normal, 1, GL_FALSE, normal.data());
    glUniform3fv(u_albedo, 1, in.material.albedo.data());
    glUniform1f(u_spec, in.material.specular);
    glUniform1f(u_shin, in.material.shininess);
    // Meshes from files may wind either way: draw both faces.
    glDisable(GL_CULL_FACE);
    glBindVertexArray(m.meshes[in.mesh].vao);
    glDrawElements(GL_TRIANGLES, m.meshes[in.mesh].count, GL_UNSIGNED_INT, nullptr);
  }
  glFinish(); double t2 = NowMs();
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolve_fbo);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, m.rgba.data());
  double t3 = NowMs(); static int cnt=0; if (++cnt % 10 == 0) std::fprintf(stderr, "shadow %.1f main %.1f resolve+read %.1f\n", t1-t0, t2-t1, t3-t2);
  // GL rows are bottom-up; images are top-down.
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
