// OpenTURNS (Debian's python3-openturns) as an independent peer of compute/uq/sobol.h and
// compute/uq/pce.h on Ishigami (7, 0.1): this test writes a pick-freeze design, a PCE sample and
// our indices, runs bench/openturns_sobol.py on them and requires its checks to pass:
//  * S (apsis Saltelli 2010 centred) vs OpenTURNS Saltelli, and ST (apsis Jansen) vs OpenTURNS
//    Jansen, within 0.07: different estimators of the same quantity on the same runs. Over 200
//    seeds at N = 4096 the S difference had sd 0.016-0.017 (worst 0.048), the ST difference sd
//    0.004-0.009 (worst 0.033), so 0.07 is 4 sd;
//  * apsis ST rescaled to OpenTURNS's Jansen normalisation equals OpenTURNS's ST to 1e-12 (the
//    same numerator; see the script's docstring);
//  * the degree-10 PCE (same points, same basis, least squares) to 1e-8.
// Skipped, saying so, when /usr/bin/python3 cannot import openturns.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "compute/uq/design_io.h"
#include "compute/uq/pce.h"
#include "compute/uq/sobol.h"
#include "compute/uq/test_functions.h"
#include "tests/compute/uq/mc_design.h"
#include "tests/support/run.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(OpenTurnsPeer, IshigamiSobolAndPce) {
  if (test::run("/usr/bin/python3 -c 'import openturns'").code != 0) {
    GTEST_SKIP() << "/usr/bin/python3 cannot import openturns (Debian package python3-openturns);"
                    " the OpenTURNS peer comparison is skipped";
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("apsis_openturns_peer_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const UqModel model = ishigami_model();
  const auto in = variable_names(model.inputs), out = variable_names(model.outputs);

  const int n = 4096;
  const Eigen::MatrixXd A = test_uq::mc_uniform(n, 3, 4242, 0),
                        B = test_uq::mc_uniform(n, 3, 4242, 1);
  const Eigen::MatrixXd X = (pick_freeze_design(A, B).array() * 2 * kPi - kPi).matrix();
  const Eigen::MatrixXd Y = test_uq::evaluate(model, X);
  write_design_csv((dir / "design.csv").string(), in, out, X, Y);
  const std::vector<SobolIndices> mc = sobol_indices(Y, 3, {100, 1});

  const auto indices = total_degree_indices(3, 10);
  const int m = 2 * static_cast<int>(indices.size());
  const Eigen::MatrixXd xi = (test_uq::mc_uniform(m, 3, 4242, 2).array() * 2 - 1).matrix();
  const Eigen::MatrixXd xs = xi * kPi;
  const Eigen::MatrixXd ys = test_uq::evaluate(model, xs);
  write_design_csv((dir / "sample.csv").string(), in, out, xs, ys);
  const PceFit fit = fit_pce(xi, std::vector<Germ>(3, Germ::Legendre), ys, indices);

  nlohmann::json j;
  j["sobol"] = sobol_indices_json(in, out, mc);
  j["pce"] = pce_indices_json(in, out, fit);
  write_json((dir / "apsis.json").string(), j);

  const std::string cmd =
      "/usr/bin/python3 " +
      test::quote((test::source_dir() / "bench/openturns_sobol.py").string()) + " --design " +
      test::quote((dir / "design.csv").string()) + " --n 4096" + " --pce-sample " +
      test::quote((dir / "sample.csv").string()) +
      " --pce-degree 10 --marginal uniform:-3.141592653589793:3.141592653589793" +
      " --tol 0.07 --exact-tol 1e-12 --pce-tol 1e-8 --apsis ";
  const test::RunResult r = test::run(cmd + test::quote((dir / "apsis.json").string()));
  std::printf("%s\n", r.out.c_str());
  EXPECT_EQ(r.code, 0) << r.out;

  // The comparison can fail: S_2 moved by 0.1 (beyond the noise tolerance) and ST_1 by 1e-6
  // (beyond the exact identity) must each be caught.
  nlohmann::json bad = j;
  bad["sobol"]["outputs"]["y"]["S"][1] = mc[0].S[1] + 0.1;
  write_json((dir / "bad_s.json").string(), bad);
  EXPECT_EQ(test::run(cmd + test::quote((dir / "bad_s.json").string())).code, 1);
  bad = j;
  bad["sobol"]["outputs"]["y"]["ST"][0] = mc[0].ST[0] + 1e-6;
  write_json((dir / "bad_st.json").string(), bad);
  EXPECT_EQ(test::run(cmd + test::quote((dir / "bad_st.json").string())).code, 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace apsis::compute
