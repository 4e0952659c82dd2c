#include "compute/assessment/assessment.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "compute/pc/foster.h"

namespace apsis::compute {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::green: return "green";
    case Verdict::yellow: return "yellow";
    case Verdict::red: return "red";
  }
  return "?";
}

Verdict verdict_for(double pc, const Thresholds& t) {
  if (!(pc < t.red)) return Verdict::red;  // includes NaN
  if (pc >= t.yellow) return Verdict::yellow;
  return Verdict::green;
}

Assessment assess(const Conjunction& c, const Thresholds& t) {
  Assessment a;
  a.conjunction = c;
  a.thresholds = t;
  a.encounter = make_encounter(c);
  a.pc["foster"] = pc_foster(a.encounter.plane, c.hbr_m);
  a.warnings = c.warnings;
  for (const auto& w : a.encounter.warnings) a.warnings.push_back(w);
  a.verdict = verdict_for(a.pc.at(a.decision_method).pc, t);
  return a;
}

namespace {
nlohmann::json vec(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json rtn(const Vector3d& v) { return {{"r", v.x()}, {"t", v.y()}, {"n", v.z()}}; }
// JSON has no NaN or infinity: such numbers become null.
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json object_json(const ConjunctionObject& o) {
  return {{"name", o.name},
          {"designator", o.designator},
          {"international_designator", o.international_designator},
          {"object_type", o.object_type},
          {"maneuverable", o.maneuverable},
          {"covariance_method", o.covariance_method},
          {"ref_frame", o.ref_frame},
          {"r_eci_m", vec(o.r_eci)},
          {"v_eci_mps", vec(o.v_eci)},
          {"sigma_rtn_m", rtn(o.cov_rtn.diagonal().head<3>().cwiseMax(0).cwiseSqrt())}};
}
}  // namespace

nlohmann::json to_json(const Assessment& a) {
  const Conjunction& c = a.conjunction;
  const Encounter& e = a.encounter;
  nlohmann::json pc = nlohmann::json::object(), log10 = nlohmann::json::object(),
                 err = nlohmann::json::object();
  for (const auto& [name, r] : a.pc) {
    pc[name] = number(r.pc);
    log10[name] = number(r.log10_pc);
    err[name] = number(r.abs_error);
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
      {"decision_method", a.decision_method},
      {"thresholds", {{"yellow", a.thresholds.yellow}, {"red", a.thresholds.red}}},
      {"verdict", verdict_name(a.verdict)},
      {"cdm_pc", c.cdm_pc ? nlohmann::json(*c.cdm_pc) : nlohmann::json()},
      {"cdm_pc_method", c.cdm_pc_method},
      {"cdm_miss_distance_m", c.cdm_miss_distance_m},
      {"warnings", a.warnings},
  };
  return j;
}

}  // namespace apsis::compute
