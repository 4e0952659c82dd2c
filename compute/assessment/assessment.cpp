#include "compute/assessment/assessment.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "compute/core/input_error.h"
#include "compute/pc/foster.h"

namespace apsis::compute {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::green:
      return "green";
    case Verdict::yellow:
      return "yellow";
    case Verdict::red:
      return "red";
  }
  return "?";
}

Verdict verdict_for(double pc, const Thresholds& t) {
  if (!(pc < t.red)) return Verdict::red;  // includes NaN
  if (pc >= t.yellow) return Verdict::yellow;
  return Verdict::green;
}

const std::vector<std::string>& fast_pc_methods() {
  static const std::vector<std::string> names = {
      "foster",   "elrod",        "alfano2005",      "chan1997", "patera2005",
      "laas2015", "alfriend1999", "alfriend1999max", "square",   "plausibility"};
  return names;
}

Assessment assess(const Conjunction& c, const Thresholds& t, const AssessOptions& opt) {
  Assessment a;
  a.conjunction = c;
  a.thresholds = t;
  a.encounter = make_encounter(c);
  a.input = pc_input(c, a.encounter);
  a.warnings = c.warnings;
  for (const auto& w : a.encounter.warnings) a.warnings.push_back(w);

  std::vector<const PcMethod*> todo;
  auto want = [&](const PcMethod* m) {
    if (std::find(todo.begin(), todo.end(), m) == todo.end()) todo.push_back(m);
  };
  want(find_pc_method("foster"));
  for (const std::string& name : opt.methods) {
    if (name == "all") {
      for (const PcMethod* m : pc_methods()) want(m);
      continue;
    }
    if (name == "fast") {
      for (const std::string& f : fast_pc_methods()) want(find_pc_method(f));
      continue;
    }
    const PcMethod* m = find_pc_method(name);
    if (!m) {
      std::string known;
      for (const PcMethod* k : pc_methods()) known += (known.empty() ? "" : ", ") + k->name();
      throw InputError("--method: unknown method '" + name + "' (known: " + known + ", fast, all)");
    }
    want(m);
  }
  auto run = [&](const PcMethod* m) {
    if (a.pc.count(m->name())) return;
    PcOptions po = opt.pc;
    // Monte Carlo sample sizes from the best estimate so far: the 3-D Nc when it is there.
    if (po.pc_hint <= 0 && a.pc.count("hall3d") && a.pc.count("foster")) {
      po.pc_hint = std::max(a.pc.at("hall3d").pc, a.pc.at("foster").pc);
    }
    PcResult r = m->compute(a.input, po);
    r.method = m->name();
    for (const auto& w : r.warnings) {
      // The clipping warning is already there from the geometry.
      if (a.encounter.covariance_repaired && w.find("clipped") != std::string::npos) continue;
      // The same warning from several methods is said once, naming them all.
      bool merged = false;
      for (auto& seen : a.warnings) {
        const size_t colon = seen.find(": ");
        if (colon != std::string::npos && seen.compare(colon + 2, std::string::npos, w) == 0 &&
            seen.find('/') == std::string::npos && seen.find(' ') > colon) {
          seen.insert(colon, ", " + m->name());
          merged = true;
          break;
        }
      }
      if (!merged) a.warnings.push_back(m->name() + ": " + w);
    }
    a.methods.push_back(m->name());
    a.pc[m->name()] = std::move(r);
  };
  // Registry order whatever the order asked: the analytic methods (hall3d among them) run
  // before the Monte Carlo ones, whose sample sizes use the 3-D Nc when it is there.
  const auto& registry = pc_methods();
  std::sort(todo.begin(), todo.end(), [&](const PcMethod* x, const PcMethod* y) {
    return std::find(registry.begin(), registry.end(), x) <
           std::find(registry.begin(), registry.end(), y);
  });
  for (const PcMethod* m : todo) run(m);
  const double pc2d = a.pc.at("foster").pc;
  a.usage = check_usage(a.input, pc2d, a.pc.count("hall3d") ? a.pc.at("hall3d").pc : -1.0);
  // Escalate as CARA's multistep does: 2-D Pc, then 3-D Nc, then the two-body Monte Carlo.
  for (int step = 0; step < 2 && opt.escalate && !a.pc.count(a.usage.recommended_method); ++step) {
    const PcMethod* m = find_pc_method(a.usage.recommended_method);
    if (!m) break;
    run(m);
    if (m->name() == "hall3d") a.usage = check_usage(a.input, pc2d, a.pc.at("hall3d").pc);
  }
  a.decision_method =
      a.pc.count(a.usage.recommended_method) ? a.usage.recommended_method : std::string("foster");
  a.verdict = verdict_for(a.pc.at(a.decision_method).pc, t);
  return a;
}

