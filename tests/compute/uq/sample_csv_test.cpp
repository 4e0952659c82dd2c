// Tests of compute/uq/sample_csv.h: the run table is read back bit for bit, and every malformed
// file is an InputError naming the file, the line and the column.
#include "compute/uq/sample_csv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "compute/core/input_error.h"
#include "compute/stats/random.h"
#include "tests/support/shared.h"

namespace apsis {
namespace {

namespace fs = std::filesystem;

compute::UqModel two_by_one() {
  compute::UqModel m;
  m.name = "toy";
  m.inputs = {{"a", "m", ""}, {"b", "", ""}};
  m.outputs = {{"y", "km", ""}};
  m.evaluate = [](const double* x, double* y) {
    y[0] = x[0] * x[1];
    return 0;
  };
  return m;
}

fs::path scratch(const std::string& name) {
  const fs::path d = test::build_dir() / "test-artifacts/sample_csv";
  fs::create_directories(d);
  return d / name;
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

TEST(SampleCsv, RoundTripIsExact) {
  const compute::UqModel m = two_by_one();
  compute::SampleTable t;
  t.x.resize(200, 2);
  t.y.resize(200, 1);
  compute::Xoshiro256pp g(5);
  for (int i = 0; i < 200; ++i) {
    // Values from 1e-31 to 1e29 in magnitude, negative ones included (subnormals: below).
    t.x(i, 0) = (g.uniform_open() - 0.5) * std::pow(10.0, (i % 60) - 30);
    t.x(i, 1) = g.uniform_open();
    t.y(i, 0) = t.x(i, 0) * t.x(i, 1);
    t.status.push_back(i % 7 == 0 ? 2 : 0);
  }
  const fs::path p = scratch("round_trip.csv");
  write(p, compute::sample_csv(m, t));
  const compute::SampleTable r = compute::read_sample_csv(p.string(), m);
  ASSERT_EQ(r.x.rows(), 200);
  EXPECT_EQ(r.status, t.status);
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(r.x(i, 0), t.x(i, 0));  // bit-exact: %.17g round-trips every double
    EXPECT_EQ(r.x(i, 1), t.x(i, 1));
    EXPECT_EQ(r.y(i, 0), t.y(i, 0));
  }
}

void expect_error(const std::string& text, int line, const std::string& key) {
  const fs::path p = scratch("bad.csv");
  write(p, text);
  try {
    compute::read_sample_csv(p.string(), two_by_one());
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.keyword(), key) << e.what();
  }
}

TEST(SampleCsv, ErrorsNameFileLineAndColumn) {
  expect_error("", 1, "");
  expect_error("run,status,a,b\n0,0,1,2\n", 1, "y");                   // missing output column
  expect_error("run,status,a,c,y\n0,0,1,2,3\n", 1, "c");               // wrong name
  expect_error("run,status,a,b,y,z\n0,0,1,2,3,4\n", 1, "z");           // extra column
  expect_error("run,status,a,b,y\n0,0,1,2,3\n1,0,1,x,3\n", 3, "b");    // not a number
  expect_error("run,status,a,b,y\n0,0,1,2\n", 2, "");                  // short row
  expect_error("run,status,a,b,y\n0,0.5,1,2,3\n", 2, "status");        // non-integer status
  expect_error("run,status,a,b,y\n", 1, "");                           // no runs
  expect_error("run,status,a,b,y\n0,0,1,2,3\n1,0,nan,2,3\n", 3, "a");  // not finite
  expect_error("run,status,a,b,y\n0,0,1,2,inf\n", 2, "y");
  expect_error("run,status,a,b,y\n0,0,1,2,1e999\n", 2, "y");           // overflow
  expect_error("run,status,a,b,y\n0,0,1,2,3\n2,0,1,2,3\n", 3, "run");  // row order broken
  expect_error("run,status,a,b,y\n1,0,1,2,3\n0,0,1,2,3\n", 2, "run");
}

TEST(SampleCsv, SubnormalsRoundTrip) {
  // %.17g writes them and strtod reads them back exactly, though it sets ERANGE.
  compute::SampleTable t;
  t.x.resize(1, 2);
  t.y.resize(1, 1);
  t.x << 4.9406564584124654e-324, -2.2250738585072009e-309;
  t.y << 0;
  t.status = {0};
  const fs::path p = scratch("subnormal.csv");
  write(p, compute::sample_csv(two_by_one(), t));
  const compute::SampleTable r = compute::read_sample_csv(p.string(), two_by_one());
  EXPECT_EQ(r.x(0, 0), t.x(0, 0));
  EXPECT_EQ(r.x(0, 1), t.x(0, 1));
}

}  // namespace
}  // namespace apsis
