// render/scene/lit_program.h: the one lit shader program every view's meshes are drawn with
// (Blinn-Phong with a key light, ambient and a limb term), their materials, and a scene: a
// list of meshes with transforms and materials, drawn opaque first, then the translucent ones
// depth-sorted back to front.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <vector>

#include "render/context/gl_context.h"
#include "render/scene/camera.h"
#include "render/scene/mesh.h"
#include "render/scene/shader.h"

namespace apsis::render {

struct Material {
  std::array<float, 3> color{0.8f, 0.8f, 0.8f};  // linear 0..1 RGB
  float opacity = 1.0f;                          // 1 opaque; below 1 blended, depth-sorted
  float ambient = 0.28f, diffuse = 0.75f;        // fractions of the colour
  float specular = 0.25f, shininess = 32.0f;     // white highlight
  float rim = 0.0f;        // limb brightening (silhouettes of translucent shells read better)
  bool unlit = false;      // the colour as given (tests of silhouettes, marks)
  bool two_sided = false;  // draw back faces too (disks, open models)
};

class LitProgram {
 public:
  LitProgram();  // compiles the program: use lit_program(ctx), which keeps one per context
  // Draws `mesh` with the model transform [mesh units to scene units], for the camera, lit by a
  // directional light towards `light_dir` (scene frame, unit), with the material's opacity.
  // Leaves the blend and cull state as it found it except GL_CULL_FACE's face.
  void draw(const Mesh& mesh, const Eigen::Matrix4d& model, const Material& material,
            const Camera& camera, const Eigen::Vector3d& light_dir) const;

 private:
  ShaderProgram program_;
};

// The lit program of `ctx`, compiled on first use and kept with the context (as flat_program).
const LitProgram& lit_program(GlContext& ctx);

struct SceneItem {
  const Mesh* mesh = nullptr;
  Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
  Material material;
  // Translucent items of one group are nested shells around one centre (an object's 1- and
  // 3-sigma ellipsoids): the group is sorted as one, by its centre's depth.
  int group = -1;
  double size = 0;  // within a group, larger shells are drawn as the outer ones [scene units]
};

class Scene {
 public:
  void add(const SceneItem& item) { items_.push_back(item); }
  // Opaque items with depth writes; then translucent groups from far to near, each as its
  // shells' back faces outer to inner, then front faces inner to outer, without depth writes
  // (correct for nested convex shells and for groups that do not interpenetrate).
  void draw(const LitProgram& program, const Camera& camera,
            const Eigen::Vector3d& light_dir) const;
  const std::vector<SceneItem>& items() const { return items_; }

 private:
  std::vector<SceneItem> items_;
};

// The model transform of the k-sigma ellipsoid of a 3x3 position covariance [m^2] centred at
// `center` for the unit sphere: rotation by the covariance's eigenvectors, scaled by k times
// the square roots of its eigenvalues (a negative eigenvalue from rounding is taken as zero).
Eigen::Matrix4d ellipsoid_model(const Eigen::Vector3d& center, const Eigen::Matrix3d& covariance,
                                double k_sigma);

// A model transform taking the unit arrow or cylinder (+z, length 1) from `from` to `to`, with
// its radius scaled by `radius_scale`.
Eigen::Matrix4d segment_model(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                              double radius_scale);

}  // namespace apsis::render
