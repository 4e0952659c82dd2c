#include "compute/assessment/od_quality.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>

#include "compute/core/constants.h"
#include "compute/core/input_error.h"
#include "compute/core/number_format.h"
#include "compute/frames/earth_rotation.h"
#include "compute/propagate/kepler_orbit.h"

namespace apsis::compute {

namespace {

constexpr const char* kClassNames[3] = {"payload", "rocket body", "debris"};

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string num(double x, int sig = 3) { return format_number(x, sig, false); }

// Degree and order of a GRAVITY_MODEL such as "EGM-96: 36D 36O" (CDM 508.0-B-1 3.5.2); CARA
// reads the first number, so a model whose degree and order differ is judged here on the smaller.
std::optional<int> geopotential_size(const std::string& model) {
  static const std::regex re(R"((\d+)\s*D\s*(\d+)\s*O)", std::regex::icase);
  std::smatch m;
  if (!std::regex_search(model, m, re)) return std::nullopt;
  return std::min(std::stoi(m[1].str()), std::stoi(m[2].str()));
}

// CARA's upper and lower bounds on the OD span (MaximumLUPIDetermination.m,
// MinimumLUPIDetermination.m) [d], from the EDR bin, eccentricity and period [min].
double max_lupi_days(int bin, double e, double period_min) {
  static constexpr double kByBin[11] = {0, 18, 17, 15, 14, 12, 11, 10, 8, 8, 7};
  if (bin == 0 || (bin == 1 && e > 0.25)) {
    return std::clamp(0.0098 * period_min + 14.009, 14.0, 30.0);
  }
  return kByBin[bin];
}
double min_lupi_days(int bin, double e) {
  static constexpr double kByBin[11] = {14, 3.5, 1.5, 1.5, 1.5, 1.5, 1.25, 1.25, 1.25, 1.25, 1.25};
  if (bin == 1 && e > 0.25) return 14;
  return kByBin[bin];
}

const char* check_title(const std::string& name) {
  static const std::pair<const char*, const char*> kTitles[] = {
      {"geopotential", "geopotential"},
      {"drag_on", "drag on/off"},
      {"srp_on", "SRP on/off"},
      {"lunar_solar", "lunar-solar"},
      {"earth_tides", "solid Earth tides"},
      {"drag_area_to_mass", "CD A/m"},
      {"srp_area_to_mass", "CR A/m"},
      {"lupi_ratio", "OD span (LUPI)"},
      {"residuals_accepted", "residuals accepted"},
      {"wrms", "weighted RMS"},
      {"default_covariance", "default covariance"},
      {"positive_definite", "positive definite"},
      {"intrack_sigma", "in-track sigma"},
      {"epoch_age", "epoch age"}};
  for (const auto& [k, v] : kTitles) {
    if (name == k) return v;
  }
  return "?";
}

}  // namespace

int cara_object_class(const std::string& object_name, const std::string& designator) {
  try {
    size_t used = 0;
    const long n = std::stol(designator, &used);
    if (used == designator.size() && n >= 80000 && n <= 89999) return 2;  // analyst objects
  } catch (const std::exception&) {
    // Not a number: the name decides.
  }
  for (const char* s : {"DEB", "NEE", "COO"}) {
    if (object_name.find(s) != std::string::npos) return 2;
  }
  for (const char* s : {"R/B", "AKM", "PKM", "PLA"}) {
    if (object_name.find(s) != std::string::npos) return 1;
  }
  return 0;
}

int edr_bin(double sedr) {
  static constexpr double kUpper[10] = {1e-7,   0.0006, 0.0010, 0.0015, 0.0020,
                                        0.0030, 0.0060, 0.0090, 0.0150, 0.0500};
  const double x = std::fabs(sedr);
  for (int i = 0; i < 10; ++i) {
    if (x <= kUpper[i]) return i;
  }
  return 10;
}

OdQuality assess_od_quality(const Cdm& cdm, int index, const OdQualityLimits& lim) {
  if (index != 0 && index != 1) throw InputError("assess_od_quality: index must be 0 or 1");
  const CdmObject& o = cdm.objects[index];
  OdQuality q;
  q.object = index == 0 ? "primary" : "secondary";

  const std::string type = upper(o.object_type);
  int cls = 0;
  if (type == "PAYLOAD" || type == "ROCKET BODY" || type == "DEBRIS") {
    cls = type == "PAYLOAD" ? 0 : type == "ROCKET BODY" ? 1 : 2;
    q.object_class_basis = "OBJECT_TYPE";
  } else {
    cls = cara_object_class(o.object_name, o.object_designator);
    q.object_class_basis = "OBJECT_NAME (CARA's rule)";
  }
  q.object_class = kClassNames[cls];

  // The orbit's shape from the state at TCA (osculating two-body elements).
  Vector3d r = o.r, v = o.v;
  if (upper(o.ref_frame) == "ITRF") itrf_to_inertial(cdm.tca, o.r, o.v, r, v);
  const KeplerOrbit orbit(r, v);
  const bool bound = orbit.elliptic;
  q.semi_major_axis_m = bound ? orbit.a : std::numeric_limits<double>::infinity();
  q.eccentricity = bound ? std::sqrt(orbit.coef_a * orbit.coef_a + orbit.coef_b * orbit.coef_b)
                         : std::numeric_limits<double>::infinity();
  q.perigee_height_m = bound ? orbit.perigee() - kEarthRadius : 0;
  const double e = q.eccentricity;
  const double perigee_km = q.perigee_height_m / 1000;
  const double period_min = bound ? orbit.period() / 60 : 2000;  // CARA's value for no period

  const bool has_sedr = o.sedr.has_value() && std::isfinite(*o.sedr);
  q.edr_bin = has_sedr ? edr_bin(*o.sedr) : -1;
  const int bin = q.edr_bin;

  auto add = [&](int group, int row, const char* name, bool passed, bool missing, std::string value,
                 std::string limit) {
    q.checks.push_back(
        {group, row, name, passed && !missing, missing, std::move(value), std::move(limit)});
  };

  // Group 1: force-model settings against the regime, area-to-mass reasonability.
  const OdQualityLimits::RegimeRow* regime = nullptr;
  for (const auto& row : lim.regimes) {
    if (e >= row.e_lo && e <= row.e_hi && perigee_km >= row.perigee_lo_km &&
        perigee_km < row.perigee_hi_km) {
      regime = &row;
      break;
    }
  }
  q.regime = q.object_class + ", e " + fixed(e, 3) + ", perigee " + fixed(perigee_km, 0) + " km, " +
             (bin >= 0 ? "EDR bin " + std::to_string(bin) : "EDR bin unknown (no SEDR)");
  const auto geo = geopotential_size(o.gravity_model);
  add(1, 1, "geopotential", regime && geo && *geo >= regime->min_geopotential, !geo,
      o.gravity_model.empty() ? "not given" : o.gravity_model,
      regime ? "\xE2\x89\xA5 " + std::to_string(regime->min_geopotential) + "D " +
                   std::to_string(regime->min_geopotential) + "O"
             : "no CARA regime");
  const std::string atmos = upper(o.atmospheric_model);
  const bool drag_on = atmos.find("NONE") == std::string::npos;
  add(1, 2, "drag_on", regime && drag_on == regime->drag, atmos.empty(),
      atmos.empty() ? "not given" : o.atmospheric_model,
      regime ? std::string(regime->drag ? "on" : "off (NONE)") : "no CARA regime");
  const std::string srp = upper(o.solar_rad_pressure);
  const bool srp_on = srp == "YES";
  add(1, 3, "srp_on", regime && srp_on == regime->srp, srp.empty(),
      srp.empty() ? "not given" : o.solar_rad_pressure,
      regime ? std::string(regime->srp ? "YES" : "NO") : "no CARA regime");
  // CARA compares with "MOON,SUN" as written; the other order and blanks are the same bodies.
  std::string bodies = upper(o.n_body_perturbations);
  bodies.erase(std::remove(bodies.begin(), bodies.end(), ' '), bodies.end());
  add(1, 4, "lunar_solar", bodies == "MOON,SUN" || bodies == "SUN,MOON", bodies.empty(),
      bodies.empty() ? "not given" : o.n_body_perturbations, "MOON,SUN");
  const std::string tides = upper(o.earth_tides);
  add(1, 5, "earth_tides", tides == "YES", tides.empty(),
      tides.empty() ? "not given" : o.earth_tides, "YES");
  const bool has_cd = o.cd_area_over_mass && std::isfinite(*o.cd_area_over_mass);
  const double cd = has_cd ? std::fabs(*o.cd_area_over_mass) : 0;
  const std::string cd_text = has_cd ? num(*o.cd_area_over_mass, 4) + " m\xC2\xB2/kg" : "not given";
  if (bin == 0) {
    add(1, 6, "drag_area_to_mass", cd == 0, !has_cd, cd_text, "0 (EDR bin 0)");
  } else {
    const auto& lo_hi = bin == 1 ? lim.drag_edr1[cls] : lim.drag_edr_gt1[cls];
    add(1, 6, "drag_area_to_mass", cd >= lo_hi[0] && cd <= lo_hi[1], !has_cd || bin < 0, cd_text,
        bin < 0 ? "EDR bin unknown"
                : num(lo_hi[0]) + "\xE2\x80\x93" + num(lo_hi[1]) + " m\xC2\xB2/kg");
  }
  {
    const bool has_cr = o.cr_area_over_mass && std::isfinite(*o.cr_area_over_mass);
    const double cr = has_cr ? std::fabs(*o.cr_area_over_mass) : 0;
    const auto& lo_hi = bin <= 1 ? lim.srp_edr01[cls] : lim.srp_edr_gt1[cls];
    add(1, 7, "srp_area_to_mass", cr >= lo_hi[0] && cr <= lo_hi[1], !has_cr || bin < 0,
        has_cr ? num(*o.cr_area_over_mass, 4) + " m\xC2\xB2/kg" : "not given",
        bin < 0 ? "EDR bin unknown"
                : num(lo_hi[0]) + "\xE2\x80\x93" + num(lo_hi[1]) + " m\xC2\xB2/kg");
  }

  // Group 2: the OD's span and statistics.
  {
    const bool has_span = o.actual_od_span_s && std::isfinite(*o.actual_od_span_s);
    const double span_d = has_span ? *o.actual_od_span_s / kSecondsPerDay : 0;
    double hi = NAN, lo = NAN;
    if (bin >= 0) hi = max_lupi_days(bin, e, period_min), lo = min_lupi_days(bin, e);
    const bool ok =
        bin >= 0 && span_d / hi < lim.max_lupi_ratio && lo / span_d < lim.min_lupi_ratio;
    add(2, 1, "lupi_ratio", ok, !has_span || bin < 0,
        has_span ? fixed(span_d, 2) + " d" : "not given",
        bin >= 0 ? num(lo) + "\xE2\x80\x93" + num(hi) + " d" : "EDR bin unknown");
  }
  {
    const bool has = o.residuals_accepted && std::isfinite(*o.residuals_accepted);
    add(2, 2, "residuals_accepted", has && *o.residuals_accepted >= lim.min_residuals_accepted,
        !has, has ? num(100 * *o.residuals_accepted, 4) + " %" : "not given",
        "\xE2\x89\xA5 " + num(100 * lim.min_residuals_accepted) + " %");
  }
  {
    const bool has = o.weighted_rms && std::isfinite(*o.weighted_rms);
    add(2, 3, "wrms",
        has && *o.weighted_rms < lim.max_wrms[cls] && *o.weighted_rms > lim.min_wrms[cls], !has,
        has ? num(*o.weighted_rms, 4) : "not given", "< " + num(lim.max_wrms[cls]));
  }

  // Group 3: the covariance.
  const Eigen::Matrix3d p = o.cov_rtn.topLeftCorner<3, 3>();
  const bool has_cov = p.allFinite();
  add(3, 1, "default_covariance",
      !(p(0, 0) > lim.default_covariance_m2 && p(1, 1) > lim.default_covariance_m2 &&
        p(2, 2) > lim.default_covariance_m2),
      !has_cov,
      has_cov ? "largest " + format_number(p.diagonal().maxCoeff(), 2, true) + " m\xC2\xB2"
              : "not given",
      "not all > " + format_number(lim.default_covariance_m2, 2, true) + " m\xC2\xB2");
  const bool pd = has_cov && Eigen::LLT<Eigen::Matrix3d>(p).info() == Eigen::Success;
  add(3, 2, "positive_definite", pd, !has_cov,
      has_cov ? (pd ? "yes" : "no (Cholesky fails)") : "not given", "yes");
  {
    // Orbit circumference by Ramanujan's approximation, as CARA [m].
    const double a = q.semi_major_axis_m, b = a * std::sqrt(std::max(0.0, 1 - e * e));
    const double circ = kPi * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));
    const double st = has_cov ? std::sqrt(std::max(0.0, p(1, 1))) : NAN;
    add(3, 3, "intrack_sigma", bound && st < circ * lim.max_intrack_sigma_per_rev, !has_cov,
        has_cov ? num(st / 1000) + " km" : "not given",
        bound ? "< " + num(circ * lim.max_intrack_sigma_per_rev / 1000) + " km" : "unbound orbit");
  }

  // Group 4: epoch age, checked only close to TCA.
  {
    const double days_to_tca = cdm.tca.seconds_since(cdm.creation_date) / kSecondsPerDay;
    const bool has = o.time_lastob_end.has_value();
    const double age = has ? cdm.tca.seconds_since(*o.time_lastob_end) / kSecondsPerDay : NAN;
    const std::string value = has ? fixed(age, 2) + " d" : "not given";
    if (days_to_tca >= lim.epoch_age_days_to_tca) {
      add(4, 1, "epoch_age", true, false, value,
          "not checked: CDM " + fixed(days_to_tca, 1) + " d before TCA");
    } else {
      const double max_age = bin >= 0 ? lim.max_epoch_age_days[bin] : NAN;
      add(4, 1, "epoch_age", has && bin >= 0 && age < max_age, !has || bin < 0, value,
          bin >= 0 ? "< " + num(max_age) + " d" : "EDR bin unknown");
    }
  }

  // Scores: each group's fraction passed, weighted (CARA's CompositeScore).
  std::array<int, 4> passed{}, count{};
  for (const OdCheck& c : q.checks) {
    ++count[c.group - 1];
    if (c.passed) ++passed[c.group - 1];
    if (!c.passed) ++q.failed;
    if (c.missing) ++q.missing;
  }
  double wsum = 0, score = 0;
  for (int g = 0; g < 4; ++g) {
    q.group_scores[g] = static_cast<double>(passed[g]) / count[g];
    score += lim.group_weights[g] * q.group_scores[g];
    wsum += lim.group_weights[g];
  }
  q.composite = score / wsum;

  // Not assessed when the CDM gives none of the OD parameters (a generated or minimal CDM):
  // CARA would score every missing one as failed, which says nothing of the orbit.
  q.assessed = o.actual_od_span_s || o.residuals_accepted || o.weighted_rms || o.sedr ||
               o.cd_area_over_mass || o.cr_area_over_mass || !o.gravity_model.empty() ||
               o.time_lastob_end;
  const std::string name = q.object;
  if (!q.assessed) {
    q.verdict = "not assessed";
    q.text = "The CDM gives no OD parameters for the " + name + ": its OD quality is not known.";
  } else if (q.failed == 0) {
    q.verdict = "all checks pass";
    q.text = "All " + std::to_string(q.checks.size()) + " of CARA's OD checks pass (composite " +
             fixed(q.composite, 3) + ").";
  } else {
    q.verdict = "review";
    std::string failed, missing;
    for (const OdCheck& c : q.checks) {
      if (c.passed) continue;
      std::string& list = c.missing ? missing : failed;
      list += (list.empty() ? "" : ", ") + std::string(check_title(c.name));
    }
    const int on_data = q.failed - q.missing;
    q.text = "Review the " + name + "'s OD (composite " + fixed(q.composite, 3) + "): ";
    if (on_data > 0) {
      q.text += std::to_string(on_data) + " of " + std::to_string(q.checks.size()) +
                " CARA checks fail (" + failed + ")";
    }
    if (q.missing > 0) {
      q.text += std::string(on_data > 0 ? "; " : "") + std::to_string(q.missing) +
                " cannot be made, their inputs not given (" + missing + ")";
    }
    q.text += ".";
  }
  return q;
}

nlohmann::json to_json(const OdQuality& q) {
  nlohmann::json checks = nlohmann::json::array();
  for (const OdCheck& c : q.checks) {
    checks.push_back({{"group", c.group},
                      {"row", c.row},
                      {"name", c.name},
                      {"title", check_title(c.name)},
                      {"passed", c.passed},
                      {"missing", c.missing},
                      {"value", c.value},
                      {"limit", c.limit}});
  }
  auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"object", q.object},
          {"object_class", q.object_class},
          {"object_class_basis", q.object_class_basis},
          {"edr_bin", q.edr_bin >= 0 ? nlohmann::json(q.edr_bin) : nlohmann::json()},
          {"semi_major_axis_m", finite(q.semi_major_axis_m)},
          {"eccentricity", finite(q.eccentricity)},
          {"perigee_height_m", finite(q.perigee_height_m)},
          {"regime", q.regime},
          {"checks", checks},
          {"group_scores", q.group_scores},
          {"composite", q.composite},
          {"failed", q.failed},
          {"missing", q.missing},
          {"assessed", q.assessed},
          {"verdict", q.verdict},
          {"text", q.text}};
}

}  // namespace apsis::compute
