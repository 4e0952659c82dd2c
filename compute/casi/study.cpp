#include "compute/casi/study.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "compute/core/constants.h"
#include "compute/core/hard_body_radius.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "compute/core/toml_fields.h"

namespace apsis::compute {

namespace {
constexpr double kDeg = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct ValidRange {
  double lo, hi;
  bool lo_open;          // lo itself is not allowed
  bool hi_open = false;  // nor hi
};

ValidRange valid_range(const std::string& name) {
  if (name == "eccentricity") return {0, 1, false, true};
  if (name == "altitude_km") return {100, 1e6, false};
  if (name == "inclination_deg") return {0, 180, false};
  if (name == "crossing_angle_deg") return {0, 180, true};
  if (name == "miss_m") return {0, kInf, false};
  if (name == "hbr_m") return {0, kMaxHardBodyRadius, false};
  if (name == "relative_speed_mps") return {0, kInf, true};
  if (name.find("sigma") != std::string::npos) return {0, kInf, true};
  return {-kInf, kInf, false};  // angles that wrap
}

bool inside(const ValidRange& r, double v) {
  return (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < r.hi : v <= r.hi);
}
}  // namespace

const std::vector<std::string>& casi_parameter_names() {
  static const std::vector<std::string> names = {"altitude_km",
                                                 "eccentricity",
                                                 "inclination_deg",
                                                 "raan_deg",
                                                 "argp_deg",
                                                 "true_anomaly_deg",
                                                 "miss_m",
                                                 "miss_angle_deg",
                                                 "crossing_angle_deg",
                                                 "relative_speed_mps",
                                                 "hbr_m",
                                                 "primary_sigma_r_m",
                                                 "primary_sigma_t_m",
                                                 "primary_sigma_n_m",
                                                 "primary_sigma_scale",
                                                 "secondary_sigma_r_m",
                                                 "secondary_sigma_t_m",
                                                 "secondary_sigma_n_m",
                                                 "secondary_sigma_scale"};
  return names;
}

double draw_parameter(const StudyParameter& p, Xoshiro256pp& rng) {
  const Distribution& d = p.distribution;
  const double a = d.parameter(0), b = d.parameter(1);
  switch (d.kind()) {
    case Distribution::Kind::Fixed:
      return a;
    case Distribution::Kind::Uniform:
      return a + (b - a) * rng.uniform_open();
    case Distribution::Kind::LogUniform:
      return std::exp(std::log(a) + (std::log(b) - std::log(a)) * rng.uniform_open());
    case Distribution::Kind::Normal:
    case Distribution::Kind::TruncatedNormal: {
      const bool truncated = d.kind() == Distribution::Kind::TruncatedNormal;
      const double lo = truncated ? d.parameter(2) : -kInf, hi = truncated ? d.parameter(3) : kInf;
      const ZigguratTables& zt = ziggurat_tables();
      for (int k = 0; k < 10000; ++k) {
        const double v = a + b * standard_normal(rng, zt);
        if (v >= lo && v <= hi) return v;
      }
      throw InputError("", p.line, "",
                       "a normal distribution truncated to [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "] almost never lands inside; widen it");
    }
    default:  // the other kinds of the vocabulary: by their quantile
      return d.quantile(rng.uniform_open());
  }
}

void validate_parameter(const std::string& name, const StudyParameter& p,
                        const std::string& source) {
  const auto& names = casi_parameter_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError(source, p.line, name, "unknown parameter (known: " + list + ")");
  }
  const ValidRange r = valid_range(name);
  auto bad = [&](const std::string& m) { throw InputError(source, p.line, name, m); };
  const Distribution& d = p.distribution;
  switch (d.kind()) {
    case Distribution::Kind::Fixed:
      if (!inside(r, d.parameter(0)))
        bad("value " + std::to_string(d.parameter(0)) + " is outside its valid range");
      break;
    case Distribution::Kind::Uniform:
    case Distribution::Kind::LogUniform:
      if (!inside(r, d.parameter(0)) || !inside(r, d.parameter(1)))
        bad("[min, max] is outside its valid range");
      break;
    case Distribution::Kind::Normal:
    case Distribution::Kind::TruncatedNormal: {
      // A normal must be truncated into the valid range explicitly: a silent clip would make
      // a distribution other than the one written.
      const bool truncated = d.kind() == Distribution::Kind::TruncatedNormal;
      const double lo = truncated ? d.parameter(2) : -kInf, hi = truncated ? d.parameter(3) : kInf;
      if ((std::isfinite(r.lo) && !(std::isfinite(lo) && inside(r, lo))) ||
          (std::isfinite(r.hi) && !(std::isfinite(hi) && inside(r, hi)))) {
        bad("a normal distribution of this parameter needs min and max inside its valid range");
      }
      break;
    }
    default:
      bad("a study takes fixed, uniform, log-uniform and normal distributions (got " +
          d.kind_name() + ")");
  }
}

