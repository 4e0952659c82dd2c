// Tests of compute/mav/study.h: the bundled study file is the built-in default, a study file
// changes what it says and nothing else, and every mistake is an InputError naming the file,
// the line and the key.
#include "compute/mav/study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "compute/core/input_error.h"
#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"
#include "tests/support/shared.h"

namespace apsis {
namespace {

namespace fs = std::filesystem;

fs::path write_study(const std::string& name, const std::string& text) {
  const fs::path d = test::build_dir() / "test-artifacts/mav_study";
  fs::create_directories(d);
  std::ofstream(d / name) << text;
  return d / name;
}

void expect_same_distribution(const compute::Distribution& a, const compute::Distribution& b,
                              const std::string& what) {
  EXPECT_EQ(a.describe(), b.describe()) << what;
  EXPECT_EQ(a.mean(), b.mean()) << what;
  EXPECT_EQ(a.sd(), b.sd()) << what;
}

TEST(MavStudy, BundledFileIsTheDefault) {
  const compute::MavStudy d = compute::default_mav_study();
  const compute::MavStudy f =
      compute::read_mav_study((test::source_dir() / "data/mav/study.toml").string());
  EXPECT_EQ(f.samples, d.samples);
  EXPECT_EQ(f.seed, d.seed);
  EXPECT_EQ(f.sobol_n, d.sobol_n);
  EXPECT_EQ(f.centred_lhs, d.centred_lhs);
  EXPECT_EQ(f.analysis.outputs, d.analysis.outputs);
  EXPECT_EQ(f.analysis.bootstrap, d.analysis.bootstrap);
  ASSERT_EQ(f.inputs.size(), 28u);
  for (size_t i = 0; i < d.inputs.size(); ++i)
    expect_same_distribution(f.inputs[i], d.inputs[i], std::to_string(i));
  ASSERT_EQ(f.analysis.predicates.size(), 1u);
  ASSERT_EQ(f.analysis.predicates[0].conditions.size(), 2u);
  for (const auto& dc : d.analysis.predicates[0].conditions) {  // TOML orders the keys by name
    const auto& fcs = f.analysis.predicates[0].conditions;
    const auto fc =
        std::find_if(fcs.begin(), fcs.end(), [&](const auto& c) { return c.output == dc.output; });
    ASSERT_NE(fc, fcs.end());
    EXPECT_NEAR(fc->min, dc.min, 1e-9);
    EXPECT_NEAR(fc->max, dc.max, 1e-9);
  }
  ASSERT_EQ(f.analysis.requirements.size(), 1u);
  EXPECT_EQ(f.analysis.requirements[0].input, compute::mav_input_index("att_pitch"));
  EXPECT_NEAR(f.analysis.requirements[0].max - f.analysis.requirements[0].min, 50.0, 1e-9);
}

TEST(MavStudy, DefaultsAreTheSpecTable) {
  // uq-mav.md 4.9: a few rows checked by hand (mean, sd of the distribution in the table's units).
  const auto d = compute::mav_default_distributions();
  ASSERT_EQ(d.size(), compute::mav_input_variables().size());
  const auto at = [&](const char* n) { return d[compute::mav_input_index(n)]; };
  EXPECT_DOUBLE_EQ(at("att_roll").sd(), 0.3);
  EXPECT_DOUBLE_EQ(at("att_pitch").sd(), 0.1);
  EXPECT_DOUBLE_EQ(at("k_T").mean(), 1.0);
  EXPECT_DOUBLE_EQ(at("k_T").sd(), 0.01);
  EXPECT_NEAR(at("dpsi_L").sd(), 360 / std::sqrt(12.0), 1e-12);  // U(-180, 180)
  EXPECT_NEAR(at("k_Cm").sd(), 0.6 / std::sqrt(12.0), 1e-12);    // U(0.7, 1.3)
  EXPECT_DOUBLE_EQ(at("b_ax").sd(), 50.0);
  EXPECT_DOUBLE_EQ(at("s_a").sd(), 100.0);
}

TEST(MavStudy, FileChangesWhatItSays) {
  const fs::path p = write_study("changes.toml", R"(samples = 500
seed = 9
lhs = "centred"
outputs = ["inclination"]
[inputs]
att_roll = { distribution = "normal", mean = 0, sd = 0.6 }
w_E = { distribution = "triangular", min = -15, mode = 0, max = 15 }
k_rho = { distribution = "lognormal", mean = 1, sd = 0.1 }
[[predicate]]
name = "plane"
inclination = { min = 92.5, max = 93.5 }
[[requirement]]
input = "att_roll"
output = "inclination"
min = 92
max = 94
p_lo = 1
p_hi = 99
)");
  const compute::MavStudy s = compute::read_mav_study(p.string());
  EXPECT_EQ(s.samples, 500);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_TRUE(s.centred_lhs);
  EXPECT_EQ(s.analysis.outputs, std::vector<int>{compute::mav_output_index("inclination")});
  EXPECT_DOUBLE_EQ(s.inputs[compute::mav_input_index("att_roll")].sd(), 0.6);
  EXPECT_NEAR(s.inputs[compute::mav_input_index("w_E")].sd(), 15 / std::sqrt(6.0),
              1e-12);  // sym. triangular: w/sqrt(6)
  EXPECT_NEAR(s.inputs[compute::mav_input_index("k_rho")].mean(), 1.0, 1e-12);
  EXPECT_NEAR(s.inputs[compute::mav_input_index("k_rho")].sd(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(s.inputs[compute::mav_input_index("att_pitch")].sd(), 0.1);  // untouched
  ASSERT_EQ(s.analysis.predicates.size(), 1u);
  EXPECT_EQ(s.analysis.predicates[0].name, "plane");
  ASSERT_EQ(s.analysis.requirements.size(), 1u);
  EXPECT_DOUBLE_EQ(s.analysis.requirements[0].p_lo, 0.01);
  EXPECT_DOUBLE_EQ(s.analysis.requirements[0].p_hi, 0.99);
}

void expect_error(const std::string& text, int line, const std::string& key) {
  const fs::path p = write_study("bad.toml", text);
  try {
    compute::read_mav_study(p.string());
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), p.string()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.keyword(), key) << e.what();
  }
}

TEST(MavStudy, ErrorsNameFileLineAndKey) {
  expect_error("samples = 5\n", 1, "samples");
  expect_error("samples = 1e300\n", 1, "samples");  // a float: refused, never cast to int64
  expect_error("samples = 100.0\n", 1, "samples");
  expect_error("samples = 100\nbogus = 1\n", 2, "bogus");
  expect_error("[inputs]\natt_rol = 1\n", 2, "inputs.att_rol");
  expect_error("[inputs]\natt_roll = { distribution = \"gamma\", mean = 1 }\n", 2,
               "inputs.att_roll.distribution");
  expect_error("[inputs]\natt_roll = { distribution = \"normal\", mean = 0 }\n", 2,
               "inputs.att_roll");
  expect_error("[inputs]\natt_roll = { distribution = \"normal\", mean = 0, sd = -1 }\n", 2,
               "inputs.att_roll");
  expect_error("[inputs]\nK = { distribution = \"uniform\", min = 2, max = 1 }\n", 2, "inputs.K");
  expect_error("outputs = [\"periapsis\"]\n", 1, "outputs");
  expect_error("[[predicate]]\nname = \"x\"\nperiapsis_alt = { min = 500, max = 400 }\n", 3,
               "predicate.periapsis_alt");
  expect_error("[[requirement]]\ninput = \"att_pitch\"\n", 1, "requirement");
  expect_error("[target]\ninclination_deg = 5\n", 2, "target.inclination_deg");
  expect_error("samples = = 3\n", 1, "");  // TOML syntax
  // Not a bool: an error, never read as true.
  expect_error("[[predicate]]\nname = \"x\"\nrequire_nominal = 0\n", 3,
               "predicate.require_nominal");
  expect_error("[pce]\nenabled = \"no\"\n", 2, "pce.enabled");
}

}  // namespace
}  // namespace apsis
