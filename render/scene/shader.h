// render/scene/shader.h: compile and link a GLSL program.
#pragma once
#include <string>

#include "render/context/gl.h"

namespace apsis::render {

class ShaderProgram {
 public:
  // Throws std::runtime_error with the compiler log on failure.
  ShaderProgram(const char* vertex_source, const char* fragment_source);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const { glUseProgram(id_); }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};

}  // namespace apsis::render