namespace {

using toml_fields::integer;
using toml_fields::line_of;
using toml_fields::number;

StudyParameter read_distribution(const toml::node& n, const std::string& src,
                                 const std::string& key) {
  StudyParameter p;
  p.line = line_of(n);
  auto bad = [&](const std::string& m) { throw InputError(src, p.line, key, m); };
  auto finite = [&](double v) {
    if (!std::isfinite(v)) bad("values must be finite numbers");
    return v;
  };
  if (n.is_number()) {
    p.distribution = Distribution::fixed(finite(number(n, src, key)));
    return p;
  }
  const toml::table* t = n.as_table();
  if (!t) bad("must be a number or a distribution table");
  const auto* kind_node = t->get("distribution");
  const std::string kind = kind_node ? kind_node->value<std::string>().value_or("") : "";
  auto need = [&](const char* field) -> double {
    const toml::node* f = t->get(field);
    if (!f) bad(std::string("distribution \"") + kind + "\" needs " + field);
    return number(*f, src, key + "." + field);
  };
  auto opt = [&](const char* field) -> std::optional<double> {
    const toml::node* f = t->get(field);
    if (!f) return std::nullopt;
    return number(*f, src, key + "." + field);
  };
  // The study's own checks first (their messages name the study's fields), then the
  // vocabulary's factory, whose own checks (a truncation with no probability) remain.
  std::function<Distribution()> make;
  if (kind == "fixed") {
    const double v = finite(need("value"));
    make = [v] { return Distribution::fixed(v); };
  } else if (kind == "uniform" || kind == "log-uniform" || kind == "log_uniform") {
    const double a = finite(need("min")), b = finite(need("max"));
    if (!(a < b)) bad("needs min < max");
    const bool log = kind != "uniform";
    if (log && !(a > 0)) bad("log-uniform needs min > 0");
    make = [a, b, log] {
      return log ? Distribution::log_uniform(a, b) : Distribution::uniform(a, b);
    };
  } else if (kind == "normal") {
    const double mean = finite(need("mean")), sd = finite(need("sd"));
    const std::optional<double> lo = opt("min"), hi = opt("max");
    if (!(sd > 0)) bad("normal needs sd > 0");
    if (!(lo.value_or(-kInf) < hi.value_or(kInf))) bad("needs min < max");
    make = [=] {
      return lo || hi
                 ? Distribution::truncated_normal(mean, sd, lo.value_or(-kInf), hi.value_or(kInf))
                 : Distribution::normal(mean, sd);
    };
  } else {
    throw InputError(src, p.line, key + ".distribution",
                     "must be one of fixed, uniform, normal, log-uniform (got \"" + kind + "\")");
  }
  for (const auto& [k, v] : *t) {
    const std::string f(k.str());
    static const std::vector<std::string> known = {"distribution", "value", "min",
                                                   "max",          "mean",  "sd"};
    if (std::find(known.begin(), known.end(), f) == known.end()) {
      throw InputError(src, line_of(v), key + "." + f, "unknown field of a distribution");
    }
  }
  try {
    p.distribution = make();
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }
  return p;
}

}  // namespace

CasiStudy read_casi_study(const std::string& path) {
  return parse_casi_study(read_input_file(path, kMaxStudyBytes, "CASI study"), path);
}

