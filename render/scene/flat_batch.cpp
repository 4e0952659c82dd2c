#include "render/scene/flat_batch.h"

#include <cmath>
#include <memory>

namespace apsis::render {

namespace {
const char* kVertex = R"(#version 330 core
layout(location = 0) in vec4 clip_position;
layout(location = 1) in vec4 color;
out vec4 v_color;
void main() { gl_Position = clip_position; v_color = color; })";
const char* kFragment = R"(#version 330 core
in vec4 v_color;
out vec4 frag;
void main() { frag = v_color; })";
}  // namespace

const ShaderProgram& flat_program(GlContext& ctx) {
  return ctx.resource<ShaderProgram>(
      "program:flat", [] { return std::make_unique<ShaderProgram>(kVertex, kFragment); });
}

FlatBatch::FlatBatch(const Camera& camera, int width, int height)
    : vp_(camera.view_projection()), width_(width), height_(height) {}

void FlatBatch::tri(const Eigen::Vector4d& a, const Eigen::Vector4d& b, const Eigen::Vector4d& c,
                    const Rgba& col) {
  auto push = [&](const Eigen::Vector4d& p) {
    vertices_.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z()), static_cast<float>(p.w()), col[0], col[1],
                         col[2], col[3]});
  };
  push(a);
  push(b);
  push(c);
}

void FlatBatch::polyline(const std::vector<Eigen::Vector3d>& pts, double width_px,
                         const Rgba& color) {
  const size_t n = pts.size();
  if (n < 2) return;
  std::vector<Eigen::Vector4d> c(n);
  std::vector<Eigen::Vector2d> s(n);  // screen position [px]
  for (size_t i = 0; i < n; ++i) {
    c[i] = clip(pts[i]);
    s[i] = Eigen::Vector2d(c[i].x() / c[i].w() * 0.5 * width_, c[i].y() / c[i].w() * 0.5 * height_);
  }
  const double half = 0.5 * width_px;
  auto offset = [&](size_t i) {
    const Eigen::Vector2d d = s[std::min(i + 1, n - 1)] - s[i == 0 ? 0 : i - 1];
    const double len = d.norm();
    Eigen::Vector2d nrm =
        len > 0 ? Eigen::Vector2d(-d.y() / len, d.x() / len) : Eigen::Vector2d(0, 1);
    // Pixel offset to clip offset: x_ndc = x_px / (W/2), clip = ndc * w.
    return Eigen::Vector4d(nrm.x() * half / (0.5 * width_) * c[i].w(),
                           nrm.y() * half / (0.5 * height_) * c[i].w(), 0, 0);
  };
  Eigen::Vector4d prev_off = offset(0);
  for (size_t i = 0; i + 1 < n; ++i) {
    if (c[i].w() <= 0 || c[i + 1].w() <= 0) {
      prev_off = offset(i + 1);
      continue;  // behind the camera
    }
    const Eigen::Vector4d next_off = offset(i + 1);
    tri(c[i] + prev_off, c[i] - prev_off, c[i + 1] + next_off, color);
    tri(c[i] - prev_off, c[i + 1] - next_off, c[i + 1] + next_off, color);
    prev_off = next_off;
  }
}

void FlatBatch::disk(const Eigen::Vector3d& center, double radius_px, const Rgba& color) {
  const Eigen::Vector4d c = clip(center);
  const int segments = 48;
  const double sx = radius_px / (0.5 * width_) * c.w(), sy = radius_px / (0.5 * height_) * c.w();
  for (int k = 0; k < segments; ++k) {
    const double a0 = 2 * M_PI * k / segments, a1 = 2 * M_PI * (k + 1) / segments;
    tri(c, c + Eigen::Vector4d(sx * std::cos(a0), sy * std::sin(a0), 0, 0),
        c + Eigen::Vector4d(sx * std::cos(a1), sy * std::sin(a1), 0, 0), color);
  }
}

void FlatBatch::ring(const Eigen::Vector3d& center, double radius_px, double width_px,
                     const Rgba& color) {
  const Eigen::Vector4d c = clip(center);
  const int segments = 64;
  const double ri = radius_px - 0.5 * width_px, ro = radius_px + 0.5 * width_px;
  auto at = [&](double r, double a) -> Eigen::Vector4d {
    return c + Eigen::Vector4d(r / (0.5 * width_) * c.w() * std::cos(a),
                               r / (0.5 * height_) * c.w() * std::sin(a), 0, 0);
  };
  for (int k = 0; k < segments; ++k) {
    const double a0 = 2 * M_PI * k / segments, a1 = 2 * M_PI * (k + 1) / segments;
    tri(at(ri, a0), at(ro, a0), at(ro, a1), color);
    tri(at(ri, a0), at(ro, a1), at(ri, a1), color);
  }
}

void FlatBatch::draw(const ShaderProgram& program, bool depth_test) {
  if (vertices_.empty()) return;
  GLuint vao = 0, vbo = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(Vertex)),
               vertices_.data(), GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(4 * sizeof(float)));
  program.use();
  if (depth_test)
    glEnable(GL_DEPTH_TEST);
  else
    glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices_.size()));
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  glDeleteBuffers(1, &vbo);
  glDeleteVertexArrays(1, &vao);
  vertices_.clear();
}

}  // namespace apsis::render
