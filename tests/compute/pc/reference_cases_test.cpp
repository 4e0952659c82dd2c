// Every expected value in ../shared/reference/pc_cara.json and pc_orekit.json, accounted for:
// checked here, checked by a named test elsewhere (the method's own test file), or not an
// apsis method of issue 3 (with the reason). A key nobody accounts for fails the test, so a new
// reference number cannot be silently ignored.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/encounter.h"
#include "compute/core/input_error.h"
#include "compute/pc/elrod.h"
#include "compute/pc/foster.h"
#include "compute/pc/square.h"
#include "tests/support/cases.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

using test::rel;

EncounterPlane as_given(const nlohmann::json& c) {
  return test::cara_as_given(test::encounter_of(c));
}

double tolerance(const nlohmann::json& c, const std::string& key, double floor) {
  double t = 1e-3;
  if (c.contains("tol_rel") && c["tol_rel"].contains(key)) t = c["tol_rel"][key];
  return std::max(t, floor);
}

TEST(ReferenceCases, EveryExpectedValueIsAccountedFor) {
  APSIS_REQUIRE_SHARED();
  // Keys checked by other tests (where the method lives), by file.
  const std::map<std::string, std::string> elsewhere = {
      {"Pc2D_PcCircle", "Elrod.CaraPcCircleGc64Values, Foster.CaraUnitAndAlfanoCasesFromStates"},
      {"Pc2D_PcCircle_TCAadj", "Foster.CaraPcMethod53FromCdmFiles"},
      {"Nc3D_Hall", "Hall3d.*"},
      {"Pc_MC_CARA_1e8", "MonteCarloTwoBody.Alfano2009AgainstCaraMonteCarlo"},
      {"Pc_SDMC", "MonteCarloTwoBody.CaraPcMethod53AgainstSdmc"},
      {"Pc_MC_TwoBody_1e9", "MonteCarloTwoBody.CaraExampleWhere2dPcFails"},
      {"PcMultiStep", "UsageChecks.AgreesWithCaraMultiStepOn53Cdms"},
      {"Alfano2005", "OrekitMethods.*"},
      {"Chan1997", "OrekitMethods.*"},
      {"Laas2015", "OrekitMethods.*"},
      {"Laas2015_lower_bound", "OrekitMethods.*"},
      {"Laas2015_upper_bound", "OrekitMethods.*"},
      {"Patera2005", "OrekitMethods.*"},
      {"Laas2015_field", "OrekitMethods.RealItrfCdm"},
      {"Patera2005_trapezoid50", "OrekitMethods.RealItrfCdm"},
      {"Patera2005_field_trapezoid55", "OrekitMethods.RealItrfCdm"},
      {"Alfriend1999", "OrekitMethods.ArmellinAppendixAlfriend"},
      {"Alfriend1999Max", "OrekitMethods.ArmellinAppendixAlfriend"},
      {"mahalanobis_distance", "Encounter.*"},
      {"miss_distance", "Encounter.ArmellinAppendix"},
      {"coppola_duration_s", "Coppola.Orekit*"},
      {"projection_row0", "Encounter.OrekitSyntheticGeometry"},
      {"projection_row1", "Encounter.OrekitSyntheticGeometry"},
      {"relative_position", "Encounter.OrekitSyntheticGeometry"},
      {"relative_velocity", "Encounter.OrekitSyntheticGeometry"},
      {"sigmaX_squared", "Encounter.OrekitSyntheticGeometry"},
      {"sigmaY_squared", "Encounter.OrekitSyntheticGeometry"},
      {"cross_term", "Encounter.OrekitSyntheticGeometry"},
      {"xm", "Encounter.OrekitSyntheticGeometry"},
      {"ym", "Encounter.OrekitSyntheticGeometry"},
      {"CARA_Pc3D", "Hall3d.Alfano2009 (same numbers as pc_cara.json Nc3D_Hall)"},
      {"CARA_PcMC", "MonteCarloTwoBody.Alfano2009AgainstCaraMonteCarlo (same numbers)"},
      {"CARA_PcMCLo95", "MonteCarloTwoBody.Alfano2009AgainstCaraMonteCarlo"},
      {"CARA_PcMCHi95", "MonteCarloTwoBody.Alfano2009AgainstCaraMonteCarlo"},
  };
  // Not methods of issue 3: what they are.
  const std::map<std::string, std::string> not_ours = {
      {"Nc2D_Hall",
       "CARA's 2-D Nc (Hall et al. 2023): not an apsis method; hall3d is its 3-D parent"},
      {"Pc3D_Coppola", "Coppola's 3-D Pc: not an apsis method (Coppola bounds are, see Coppola.*)"},
      {"FrisbeeMaxPc_primary_cov_only", "maximum Pc: the scaled-Pc issue (5)"},
      {"FrisbeeMaxPc_secondary_cov_only", "maximum Pc: the scaled-Pc issue (5)"},
      {"DilutionMaxPc", "maximum Pc over scaling: the scaled-Pc issue (5)"},
      {"Pc_MC_Alfano_1e8",
       "Alfano's own Monte Carlo, other dynamics; CARA's 1e8 run is the reference"},
      {"A09_PcMC1e8", "Alfano's own Monte Carlo (as Pc_MC_Alfano_1e8)"},
      {"Pc_MC_BFMC_1e7", "high-fidelity brute-force MC (not two-body)"},
      {"A09_InstProb", "Alfano's instantaneous probability: not a Pc method"},
      {"IsPosDef", "flag of CARA's remediation, see CdmReaderShared / Foster NPD cases"},
      {"IsRemediated", "flag of CARA's remediation, see Encounter warnings"},
      {"Alfriend1999Max_vs_Pc_max_rel_diff_mean_max", "Armellin/ESA data set, not in ../shared"},
      {"Alfriend1999Max_vs_Pc_max_rel_diff_std_max", "Armellin/ESA data set, not in ../shared"},
      {"Alfriend1999_vs_Pc_approx_rel_diff_mean_max", "Armellin/ESA data set, not in ../shared"},
      {"Alfriend1999_vs_Pc_approx_rel_diff_std_max", "Armellin/ESA data set, not in ../shared"},
      {"mahalanobis_vs_sqrt_dm2_rel_diff_mean_max", "Armellin/ESA data set, not in ../shared"},
      {"mahalanobis_vs_sqrt_dm2_rel_diff_std_max", "Armellin/ESA data set, not in ../shared"},
  };

  std::map<std::string, int> checked, deferred, skipped;
  std::set<std::string> unaccounted;
  // --- pc_cara.json: the keys checked here.
  for (const auto& c : test::load_json(test::shared_dir() / "reference/pc_cara.json")) {
    for (auto it = c["expected"].begin(); it != c["expected"].end(); ++it) {
      const std::string key = it.key();
      const std::string name = c["name"];
      if (key == "Pc2D_Foster_circle" || key == "Pc2D_Foster_square" ||
          key == "Pc2D_Foster_squareEquArea" || key == "Pc2D_Elrod" ||
          key == "Pc2D_CARA_computed") {
        if (it.value().is_null() &&
            c["tags"].dump().find("zero_relative_velocity") != std::string::npos) {
          // CARA gives NaN for identical orbits; apsis refuses the event (no encounter plane).
          EXPECT_THROW(as_given(c), InputError) << name;
          ++checked[key];
          continue;
        }
        const EncounterPlane p = as_given(c);
        const double hbr = c["hbr"];
        double ours = 0;
        if (key == "Pc2D_Foster_circle") ours = pc_foster(p, hbr).pc;
        if (key == "Pc2D_Foster_square") ours = *pc_square(p, hbr).upper_bound;
        if (key == "Pc2D_Foster_squareEquArea") ours = pc_square(p, hbr).pc;
        if (key == "Pc2D_Elrod") ours = pc_elrod(p, hbr, 64).pc;
        if (key == "Pc2D_CARA_computed") ours = pc_elrod(p, hbr, 64).pc;  // CARA's own GC-64
        if (it.value().is_null()) {
          // CARA's Elrod returns NaN where it cannot remediate; apsis clips as PcCircle does.
          // Both are policies (pc-cara-notes.md 5.7): accept NaN or a value, never a crash.
          EXPECT_TRUE(std::isnan(ours) || ours >= 0) << name;
        } else {
          const double expected = it.value();
          if (expected == 0) {
            EXPECT_LT(ours, 1e-12) << name << " " << key;
          } else {
            // CARA's 2-D values carry their own method's error (5.5, 5.6): 1e-3 as CARA's test.
            const double tol = tolerance(c, key, key == "Pc2D_CARA_computed" ? 1e-8 : 1e-6);
            EXPECT_LT(rel(ours, expected), tol)
                << name << " " << key << " " << ours << " vs " << expected;
          }
        }
        ++checked[key];
      } else if (elsewhere.count(key)) {
        ++deferred[key];
      } else if (not_ours.count(key)) {
        ++skipped[key];
      } else {
        unaccounted.insert(key);
      }
    }
  }
  // --- pc_orekit.json.
  for (const auto& c : test::load_json(test::shared_dir() / "reference/pc_orekit.json")) {
    if (!c.contains("expected")) continue;
    for (auto it = c["expected"].begin(); it != c["expected"].end(); ++it) {
      const std::string key = it.key();
      if (key == "cdm_COLLISION_PROBABILITY_FOSTER-1992" || key == "Pc2D_Foster") {
        // The Pc the CDM states (printed to 4 digits) against our Foster from the file's states;
        // cdm-orekit-notes.md 4.1: median 1e-4, worst 2.6e-3 relative, suggested 3e-3.
        const auto& in = c["inputs"];
        if (c["name"].get<std::string>().find("ION_SCV8") != std::string::npos &&
            key != "Pc2D_Foster") {
          // CSpOC's stated 0.00445 is not reproduced by Orekit either (0.0034965, which apsis
          // matches in Encounter.ItrfCdmMatchesOrekit); Orekit suspects a square region.
          ++skipped[key + " (CSpOC's own value, see notes 2.4)"];
          continue;
        }
        std::string local = in.value("local_copy", "");
        if (local.empty() && in.contains("cdm_file")) {
          local = "cdm-samples/nasa-cara/pc-test-cases/" +
                  std::filesystem::path(in["cdm_file"].get<std::string>()).filename().string();
        }
        const auto file = test::shared_dir() / local;
        if (!std::filesystem::exists(file)) {
          ++skipped[key + " (CDM file not in ../shared)"];
          continue;
        }
        CdmReadOptions ro;
        ro.lenient_units = true;
        ConjunctionOptions co;
        const double hbr = in.value("combined_hbr_m", in.value("HBR_m", 0.0));
        if (hbr > 0) co.hbr_m = hbr;
        const Conjunction conj = conjunction_from_cdm(read_cdm_file(file.string(), ro), co);
        const double ours = pc_foster(make_encounter(conj).plane, conj.hbr_m).pc;
        const double expected = it.value();
        if (key == "Pc2D_Foster" || expected > 1e-10) {
          EXPECT_LT(rel(ours, expected), key == "Pc2D_Foster" ? 1e-6 : 3e-3)
              << c["name"] << " " << ours << " vs " << expected;
        }
        ++checked[key];
      } else if (key == "PcCircle" || key.rfind("PcCircle_HBR_", 0) == 0 ||
                 key == "Pc2D_Foster_circle" || key == "Pc2D_Foster_square" ||
                 key == "Pc2D_Foster_squareEquArea" || key == "A09_PcLinear100" ||
                 key == "CARA_Pc2D") {
        ++deferred[key + " (same numbers as pc_cara.json)"];
      } else if (elsewhere.count(key)) {
        ++deferred[key];
      } else if (not_ours.count(key)) {
        ++skipped[key];
      } else {
        unaccounted.insert(key);
      }
    }
  }
  std::printf("reference values checked here:\n");
  for (const auto& [k, n] : checked) std::printf("  %-40s %3d\n", k.c_str(), n);
  std::printf("checked by the method's own tests:\n");
  for (const auto& [k, n] : deferred)
    std::printf("  %-40s %3d  %s\n", k.c_str(), n,
                elsewhere.count(k) ? elsewhere.at(k).c_str() : "");
  std::printf("not issue-3 methods:\n");
  for (const auto& [k, n] : skipped) {
    std::printf("  %-40s %3d  %s\n", k.c_str(), n, not_ours.count(k) ? not_ours.at(k).c_str() : "");
  }
  for (const auto& k : unaccounted) ADD_FAILURE() << "reference key nobody checks: " << k;
}

}  // namespace
}  // namespace apsis::compute
