// tests/support/golden.h: compare a picture with its golden and fail with the artefact paths.
#pragma once
#include <gtest/gtest.h>

#include "report/image/golden.h"
#include "tests/support/shared.h"

namespace apsis::test {

inline void expect_golden(const render::RgbImage& img, const std::string& suite,
                          const std::string& name, const report::GoldenTolerance& tol,
                          const std::string& fingerprint = "") {
  const report::GoldenResult r =
      report::compare_with_golden(img, (source_dir() / "golden").string(), suite, name, tol,
                                  (build_dir() / "test-artifacts").string(), fingerprint);
  EXPECT_TRUE(r.passed) << "golden " << suite << "/" << name << ": " << r.message;
  if (r.updated) std::printf("%s\n", r.message.c_str());
  // A pass that is not exact says by how much, so a change of the picture is seen and stated.
  if (r.passed && !r.exact && !r.updated) {
    std::printf("golden %s/%s: within tolerance, %.4f %% of pixels over, max delta %d, rms %.4f\n",
                suite.c_str(), name.c_str(), 100 * r.differing_fraction, r.max_delta, r.rms);
  }
}

}  // namespace apsis::test
