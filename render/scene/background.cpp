#include "render/scene/background.h"

namespace apsis::render {

void draw_background_gradient(const ShaderProgram& flat) {
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // Two triangles given directly in clip space (x, y, z, w, r, g, b, a).
  struct V {
    float x, y, z, w, r, g, b, a;
  };
  const V verts[6] = {
      {-1, -1, 0.99f, 1, 0.027f, 0.035f, 0.063f, 1}, {1, -1, 0.99f, 1, 0.027f, 0.035f, 0.063f, 1},
      {1, 1, 0.99f, 1, 0.071f, 0.094f, 0.161f, 1},   {-1, -1, 0.99f, 1, 0.027f, 0.035f, 0.063f, 1},
      {1, 1, 0.99f, 1, 0.071f, 0.094f, 0.161f, 1},   {-1, 1, 0.99f, 1, 0.071f, 0.094f, 0.161f, 1}};
  GLuint vao = 0, vbo = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof verts, verts, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(V), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(V), reinterpret_cast<void*>(16));
  flat.use();
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glDepthMask(GL_TRUE);
  glDeleteBuffers(1, &vbo);
  glDeleteVertexArrays(1, &vao);
}

}  // namespace apsis::render
