// Tests of Orekit's short-term-encounter 2-D methods (compute/pc/alfano2005.h, chan1997.h,
// patera2005.h, laas2015.h, alfriend1999.h) against the values Orekit's own tests assert,
// ../shared/reference/pc_orekit.json (CS-SI/Orekit at fe4aee84, notes in
// ../shared/specs/cdm-orekit-notes.md sections 1, 2 and 6), at Orekit's absolute tolerances,
// with the exact 2-D Pc (compute::pc_foster) beside every value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/frames/rtn.h"
#include "compute/pc/alfano2005.h"
#include "compute/pc/alfriend1999.h"
#include "compute/pc/chan1997.h"
#include "compute/pc/foster.h"
#include "compute/pc/laas2015.h"
#include "compute/pc/patera2005.h"
#include "compute/pc/pc_method.h"
#include "compute/pc/principal_plane.h"
#include "tests/support/shared.h"

namespace apsis::compute {
namespace {

// ---- bookkeeping: the worst deviation per method, printed at the end --------------------------

struct Worst {
  double vs_orekit_in_tol = 0;  // |ours - Orekit| / Orekit's tolerance
  std::string orekit_case;
  double vs_foster_rel = 0;  // |ours - foster| / foster
  std::string foster_case;
  int orekit_n = 0, foster_n = 0;
};
std::map<std::string, Worst>& worst() {
  static std::map<std::string, Worst> w;
  return w;
}
void note_orekit(const std::string& method, const std::string& name, double ours, double expected,
                 double tol) {
  Worst& w = worst()[method];
  ++w.orekit_n;
  const double d = std::fabs(ours - expected) / tol;
  if (d >= w.vs_orekit_in_tol) {
    w.vs_orekit_in_tol = d;
    w.orekit_case = name;
  }
}
void note_foster(const std::string& method, const std::string& name, double ours, double exact) {
  Worst& w = worst()[method];
  ++w.foster_n;
  const double d = exact > 0 ? std::fabs(ours - exact) / exact : std::fabs(ours);
  if (d >= w.vs_foster_rel) {
    w.vs_foster_rel = d;
    w.foster_case = name;
  }
}

// Orekit values held to a looser tolerance than Orekit's, or not asserted, with the reason.
struct Unmatched {
  std::string method, name;
  double ours, orekit, orekit_tol, exact;
  std::string why;
};
std::vector<Unmatched>& unmatched() {
  static std::vector<Unmatched> u;
  return u;
}
void note_unmatched(const std::string& method, const std::string& name, double ours, double orekit,
                    double orekit_tol, double exact, const std::string& why) {
  unmatched().push_back({method, name, ours, orekit, orekit_tol, exact, why});
}

class PrintWorst : public ::testing::Environment {
 public:
  void TearDown() override {
    if (worst().empty()) return;
    std::printf("\nOrekit 2-D methods: worst deviations\n");
    std::printf("  %-16s %-34s %-44s\n", "method", "vs Orekit (in its tolerance)",
                "vs foster (relative)");
    for (const auto& [m, w] : worst()) {
      char a[80] = "-", b[80] = "-";
      if (w.orekit_n) {
        std::snprintf(a, sizeof a, "%.3g x tol (%s, n=%d)", w.vs_orekit_in_tol,
                      w.orekit_case.c_str(), w.orekit_n);
      }
      if (w.foster_n) {
        std::snprintf(b, sizeof b, "%.3g (%s, n=%d)", w.vs_foster_rel, w.foster_case.c_str(),
                      w.foster_n);
      }
      std::printf("  %-16s %-34s %-44s\n", m.c_str(), a, b);
    }
    if (unmatched().empty()) return;
    std::printf("Orekit values not matched at Orekit's own tolerance:\n");
    for (const Unmatched& u : unmatched()) {
      std::printf("  %-11s %-26s ours %.17g, Orekit %.17g (+-%.2g), exact %.12g: %s\n",
                  u.method.c_str(), u.name.c_str(), u.ours, u.orekit, u.orekit_tol, u.exact,
                  u.why.c_str());
    }
  }
};
const auto* const kPrintWorst = ::testing::AddGlobalTestEnvironment(new PrintWorst);

// ---- inputs ----------------------------------------------------------------------------------

const nlohmann::json& orekit_cases() {
  static const nlohmann::json j = test::load_json(test::shared_dir() / "reference/pc_orekit.json");
  return j;
}
const nlohmann::json& find_case(const std::string& name) {
  for (const auto& c : orekit_cases()) {
    if (c["name"] == name) return c;
  }
  ADD_FAILURE() << "no case " << name << " in pc_orekit.json";
  static const nlohmann::json none = nlohmann::json::object();
  return none;
}

Vector3d vec3(const nlohmann::json& j, double scale = 1.0) {
  return Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()) * scale;
}

// A 3x3 RTN position covariance [m^2] turned inertial the way Orekit reads QSW_INERTIAL (and CARA
// its RIC2ECI): a 6x6 with zero velocity rows, rotated by the object's RTN frame.
Matrix3d inertial_from_rtn(const Matrix3d& cov_rtn, const Vector3d& r, const Vector3d& v) {
  Matrix6d c6 = Matrix6d::Zero();
  c6.topLeftCorner<3, 3>() = cov_rtn;
  return covariance_rtn_to_inertial(c6, r, v).topLeftCorner<3, 3>();
}
Matrix3d mat3(const nlohmann::json& j) {
  Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = j[i][k];
  return m;
}
// data.csv's RTN covariance in km^2 (rr, tt, nn, rt, rn, tn) as m^2.
Matrix3d rtn_from_csv(const nlohmann::json& j) {
  Matrix3d m;
  m << j["rr"].get<double>(), j["rt"].get<double>(), j["rn"].get<double>(),  //
      j["rt"].get<double>(), j["tt"].get<double>(), j["tn"].get<double>(),   //
      j["rn"].get<double>(), j["tn"].get<double>(), j["nn"].get<double>();
  return m * 1e6;
}

const PcMethod& method(const std::string& name) {
  const PcMethod* m = find_pc_method(name);
  if (!m) {
    ADD_FAILURE() << "method " << name << " is not registered";
    return *find_pc_method("foster");
  }
  return *m;
}

PcInput plane_input(const EncounterPlane& plane, double hbr) {
  PcInput in;
  in.plane = plane;
  in.hbr = hbr;
  return in;
}

bool has_warning(const PcResult& r, const std::string& text) {
  for (const auto& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

// The methods under test by Orekit's names, on principal-axis inputs.
PcResult run_principal(const std::string& orekit_name, double xm, double ym, double sx, double sy,
                       double r, const Laas2015Options& laas = {}) {
  if (orekit_name == "Alfano2005") return pc_alfano2005_principal(xm, ym, sx, sy, r);
  if (orekit_name == "Chan1997") return pc_chan1997_principal(xm, ym, sx, sy, r);
  if (orekit_name == "Patera2005") return pc_patera2005_principal(xm, ym, sx, sy, r);
  if (orekit_name.rfind("Laas2015", 0) == 0) return pc_laas2015_principal(xm, ym, sx, sy, r, laas);
  ADD_FAILURE() << "unknown Orekit method " << orekit_name;
  return {};
}
std::string apsis_name(const std::string& orekit_name) {
  if (orekit_name == "Alfano2005") return "alfano2005";
  if (orekit_name == "Chan1997") return "chan1997";
  if (orekit_name == "Patera2005") return "patera2005";
  if (orekit_name == "Laas2015_lower_bound") return "laas2015 lower";
  if (orekit_name == "Laas2015_upper_bound") return "laas2015 upper";
  return "laas2015";
}
double value_of(const std::string& orekit_name, const PcResult& r) {
  if (orekit_name == "Laas2015_lower_bound") return r.lower_bound.value_or(NAN);
  if (orekit_name == "Laas2015_upper_bound") return r.upper_bound.value_or(NAN);
  return r.pc;
}

// ---- 2.1: the encounter-plane cases ----------------------------------------------------------

TEST(OrekitMethods, EncounterPlaneCases) {
  APSIS_REQUIRE_SHARED();
  // Orekit's *Test.java ChanTestCase01..12, CsmTestCase1..3, CdmTestCase1..2, AlfanoTestCase3/5 and
  // Laas2015Test's custom-accuracy case, ../shared/reference/pc_orekit.json kind
  // "encounter_plane": inputs in the rotated plane (sigma_x <= sigma_y), absolute tolerances.
  int n_cases = 0, n_values = 0;
  std::printf("%-26s %-21s %-14s %-14s %-9s %-14s\n", "case", "method", "Orekit", "apsis",
              "|d|/tol", "exact (foster)");
  for (const auto& c : orekit_cases()) {
    if (c["kind"] != "encounter_plane") continue;
    const std::string name =
        std::string(c["name"]).substr(std::string("orekit/encounter-plane/").size());
    const auto& in = c["inputs"];
    const double xm = in["xm"], ym = in["ym"], sx = in["sigmaX"], sy = in["sigmaY"],
                 r = in["radius"];
    Laas2015Options laas;
    if (in.contains("laas_absolute_accuracy")) {
      laas.abs_accuracy = in["laas_absolute_accuracy"];
      laas.max_terms = in["laas_max_terms"];
    }
    const PcResult exact = pc_foster_principal(xm, ym, sx, sy, r);
    // foster reproduces the notes' independent mpmath value (a check of the reference itself).
    if (c.contains("independent_check")) {
      EXPECT_NEAR(exact.pc, c["independent_check"]["exact_2d_pc"].get<double>(), 1e-10 * exact.pc)
          << name;
    }
    ++n_cases;
    for (const auto& [key, expected_json] : c["expected"].items()) {
      const double expected = expected_json;
      const double tol = c["tol"][key];
      const PcResult got = run_principal(key, xm, ym, sx, sy, r, laas);
      const double value = value_of(key, got);
      const std::string m = apsis_name(key);
      std::printf("%-26s %-21s %-14.6g %-14.8g %-9.3g %-14.8g\n", name.c_str(), m.c_str(), expected,
                  value, std::fabs(value - expected) / tol, exact.pc);
      ++n_values;
      if (name == "Alfano_test_case_5" && key == "Laas2015") {
        // Orekit's 0.044507 is the rounding of its double-precision recurrence (p R^2 = 35884:
        // the alternating recurrence loses ~3e-5 relative; Orekit's Field version of the same
        // code gives 0.044515). Ours runs in double-double and gives the series' exact value
        // 0.04450986 (the 2-D integral is 0.04450986). Checked against Orekit within the spread of
        // its two versions, 1e-5, and against the exact value within our abs_error.
        // The 37000-term cap leaves a truncation of ~1e-10, which abs_error covers.
        EXPECT_NEAR(value, expected, 1e-5) << name;
        EXPECT_LE(std::fabs(value - exact.pc), got.abs_error + exact.abs_error) << name;
        EXPECT_LT(got.abs_error, 1e-8 * exact.pc) << name;
        note_orekit(m, name + " (x1e-5 tol)", value, expected, 1e-5);
        note_unmatched(m, name, value, expected, tol, exact.pc,
                       "Orekit's double recurrence rounding (its Field version: 0.044515)");
        continue;
      }
      if (name == "CDM_test_case_2" && key == "Alfano2005") {
        // Orekit's 2.1652e-20 (-5 %) is not the series' error: at the same M = 10, Alfano's series
        // evaluated exactly (mpmath, 40 digits) gives 2.2795883e-20, ours 2.2795883e-20. Orekit
        // computes each chord's probability as erf(b) - erf(a) with both ends near -1 (the miss is
        // 8 sigma_y out), which keeps no digit; ours uses the normal interval without that
        // cancellation. Checked against the exact series value and the 2-D integral (the series'
        // own error at M = 10 is 5e-6 relative).
        EXPECT_NEAR(value, 2.279588312887652e-20, 1e-13 * value) << name;
        EXPECT_NEAR(value, exact.pc, 1e-5 * exact.pc) << name;
        note_unmatched(m, name, value, expected, tol, exact.pc,
                       "Orekit's erf(b) - erf(a) cancellation; the series itself gives ours");
        continue;
      }
      if (name == "Alfano_test_case_5" && key == "Patera2005") {
        // Orekit asserts 4.4509e-2 only in a @Disabled test: its trapezoid rule (at most 50000
        // evaluations) cannot resolve this contour (sigma_y / sigma_x = 4763: the integrand's
        // peaks are 1.6e-4 rad wide), and it gives ~1 at its default 5 stages. Ours refines to
        // the budget's last stage, warns that it is unresolved, and its abs_error covers the
        // miss; Orekit's value is printed, not asserted.
        EXPECT_TRUE(has_warning(got, "resolved")) << name;
        EXPECT_LE(std::fabs(value - exact.pc), got.abs_error) << name;
        note_unmatched(m, name, value, expected, tol, exact.pc,
                       "Orekit @Disabled: trapezoid cannot resolve it in 50000 evaluations");
        continue;
      }
      EXPECT_NEAR(value, expected, tol) << name << " " << key;
      note_orekit(m, name, value, expected, tol);
      if (key == "Laas2015_lower_bound") {
        EXPECT_LE(value, exact.pc * (1 + 1e-12)) << name;
      }
      if (key == "Laas2015_upper_bound") {
        EXPECT_GE(value, exact.pc * (1 - 1e-12)) << name;
      }
    }
  }
  EXPECT_EQ(n_cases, 20);  // 19 encounter-plane cases and the custom-accuracy Laas case
  EXPECT_GE(n_values, 19 * 4 + 1);
}

// The same cases on a rotated, correlated plane through the PcMethod interface: every method
// works in the principal axes of any EncounterPlane, so the rotation changes nothing beyond the
// rounding of the eigen-decomposition (amplified by the conditioning: sigma_y^2 / sigma_x^2 up to
// 2.3e7 in Alfano's case 5, where chan1997's 1.7e-202 moves by that much).
TEST(OrekitMethods, RotatedPlanesThroughTheInterface) {
  APSIS_REQUIRE_SHARED();
  double worst_rel = 0;
  std::string worst_name;
  for (const auto& c : orekit_cases()) {
    if (c["kind"] != "encounter_plane" || c["inputs"].contains("laas_absolute_accuracy")) continue;
    const std::string name = c["name"];
    const auto& in = c["inputs"];
    const double xm = in["xm"], ym = in["ym"], sx = in["sigmaX"], sy = in["sigmaY"],
                 r = in["radius"];
    const double a = 0.7;  // [rad]
    Matrix2d rot;
    rot << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    EncounterPlane plane;
    plane.miss = rot * Vector2d(xm, ym);
    plane.cov = rot * Vector2d(sx * sx, sy * sy).asDiagonal() * rot.transpose();
    const double cond = (sy * sy) / (sx * sx);
    for (const std::string m :
         {"alfano2005", "chan1997", "patera2005", "laas2015", "alfriend1999", "alfriend1999max"}) {
      const PcResult rotated = method(m).compute(plane_input(plane, r));
      const PcResult direct = method(m).compute(pc_input_principal(xm, ym, sx, sy, r));
      EXPECT_EQ(rotated.method, m);
      EXPECT_EQ(rotated.terms, direct.terms) << name << " " << m;
      const double rel = std::fabs(rotated.log10_pc - direct.log10_pc) * 2.302585;
      EXPECT_LT(rel, 1e-13 * cond * (1 + std::fabs(direct.log10_pc)) + 1e-12)
          << name << " " << m << " " << rotated.pc << " vs " << direct.pc;
      if (rel > worst_rel) {
        worst_rel = rel;
        worst_name = name + " " + m;
      }
    }
  }
  std::printf("rotated planes: worst relative change %.2e (%s)\n", worst_rel, worst_name.c_str());
}

// ---- 2.2: state-vector cases -----------------------------------------------------------------

TEST(OrekitMethods, ArmellinAppendixAlfriend) {
  APSIS_REQUIRE_SHARED();
  // Alfriend1999Test / Alfriend1999MaxTest "FromArmellinAppendix" and
  // ShortTermEncounter2DDefinitionTest (miss, Mahalanobis), pc_orekit.json case
  // orekit/state-vectors/Armellin2021_appendix: EME2000 states, each RTN 3x3 position covariance.
  const auto& c = find_case("orekit/state-vectors/Armellin2021_appendix");
  const auto& in = c["inputs"];
  const Vector3d r1 = vec3(in["reference"]["position"]), v1 = vec3(in["reference"]["velocity"]);
  const Vector3d r2 = vec3(in["other"]["position"]), v2 = vec3(in["other"]["velocity"]);
  const Matrix3d c1 = inertial_from_rtn(mat3(in["reference"]["cov_rtn_position_3x3"]), r1, v1);
  const Matrix3d c2 = inertial_from_rtn(mat3(in["other"]["cov_rtn_position_3x3"]), r2, v2);
  const double hbr = in["combined_radius"];
  const Encounter e = make_encounter(r1, v1, c1, r2, v2, c2, hbr);
  const auto& ex = c["expected"];
  const auto& tol = c["tol"];
  EXPECT_NEAR(e.miss_distance_m, ex["miss_distance"].get<double>(),
              tol["miss_distance"].get<double>());
  EXPECT_NEAR(e.mahalanobis, ex["mahalanobis_distance"].get<double>(),
              tol["mahalanobis_distance"].get<double>());
  // The principal-axis values Orekit's Taylor tests use for this case.
  const auto& pl = c["encounter_plane_from_orekit_taylor_tests"];
  const PcResult exact = pc_foster(e.plane, hbr);
  EXPECT_NEAR(exact.pc, c["independent_check"]["exact_2d_pc"].get<double>(), 1e-9);
  const PcResult from_plane_values =
      pc_alfriend1999_principal(pl["xm"], pl["ym"], pl["sigmaX"], pl["sigmaY"], hbr);

  const PcResult a = method("alfriend1999").compute(plane_input(e.plane, hbr));
  const PcResult amax = method("alfriend1999max").compute(plane_input(e.plane, hbr));
  EXPECT_NEAR(a.pc, ex["Alfriend1999"].get<double>(), tol["Alfriend1999"].get<double>());
  EXPECT_NEAR(amax.pc, ex["Alfriend1999Max"].get<double>(), tol["Alfriend1999Max"].get<double>());
  EXPECT_NEAR(a.pc, from_plane_values.pc, 1e-12);
  // data.csv row 1's Pc_approx and Pc_max columns (Alfriend eq. 18, 21), as the notes give them.
  EXPECT_NEAR(a.pc, 0.14755966615994, 1e-9);
  EXPECT_NEAR(amax.pc, 0.192590968666693, 1e-9);
  note_orekit("alfriend1999", "Armellin appendix", a.pc, ex["Alfriend1999"], tol["Alfriend1999"]);
  note_orekit("alfriend1999max", "Armellin appendix", amax.pc, ex["Alfriend1999Max"],
              tol["Alfriend1999Max"]);
  note_foster("alfriend1999", "Armellin appendix", a.pc, exact.pc);
  note_foster("alfriend1999max", "Armellin appendix", amax.pc, exact.pc);
  std::printf(
      "Armellin appendix: alfriend1999 %.8g (Orekit %.6g), alfriend1999max %.8g (Orekit "
      "%.6g), exact %.8g\n",
      a.pc, ex["Alfriend1999"].get<double>(), amax.pc, ex["Alfriend1999Max"].get<double>(),
      exact.pc);
  // The other methods on the same event, beside the exact value.
  for (const std::string m : {"alfano2005", "chan1997", "patera2005", "laas2015"}) {
    const PcResult p = method(m).compute(plane_input(e.plane, hbr));
    note_foster(m, "Armellin appendix", p.pc, exact.pc);
  }
}

TEST(OrekitMethods, EquatorialVersusPolarAlfano2005) {
  APSIS_REQUIRE_SHARED();
  // Alfano2005Test, the synthetic equatorial-vs-polar encounter, pc_orekit.json case
  // orekit/state-vectors/equatorial_vs_polar_full_covariance: both 6x6 RTN covariances all 100
  // except (3,3) = 200, radii 8 + 2 m. Orekit's 1e-17 is a non-regression tolerance below one ulp
  // of 0.2146 (2.8e-17): it holds only for Orekit's own arithmetic (Hipparchus' erf is a
  // regularized-gamma series good to 1e-15). Held here to 2e-15 relative, and the difference is
  // printed.
  const auto& c = find_case("orekit/state-vectors/equatorial_vs_polar_full_covariance");
  const auto& in = c["inputs"];
  const Vector3d r1 = vec3(in["reference"]["position"]), v1 = vec3(in["reference"]["velocity"]);
  const Vector3d r2 = vec3(in["other"]["position"]), v2 = vec3(in["other"]["velocity"]);
  Matrix6d c6;
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k) c6(i, k) = in["cov_6x6_rtn_both"][i][k];
  const Matrix3d c1 = covariance_rtn_to_inertial(c6, r1, v1).topLeftCorner<3, 3>();
  const Matrix3d c2 = covariance_rtn_to_inertial(c6, r2, v2).topLeftCorner<3, 3>();
  const double hbr = in["reference_radius"].get<double>() + in["other_radius"].get<double>();
  const Encounter e = make_encounter(r1, v1, c1, r2, v2, c2, hbr);
  const PcResult p = pc_alfano2005(e.plane, hbr);
  const PcResult exact = pc_foster(e.plane, hbr);
  const double expected = c["expected"]["Alfano2005"];
  EXPECT_EQ(p.terms, 50);  // M = int(5 * 10 / min(10, 20, 1))
  // Alfano's series at M = 50 in exact arithmetic (mpmath, 40 digits) is 0.21464810889751217:
  // Orekit's own rounding is 1.5e-16 (7e-16 relative).
  EXPECT_NEAR(p.pc, 0.21464810889751217, 1e-15 * expected);
  EXPECT_NEAR(p.pc, expected, 2e-15 * expected);
  EXPECT_NEAR(exact.pc, c["independent_check"]["exact_2d_pc"].get<double>(), 1e-12);
  note_orekit("alfano2005", "equatorial vs polar (x2e-15 rel tol)", p.pc, expected,
              2e-15 * expected);
  if (std::fabs(p.pc - expected) > 1e-17) {
    note_unmatched("alfano2005", "equatorial vs polar", p.pc, expected, 1e-17, exact.pc,
                   "below one ulp: Orekit's own rounding (exact series 0.21464810889751217)");
  }
  note_foster("alfano2005", "equatorial vs polar", p.pc, exact.pc);
  std::printf(
      "equatorial vs polar: alfano2005 %.17g, Orekit %.17g (diff %.2g, Orekit tol 1e-17), "
      "exact %.12g\n",
      p.pc, expected, p.pc - expected, exact.pc);
}

TEST(OrekitMethods, PateraSpecialBranchArmellinRow210) {
  APSIS_REQUIRE_SHARED();
  // Patera2005Test.testReturnValueCloseToUnmodifiedCase210, pc_orekit.json case
  // orekit/state-vectors/Armellin_row210_radius_equals_miss: data.csv row 210 (km, km^2), the
  // combined radius forced to the miss distance, so |miss - R| <= 0.1 m selects the special
  // formula. A non-regression value only (notes 2.2 and 6.2): the exact integral is 2 % higher.
  // Orekit's 1e-19 is below what the computation path carries: the states are converted from km
  // (products rounded at 2.5e-10 m) and differenced to a 14 m miss, which moves Pc by ~1e-11
  // relative between implementations: held here to 1e-10 relative.
  const auto& c = find_case("orekit/state-vectors/Armellin_row210_radius_equals_miss");
  const auto& in = c["inputs"];
  const Vector3d r1 = vec3(in["primary_pos_km"], 1e3), v1 = vec3(in["primary_vel_km_s"], 1e3);
  const Vector3d r2 = vec3(in["secondary_pos_km"], 1e3), v2 = vec3(in["secondary_vel_km_s"], 1e3);
  const Matrix3d c1 = inertial_from_rtn(rtn_from_csv(in["primary_cov_rtn_km2"]), r1, v1);
  const Matrix3d c2 = inertial_from_rtn(rtn_from_csv(in["secondary_cov_rtn_km2"]), r2, v2);
  const double hbr = 14.23840546148;  // d* of data.csv in m, as the case's inputs give it
  const Encounter e = make_encounter(r1, v1, c1, r2, v2, c2, hbr);
  EXPECT_LT(std::fabs(e.plane.miss.norm() - hbr), kPateraEqualityBand);
  const PcResult p = pc_patera2005(e.plane, hbr);
  const PcResult exact = pc_foster(e.plane, hbr);
  const double expected = c["expected"]["Patera2005"];
  EXPECT_NEAR(p.pc, expected, 1e-10 * expected);
  EXPECT_TRUE(has_warning(p, "special branch")) << "the truncated series' 2 % must be reported";
  EXPECT_NEAR(exact.pc, c["independent_check"]["exact_2d_pc"].get<double>(), 1e-12);
  // The honest error bound covers the 2 %.
  EXPECT_LE(std::fabs(p.pc - exact.pc), p.abs_error);
  EXPECT_LT(p.abs_error, 1.2 * std::fabs(p.pc - exact.pc) + 1e-12);
  note_orekit("patera2005", "Armellin row 210 special (x1e-10 rel tol)", p.pc, expected,
              1e-10 * expected);
  if (std::fabs(p.pc - expected) > 1e-19) {
    note_unmatched("patera2005", "Armellin row 210", p.pc, expected, 1e-19, exact.pc,
                   "km-to-m and r2 - r1 rounding of the geometry (held to 1e-10 rel)");
  }
  std::printf(
      "Patera special branch, Armellin row 210: patera2005 %.17g, Orekit %.17g "
      "(diff %.2g), exact %.12g, abs_error %.3g, %d evaluations\n",
      p.pc, expected, p.pc - expected, exact.pc, p.abs_error, p.terms);
}

// ---- 2.3 and 2.4: CDM files ------------------------------------------------------------------

TEST(OrekitMethods, AlfanoCdmCases) {
  APSIS_REQUIRE_SHARED();
  // Alfano2005Test, Laas2015Test, Patera2005Test AlfanoCDMTestCase01..11 (no 10, no 12),
  // pc_orekit.json cases orekit/cdm/AlfanoTestCaseNN: Alfano's 2009 linear Pc (CARA's
  // A09_PcLinear100) expected from all three methods, HBR passed by the test. Files:
  // AlfanoTestCase01 from ../shared/cdm-samples/orekit/ (Orekit's own copy); the others are held
  // only as CARA's originals, ../shared/cdm-samples/nasa-cara/sample-cdms/AlfanoTestCaseNN.cdm,
  // which differ from Orekit's copies in the unit of RELATIVE_VELOCITY_R/T/N ([m] there), hence
  // lenient_units.
  int n = 0;
  std::printf("%-18s %-44s %-12s %-12s %-12s %-12s %-12s\n", "case", "file", "Orekit", "alfano2005",
              "laas2015", "patera2005", "exact");
  for (const auto& c : orekit_cases()) {
    const std::string name = c["name"];
    if (name.rfind("orekit/cdm/AlfanoTestCase", 0) != 0) continue;
    const std::string nn = name.substr(name.size() - 2);
    std::filesystem::path file;
    CdmReadOptions ro;
    if (c["inputs"].contains("local_copy")) {
      file = test::shared_dir() / c["inputs"]["local_copy"].get<std::string>();
    } else {
      file =
          test::shared_dir() / ("cdm-samples/nasa-cara/sample-cdms/AlfanoTestCase" + nn + ".cdm");
      ro.lenient_units = true;
    }
    ConjunctionOptions co;
    co.hbr_m = c["inputs"]["combined_hbr_m"].get<double>();
    const Conjunction conj = conjunction_from_cdm(read_cdm_file(file.string(), ro), co);
    const Encounter e = make_encounter(conj);
    const double hbr = conj.hbr_m;
    const auto& ic = c["independent_check"];
    // The notes' plane (their own pipeline) agrees with ours.
    const PrincipalPlane pp = principal_plane(e.plane, hbr);
    EXPECT_NEAR(pp.sigma_x, ic["sigmaX"].get<double>(), 1e-9 * pp.sigma_x) << name;
    EXPECT_NEAR(pp.sigma_y, ic["sigmaY"].get<double>(), 1e-9 * pp.sigma_y) << name;
    EXPECT_NEAR(std::hypot(pp.xm, pp.ym),
                std::hypot(ic["xm"].get<double>(), ic["ym"].get<double>()), 1e-9)
        << name;
    const PcResult exact = pc_foster(e.plane, hbr);
    EXPECT_NEAR(exact.pc, ic["exact_2d_pc_from_cdm"].get<double>(), 1e-9 * exact.pc) << name;
    double shown[3];
    int i = 0;
    for (const std::string key : {"Alfano2005", "Laas2015", "Patera2005"}) {
      const std::string m = apsis_name(key);
      const PcResult p = method(m).compute(plane_input(e.plane, hbr));
      const double expected = c["expected"][key], tol = c["tol"][key];
      EXPECT_NEAR(p.pc, expected, tol) << name << " " << key;
      note_orekit(m, "CDM Alfano " + nn, p.pc, expected, tol);
      note_foster(m, "CDM Alfano " + nn, p.pc, exact.pc);
      shown[i++] = p.pc;
    }
    std::printf("%-18s %-44s %-12.9g %-12.9g %-12.9g %-12.9g %-12.9g\n",
                ("Alfano CDM " + nn).c_str(),
                std::filesystem::relative(file, test::shared_dir()).string().c_str(),
                c["expected"]["Alfano2005"].get<double>(), shown[0], shown[1], shown[2], exact.pc);
    ++n;
  }
  EXPECT_EQ(n, 10);
}

TEST(OrekitMethods, RealItrfCdm) {
  APSIS_REQUIRE_SHARED();
  // Laas2015Test.testComputeProbabilityFromACdm and Patera2005Test.testComputeProbabilityFromACdm
  // (Patera with Hipparchus' default TrapezoidIntegrator(): 3 stages minimum, 50 evaluations),
  // pc_orekit.json case orekit/cdm/ION_SCV8_vs_STARLINK_1233, file
  // ../shared/cdm-samples/orekit/ION_SCV8_vs_STARLINK_1233.txt, radii 5 + 5 m. Orekit's 1e-18 is
  // its own non-regression level with the full IERS ITRF-to-GCRF chain; apsis turns ITRF
  // inertial by the Earth's rotation alone (compute/frames/earth_rotation.h), which the notes
  // (2.4) measure at 2e-8 relative from Orekit: held to 5e-8 relative.
  const auto& c = find_case("orekit/cdm/ION_SCV8_vs_STARLINK_1233");
  const auto file = test::shared_dir() / c["inputs"]["local_copy"].get<std::string>();
  ConjunctionOptions co;
  co.hbr_m = c["inputs"]["primary_radius_m"].get<double>() +
             c["inputs"]["secondary_radius_m"].get<double>();
  const Conjunction conj = conjunction_from_cdm(read_cdm_file(file.string()), co);
  const Encounter e = make_encounter(conj);
  const PcResult laas = pc_laas2015(e.plane, conj.hbr_m);
  Patera2005Options trapezoid50;
  trapezoid50.min_stages = 3;
  trapezoid50.max_evaluations = 50;
  const PcResult patera = pc_patera2005(e.plane, conj.hbr_m, trapezoid50);
  const PcResult exact = pc_foster(e.plane, conj.hbr_m);
  const double exp_laas = c["expected"]["Laas2015"],
               exp_patera = c["expected"]["Patera2005_trapezoid50"];
  EXPECT_NEAR(laas.pc, exp_laas, 5e-8 * exp_laas);
  EXPECT_NEAR(patera.pc, exp_patera, 5e-8 * exp_patera);
  EXPECT_LE(patera.terms, 50);
  EXPECT_TRUE(patera.warnings.empty()) << patera.warnings.front();
  // The notes' own Earth-rotation pipeline gives the same geometry as ours.
  EXPECT_NEAR(exact.pc, c["independent_check"]["pc_itrf_states_plus_omega_cross_r"].get<double>(),
              1e-9 * exact.pc);
  EXPECT_NEAR(laas.pc, exact.pc, laas.abs_error + exact.abs_error + 1e-14);
  EXPECT_NEAR(patera.pc, exact.pc, patera.abs_error + exact.abs_error + 1e-14);
  note_orekit("laas2015", "ITRF CDM (x5e-8 rel tol)", laas.pc, exp_laas, 5e-8 * exp_laas);
  note_orekit("patera2005", "ITRF CDM (x5e-8 rel tol)", patera.pc, exp_patera, 5e-8 * exp_patera);
  note_unmatched("laas2015", "ITRF CDM", laas.pc, exp_laas, 1e-18, exact.pc,
                 "Earth rotation only vs Orekit's IERS chain (held to 5e-8 rel)");
  note_unmatched("patera2005", "ITRF CDM (trapezoid50)", patera.pc, exp_patera, 1e-18, exact.pc,
                 "Earth rotation only vs Orekit's IERS chain (held to 5e-8 rel)");
  std::printf(
      "ITRF CDM: laas2015 %.17g (Orekit %.17g, %.2g rel), patera2005 %.17g (Orekit %.17g, "
      "%.2g rel, %d evaluations), exact %.17g; the CDM states %.7g (FOSTER-1992)\n",
      laas.pc, exp_laas, laas.pc / exp_laas - 1, patera.pc, exp_patera, patera.pc / exp_patera - 1,
      patera.terms, exact.pc, c["expected"]["cdm_COLLISION_PROBABILITY_FOSTER-1992"].get<double>());
}

// ---- agreement with the exact 2-D Pc ---------------------------------------------------------

struct PlaneCase {
  std::string name;
  double xm, ym, sx, sy, r;
};

std::vector<PlaneCase> comparison_cases() {
  std::vector<PlaneCase> v;
  if (test::have_shared()) {
    for (const auto& c : orekit_cases()) {
      if (c["kind"] != "encounter_plane" || c["inputs"].contains("laas_absolute_accuracy"))
        continue;
      const auto& in = c["inputs"];
      v.push_back({std::string(c["name"]).substr(23), in["xm"], in["ym"], in["sigmaX"],
                   in["sigmaY"], in["radius"]});
    }
  }
  // Synthetic corners: zero miss, Pc ~ 1, isotropic, R ~ sigma, the inside branch, far tails.
  v.push_back({"zero miss", 0, 0, 30, 90, 5});
  v.push_back({"zero miss isotropic", 0, 0, 50, 50, 20});
  v.push_back({"R = 2 sigma", 10, 5, 10, 40, 20});
  v.push_back({"Pc ~ 1", 1, 2, 3, 4, 40});
  v.push_back({"inside, R = 3 sigma_x", 3, -2, 5, 50, 15});
  v.push_back({"tail 6e-52", 0, 1500, 30, 100, 5});
  v.push_back({"tail 1e-120", 700, 0, 30, 100, 5});
  return v;
}

TEST(OrekitMethods, AgreementWithFoster) {
  // The series that are exact to their accuracy (laas2015; patera2005 in its normal branches) must
  // agree with pc_foster within their own abs_error; the approximations (alfano2005, chan1997,
  // alfriend1999) are printed beside it. Cases: Orekit's encounter-plane cases (when ../shared is
  // present) and synthetic corners.
  std::printf("%-26s %-13s %-10s %-10s %-10s %-10s %-10s %-10s\n", "case", "foster", "laas",
              "patera", "alfano", "chan", "alfriend", "alf.max");
  for (const PlaneCase& c : comparison_cases()) {
    const PcResult exact = pc_foster_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const PcResult laas = pc_laas2015_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const PcResult patera = pc_patera2005_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const PcResult alfano = pc_alfano2005_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const PcResult chan = pc_chan1997_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const PcResult alf = pc_alfriend1999_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    const PcResult alfmax = pc_alfriend1999max_principal(c.xm, c.ym, c.sx, c.sy, c.r);
    for (const PcResult* p : {&laas, &patera, &alfano, &chan, &alf, &alfmax}) {
      EXPECT_FALSE(std::isnan(p->pc)) << c.name << " " << p->method;
      EXPECT_FALSE(std::isnan(p->log10_pc)) << c.name << " " << p->method;
      EXPECT_GE(p->pc, 0.0) << c.name << " " << p->method;
      EXPECT_LE(p->pc, 1.0) << c.name << " " << p->method;
    }
    // Relative deviations in log form, so that tails below the double range compare too.
    auto rel = [&](const PcResult& p) {
      return std::expm1(std::fabs(p.log10_pc - exact.log10_pc) * 2.302585092994046);
    };
    const double tol_laas = (laas.abs_error + exact.abs_error) / std::max(exact.pc, 1e-300);
    EXPECT_LE(rel(laas), tol_laas * 1.0001 + 1e-12) << c.name;
    if (laas.terms == 0) {
      // The bounds alone met the 1e-30 accuracy (they coincide for a concentric isotropic case;
      // otherwise Pc < 1e-30 and Orekit's mean of the bounds is flagged); they hold Pc.
      if (*laas.upper_bound > 1.01 * *laas.lower_bound) {
        EXPECT_TRUE(has_warning(laas, "mean of Serra's bounds")) << c.name;
      }
      EXPECT_LE(*laas.lower_bound, exact.pc * (1 + 1e-12)) << c.name;
      EXPECT_GE(*laas.upper_bound, exact.pc * (1 - 1e-12)) << c.name;
    } else if (laas.warnings.empty()) {
      EXPECT_LT(rel(laas), 1e-12) << c.name;  // the summed series is exact to rounding
    }
    const bool patera_resolved = patera.warnings.empty();
    if (patera_resolved) {
      EXPECT_LE(std::fabs(patera.pc - exact.pc), patera.abs_error + exact.abs_error + 1e-300)
          << c.name;
      EXPECT_LT(rel(patera), 1e-6) << c.name;  // Orekit's 1e-6 relative trapezoid tolerance
    } else {
      EXPECT_LE(std::fabs(patera.pc - exact.pc), patera.abs_error + exact.abs_error) << c.name;
    }
    if (laas.terms > 0) note_foster("laas2015", c.name, exact.pc * (1 + rel(laas)), exact.pc);
    if (patera_resolved) note_foster("patera2005", c.name, exact.pc * (1 + rel(patera)), exact.pc);
    note_foster("alfano2005", c.name, exact.pc * (1 + rel(alfano)), exact.pc);
    note_foster("chan1997", c.name, exact.pc * (1 + rel(chan)), exact.pc);
    std::printf("%-26s %-13.7g %-10.3g %-10.3g %-10.3g %-10.3g %-10.3g %-10.3g%s\n", c.name.c_str(),
                exact.pc, rel(laas), rel(patera), rel(alfano), rel(chan), rel(alf), rel(alfmax),
                patera_resolved ? "" : "  (patera unresolved)");
  }
  std::printf("(columns after foster: relative deviation from foster)\n");
}

// ---- edge cases ------------------------------------------------------------------------------

const std::vector<std::string> kMethods = {"alfano2005", "chan1997",     "patera2005",
                                           "laas2015",   "alfriend1999", "alfriend1999max"};

TEST(OrekitMethods, ZeroHbrIsZero) {
  for (const std::string& m : kMethods) {
    const PcResult p = method(m).compute(pc_input_principal(10, 20, 30, 90, 0));
    EXPECT_EQ(p.pc, 0.0) << m;
    EXPECT_TRUE(std::isinf(p.log10_pc) && p.log10_pc < 0) << m;
    EXPECT_TRUE(p.warnings.empty()) << m;
    const PcResult neg = method(m).compute(pc_input_principal(10, 20, 30, 90, -1));
    EXPECT_EQ(neg.pc, 0.0) << m;  // CARA sets a negative HBR to 0
  }
  const PcResult laas = pc_laas2015_principal(10, 20, 30, 90, 0);
  EXPECT_EQ(laas.lower_bound.value_or(-1), 0.0);
  EXPECT_EQ(laas.upper_bound.value_or(-1), 0.0);
}

TEST(OrekitMethods, ZeroMissClosedForm) {
  // Zero miss, sigma_x = sigma_y = s: Pc = 1 - exp(-R^2 / (2 s^2)) exactly.
  const double s = 40, r = 25, exact = -std::expm1(-r * r / (2 * s * s));
  const PcResult laas = pc_laas2015_principal(0, 0, s, s, r);
  const PcResult patera = pc_patera2005_principal(0, 0, s, s, r);
  const PcResult chan = pc_chan1997_principal(0, 0, s, s, r);
  const PcResult alfano = pc_alfano2005_principal(0, 0, s, s, r);
  EXPECT_NEAR(laas.pc, exact, 1e-14);
  EXPECT_NEAR(patera.pc, exact, 1e-12);
  EXPECT_NEAR(chan.pc, exact, 1e-14);  // Chan's mapping is exact for an isotropic Gaussian
  EXPECT_EQ(alfano.terms, 100000);     // Orekit's rule with a zero miss
  EXPECT_NEAR(alfano.pc, exact, 1e-9 * exact);
  const PcResult amax = pc_alfriend1999max_principal(0, 0, s, s, r);
  EXPECT_EQ(amax.pc, 1.0);  // the divergent formula, capped with a warning
  EXPECT_TRUE(has_warning(amax, "capped"));
}

TEST(OrekitMethods, FarTailsWithoutNan) {
  // dm = 60 along x: Pc ~ 1e-784, far below the double range. The series report 0 with a
  // warning and keep log10_pc; foster's log10_pc is the reference.
  const double xm = 60 * 30, ym = 0, sx = 30, sy = 100, r = 5;
  const PcResult exact = pc_foster_principal(xm, ym, sx, sy, r);
  ASSERT_LT(exact.log10_pc, -700);
  for (const std::string& m : kMethods) {
    const PcResult p = method(m).compute(pc_input_principal(xm, ym, sx, sy, r));
    EXPECT_FALSE(std::isnan(p.pc)) << m;
    EXPECT_TRUE(std::isfinite(p.log10_pc)) << m << " " << p.log10_pc;
    if (m != "alfriend1999max") {  // a maximum over covariance scaling: not small here
      EXPECT_EQ(p.pc, 0.0) << m;
      EXPECT_TRUE(has_warning(p, "below the double range")) << m;
    }
    std::printf("far tail: %-16s log10_pc %.10g (foster %.10g)\n", m.c_str(), p.log10_pc,
                exact.log10_pc);
  }
  // The methods exact to their accuracy agree with foster on log10 Pc.
  EXPECT_NEAR(pc_patera2005_principal(xm, ym, sx, sy, r).log10_pc, exact.log10_pc, 1e-9);
  // Laas2015 meets its 1e-30 absolute accuracy with the bounds alone here and returns their mean
  // (Orekit's rule), 6 decades above Pc but within 1e-30: flagged by a warning.
  const PcResult laas = pc_laas2015_principal(xm, ym, sx, sy, r);
  EXPECT_EQ(laas.terms, 0);
  EXPECT_TRUE(has_warning(laas, "mean of Serra's bounds"));
  EXPECT_GT(laas.log10_pc, exact.log10_pc);
  // Alfano2005 carries its Simpson error (M = 10 here), a few per cent.
  EXPECT_NEAR(pc_alfano2005_principal(xm, ym, sx, sy, r).log10_pc, exact.log10_pc, 0.05);
}

TEST(OrekitMethods, RepairAndInvalidInputs) {
  // A non-positive-definite plane covariance is clipped as CARA does, with a warning.
  EncounterPlane npd;
  npd.miss = Vector2d(20, 5);
  npd.cov << 100, 0, 0, -4;
  for (const std::string& m : kMethods) {
    const PcResult p = method(m).compute(plane_input(npd, 10));
    EXPECT_TRUE(p.covariance_repaired) << m;
    EXPECT_TRUE(has_warning(p, "clipped")) << m;
    EXPECT_FALSE(std::isnan(p.pc)) << m;
  }
  EncounterPlane none;
  none.miss = Vector2d(20, 5);
  none.cov << -1, 0, 0, -4;
  for (const std::string& m : kMethods) {
    const PcResult p = method(m).compute(plane_input(none, 10));
    EXPECT_TRUE(std::isnan(p.pc)) << m;
    EXPECT_FALSE(p.warnings.empty()) << m;
  }
  // Direct principal-axis calls: sigma <= 0 is refused; sigma_x > sigma_y is swapped.
  EXPECT_TRUE(std::isnan(pc_laas2015_principal(1, 2, 0, 3, 1).pc));
  EXPECT_NEAR(pc_laas2015_principal(2, 1, 3, 1, 1).pc, pc_laas2015_principal(1, 2, 1, 3, 1).pc,
              1e-15);
}

TEST(OrekitMethods, TermCountsOutsideIntRangeAreClampedBeforeConversion) {
  // Issue 15: a term count computed in double was converted to int before it was clamped, which
  // is undefined behaviour for a double outside int's range (UBSan float-cast-overflow in the
  // sanitizer build; on x86 the conversion gave INT_MIN, so the clamp hid it in a gcc build).
  // alfano2005_terms with a negative HBR of 1e300 (its ratio 5 R / min(sigma, miss) is -5e300):
  // the fewest terms, Orekit's lower bound.
  EXPECT_EQ(alfano2005_terms(0, 10, 25, 50, -1e300), 10);
  EXPECT_EQ(alfano2005_terms(0, 10, 25, 50, std::nan("")), 100000);
  // Patera's feature width here is sigma^2 / r_min / R = 1e-160 / 1e150 = 1e-310 rad, so the
  // stage that resolves it, log2(4 pi / width), overflows to +inf: no stage of the trapezoid
  // rule resolves it and the result says so. Pc itself is exp(-(1e150)^2 / 2e-160), 0 in double.
  const PcResult far = pc_patera2005_principal(1e150, 0, 1e-80, 1e-80, 1);
  EXPECT_EQ(far.pc, 0.0);
  EXPECT_TRUE(has_warning(far, "narrowest feature"))
      << (far.warnings.empty() ? "" : far.warnings[0]);
}

TEST(OrekitMethods, TermCountsFollowOrekit) {
  // Orekit's term-count rules (notes 1.4).
  EXPECT_EQ(alfano2005_terms(0, 10, 25, 50, 5), 10);  // int(1.0) -> clamped to 10
  EXPECT_EQ(alfano2005_terms(-3.8872073, 0.1591646, 1.4101830, 114.2585190, 15), 53);
  EXPECT_EQ(alfano2005_terms(-1.2217895, 2.1230067, 0.0373279, 177.8109003, 10), 1339);
  EXPECT_EQ(alfano2005_terms(0, 0, 1, 1, 1), 100000);
  EXPECT_EQ(chan1997_terms(0.005, 100), 3);
  EXPECT_EQ(chan1997_terms(100, 0.5), 3);
  EXPECT_EQ(chan1997_terms(0.5, 100), 10);
  EXPECT_EQ(chan1997_terms(100, 5), 10);
  EXPECT_EQ(chan1997_terms(10, 100), 20);
  EXPECT_EQ(chan1997_terms(100, 20), 20);
  EXPECT_EQ(chan1997_terms(100, 100), 60);
  // Alfano's case 5: u = 15.07, v = 1071, so "u <= 25" gives 20 terms.
  EXPECT_EQ(pc_chan1997_principal(-1.2217895, 2.1230067, 0.0373279, 177.8109003, 10).terms, 20);
  EXPECT_EQ(pc_chan1997_principal(10000, 0, 1000, 3000, 10).terms, 3);  // Chan 08: u = 3.3e-5
  // Laas2015: Orekit's n = max(n1, n2) - 1; Chan 08 gives n1 = 2, n2 = 19, so 18 terms; Alfano's
  // case 5 hits the 37000 cap, and says so.
  EXPECT_EQ(pc_laas2015_principal(10000, 0, 1000, 3000, 10).terms, 18);
  const PcResult a5 = pc_laas2015_principal(-1.2217895, 2.1230067, 0.0373279, 177.8109003, 10);
  EXPECT_EQ(a5.terms, 37000);
  EXPECT_TRUE(has_warning(a5, "cap"));
  // Patera: Orekit's 5 stages (33 evaluations) where the integrand is smooth.
  EXPECT_EQ(pc_patera2005_principal(10000, 0, 1000, 3000, 10).terms, 33);
}

}  // namespace
}  // namespace apsis::compute
