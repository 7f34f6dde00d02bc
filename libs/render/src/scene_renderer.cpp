#include "vdt/render/scene_renderer.hpp"

#include <GLES3/gl3.h>

#include <array>
#include <cstddef>
#include <string>

namespace vdt::render {
namespace {

const char* kVertexShader = R"(#version 300 es
uniform mat4 u_mvp;
uniform mat3 u_normal;
uniform vec4 u_tint;
uniform float u_lit;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
out vec4 v_color;
void main() {
  // Sun from the south-east, high; two-sided so that thin surfaces are lit from both faces.
  vec3 sun = normalize(vec3(-0.4, 0.5, -0.8));
  float diffuse = abs(dot(normalize(u_normal * a_normal), sun));
  float light = mix(1.0, 0.45 + 0.55 * diffuse, u_lit);
  v_color = vec4(a_color.rgb * light, a_color.a) * u_tint;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

const char* kFragmentShader = R"(#version 300 es
precision mediump float;
in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

GLuint compile(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::array<char, 1024> log{};
    glGetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteShader(s);
    throw GlError(std::string("shader compile: ") + log.data());
  }
  return s;
}

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) { return m.cast<float>(); }

Eigen::Matrix4d model_matrix(const Eigen::Vector3d& p, const Eigen::Matrix3d& r, double scale = 1.0) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = r * scale;
  m.block<3, 1>(0, 3) = p;
  return m;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
  GLenum mode = GL_TRIANGLES;
};

void set_attributes() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, color)));
}

GpuMesh upload(const Mesh& m) {
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(Vertex)), m.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)), m.indices.data(),
               GL_STATIC_DRAW);
  set_attributes();
  glBindVertexArray(0);
  g.count = static_cast<GLsizei>(m.indices.size());
  return g;
}

GpuMesh upload_lines(const std::vector<Vertex>& v, GLenum usage) {
  GpuMesh g;
  g.mode = GL_LINES;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(), usage);
  set_attributes();
  glBindVertexArray(0);
  g.count = static_cast<GLsizei>(v.size());
  return g;
}

void release(GpuMesh& g) {
  if (g.ibo) glDeleteBuffers(1, &g.ibo);
  if (g.vbo) glDeleteBuffers(1, &g.vbo);
  if (g.vao) glDeleteVertexArrays(1, &g.vao);
  g = {};
}

}  // namespace

struct SceneRenderer::Gl {
  GLuint program = 0, fbo = 0, color = 0, depth = 0;
  GLint u_mvp = -1, u_normal = -1, u_tint = -1, u_lit = -1;
  GpuMesh world, grid, airframe, rotor, dynamic_lines;
  std::vector<RotorPart> rotors;
  std::vector<Vertex> line_scratch;

  ~Gl() {
    for (auto* m : {&world, &grid, &airframe, &rotor, &dynamic_lines}) release(*m);
    if (depth) glDeleteRenderbuffers(1, &depth);
    if (color) glDeleteRenderbuffers(1, &color);
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (program) glDeleteProgram(program);
  }

  void draw(const GpuMesh& m, const Eigen::Matrix4d& view_projection, const Eigen::Matrix4d& model,
            const Eigen::Vector4f& tint, bool lit) {
    const Eigen::Matrix4f mvp = to_float(view_projection * model);
    const Eigen::Matrix3f normal = model.block<3, 3>(0, 0).inverse().transpose().cast<float>();
    glUniformMatrix4fv(u_mvp, 1, GL_FALSE, mvp.data());  // Eigen is column-major like GL
    glUniformMatrix3fv(u_normal, 1, GL_FALSE, normal.data());
    glUniform4fv(u_tint, 1, tint.data());
    glUniform1f(u_lit, lit ? 1.0F : 0.0F);
    glBindVertexArray(m.vao);
    if (m.mode == GL_LINES)
      glDrawArrays(GL_LINES, 0, m.count);
    else
      glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }

  void vehicle(const VehicleSnapshot& v, const SceneState& scene, const Eigen::Matrix4d& vp, const Eigen::Vector4f& tint) {
    const Eigen::Matrix3d r = v.attitude.normalized().toRotationMatrix();
    draw(airframe, vp, model_matrix(v.position_ned_m, r), tint, true);
    for (std::size_t i = 0; i < rotors.size(); ++i) {
      const auto& rp = rotors[i];
      const double phase = i < scene.rotor_phase_rad.size() ? scene.rotor_phase_rad[i] : 0.0;
      const Eigen::Matrix3d rr = r * rotor_orientation(rp, v.front_tilt_rad, phase);
      draw(rotor, vp, model_matrix(v.position_ned_m + r * rp.hub_m, rr, rp.radius_m), tint, true);
    }
  }
};

