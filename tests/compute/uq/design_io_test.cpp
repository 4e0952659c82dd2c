// Tests of compute/uq/design_io.h: the CSV round-trips every double exactly (17 significant
// digits, read back with strtod) and the JSON carries the indices under the documented keys.
#include "compute/uq/design_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

TEST(DesignIo, CsvRoundTripsExactly) {
  Eigen::MatrixXd X(2, 2), Y(2, 1);
  X << 0.1, -1.0 / 3, 1e-300, 6.02214076e23;
  Y << 3.141592653589793, -0.0;
  const std::string text = design_csv({"a", "b"}, {"y"}, X, Y);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "a,b,y");
  for (int r = 0; r < 2; ++r) {
    std::getline(in, line);
    const char* p = line.c_str();
    char* end = nullptr;
    for (int c = 0; c < 3; ++c) {
      const double v = std::strtod(p, &end);
      EXPECT_EQ(v, c < 2 ? X(r, c) : Y(r, 0)) << r << " " << c;
      p = end + 1;
    }
  }
  EXPECT_THROW(design_csv({"a,b", "c"}, {"y"}, X, Y), std::invalid_argument);
  EXPECT_THROW(design_csv({"a"}, {"y"}, X, Y), std::invalid_argument);

  const auto path = std::filesystem::temp_directory_path() /
                    ("apsis_design_io_" + std::to_string(getpid()) + ".csv");
  write_design_csv(path.string(), {"a", "b"}, {"y"}, X, Y);
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), text);
  std::filesystem::remove(path);
}

TEST(DesignIo, SobolJsonKeys) {
  SobolIndices r;
  r.n = 8;
  r.mean = 1.5;
  r.variance = 2;
  r.S = Eigen::Vector2d(0.25, 0.5);
  r.ST = Eigen::Vector2d(0.3, 0.7);
  for (Eigen::VectorXd* v :
       {&r.S_lo, &r.S_hi, &r.ST_lo, &r.ST_hi, &r.S_sd, &r.ST_sd, &r.S_conf, &r.ST_conf}) {
    *v = Eigen::Vector2d(0, 0);
  }
  r.check = {SobolCheck::ok, SobolCheck::negative_within_noise};
  const nlohmann::json j = sobol_indices_json({"u", "v"}, {"out"}, {r});
  EXPECT_EQ(j["N"], 8);
  EXPECT_EQ(j["outputs"]["out"]["S"][1], 0.5);
  EXPECT_EQ(j["outputs"]["out"]["ST"][0], 0.3);
  EXPECT_EQ(j["outputs"]["out"]["check"][1], "negative_within_noise");
  EXPECT_THROW(sobol_indices_json({"u"}, {"out"}, {r}), std::invalid_argument);
}

}  // namespace
}  // namespace apsis::compute
