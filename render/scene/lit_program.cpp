#include "render/scene/lit_program.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "render/assets/texture.h"
#include "render/context/gl_context.h"

namespace apsis::render {

namespace {
const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
uniform mat4 mvp;
uniform mat4 model;
uniform mat3 normal_matrix;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_local;
out vec2 v_uv;
void main() {
  v_world = (model * vec4(position, 1.0)).xyz;
  v_normal = normal_matrix * normal;
  v_local = position;
  v_uv = uv;
  gl_Position = mvp * vec4(position, 1.0);
})";

const char* kLitFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec3 v_local;
in vec2 v_uv;
uniform vec3 color;
uniform float opacity;
uniform vec4 terms;      // ambient, diffuse, specular, shininess
uniform vec3 rim_terms;  // strength, exponent, share that follows the light
uniform vec3 rim_color;
uniform bool unlit;
uniform vec3 light_dir;
uniform vec3 eye;
uniform bool textured;
uniform sampler2D surface;
uniform float twilight;
uniform bool night_textured;
uniform sampler2D night;
uniform vec2 night_terms;  // base share, map gain
uniform float graticule_step;
uniform vec3 graticule_color;
out vec4 frag;
float grid_line(float angle_deg, float step_deg) {
  float f = angle_deg / step_deg;
  float d = abs(f - floor(f + 0.5));
  float w = fwidth(f);
  return 1.0 - smoothstep(0.5 * w, 1.5 * w, d);
}
void main() {
  if (unlit) { frag = vec4(color, opacity); return; }
  vec3 n = normalize(v_normal);
  vec3 v = normalize(eye - v_world);
  if (!gl_FrontFacing) n = -n;
  vec3 base = textured ? texture(surface, v_uv).rgb : color;
  if (graticule_step > 0.0) {
    vec3 p = normalize(v_local);
    float lat = degrees(asin(clamp(p.z, -1.0, 1.0)));
    float lon = degrees(atan(p.y, p.x));
    float g = max(0.55 * grid_line(lat, graticule_step), 0.55 * grid_line(lon, graticule_step));
    g = max(g, 0.9 * max(grid_line(lat, 3.0 * graticule_step),
                         grid_line(lon, 3.0 * graticule_step)));
    base = mix(base, graticule_color, 0.45 * g);
  }
  float cos_light = dot(n, light_dir);
  float diffuse = max(cos_light, 0.0);
  vec3 h = normalize(light_dir + v);
  float spec = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), terms.w) : 0.0;
  vec3 c = base * (terms.x + terms.y * diffuse) + terms.z * spec * vec3(1.0);
  if (twilight > 0.0) {
    vec3 dark = night_textured ? base * night_terms.x + night_terms.y * texture(night, v_uv).rgb
                               : base * terms.x;
    c = mix(dark, c, smoothstep(-twilight, twilight, cos_light));
  }
  float limb = pow(1.0 - max(dot(n, v), 0.0), rim_terms.y);
  c += rim_terms.x * limb * rim_color * (1.0 - rim_terms.z + rim_terms.z * diffuse);
  frag = vec4(min(c, vec3(1.0)), min(1.0, opacity * (1.0 + rim_terms.x * limb)));
})";
}  // namespace

LitProgram::LitProgram() : program_(kLitVertex, kLitFragment) {
  program_.use();
  glUniform1i(program_.uniform("surface"), 0);
  glUniform1i(program_.uniform("night"), 1);
}

const LitProgram& lit_program(GlContext& ctx) {
  return ctx.resource<LitProgram>("program:lit", [] { return std::make_unique<LitProgram>(); });
}

