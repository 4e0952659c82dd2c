// render/scene/flat_batch.h: unlit, screen-space geometry: polylines of a given pixel width
// (ribbons built on the CPU, since core-profile GL has no wide lines), filled disks and rings.
// Vertices are in clip space, so depth still works against the 3-D scene.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <memory>
#include <vector>

#include "render/context/gl.h"
#include "render/context/gl_context.h"
#include "render/scene/camera.h"
#include "render/scene/shader.h"

namespace apsis::render {

using Rgba = std::array<float, 4>;

class FlatBatch {
 public:
  FlatBatch(const Camera& camera, int width, int height);

  // A polyline through scene points, width [px].
  void polyline(const std::vector<Eigen::Vector3d>& points, double width_px, const Rgba& color);
  // A filled disk of radius [px] centred on a scene point, and a ring (outline).
  void disk(const Eigen::Vector3d& center, double radius_px, const Rgba& color);
  void ring(const Eigen::Vector3d& center, double radius_px, double width_px, const Rgba& color);

  // Draws everything added so far with alpha blending, with a program from
  // flat_program(ctx); clears the batch.
  void draw(const ShaderProgram& program, bool depth_test);

 private:
  struct Vertex {
    float x, y, z, w, r, g, b, a;
  };
  void tri(const Eigen::Vector4d& a, const Eigen::Vector4d& b, const Eigen::Vector4d& c,
           const Rgba& col);
  Eigen::Vector4d clip(const Eigen::Vector3d& p) const { return vp_ * p.homogeneous(); }

  Mat4 vp_;
  int width_, height_;
  std::vector<Vertex> vertices_;
};

// The program FlatBatch draws with, compiled once per GL context and kept with it (llvmpipe
// JIT-compiles each program's variants on first draw: tens of milliseconds each).
const ShaderProgram& flat_program(GlContext& ctx);

}  // namespace apsis::render
