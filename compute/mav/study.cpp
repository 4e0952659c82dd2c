#include "compute/mav/study.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "compute/core/constants.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "compute/core/toml_fields.h"
#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"

namespace apsis::compute {

std::vector<Distribution> mav_default_distributions() {
  using D = Distribution;
  // uq-mav.md 4.9, in the table's order and units.
  return {
      D::normal(1, 0.01),     // k_T
      D::normal(1, 0.005),    // k_Isp
      D::normal(0, 1.0),      // dm_p [kg]
      D::normal(0, 0.05),     // eps_p [deg]
      D::normal(0, 0.05),     // eps_y [deg]
      D::uniform(1.8, 2.2),   // K
      D::normal(0, 1.5),      // dm_inert [kg]
      D::normal(0, 0.02),     // dx_cg [m]
      D::normal(0, 1.0),      // y_cg [mm]
      D::uniform(0.9, 1.1),   // k_CD
      D::uniform(0.8, 1.2),   // k_CN
      D::uniform(0.7, 1.3),   // k_Cm
      D::uniform(0.8, 1.2),   // k_rho
      D::normal(0, 5),        // dT [K]
      D::normal(0, 8),        // w_E [m/s]
      D::normal(0, 8),        // w_N [m/s]
      D::uniform(-180, 180),  // dpsi_L [deg]
      D::normal(0, 0.5),      // de0 [deg]
      D::normal(0, 0.3),      // att_roll [deg]
      D::normal(0, 0.1),      // att_pitch [deg]
      D::normal(0, 0.1),      // att_yaw [deg]
      D::normal(0, 0.05),     // b_gx [deg/h]
      D::normal(0, 0.05),     // b_gy
      D::normal(0, 0.05),     // b_gz
      D::normal(0, 50),       // b_ax [micro-g]
      D::normal(0, 50),       // b_ay
      D::normal(0, 50),       // b_az
      D::normal(0, 100),      // s_a [ppm]
  };
}

const char* mav_status_name(int status) {
  switch (status) {
    case kMavOk:
      return "nominal";
    case kMavExhaustedBurn2:
      return "propellant exhausted in burn 2";
    case kMavExhaustedBurn1:
      return "propellant exhausted in burn 1";
    case kMavGroundImpact:
      return "ground impact";
    case kMavTimeout:
      return "time-out";
    case kMavNumerical:
      return "non-finite state";
    default:
      return "unknown status";
  }
}

int mav_output_index(const std::string& name) {
  const auto outs = mav_output_variables();
  for (size_t i = 0; i < outs.size(); ++i) {
    if (outs[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int mav_input_index(const std::string& name) {
  const auto ins = mav_input_variables();
  for (size_t i = 0; i < ins.size(); ++i) {
    if (ins[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// The orbit requirement of the bundled study: both apsides within 25 km of the altitudes the
// guidance reaches at nominal (465 x 475 km osculating at burn-2 cutoff, J2 included: see
// uq-mav.md 4.1), the study's "+/-25 km".
constexpr double kOrbitBand = 25.0;  // [km]

}  // namespace

namespace {

// The bundled study's predicate and requirement: both apsides within kOrbitBand of what the
// guidance reaches at nominal under the study's model options.
void set_default_orbit_checks(MavStudy& s, bool predicate, bool requirement) {
  const MavOutputs nominal = run_mav(MavInputs{}, s.model);
  const double hp = nominal.periapsis_alt / 1000.0, ha = nominal.apoapsis_alt / 1000.0;
  if (predicate) {
    UqPredicate orbit;
    orbit.name = "orbit";
    orbit.description = "periapsis and apoapsis within 25 km of the nominal orbit";
    orbit.conditions = {{mav_output_index("periapsis_alt"), hp - kOrbitBand, hp + kOrbitBand},
                        {mav_output_index("apoapsis_alt"), ha - kOrbitBand, ha + kOrbitBand}};
    s.analysis.predicates = {orbit};
  }
  if (requirement) {
    UqRequirement req;
    req.name = "apoapsis within 25 km";
    req.input = mav_input_index("att_pitch");
    req.output = mav_output_index("apoapsis_alt");
    req.min = ha - kOrbitBand;
    req.max = ha + kOrbitBand;
    s.analysis.requirements = {req};
  }
}

}  // namespace

MavStudy default_mav_study() {
  MavStudy s;
  s.model = calibrate_inclination_aim(s.model);
  s.inputs = mav_default_distributions();
  for (const char* name : {"periapsis_alt", "apoapsis_alt", "inclination", "litvc_propellant",
                           "propellant_remaining"}) {
    s.analysis.outputs.push_back(mav_output_index(name));
  }
  set_default_orbit_checks(s, true, true);
  return s;
}

namespace {

using namespace toml_fields;

Distribution read_distribution(const toml::node& n, const std::string& src,
                               const std::string& key) {
  const int line = line_of(n);
  try {
    if (n.is_number()) {
      // Every method here needs each input to vary (a constant column has no germ, no KS
      // distance, no bins); an input to leave out gets a distribution too narrow to matter.
      throw InputError(src, line, key,
                       "must be a distribution table (inputs cannot be fixed: give a narrow "
                       "distribution instead)");
    }
    const toml::table* t = n.as_table();
    if (!t) throw InputError(src, line, key, "must be a number or a distribution table");
    const toml::node* kind_node = t->get("distribution");
    if (!kind_node)
      throw InputError(src, line, key, "a distribution table needs distribution = \"...\"");
    const std::string kind = text(*kind_node, src, key + ".distribution");
    auto need = [&](const char* field) -> double {
      const toml::node* f = t->get(field);
      if (!f) throw InputError(src, line, key, "distribution \"" + kind + "\" needs " + field);
      return number(*f, src, key + "." + field);
    };
    if (kind == "normal") {
      only_fields(*t, {"distribution", "mean", "sd"}, src, key + ".");
      return Distribution::normal(need("mean"), need("sd"));
    }
    if (kind == "uniform") {
      only_fields(*t, {"distribution", "min", "max"}, src, key + ".");
      return Distribution::uniform(need("min"), need("max"));
    }
    if (kind == "truncated_normal") {
      only_fields(*t, {"distribution", "mean", "sd", "min", "max"}, src, key + ".");
      return Distribution::truncated_normal(need("mean"), need("sd"), need("min"), need("max"));
    }
    if (kind == "lognormal") {
      // Given as the variable's own mean and sd (a multiplier N(1, 0.1) reads the same way),
      // or as mu_log and sd_log of its logarithm.
      if (t->get("mu_log")) {
        only_fields(*t, {"distribution", "mu_log", "sd_log"}, src, key + ".");
        return Distribution::lognormal(need("mu_log"), need("sd_log"));
      }
      only_fields(*t, {"distribution", "mean", "sd"}, src, key + ".");
      return Distribution::lognormal_from_moments(need("mean"), need("sd"));
    }
    if (kind == "triangular") {
      only_fields(*t, {"distribution", "min", "mode", "max"}, src, key + ".");
      return Distribution::triangular(need("min"), need("mode"), need("max"));
    }
    throw InputError(
        src, line_of(*kind_node), key + ".distribution",
        "must be one of normal, uniform, truncated_normal, lognormal, triangular (got \"" + kind +
            "\")");
  } catch (const std::invalid_argument& e) {
    throw InputError(src, line, key, e.what());
  }
}

}  // namespace

MavStudy read_mav_study(const std::string& path) {
  return parse_mav_study(read_input_file(path, kMaxMavStudyBytes, "MAV study"), path);
}

MavStudy parse_mav_study(std::string_view toml_text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "",
                     std::string(e.description()));
  }
  MavStudy s = default_mav_study();
  s.source = path;
  UqAnalysisSettings& a = s.analysis;
  bool predicates_given = false, requirements_given = false;
  // "within = W" bands are relative to the nominal run, known only once [target] is read:
  // (predicate, condition, W) and (requirement, W), resolved after the loop.
  std::vector<std::tuple<size_t, size_t, double>> within_conditions;
  std::vector<std::pair<size_t, double>> within_requirements;
  const auto outputs = mav_output_variables();
  const auto inputs = mav_input_variables();
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    const int line = line_of(v);
    if (key == "samples") {
      s.samples = integer(v, path, key, 10, 10000000);
    } else if (key == "seed") {
      s.seed = static_cast<uint64_t>(integer(v, path, key, 0, INT64_MAX));
      a.seed = s.seed;
    } else if (key == "lhs") {
      const std::string m = text(v, path, key);
      if (m != "random" && m != "centred" && m != "centered")
        throw InputError(path, line, key, "must be random or centred");
      s.centred_lhs = m != "random";
    } else if (key == "sobol_n") {
      s.sobol_n = integer(v, path, key, 8, 1000000);
    } else if (key == "bootstrap") {
      a.bootstrap = static_cast<int>(integer(v, path, key, 0, 100000));
    } else if (key == "alpha") {
      a.alpha = number(v, path, key);
      if (!(a.alpha > 0 && a.alpha < 1)) throw InputError(path, line, key, "must be in (0, 1)");
    } else if (key == "trend_bins") {
      a.trend_bins = static_cast<int>(integer(v, path, key, 3, 100));
    } else if (key == "outputs") {
      const toml::array* arr = v.as_array();
      if (!arr || arr->empty())
        throw InputError(path, line, key, "must be a non-empty list of output names");
      a.outputs.clear();
      for (const toml::node& e : *arr) {
        const std::string name = text(e, path, key);
        const int idx = mav_output_index(name);
        if (idx < 0) throw InputError(path, line_of(e), key, "unknown output \"" + name + "\"");
        a.outputs.push_back(idx);
      }
    } else if (key == "target") {
      const toml::table* t = v.as_table();
      if (!t) throw InputError(path, line, key, "must be a table ([target])");
      only_fields(*t, {"altitude_km", "inclination_deg"}, path, "target.");
      if (const toml::node* n = t->get("altitude_km")) {
        const double h = number(*n, path, "target.altitude_km");
        if (!(h >= 150 && h <= 2000))
          throw InputError(path, line_of(*n), "target.altitude_km", "must be in [150, 2000] [km]");
        s.model.target_altitude = h * 1000.0;
      }
      if (const toml::node* n = t->get("inclination_deg")) {
        const double i = number(*n, path, "target.inclination_deg");
        // The launch azimuth asin(cos i / cos phi) needs |cos i| <= cos(latitude).
        if (!(std::abs(std::cos(i * kPi / 180)) <= std::cos(s.model.launch_latitude))) {
          throw InputError(path, line_of(*n), "target.inclination_deg",
                           "is not reachable from the launch latitude");
        }
        s.model.target_inclination = i * kPi / 180.0;
      }
    } else if (key == "inputs") {
      const toml::table* t = v.as_table();
      if (!t) throw InputError(path, line, key, "must be a table ([inputs])");
      for (const auto& [ik, iv] : *t) {
        const std::string name(ik.str());
        const int idx = mav_input_index(name);
        if (idx < 0)
          throw InputError(path, line_of(iv), "inputs." + name,
                           "unknown input (see `apsis mav inputs`)");
        s.inputs[idx] = read_distribution(iv, path, "inputs." + name);
      }
    } else if (key == "predicate") {
      const toml::array* arr = v.as_array();
      if (!arr) throw InputError(path, line, key, "must be an array of tables ([[predicate]])");
      if (!predicates_given) a.predicates.clear();
      predicates_given = true;
      for (const toml::node& e : *arr) {
        const toml::table* t = e.as_table();
        if (!t) throw InputError(path, line_of(e), key, "must be a table");
        UqPredicate p;
        for (const auto& [pk, pv] : *t) {
          const std::string f(pk.str());
          if (f == "name")
            p.name = text(pv, path, "predicate.name");
          else if (f == "description")
            p.description = text(pv, path, "predicate.description");
          else if (f == "require_nominal")
            p.require_nominal = boolean(pv, path, "predicate.require_nominal");
          else {
            const int idx = mav_output_index(f);
            if (idx < 0) throw InputError(path, line_of(pv), "predicate." + f, "unknown output");
            const toml::table* c = pv.as_table();
            if (!c)
              throw InputError(path, line_of(pv), "predicate." + f,
                               "must be { min = ..., max = ... }");
            only_fields(*c, {"min", "max", "within"}, path, "predicate." + f + ".");
            UqPredicate::Condition cond;
            cond.output = idx;
            if (const toml::node* n = c->get("within")) {
              const double w = number(*n, path, "predicate." + f + ".within");
              if (!(w > 0) || c->get("min") || c->get("max")) {
                throw InputError(path, line_of(*n), "predicate." + f + ".within",
                                 "must be positive and alone (no min/max)");
              }
              within_conditions.emplace_back(a.predicates.size(), p.conditions.size(), w);
            }
            if (const toml::node* n = c->get("min"))
              cond.min = number(*n, path, "predicate." + f + ".min");
            if (const toml::node* n = c->get("max"))
              cond.max = number(*n, path, "predicate." + f + ".max");
            if (!(cond.min < cond.max))
              throw InputError(path, line_of(pv), "predicate." + f, "min must be below max");
            p.conditions.push_back(cond);
          }
        }
        if (p.name.empty()) throw InputError(path, line_of(e), "predicate", "needs a name");
        a.predicates.push_back(p);
      }
    } else if (key == "requirement") {
      const toml::array* arr = v.as_array();
      if (!arr) throw InputError(path, line, key, "must be an array of tables ([[requirement]])");
      if (!requirements_given) a.requirements.clear();
      requirements_given = true;
      for (const toml::node& e : *arr) {
        const toml::table* t = e.as_table();
        if (!t) throw InputError(path, line_of(e), key, "must be a table");
        only_fields(*t, {"name", "input", "output", "min", "max", "within", "p_lo", "p_hi"}, path,
                    "requirement.");
        UqRequirement r;
        const toml::node* in = t->get("input");
        const toml::node* out = t->get("output");
        if (!in || !out) throw InputError(path, line_of(e), key, "needs input and output");
        r.input = mav_input_index(text(*in, path, "requirement.input"));
        if (r.input < 0) throw InputError(path, line_of(*in), "requirement.input", "unknown input");
        r.output = mav_output_index(text(*out, path, "requirement.output"));
        if (r.output < 0)
          throw InputError(path, line_of(*out), "requirement.output", "unknown output");
        if (const toml::node* n = t->get("within")) {
          const double w = number(*n, path, "requirement.within");
          if (!(w > 0) || t->get("min") || t->get("max")) {
            throw InputError(path, line_of(*n), "requirement.within",
                             "must be positive and alone (no min/max)");
          }
          within_requirements.emplace_back(a.requirements.size(), w);
          r.min = -1;
          r.max = 1;  // placeholders until the nominal is known
        }
        if (const toml::node* n = t->get("min")) r.min = number(*n, path, "requirement.min");
        if (const toml::node* n = t->get("max")) r.max = number(*n, path, "requirement.max");
        if (const toml::node* n = t->get("p_lo"))
          r.p_lo = number(*n, path, "requirement.p_lo") / 100.0;
        if (const toml::node* n = t->get("p_hi"))
          r.p_hi = number(*n, path, "requirement.p_hi") / 100.0;
        if (!(r.min < r.max)) throw InputError(path, line_of(e), key, "min must be below max");
        if (!(r.p_lo > 0 && r.p_lo < r.p_hi && r.p_hi < 1)) {
          throw InputError(path, line_of(e), key,
                           "p_lo and p_hi are percentages with 0 < p_lo < p_hi < 100");
        }
        r.name = t->get("name") ? text(*t->get("name"), path, "requirement.name")
                                : outputs[r.output].name + " requirement";
        a.requirements.push_back(r);
      }
    } else if (key == "tree") {
      const toml::table* t = v.as_table();
      if (!t) throw InputError(path, line, key, "must be a table ([tree])");
      only_fields(*t, {"max_depth", "min_leaf_fraction"}, path, "tree.");
      if (const toml::node* n = t->get("max_depth"))
        a.tree_depth = static_cast<int>(integer(*n, path, "tree.max_depth", 1, 8));
      if (const toml::node* n = t->get("min_leaf_fraction")) {
        a.tree_min_leaf_fraction = number(*n, path, "tree.min_leaf_fraction");
        if (!(a.tree_min_leaf_fraction > 0 && a.tree_min_leaf_fraction < 0.5)) {
          throw InputError(path, line_of(*n), "tree.min_leaf_fraction", "must be in (0, 0.5)");
        }
      }
    } else if (key == "pce") {
      const toml::table* t = v.as_table();
      if (!t) throw InputError(path, line, key, "must be a table ([pce])");
      only_fields(*t, {"enabled", "degree", "interaction"}, path, "pce.");
      if (const toml::node* n = t->get("enabled")) a.pce = boolean(*n, path, "pce.enabled");
      if (const toml::node* n = t->get("degree"))
        a.pce_degree = static_cast<int>(integer(*n, path, "pce.degree", 1, 6));
      if (const toml::node* n = t->get("interaction"))
        a.pce_interaction = static_cast<int>(integer(*n, path, "pce.interaction", 1, 6));
    } else {
      throw InputError(
          path, line, key,
          "unknown key (known: samples, seed, lhs, sobol_n, bootstrap, alpha, trend_bins, outputs, "
          "[target], [inputs], [[predicate]], [[requirement]], [tree], [pce])");
    }
  }
  (void)inputs;
  // The guidance aims so that the nominal ends on the (possibly changed) target; defaults
  // follow a changed target.
  s.model = calibrate_inclination_aim(s.model);
  if (!predicates_given || !requirements_given)
    set_default_orbit_checks(s, !predicates_given, !requirements_given);
  if (!within_conditions.empty() || !within_requirements.empty()) {
    const UqModel model = mav_uq_model(s.model);
    std::vector<double> x(model.inputs.size()), y(model.outputs.size());
    mav_inputs_to(MavInputs{}, x.data());
    model.evaluate(x.data(), y.data());
    for (const auto& [pi, ci, w] : within_conditions) {
      UqPredicate::Condition& c = a.predicates[pi].conditions[ci];
      c.min = y[c.output] - w;
      c.max = y[c.output] + w;
    }
    for (const auto& [ri, w] : within_requirements) {
      UqRequirement& r = a.requirements[ri];
      r.min = y[r.output] - w;
      r.max = y[r.output] + w;
    }
  }
  return s;
}

}  // namespace apsis::compute
