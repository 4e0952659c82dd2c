// render/scene/mesh.h: triangle meshes (positions and normals, indexed) on the CPU and on the
// GPU, and the primitive shapes the views build scenes from. Units are the caller's (the
// encounter view uses metres, the globes Earth or Mars radii).
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "render/context/gl.h"

namespace apsis::render {

struct MeshData {
  std::vector<Eigen::Vector3f> positions, normals;  // one normal a vertex, unit length
  // Texture coordinates, one a vertex, or none (the GPU mesh then gets (0, 0)) [0..1].
  std::vector<Eigen::Vector2f> uvs;
  std::vector<uint32_t> indices;  // triangles, counter-clockwise from outside
  // Appends `other`, transformed by the affine `transform` (normals by its inverse transpose).
  void append(const MeshData& other,
              const Eigen::Affine3d& transform = Eigen::Affine3d::Identity());
};

// Unit sphere at the origin: `slices` around z, `stacks` pole to pole, with texture coordinates
// of an equirectangular map (u east from longitude -180 deg, v south from the north pole).
MeshData make_sphere(int slices = 96, int stacks = 48);
// Cylinder of radius 1 from z = 0 to z = 1, capped at both ends.
MeshData make_cylinder(int segments = 32);
// Cone of base radius 1 at z = 0, apex at z = 1, with its base cap.
MeshData make_cone(int segments = 32);
// Box from -1 to 1 on every axis, flat-shaded faces.
MeshData make_box();
// Disk of radius 1 in the z = 0 plane, normal +z (draw without culling: it has one side).
MeshData make_disk(int segments = 96);
// An arrow along +z of length 1: a shaft of radius `shaft_radius` and a head of radius
// `head_radius` and length `head_length` (all in units of the length).
MeshData make_arrow(double shaft_radius = 0.02, double head_radius = 0.06,
                    double head_length = 0.2);

// A mesh on the GPU: attribute 0 position, 1 normal, 2 texture coordinate.
class Mesh {
 public:
  explicit Mesh(const MeshData& data);
  ~Mesh();
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  void draw() const;
  // The mesh's bounding box corners on the CPU side [mesh units].
  const Eigen::Vector3f& lower() const { return lower_; }
  const Eigen::Vector3f& upper() const { return upper_; }

 private:
  GLuint vao_ = 0, vbo_ = 0, ebo_ = 0;
  GLsizei index_count_ = 0;
  Eigen::Vector3f lower_, upper_;
};

}  // namespace apsis::render
