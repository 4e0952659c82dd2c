// Tests of compute/uq/runner.h: every row evaluated once with the model's own closed form,
// results independent of the thread count, failures counted, exceptions carried to the caller.
#include "compute/uq/runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include "compute/uq/design.h"

namespace apsis::compute {
namespace {

double ishigami_f(const double* x) {
  return std::sin(x[0]) + 7 * std::sin(x[1]) * std::sin(x[1]) +
         0.1 * std::pow(x[2], 4) * std::sin(x[0]);
}

// Ishigami (a = 7, b = 0.1) plus a row counter; status 1 when x1 > 3 (a "failure").
UqModel ishigami(std::atomic<long>* calls) {
  UqModel m;
  m.name = "ishigami";
  m.inputs = {{"x1", "rad", ""}, {"x2", "rad", ""}, {"x3", "rad", ""}};
  m.outputs = {{"f", "", ""}, {"x1_copy", "rad", ""}};
  m.evaluate = [calls](const double* x, double* y) {
    if (calls) ++*calls;
    y[0] = ishigami_f(x);
    y[1] = x[0];
    return x[0] > 3.0 ? 1 : 0;
  };
  return m;
}

TEST(Runner, EveryRowOnceSameResultsAnyThreadCount) {
  const std::vector<Distribution> d(3, Distribution::uniform(-M_PI, M_PI));
  const Eigen::MatrixXd x = map_design(latin_hypercube(1003, 3, 1, 0), d);
  std::atomic<long> calls{0};
  const UqModel m = ishigami(&calls);
  const RunResult r1 = run_model(m, x, {1, false, false, ""});
  EXPECT_EQ(calls.load(), 1003);
  calls = 0;
  const RunResult r2 = run_model(m, x, {2, false, false, ""});
  EXPECT_EQ(calls.load(), 1003);
  const RunResult r7 = run_model(m, x, {7, false, false, ""});
  EXPECT_TRUE(r1.y == r2.y);
  EXPECT_TRUE(r1.y == r7.y);
  EXPECT_EQ(r1.status, r7.status);
  int expected_failures = 0;
  for (int i = 0; i < x.rows(); ++i) {
    // The row landed where it belongs: the copy of x1 and the closed form.
    EXPECT_EQ(r2.y(i, 1), x(i, 0));
    const double xi[3] = {x(i, 0), x(i, 1), x(i, 2)};
    EXPECT_EQ(r2.y(i, 0), ishigami_f(xi));
    expected_failures += x(i, 0) > 3.0;
  }
  EXPECT_EQ(r2.failures(), expected_failures);
  EXPECT_GT(expected_failures, 0);
}

TEST(Runner, ExceptionIsRethrownWithTheRow) {
  UqModel m = ishigami(nullptr);
  m.evaluate = [](const double* x, double* y) -> int {
    if (x[0] == 42.0) throw std::domain_error("boom");
    y[0] = y[1] = 0;
    return 0;
  };
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(500, 3);
  x(317, 0) = 42.0;
  try {
    run_model(m, x, {2, false, false, ""});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("row 317"), std::string::npos) << w;
    EXPECT_NE(w.find("boom"), std::string::npos) << w;
    EXPECT_NE(w.find("ishigami"), std::string::npos) << w;
  }
}

TEST(Runner, ShapeErrorsAndForcedProgress) {
  const UqModel m = ishigami(nullptr);
  EXPECT_THROW(run_model(m, Eigen::MatrixXd::Zero(3, 2)), std::invalid_argument);
  UqModel empty = m;
  empty.evaluate = nullptr;
  EXPECT_THROW(run_model(empty, Eigen::MatrixXd::Zero(3, 3)), std::invalid_argument);
  // Forced bar: drawn on stderr, ending in a newline.
  testing::internal::CaptureStderr();
  const RunResult r = run_model(m, Eigen::MatrixXd::Zero(50, 3), {2, false, true, "test"});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.y.rows(), 50);
  EXPECT_NE(err.find("test ["), std::string::npos) << err;
  EXPECT_NE(err.find("100% 50/50"), std::string::npos) << err;
  EXPECT_EQ(err.back(), '\n');
  // Not forced and (under ctest) not a terminal: nothing on stderr.
  testing::internal::CaptureStderr();
  run_model(m, Eigen::MatrixXd::Zero(50, 3), {2, false, false, "quiet"});
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  // Zero rows: an empty result, no threads needed.
  EXPECT_EQ(run_model(m, Eigen::MatrixXd::Zero(0, 3)).y.rows(), 0);
}

}  // namespace
}  // namespace apsis::compute
