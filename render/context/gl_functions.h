// render/context/gl_functions.h: the GL entry points the render layer calls, as an X-macro
// list, and the loader that points epoxy's dispatch at one backend's implementations. A test
// (tests/render/gl_context_test.cpp) reads render/'s sources and fails when a GL call is
// missing here: under OSMesa a missing one would abort in epoxy's resolver.
#pragma once
#include <string>

#include "render/context/gl.h"

// One function a line, kept out of clang-format: version 14 did not settle on a layout for this
// X-macro list (each pass re-flowed it differently, so scripts/check-format never passed).
// clang-format off
#define APSIS_GL_FUNCTIONS(X) \
  X(glActiveTexture) \
  X(glAttachShader) \
  X(glBindBuffer) \
  X(glBindFramebuffer) \
  X(glBindRenderbuffer) \
  X(glBindTexture) \
  X(glBindVertexArray) \
  X(glBlendFuncSeparate) \
  X(glBlitFramebuffer) \
  X(glBufferData) \
  X(glCheckFramebufferStatus) \
  X(glClear) \
  X(glClearColor) \
  X(glClearDepth) \
  X(glCompileShader) \
  X(glCreateProgram) \
  X(glCreateShader) \
  X(glCullFace) \
  X(glDeleteBuffers) \
  X(glDeleteFramebuffers) \
  X(glDeleteProgram) \
  X(glDeleteRenderbuffers) \
  X(glDeleteShader) \
  X(glDeleteTextures) \
  X(glDeleteVertexArrays) \
  X(glDepthFunc) \
  X(glDepthMask) \
  X(glDisable) \
  X(glDrawArrays) \
  X(glDrawElements) \
  X(glEnable) \
  X(glEnableVertexAttribArray) \
  X(glFinish) \
  X(glFramebufferRenderbuffer) \
  X(glFrontFace) \
  X(glGenBuffers) \
  X(glGenFramebuffers) \
  X(glGenRenderbuffers) \
  X(glGenTextures) \
  X(glGenVertexArrays) \
  X(glGenerateMipmap) \
  X(glGetError) \
  X(glGetIntegerv) \
  X(glGetProgramInfoLog) \
  X(glGetProgramiv) \
  X(glGetShaderInfoLog) \
  X(glGetShaderiv) \
  X(glGetString) \
  X(glGetUniformLocation) \
  X(glLinkProgram) \
  X(glPixelStorei) \
  X(glReadPixels) \
  X(glRenderbufferStorage) \
  X(glRenderbufferStorageMultisample) \
  X(glShaderSource) \
  X(glTexImage2D) \
  X(glTexParameteri) \
  X(glUniform1f) \
  X(glUniform1i) \
  X(glUniform2fv) \
  X(glUniform3fv) \
  X(glUniform4fv) \
  X(glUniformMatrix3fv) \
  X(glUniformMatrix4fv) \
  X(glUseProgram) \
  X(glVertexAttribPointer) \
  X(glViewport)
// clang-format on

namespace apsis::render {

using GlProcLoader = void* (*)(const char* name);

// Points every function of APSIS_GL_FUNCTIONS at `load(name)`. Throws std::runtime_error
// naming the first function the backend does not provide. `backend` names it in the message.
void load_gl_functions(GlProcLoader load, const std::string& backend);

}  // namespace apsis::render
