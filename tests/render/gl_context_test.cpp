// Tests of render/context: both backends give a GL core context on llvmpipe, the backend
// choice (--gl, $APSIS_GL), and that every GL function render/ calls is in the list the
// backends load (under OSMesa a missing one would abort in epoxy's resolver).
#include "render/context/gl_context.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "compute/core/input_error.h"
#include "render/context/gl_functions.h"
#include "tests/support/gl_backends.h"
#include "tests/support/shared.h"

namespace apsis::render {
namespace {

class GlBackendTest : public testing::TestWithParam<GlBackend> {};

TEST_P(GlBackendTest, GivesACoreContextOnLlvmpipe) {
  const auto ctx = create_offscreen_context(GetParam());
  EXPECT_EQ(ctx->backend(), gl_backend_name(GetParam()));
  const std::string fp = ctx->fingerprint();
  EXPECT_NE(fp.find("Core Profile"), std::string::npos) << fp;
  // The software rasteriser, whatever GPU the machine has: the goldens depend on it.
  EXPECT_NE(fp.find("llvmpipe"), std::string::npos) << fp;
  GLint samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &samples);
  EXPECT_GE(samples, 4);
}
APSIS_ALL_GL_BACKENDS(GlBackendTest);

TEST(GlContext, AutoPrefersEgl) {
  EXPECT_EQ(create_offscreen_context(GlBackend::automatic)->backend(), "egl");
}

TEST(GlContext, TwoBackendsInOneProcessTakeTurns) {
  const auto backends = compiled_gl_backends();
  if (backends.size() < 2) GTEST_SKIP() << "built without OSMesa";
  auto a = create_offscreen_context(GlBackend::egl);
  auto b = create_offscreen_context(GlBackend::osmesa);
  a->make_current();
  EXPECT_NE(a->fingerprint().find("Core Profile"), std::string::npos);
  b->make_current();
  EXPECT_NE(b->fingerprint().find("Core Profile"), std::string::npos);
}

TEST(GlContext, BackendNamesAndEnvironment) {
  EXPECT_EQ(parse_gl_backend("egl"), GlBackend::egl);
  EXPECT_EQ(parse_gl_backend("osmesa"), GlBackend::osmesa);
  EXPECT_EQ(parse_gl_backend("auto"), GlBackend::automatic);
  EXPECT_THROW(parse_gl_backend("vulkan"), InputError);
  setenv("APSIS_GL", "osmesa", 1);
  EXPECT_EQ(gl_backend_from_environment(), GlBackend::osmesa);
  setenv("APSIS_GL", "glx", 1);
  try {
    gl_backend_from_environment();
    ADD_FAILURE() << "APSIS_GL=glx accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("APSIS_GL"), std::string::npos) << e.what();
  }
  unsetenv("APSIS_GL");
  EXPECT_EQ(gl_backend_from_environment(), GlBackend::automatic);
}

// Every glFoo( in render/'s sources is loaded by load_gl_functions.
TEST(GlFunctions, ListCoversEveryCallInRender) {
  std::set<std::string> listed;
#define APSIS_NAME(name) listed.insert(#name);
  APSIS_GL_FUNCTIONS(APSIS_NAME)
#undef APSIS_NAME
  const std::regex call(R"(\b(gl[A-Z][A-Za-z0-9]*)\s*\()");
  int calls = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(test::source_dir() / "render")) {
    if (entry.path().extension() != ".cpp" && entry.path().extension() != ".h") continue;
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    for (std::sregex_iterator it(text.begin(), text.end(), call), end; it != end; ++it) {
      ++calls;
      EXPECT_TRUE(listed.count((*it)[1]))
          << (*it)[1] << " in " << entry.path() << " is not in APSIS_GL_FUNCTIONS";
    }
  }
  EXPECT_GT(calls, 100);
}

// Every lit surface (the globes, the ellipsoids, the models, the tube) goes through the one lit
// program of render/scene/lit_program (shared per context through GlContext::resource): no
// view compiles a GLSL program of its own (before, the orbits and MAV views each had one).
TEST(LitProgram, NoViewHasItsOwnShader) {
  int views = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::source_dir() / "render" / "views")) {
    if (entry.path().extension() != ".cpp") continue;
    ++views;
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_EQ(text.find("#version"), std::string::npos) << entry.path() << " has a GLSL source";
    EXPECT_EQ(text.find("ShaderProgram "), std::string::npos)
        << entry.path() << " compiles a program";
    if (text.find("scene.draw(") != std::string::npos) {
      EXPECT_NE(text.find("lit_program(ctx)"), std::string::npos)
          << entry.path() << " draws a scene without the context's lit program";
    }
  }
  EXPECT_GE(views, 4);
}

}  // namespace
}  // namespace apsis::render