SceneRenderer::SceneRenderer(GlContext& context, const VehicleModel& vehicle, const WorldModel& world, int width,
                             int height)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) throw GlError("frame size out of range");
  context.make_current();
  GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  gl_->program = glCreateProgram();
  glAttachShader(gl_->program, vs);
  glAttachShader(gl_->program, fs);
  glLinkProgram(gl_->program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(gl_->program, GL_LINK_STATUS, &ok);
  if (!ok) throw GlError("shader link failed");
  gl_->u_mvp = glGetUniformLocation(gl_->program, "u_mvp");
  gl_->u_normal = glGetUniformLocation(gl_->program, "u_normal");
  gl_->u_tint = glGetUniformLocation(gl_->program, "u_tint");
  gl_->u_lit = glGetUniformLocation(gl_->program, "u_lit");

  glGenFramebuffers(1, &gl_->fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glGenRenderbuffers(1, &gl_->color);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl_->color);
  glGenRenderbuffers(1, &gl_->depth);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl_->depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw GlError("framebuffer incomplete");

  gl_->world = upload(world.solid);
  gl_->grid = upload_lines(world.lines.vertices, GL_STATIC_DRAW);
  gl_->airframe = upload(vehicle.airframe);
  gl_->rotor = upload(vehicle.rotor);
  gl_->rotors = vehicle.rotors;
  gl_->dynamic_lines = upload_lines({}, GL_DYNAMIC_DRAW);
  if (glGetError() != GL_NO_ERROR) throw GlError("GL error while uploading the scene");
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::clear_and_read(cv::Mat& rgba) {
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glViewport(0, 0, width_, height_);
  glClearColor(0.55F, 0.72F, 0.90F, 1.0F);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  rgba.create(height_, width_, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
}

void SceneRenderer::render(const SceneState& scene, const std::vector<EyeView>& eyes, cv::Mat& rgba) {
  auto& g = *gl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glViewport(0, 0, width_, height_);
  glClearColor(0.55F, 0.72F, 0.90F, 1.0F);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);  // thin surfaces are seen from both sides
  glUseProgram(g.program);

  // Trails and route for this frame.
  g.line_scratch.clear();
  const auto polyline = [&](const auto& pts, const Eigen::Vector4f& c) {
    for (std::size_t i = 1; i < pts.size(); ++i) {
      LineMesh lm;
      lm.add_segment(pts[i - 1], pts[i], c);
      g.line_scratch.insert(g.line_scratch.end(), lm.vertices.begin(), lm.vertices.end());
    }
  };
  polyline(scene.twin_trail.points(), Eigen::Vector4f(0.1F, 0.5F, 1.0F, 1.0F));
  polyline(scene.physical_trail.points(), Eigen::Vector4f(1.0F, 0.55F, 0.1F, 1.0F));
  if (scene.route_ned_m.size() > 1) {
    auto closed = scene.route_ned_m;
    closed.push_back(scene.route_ned_m.front());
    polyline(closed, Eigen::Vector4f(1.0F, 0.95F, 0.2F, 1.0F));
  }
  glBindBuffer(GL_ARRAY_BUFFER, g.dynamic_lines.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.line_scratch.size() * sizeof(Vertex)), g.line_scratch.data(),
               GL_DYNAMIC_DRAW);
  g.dynamic_lines.count = static_cast<GLsizei>(g.line_scratch.size());

  // Rows of the read-back image run top first: draw upside down in clip space, so viewports count from the top.
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1.0;
  const Eigen::Vector4f opaque(1, 1, 1, 1);
  for (const auto& eye : eyes) {
    glViewport(eye.x, eye.y, eye.width, eye.height);
    const Eigen::Matrix4d vp = flip * eye.projection * eye.view;
    glDisable(GL_BLEND);
    g.draw(g.world, vp, Eigen::Matrix4d::Identity(), opaque, true);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    g.draw(g.grid, vp, Eigen::Matrix4d::Identity(), opaque, false);
    if (g.dynamic_lines.count > 0) g.draw(g.dynamic_lines, vp, Eigen::Matrix4d::Identity(), opaque, false);
    if (scene.twin.valid) g.vehicle(scene.twin, scene, vp, opaque);
    if (scene.physical.valid) {
      glDepthMask(GL_FALSE);  // the aircraft is a ghost: seen through, hiding nothing
      g.vehicle(scene.physical, scene, vp, Eigen::Vector4f(1.0F, 0.65F, 0.35F, 0.45F));  // orange ghost
      glDepthMask(GL_TRUE);
    }
  }
  glDisable(GL_BLEND);
  rgba.create(height_, width_, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
}

}  // namespace vdt::render
