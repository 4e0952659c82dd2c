#include "render/scene/sphere_mesh.h"

#include <cmath>
#include <vector>

namespace apsis::render {

SphereMesh::SphereMesh(int slices, int stacks) {
  std::vector<float> v;
  std::vector<unsigned> idx;
  const double pi = 3.14159265358979323846;
  for (int j = 0; j <= stacks; ++j) {
    const double lat = pi / 2 - pi * j / stacks;  // +90 deg (north) to -90
    for (int i = 0; i <= slices; ++i) {
      const double lon = -pi + 2 * pi * i / slices;  // -180 to 180 deg
      v.push_back(static_cast<float>(std::cos(lat) * std::cos(lon)));
      v.push_back(static_cast<float>(std::cos(lat) * std::sin(lon)));
      v.push_back(static_cast<float>(std::sin(lat)));
      v.push_back(static_cast<float>(static_cast<double>(i) / slices));
      v.push_back(static_cast<float>(static_cast<double>(j) / stacks));
    }
  }
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const unsigned a = j * (slices + 1) + i, b = a + slices + 1;
      idx.insert(idx.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  index_count_ = static_cast<GLsizei>(idx.size());
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &ebo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(unsigned)),
               idx.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
}

SphereMesh::~SphereMesh() {
  glDeleteBuffers(1, &ebo_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void SphereMesh::draw() const {
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace apsis::render
