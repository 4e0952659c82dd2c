// tests/support/gl_backends.h: run a render test on every GL backend this build has (EGL, and
// OSMesa with APSIS_WITH_OSMESA): TEST_P suites instantiated with APSIS_ALL_GL_BACKENDS.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "render/context/gl_context.h"

namespace apsis::test {

inline std::string gl_backend_test_name(const testing::TestParamInfo<render::GlBackend>& info) {
  return render::gl_backend_name(info.param);
}

}  // namespace apsis::test

#define APSIS_ALL_GL_BACKENDS(suite)                                                 \
  INSTANTIATE_TEST_SUITE_P(Backends, suite,                                          \
                           testing::ValuesIn(apsis::render::compiled_gl_backends()), \
                           apsis::test::gl_backend_test_name)
