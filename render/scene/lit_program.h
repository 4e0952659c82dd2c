// render/scene/lit_program.h: the one lit shader program every view's meshes are drawn with
// (Blinn-Phong with a key light, ambient and a limb term; the globes' day and night maps and
// graticule are material terms of the same program), their materials, and a scene: a list of
// meshes with transforms and materials, drawn opaque first, then the translucent ones
// depth-sorted back to front.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <optional>
#include <vector>

#include "render/context/gl_context.h"
#include "render/scene/camera.h"
#include "render/scene/mesh.h"
#include "render/scene/shader.h"

namespace apsis::render {

class Texture2D;

struct Material {
  std::array<float, 3> color{0.8f, 0.8f, 0.8f};  // linear 0..1 RGB
  float opacity = 1.0f;                          // 1 opaque; below 1 blended, depth-sorted
  float ambient = 0.28f, diffuse = 0.75f;        // fractions of the colour
  float specular = 0.25f, shininess = 32.0f;     // white highlight
  // Limb brightening rim * (1 - cos(view angle))^rim_power in rim_color (the colour when
  // unset), of which the share rim_lit follows the light (silhouettes of translucent shells
  // read better; a globe's atmosphere is brighter on its day side).
  float rim = 0.0f, rim_power = 2.0f, rim_lit = 0.0f;
  std::optional<std::array<float, 3>> rim_color;
  bool unlit = false;      // the colour as given (tests of silhouettes, marks)
  bool two_sided = false;  // draw back faces too (disks, open models)
  // The colour from a map at the mesh's texture coordinates instead of `color` (the Earth's
  // day map); not owned.
  const Texture2D* texture = nullptr;
  // Day and night: the lit colour fades into the dark side's over a band of cos(sun angle)
  // -twilight..twilight (0: no band, plain diffuse). The dark side is ambient * colour, or with
  // a night map night_base * colour + night_gain * map (city lights); not owned.
  float twilight = 0.0f;
  const Texture2D* night_texture = nullptr;
  float night_base = 0.07f, night_gain = 0.9f;
  // A latitude-longitude grid on a unit sphere (the mesh's own z is the pole, x the prime
  // meridian): lines every graticule_step_deg, stronger every third, one pixel wide at any
  // zoom, mixed towards graticule_color (0: no grid) [deg].
  float graticule_step_deg = 0.0f;
  std::array<float, 3> graticule_color{0.36f, 0.20f, 0.12f};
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
