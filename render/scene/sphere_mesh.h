// render/scene/sphere_mesh.h: a UV sphere (unit radius) with normals and texture coordinates.
#pragma once
#include "render/context/gl.h"

namespace apsis::render {

class SphereMesh {
 public:
  // slices around the pole axis, stacks from pole to pole.
  SphereMesh(int slices = 128, int stacks = 64);
  ~SphereMesh();
  SphereMesh(const SphereMesh&) = delete;
  SphereMesh& operator=(const SphereMesh&) = delete;

  // Draws with attribute 0 = position (= normal), 1 = texture coordinate (u east, v south).
  void draw() const;

 private:
  GLuint vao_ = 0, vbo_ = 0, ebo_ = 0;
  GLsizei index_count_ = 0;
};

}  // namespace apsis::render