CasiStudy parse_casi_study(std::string_view toml_text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "",
                     std::string(e.description()));
  }
  CasiStudy s;
  s.source = path;
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    const int line = line_of(v);
    if (key == "regime") {
      const auto r = parse_regime(v.value<std::string>().value_or(""));
      if (!r) throw InputError(path, line, key, "must be one of leo, meo, geo, heo");
      s.regime = *r;
    } else if (key == "count") {
      s.count = integer(v, path, key, 1, 10000000);
    } else if (key == "seed") {
      s.seed = static_cast<uint64_t>(integer(v, path, key, 0, std::numeric_limits<int64_t>::max()));
    } else if (key == "format") {
      const std::string f = v.value<std::string>().value_or("");
      if (f == "kvn")
        s.format = Cdm::Format::kvn;
      else if (f == "xml")
        s.format = Cdm::Format::xml;
      else
        throw InputError(path, line, key, "must be kvn or xml");
    } else if (key == "tca") {
      const auto e = parse_epoch(v.value<std::string>().value_or(""));
      if (!e)
        throw InputError(path, line, key,
                         "must be an ISO date in quotes, e.g. \"2027-03-01T12:00:00\"");
      s.tca = *e;
    } else if (key == "lead_days") {
      s.lead_days = number(v, path, key);
      if (!(s.lead_days >= 0 && s.lead_days < 366))
        throw InputError(path, line, key, "must be in [0, 366) [d]");
    } else if (key == "parameters") {
      const toml::table* t = v.as_table();
      if (!t) throw InputError(path, line, key, "must be a table ([parameters])");
      for (const auto& [pk, pv] : *t) {
        const std::string name(pk.str());
        StudyParameter p = read_distribution(pv, path, name);
        validate_parameter(name, p, path);
        s.parameters[name] = p;
      }
    } else if (key == "series") {
      const toml::table* t = v.as_table();
      if (!t) throw InputError(path, line, key, "must be a table ([series])");
      SeriesSpec ss;
      for (const auto& [sk, sv] : *t) {
        const std::string f(sk.str());
        const double x = number(sv, path, "series." + f);
        if (f == "first_lead_days")
          ss.first_lead_days = x;
        else if (f == "last_lead_days")
          ss.last_lead_days = x;
        else if (f == "step_hours")
          ss.step_hours = x;
        else if (f == "k_true_primary")
          ss.k_true_primary = x;
        else if (f == "k_true_secondary")
          ss.k_true_secondary = x;
        else if (f == "g_rn_per_day")
          ss.g_rn_per_day = x;
        else if (f == "tau_days")
          ss.tau_days = x;
        else
          throw InputError(path, line_of(sv), "series." + f, "unknown series field");
      }
      if (!(ss.step_hours > 0) || !(ss.first_lead_days >= ss.last_lead_days) ||
          !(ss.last_lead_days >= 0) || !(ss.k_true_primary > 0) || !(ss.k_true_secondary > 0) ||
          !(ss.tau_days > 0) || !(ss.g_rn_per_day >= 0)) {
        throw InputError(path, line, key,
                         "needs first_lead_days >= last_lead_days >= 0, step_hours > 0, "
                         "k_true_* > 0, tau_days > 0, g_rn_per_day >= 0");
      }
      s.series = ss;
    } else {
      throw InputError(path, line, key, "unknown key of a CASI study");
    }
  }
  if (s.parameters.count("relative_speed_mps") && s.parameters.count("crossing_angle_deg")) {
    throw InputError(path, s.parameters.at("relative_speed_mps").line, "relative_speed_mps",
                     "give the relative speed or the crossing angle, not both");
  }
  return s;
}

CasiEventSpec draw_study_event(const CasiStudy& study, uint64_t index) {
  CasiEventSpec e = draw_event_spec(study.regime, study.seed, index);
  if (study.tca) e.tca = *study.tca;
  Xoshiro256pp rng(study.seed ^ 0x57D7570D1E5ull, index);
  auto set_sigma = [](RtnUncertainty& u, int axis, double value) {
    // The velocity sigmas the preset ties to this position sigma follow it (along-track
    // position -> radial velocity, radial -> along-track velocity, normal -> normal).
    static const int tied[3] = {4, 3, 5};
    const double f = value / u.sigma(axis);
    u.sigma(axis) = value;
    u.sigma(tied[axis]) *= f;
  };
  for (const std::string& name : casi_parameter_names()) {
    const auto it = study.parameters.find(name);
    if (it == study.parameters.end()) continue;
    const double v = draw_parameter(it->second, rng);
    if (name == "altitude_km")
      e.primary.a = kEarthRadius + v * 1e3;
    else if (name == "eccentricity")
      e.primary.e = v;
    else if (name == "inclination_deg")
      e.primary.i = v * kDeg;
    else if (name == "raan_deg")
      e.primary.raan = v * kDeg;
    else if (name == "argp_deg")
      e.primary.argp = v * kDeg;
    else if (name == "true_anomaly_deg")
      e.primary.nu = v * kDeg;
    else if (name == "miss_m")
      e.miss_m = v;
    else if (name == "miss_angle_deg")
      e.miss_angle_rad = v * kDeg;
    else if (name == "crossing_angle_deg") {
      e.crossing_angle_rad = v * kDeg;
      e.relative_speed_mps.reset();
    } else if (name == "relative_speed_mps")
      e.relative_speed_mps = v;
    else if (name == "hbr_m")
      e.hbr_m = v;
    else {
      RtnUncertainty& u =
          name.rfind("primary_", 0) == 0 ? e.primary_uncertainty : e.secondary_uncertainty;
      if (name.find("sigma_scale") != std::string::npos)
        u.sigma *= v;
      else if (name.find("sigma_r_m") != std::string::npos)
        set_sigma(u, 0, v);
      else if (name.find("sigma_t_m") != std::string::npos)
        set_sigma(u, 1, v);
      else if (name.find("sigma_n_m") != std::string::npos)
        set_sigma(u, 2, v);
    }
  }
  return e;
}

SeriesSpec study_series_spec(const CasiStudy& study, uint64_t index) {
  SeriesSpec s = study.series.value_or(SeriesSpec{});
  // One seed per event from the study's seed (SplitMix64 inside Xoshiro256pp spreads it).
  Xoshiro256pp rng(study.seed ^ 0x5E41E5ull, index);
  s.seed = rng();
  return s;
}

}  // namespace apsis::compute
