#include "render/scene/mesh.h"

#include <cmath>
#include <limits>

namespace apsis::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
using Eigen::Vector3f;

Vector3f f3(double x, double y, double z) {
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

// A flat polygon fan (a cap) of `segments` around the z axis at height z, facing `normal_z`.
void add_cap(MeshData& m, int segments, double z, double normal_z) {
  const auto centre = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back(f3(0, 0, z));
  m.normals.push_back(f3(0, 0, normal_z));
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * kPi * i / segments;
    m.positions.push_back(f3(std::cos(a), std::sin(a), z));
    m.normals.push_back(f3(0, 0, normal_z));
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t a = centre + 1 + i, b = a + 1;
    if (normal_z > 0)
      m.indices.insert(m.indices.end(), {centre, a, b});
    else
      m.indices.insert(m.indices.end(), {centre, b, a});
  }
}
}  // namespace

void MeshData::append(const MeshData& o, const Eigen::Affine3d& t) {
  const auto base = static_cast<uint32_t>(positions.size());
  // Texture coordinates stay paired with their vertices: a part without them gets (0, 0).
  if (!o.uvs.empty() || !uvs.empty()) {
    uvs.resize(base, Eigen::Vector2f::Zero());
    if (o.uvs.size() == o.positions.size()) {
      uvs.insert(uvs.end(), o.uvs.begin(), o.uvs.end());
    } else {
      uvs.resize(base + o.positions.size(), Eigen::Vector2f::Zero());
    }
  }
  const Eigen::Matrix3d normal_matrix = t.linear().inverse().transpose();
  for (size_t i = 0; i < o.positions.size(); ++i) {
    positions.push_back((t * o.positions[i].cast<double>()).cast<float>());
    normals.push_back((normal_matrix * o.normals[i].cast<double>()).normalized().cast<float>());
  }
  // A mirroring transform turns the winding; keep triangles counter-clockwise from outside.
  const bool flip = t.linear().determinant() < 0;
  for (size_t i = 0; i + 2 < o.indices.size(); i += 3) {
    indices.push_back(base + o.indices[i]);
    indices.push_back(base + o.indices[flip ? i + 2 : i + 1]);
    indices.push_back(base + o.indices[flip ? i + 1 : i + 2]);
  }
}

MeshData make_sphere(int slices, int stacks) {
  MeshData m;
  for (int j = 0; j <= stacks; ++j) {
    const double lat = kPi / 2 - kPi * j / stacks;
    for (int i = 0; i <= slices; ++i) {
      const double lon = -kPi + 2 * kPi * i / slices;
      const Vector3f p =
          f3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
      m.positions.push_back(p);
      m.normals.push_back(p);
      m.uvs.emplace_back(static_cast<float>(static_cast<double>(i) / slices),
                         static_cast<float>(static_cast<double>(j) / stacks));
    }
  }
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const uint32_t a = j * (slices + 1) + i, b = a + slices + 1;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  return m;
}

MeshData make_cylinder(int segments) {
  MeshData m;
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * kPi * i / segments, c = std::cos(a), s = std::sin(a);
    m.positions.push_back(f3(c, s, 0));
    m.normals.push_back(f3(c, s, 0));
    m.positions.push_back(f3(c, s, 1));
    m.normals.push_back(f3(c, s, 0));
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t a = 2 * i, b = a + 1, c = a + 2, d = a + 3;
    m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
  }
  add_cap(m, segments, 0, -1);
  add_cap(m, segments, 1, 1);
  return m;
}

MeshData make_cone(int segments) {
  MeshData m;
  const double slope = 1 / std::sqrt(2.0);  // normal of a cone as wide as it is tall
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * kPi * i / segments, c = std::cos(a), s = std::sin(a);
    m.positions.push_back(f3(c, s, 0));
    m.normals.push_back(f3(c * slope, s * slope, slope));
    m.positions.push_back(f3(0, 0, 1));
    m.normals.push_back(f3(c * slope, s * slope, slope));
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t a = 2 * i, apex = a + 1, c = a + 2;
    m.indices.insert(m.indices.end(), {a, c, apex});
  }
  add_cap(m, segments, 0, -1);
  return m;
}

MeshData make_box() {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const Eigen::Vector3d u = Eigen::Vector3d::Unit((axis + 1) % 3) * sign;
      const Eigen::Vector3d v = n.cross(u);
      const auto base = static_cast<uint32_t>(m.positions.size());
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        m.positions.push_back((n + a * u + b * v).cast<float>());
        m.normals.push_back(n.cast<float>());
      }
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
  return m;
}

MeshData make_disk(int segments) {
  MeshData m;
  add_cap(m, segments, 0, 1);
  return m;
}

MeshData make_arrow(double shaft_radius, double head_radius, double head_length) {
  MeshData m;
  Eigen::Affine3d shaft = Eigen::Affine3d::Identity();
  shaft.scale(Eigen::Vector3d(shaft_radius, shaft_radius, 1 - head_length));
  m.append(make_cylinder(24), shaft);
  Eigen::Affine3d head = Eigen::Affine3d::Identity();
  head.translate(Eigen::Vector3d(0, 0, 1 - head_length));
  head.scale(Eigen::Vector3d(head_radius, head_radius, head_length));
  m.append(make_cone(24), head);
  return m;
}

Mesh::Mesh(const MeshData& data) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  lower_ = Vector3f::Constant(kInf);
  upper_ = Vector3f::Constant(-kInf);
  constexpr int kFloats = 8;  // position, normal, texture coordinate
  const bool has_uv = data.uvs.size() == data.positions.size();
  std::vector<float> v;
  v.reserve(data.positions.size() * kFloats);
  for (size_t i = 0; i < data.positions.size(); ++i) {
    const Vector3f& p = data.positions[i];
    const Vector3f& n = data.normals[i];
    const Eigen::Vector2f uv = has_uv ? data.uvs[i] : Eigen::Vector2f::Zero();
    v.insert(v.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), uv.x(), uv.y()});
    lower_ = lower_.cwiseMin(p);
    upper_ = upper_.cwiseMax(p);
  }
  index_count_ = static_cast<GLsizei>(data.indices.size());
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &ebo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(data.indices.size() * sizeof(uint32_t)), data.indices.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kFloats * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kFloats * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, kFloats * sizeof(float),
                        reinterpret_cast<void*>(6 * sizeof(float)));
  glBindVertexArray(0);
}

Mesh::~Mesh() {
  glDeleteBuffers(1, &ebo_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void Mesh::draw() const {
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace apsis::render