namespace {
nlohmann::json vec(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json rtn(const Vector3d& v) { return {{"r", v.x()}, {"t", v.y()}, {"n", v.z()}}; }
// JSON has no NaN or infinity: such numbers become null.
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json object_json(const ConjunctionObject& o) {
  return {
      {"name", o.name},
      {"designator", o.designator},
      {"international_designator", o.international_designator},
      {"object_type", o.object_type},
      {"maneuverable", o.maneuverable},
      {"covariance_method", o.covariance_method},
      {"ref_frame", o.ref_frame},
      {"r_eci_m", vec(o.r_eci)},
      {"v_eci_mps", vec(o.v_eci)},
      {"sigma_rtn_m", rtn(o.cov_rtn.diagonal().head<3>().cwiseMax(0).cwiseSqrt())},
      // The whole position block, for the briefing's encounter close-up (its ellipsoids).
      {"position_cov_rtn_m2",
       {vec(o.cov_rtn.block<1, 3>(0, 0).transpose()), vec(o.cov_rtn.block<1, 3>(1, 0).transpose()),
        vec(o.cov_rtn.block<1, 3>(2, 0).transpose())}}};
}
}  // namespace

nlohmann::json to_json(const Assessment& a) {
  const Conjunction& c = a.conjunction;
  const Encounter& e = a.encounter;
  const double foster = a.pc.at("foster").pc;
  nlohmann::json pc = nlohmann::json::object(), log10 = nlohmann::json::object(),
                 err = nlohmann::json::object(), intervals = nlohmann::json::object(),
                 bounds = nlohmann::json::object(), details = nlohmann::json::object();
  for (const std::string& name : a.methods) {
    const PcResult& r = a.pc.at(name);
    pc[name] = number(r.pc);
    log10[name] = number(r.log10_pc);
    err[name] = number(r.abs_error);
    if (r.interval) intervals[name] = {number(r.interval->lo), number(r.interval->hi)};
    if (r.lower_bound || r.upper_bound) {
      bounds[name] = {r.lower_bound ? number(*r.lower_bound) : nlohmann::json(),
                      r.upper_bound ? number(*r.upper_bound) : nlohmann::json()};
    }
    nlohmann::json d = {
        {"description", find_pc_method(name) ? find_pc_method(name)->description() : ""},
        {"log10_pc", number(r.log10_pc)},
        {"abs_error", number(r.abs_error)},
        {"relative_to_foster", foster > 0 ? number(r.pc / foster - 1) : nlohmann::json()},
        {"covariance_repaired", r.covariance_repaired},
        {"warnings", r.warnings}};
    if (r.terms) d["terms"] = r.terms;
    if (r.samples) {
      d["samples"] = r.samples;
      d["hits"] = r.hits;
    }
    if (r.interval) d["interval_kind"] = r.interval->kind;
    details[name] = d;
  }
  nlohmann::json flags = nlohmann::json::object();
  for (const UsageFlag& f : a.usage.flags) {
    flags[f.name] = {
        {"raised", f.raised}, {"value", number(f.value)}, {"limit", f.limit}, {"note", f.note}};
  }
  nlohmann::json j = {
      {"source", c.source},
      {"message_id", c.message_id},
      {"originator", c.originator},
      {"creation_date", c.creation_date.iso(3)},
      {"tca", c.tca.iso(3)},
      {"primary", object_json(c.primary)},
      {"secondary", object_json(c.secondary)},
      {"inertial_frame", c.inertial_frame},
      {"miss_distance_m", e.miss_distance_m},
      {"miss_rtn_m", rtn(e.miss_rtn)},
      {"miss_projected_m", e.miss_projected_m},
      {"tca_offset_s", e.tca_offset_s},
      {"relative_speed_mps", e.relative_speed_mps},
      {"crossing_angle_deg", e.crossing_angle_rad * 180.0 / 3.14159265358979323846},
      {"hbr_m", c.hbr_m},
      {"hbr_source", c.hbr_source},
      {"mahalanobis", number(e.mahalanobis)},
      {"covariance_repaired", e.covariance_repaired},
      {"encounter_plane",
       {{"miss_m", {e.plane.miss.x(), e.plane.miss.y()}},
        {"cov_m2",
         {{e.cov_plane_used(0, 0), e.cov_plane_used(0, 1)},
          {e.cov_plane_used(1, 0), e.cov_plane_used(1, 1)}}}}},
      {"pc", pc},
      {"log10_pc", log10},
      {"pc_abs_error", err},
      {"pc_interval", intervals},
      {"pc_bounds", bounds},
      {"pc_details", details},
      {"flags", flags},
      {"pc2d_valid", a.usage.pc2d_valid},
      {"recommended_method", a.usage.recommended_method},
      {"recommendation_reason", a.usage.reason},
      {"conjunction_bounds_s", {number(a.usage.t_begin_s), number(a.usage.t_end_s)}},
      {"decision_method", a.decision_method},
      {"thresholds",
       {{"yellow", a.thresholds.yellow},
        {"red", a.thresholds.red},
        {"post", a.thresholds.post},
        {"screen", a.thresholds.screen}}},
      {"verdict", verdict_name(a.verdict)},
      {"cdm_pc", c.cdm_pc ? nlohmann::json(*c.cdm_pc) : nlohmann::json()},
      {"cdm_pc_method", c.cdm_pc_method},
      {"cdm_miss_distance_m", c.cdm_miss_distance_m},
      {"warnings", a.warnings},
  };
  return j;
}

}  // namespace apsis::compute