void LitProgram::draw(const Mesh& mesh, const Eigen::Matrix4d& model, const Material& m,
                      const Camera& camera, const Eigen::Vector3d& light_dir) const {
  const Eigen::Matrix4f mvp = (camera.view_projection() * model).cast<float>();
  const Eigen::Matrix4f model_f = model.cast<float>();
  const Eigen::Matrix3f normal_matrix =
      model.topLeftCorner<3, 3>().inverse().transpose().cast<float>();
  const Eigen::Vector3f light = light_dir.normalized().cast<float>();
  const Eigen::Vector3f eye = camera.eye.cast<float>();
  const float terms[4] = {m.ambient, m.diffuse, m.specular, m.shininess};
  const float rim_terms[3] = {m.rim, m.rim_power, m.rim_lit};
  const std::array<float, 3> rim_color = m.rim_color.value_or(m.color);
  const float night_terms[2] = {m.night_base, m.night_gain};
  program_.use();
  glUniformMatrix4fv(program_.uniform("mvp"), 1, GL_FALSE, mvp.data());
  glUniformMatrix4fv(program_.uniform("model"), 1, GL_FALSE, model_f.data());
  glUniformMatrix3fv(program_.uniform("normal_matrix"), 1, GL_FALSE, normal_matrix.data());
  glUniform3fv(program_.uniform("color"), 1, m.color.data());
  glUniform1f(program_.uniform("opacity"), m.opacity);
  glUniform4fv(program_.uniform("terms"), 1, terms);
  glUniform3fv(program_.uniform("rim_terms"), 1, rim_terms);
  glUniform3fv(program_.uniform("rim_color"), 1, rim_color.data());
  glUniform1i(program_.uniform("unlit"), m.unlit ? 1 : 0);
  glUniform3fv(program_.uniform("light_dir"), 1, light.data());
  glUniform3fv(program_.uniform("eye"), 1, eye.data());
  glUniform1i(program_.uniform("textured"), m.texture ? 1 : 0);
  glUniform1f(program_.uniform("twilight"), m.twilight);
  glUniform1i(program_.uniform("night_textured"), m.night_texture ? 1 : 0);
  glUniform2fv(program_.uniform("night_terms"), 1, night_terms);
  glUniform1f(program_.uniform("graticule_step"), m.graticule_step_deg);
  glUniform3fv(program_.uniform("graticule_color"), 1, m.graticule_color.data());
  if (m.texture) m.texture->bind(0);
  if (m.night_texture) m.night_texture->bind(1);
  mesh.draw();
}

void Scene::draw(const LitProgram& program, const Camera& camera,
                 const Eigen::Vector3d& light_dir) const {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glFrontFace(GL_CCW);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  for (const SceneItem& it : items_) {
    if (it.material.opacity < 1.0f) continue;
    if (it.material.two_sided) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
    }
    program.draw(*it.mesh, it.model, it.material, camera, light_dir);
  }
  // Translucent: groups (an ungrouped item is a group of its own) by their centre's depth.
  struct Group {
    double depth = 0;
    std::vector<const SceneItem*> shells;
  };
  std::map<int, Group> grouped;
  std::vector<Group> groups;
  const Eigen::Vector3d forward = (camera.target - camera.eye).normalized();
  for (const SceneItem& it : items_) {
    if (it.material.opacity >= 1.0f) continue;
    const Eigen::Vector3d centre = it.model.block<3, 1>(0, 3);
    Group single;
    Group& g = it.group >= 0 ? grouped[it.group] : single;
    g.depth = (centre - camera.eye).dot(forward);
    g.shells.push_back(&it);
    if (it.group < 0) groups.push_back(single);
  }
  for (auto& [id, g] : grouped) groups.push_back(g);
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return a.depth > b.depth; });
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (Group& g : groups) {
    std::stable_sort(g.shells.begin(), g.shells.end(),
                     [](const SceneItem* a, const SceneItem* b) { return a->size > b->size; });
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);  // back faces, outer shell first
    for (const SceneItem* s : g.shells) {
      program.draw(*s->mesh, s->model, s->material, camera, light_dir);
    }
    glCullFace(GL_BACK);  // front faces, inner shell first
    for (auto it = g.shells.rbegin(); it != g.shells.rend(); ++it) {
      program.draw(*(*it)->mesh, (*it)->model, (*it)->material, camera, light_dir);
    }
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
}

Eigen::Matrix4d ellipsoid_model(const Eigen::Vector3d& center, const Eigen::Matrix3d& cov,
                                double k) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (cov + cov.transpose()));
  // A zero variance (a covariance of rank 2 or less) would make a flat ellipsoid whose normals
  // (the inverse transpose) are infinite: its axis is kept at a millionth of the longest, and
  // of a millimetre when all are zero.
  Eigen::Vector3d semi_axes = k * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  semi_axes = semi_axes.cwiseMax(1e-6 * std::max(semi_axes.maxCoeff(), 1e-3));
  // A proper rotation: an eigenvector basis with determinant -1 would mirror the sphere and turn
  // its triangles' winding, and back-face culling would then keep the wrong half.
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(0) = -axes.col(0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = axes * semi_axes.asDiagonal();
  m.block<3, 1>(0, 3) = center;
  return m;
}

Eigen::Matrix4d segment_model(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                              double radius_scale) {
  const Eigen::Vector3d d = to - from;
  const double len = d.norm();
  const Eigen::Vector3d z = len > 0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d helper =
      std::fabs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized(), y = z.cross(x);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = x * radius_scale;
  m.block<3, 1>(0, 1) = y * radius_scale;
  m.block<3, 1>(0, 2) = d;
  m.block<3, 1>(0, 3) = from;
  return m;
}

}  // namespace apsis::render
