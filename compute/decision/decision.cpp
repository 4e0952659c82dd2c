#include "compute/decision/decision.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "compute/core/input_error.h"
#include "compute/core/number_format.h"
#include "compute/scaling/scaled_encounter.h"

namespace apsis::compute {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string pc_text(double pc, double log10_pc) { return format_probability(pc, log10_pc, 3); }
std::string pc_text(double pc) { return format_probability(pc, 3); }
std::string threshold_text(double t) { return format_number(t, 2, true); }
std::string k_text(double k) { return format_number(k, 3, false); }

// JSON has no NaN or infinity: such numbers become null.
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

void add_reasons(Decision& d) {
  const Assessment& a = d.assessment;
  const Thresholds& t = a.thresholds;
  const PcResult& pc = a.pc.at(a.decision_method);
  const std::string metric = "Pc (" + a.decision_method + ")";
  DecisionReason nominal{"pc", pc.pc, kNaN, "sets", ""};
  if (std::isnan(pc.pc)) {
    nominal.text = metric + " could not be computed, so the event cannot be cleared: red.";
  } else if (d.nominal_verdict == Verdict::red) {
    nominal.threshold = t.red;
    nominal.text = metric + " " + pc_text(pc.pc, pc.log10_pc) +
                   " is at or above the action threshold " + threshold_text(t.red) + ": red.";
  } else if (d.nominal_verdict == Verdict::yellow) {
    nominal.threshold = t.yellow;
    nominal.text = metric + " " + pc_text(pc.pc, pc.log10_pc) +
                   " lies between the watch threshold " + threshold_text(t.yellow) +
                   " and the action threshold " + threshold_text(t.red) +
                   ": yellow, ask for more tracking and follow the next CDMs.";
  } else {
    nominal.threshold = t.yellow;
    nominal.text = metric + " " + pc_text(pc.pc, pc.log10_pc) + " is below the watch threshold " +
                   threshold_text(t.yellow) + ": green.";
  }
  if (pc.covariance_repaired) nominal.text += " The covariance was repaired (see the warnings).";
  d.reasons.push_back(nominal);

  const KpKsMap& m = d.map;
  if (!d.scaled_decides) {
    d.reasons.push_back({"scaled_pc_not_deciding", m.box ? m.box->max.pc : m.d4.sup, kNaN,
                         "informs", d.scaled_note});
  } else if (m.box) {
    const double mx = m.box->max.pc;
    const Verdict vbox = verdict_for(mx, t);
    const std::string at = " at Kp " + k_text(m.box->max.kp) + ", Ks " + k_text(m.box->max.ks) +
                           " (" + d.box_source + ")";
    if (static_cast<int>(vbox) > static_cast<int>(d.verdict)) {
      const double thr = vbox == Verdict::red ? t.red : t.yellow;
      d.reasons.push_back({"pc_box_max", mx, thr, "raises",
                           "Raised to " + std::string(verdict_name(vbox)) +
                               " on the realistic box: Pc reaches " + pc_text(mx) + at +
                               ", at or above the " + (vbox == Verdict::red ? "action" : "watch") +
                               " threshold " + threshold_text(thr) + "."});
      d.verdict = vbox;
    } else {
      d.reasons.push_back({"pc_box_max", mx, kNaN, "keeps",
                           "Over the realistic box (" + d.box_source + ") Pc stays between " +
                               pc_text(m.box->min.pc) + " and " + pc_text(mx) +
                               ": the verdict stands."});
    }
  } else if (m.d4.diluted) {
    d.reasons.push_back(
        {"d4", m.d4.sup, m.d4.threshold, "informs",
         "Diluted: with smaller covariances Pc could reach " + pc_text(m.d4.sup) +
             " (the action threshold is " + threshold_text(m.d4.threshold) +
             "); no realistic box is known, so the verdict stays on the nominal Pc."});
  }
  if (d.history && d.history->trend.n >= 2) {
    d.reasons.push_back(
        {"trend", d.history->trend.slope, kNaN, "informs", d.history->trend.text + "."});
  }
}

// The trade space of a yellow or red event on the decision's own box and thresholds, and the
// reason that names the recommended burn (or says there is none).
void add_mitigation(Decision& d, const Conjunction& event, const DecisionOptions& opt) {
  TradeSpaceOptions to;
  to.lead_s = default_lead_grid(event, opt.mitigation_lead_nodes);
  to.dv_mps = default_dv_grid(opt.mitigation_max_dv_mps, opt.mitigation_dv_nodes_per_sign);
  to.max_dv_mps = opt.mitigation_max_dv_mps;
  to.t_post = opt.thresholds.post;
  to.box = d.map.box ? std::optional<RealisticBox>(d.map.box->box) : std::nullopt;
  to.box_source = d.box_source;
  try {
    d.mitigation = manoeuvre_trade_space(event, to);
  } catch (const InputError& e) {
    d.warnings.push_back(std::string("no manoeuvre trade space: ") + e.what());
    return;
  }
  TradeSpace& t = *d.mitigation;
  if (!d.scaled_decides) {
    t.warnings.push_back(
        "The trade space is of the 2-D Pc (foster), which does not decide this "
        "event (" +
        d.assessment.decision_method +
        "): its burns show the direction and size that clear the 2-D Pc, not a "
        "cleared " +
        d.assessment.decision_method + ".");
  }
  const double value = t.recommended ? t.recommended->pc_box : kNaN;
  std::string summary = t.summary;
  if (!d.scaled_decides) {
    // The trade space's sentence speaks of the 2-D Pc; the verdict's reason must not let it pass
    // for the deciding method's (TROPICS: "No burn needed: Pc' box is already 0" under a
    // hall3d Pc of 1.3e-6).
    const std::string& m = d.assessment.decision_method;
    const PcResult& deciding = d.assessment.pc.at(m);
    if (t.nominal_pc_box <= t.t_post) {
      summary = "No burn sized: the trade space's 2-D Pc (foster), box maximum " +
                format_probability(t.nominal_pc_box) +
                ", is already at or below the post-manoeuvre threshold " +
                format_probability(t.t_post) + ", but it does not decide this event; the " + m +
                " Pc " + format_probability(deciding.pc, deciding.log10_pc) +
                (deciding.pc <= t.t_post ? " is at or below it too."
                                         : " is above it: size a burn on " + m + ".");
    } else {
      summary += " Sized on the 2-D Pc (foster), which does not decide this event (" + m + ").";
    }
    t.summary = summary;  // the briefing's mitigation page says the same
  }
  // A yellow event is watched, not manoeuvred: its trade space is what a red one would need.
  d.reasons.push_back({"mitigation", value, t.t_post, "informs",
                       d.verdict == Verdict::red ? summary : "Should it turn red: " + summary});
}

nlohmann::json realism_json(const RealisticBoxResult& r) {
  nlohmann::json j = {{"source", r.source}, {"notes", r.notes}};
  j["primary"] = r.primary ? to_json(*r.primary) : nlohmann::json();
  j["secondary"] = r.secondary ? to_json(*r.secondary) : nlohmann::json();
  if (r.box) {
    j["box"] = {{"kp", {r.box->kp_lo, r.box->kp_hi}}, {"ks", {r.box->ks_lo, r.box->ks_hi}}};
  } else {
    j["box"] = nullptr;
  }
  return j;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// One object's MANEUVERABLE (YES, NO or N/A in CDM 508.0-B-1) as words.
std::string manoeuvre_phrase(const std::string& value) {
  const std::string v = upper(value);
  if (v == "YES") return "can manoeuvre";
  if (v == "NO") return "cannot manoeuvre";
  if (v == "N/A") return "has no manoeuvre capability stated (N/A)";
  if (v.empty()) return "has no MANEUVERABLE in the CDM";
  return "has MANEUVERABLE = " + value;
}

EventFacts event_facts(const Conjunction& event, const std::optional<EventHistory>& history,
                       const DecisionOptions& opt) {
  EventFacts f;
  f.as_of = event.creation_date;
  f.as_of_source = "the CDM's CREATION_DATE";
  int count = 1;
  if (history) {
    bool decided_in_history = false;
    for (const HistoryEntry& h : history->entries) {
      if (h.creation_date == event.creation_date && h.message_id == event.message_id) {
        decided_in_history = true;
      } else if (f.as_of < h.creation_date) {
        f.as_of = h.creation_date;
        f.as_of_source = "the event's latest CDM";
      }
    }
    count = static_cast<int>(history->entries.size()) + (decided_in_history ? 0 : 1);
  }
  if (opt.as_of) {
    f.as_of = *opt.as_of;
    f.as_of_source = opt.as_of_source;
  }
  f.cdm_count = count;
  f.time_to_tca_s = event.tca.seconds_since(f.as_of);
  f.cdm_age_s = f.as_of.seconds_since(event.creation_date);
  if (const Cdm* cdm = event.cdm.get()) {
    f.screen_volume_frame = cdm->screen_volume_frame;
    f.screen_volume_shape = cdm->screen_volume_shape;
    f.screen_volume_m = cdm->screen_volume;
    f.start_screen_period = cdm->start_screen_period;
    f.stop_screen_period = cdm->stop_screen_period;
    f.screen_entry_time = cdm->screen_entry_time;
    f.screen_exit_time = cdm->screen_exit_time;
    auto scan = [&](const std::vector<CdmComment>& comments) {
      for (const CdmComment& c : comments) {
        if (upper(c.text).find("EMERGENCY") == std::string::npos) continue;
        std::string t = c.text;
        t.erase(0, t.find_first_not_of(" \t"));
        t.erase(t.find_last_not_of(" \t") + 1);
        f.emergency_comments.push_back("line " + std::to_string(c.line) + ": " + t);
      }
    };
    scan(cdm->header_comments);
    scan(cdm->relative_comments);
    for (const CdmObject& o : cdm->objects) scan(o.comments);
  }
  f.maneuverable_text = "Primary " + manoeuvre_phrase(event.primary.maneuverable) + "; secondary " +
                        manoeuvre_phrase(event.secondary.maneuverable) + ".";
  if (upper(event.primary.maneuverable) == "YES" && upper(event.secondary.maneuverable) == "YES") {
    f.maneuverable_text += " Both can: agree with the other operator who moves.";
  }
  return f;
}

ObjectMass mass_of(const Conjunction& event, int index, const std::optional<double>& given,
                   const char* option) {
  if (given) return {given, option};
  if (event.cdm && event.cdm->objects[index].mass &&
      std::isfinite(*event.cdm->objects[index].mass)) {
    return {event.cdm->objects[index].mass,
            std::string("CDM MASS (") + (index == 0 ? "OBJECT1" : "OBJECT2") + ")"};
  }
  return {};
}

nlohmann::json epoch_or_null(const std::optional<Epoch>& e) {
  return e ? nlohmann::json(e->iso(3)) : nlohmann::json();
}

nlohmann::json facts_json(const EventFacts& f) {
  nlohmann::json volume;
  if (f.screen_volume_m) {
    volume = {(*f.screen_volume_m)(0), (*f.screen_volume_m)(1), (*f.screen_volume_m)(2)};
  }
  return {{"as_of", f.as_of.iso(3)},
          {"as_of_source", f.as_of_source},
          {"time_to_tca_s", f.time_to_tca_s},
          {"cdm_age_s", f.cdm_age_s},
          {"cdm_count", f.cdm_count},
          {"screen_volume_frame", f.screen_volume_frame},
          {"screen_volume_shape", f.screen_volume_shape},
          {"screen_volume_m", volume},
          {"start_screen_period", epoch_or_null(f.start_screen_period)},
          {"stop_screen_period", epoch_or_null(f.stop_screen_period)},
          {"screen_entry_time", epoch_or_null(f.screen_entry_time)},
          {"screen_exit_time", epoch_or_null(f.screen_exit_time)},
          {"emergency_comments", f.emergency_comments},
          {"maneuverable_text", f.maneuverable_text}};
}

}  // namespace

ScaleCurves scale_curves(const ScaledEncounter& enc, double k_lo, double k_hi, int n) {
  if (!(k_lo > 0 && k_hi > k_lo && n >= 2)) throw InputError("scale_curves: bad K range");
  ScaleCurves c;
  for (int i = 0; i < n; ++i) {
    const double k = k_lo * std::pow(k_hi / k_lo, static_cast<double>(i) / (n - 1));
    c.k.push_back(k);
    c.pc_combined.push_back(scaled_pc(enc, k, k).pc);
    c.pc_primary.push_back(scaled_pc(enc, k, 1).pc);
    c.pc_secondary.push_back(scaled_pc(enc, 1, k).pc);
  }
  return c;
}

Decision decide(const Conjunction& event, const DecisionOptions& opt) {
  Decision d;
  d.assessment = assess(event, opt.thresholds, opt.assess);
  const Assessment& a = d.assessment;
  d.warnings = a.warnings;
  d.nominal_verdict = a.verdict;
  d.verdict = a.verdict;

  KpKsMapOptions mo;
  mo.threshold = opt.thresholds.red;
  const std::vector<Conjunction>& history = opt.history;
  EventBox eb = event_box(event, history);
  mo.box = eb.box;
  d.box_source = eb.source;
  d.realism = std::move(eb.realism);
  for (auto& n : eb.notes) d.warnings.push_back(std::move(n));
  const ScaledEncounter enc = make_scaled_encounter(event);
  d.map = kp_ks_map(enc, mo);
  d.curves = scale_curves(enc);

  if (history.size() >= 2) {
    HistoryOptions ho;
    // Each CDM's box maximum from the CDMs created up to it (the box the analyst had then),
    // never from later ones; with too few CDMs for a realism test, the event's own box.
    if (d.realism) {
      ho.box_from_series = true;
    } else {
      ho.box = mo.box;
    }
    for (auto& g : group_into_events(history, ho)) {
      if (g.primary == event.primary.designator && g.secondary == event.secondary.designator &&
          std::fabs(g.tca.seconds_since(event.tca)) < ho.tca_window_s) {
        d.history = std::move(g);
        break;
      }
    }
    if (!d.history) {
      d.warnings.push_back("none of the " + std::to_string(history.size()) +
                           " history CDMs is of this event (object pair and TCA): no history");
    }
  }

  d.facts = event_facts(event, d.history, opt);
  if (event.cdm) {
    for (int i = 0; i < 2; ++i) d.od_quality[i] = assess_od_quality(*event.cdm, i);
  }
  d.consequence = collision_consequence(
      mass_of(event, 0, opt.mass_primary_kg, "--mass-primary"),
      mass_of(event, 1, opt.mass_secondary_kg, "--mass-secondary"), a.encounter.relative_speed_mps);

  d.scaled_decides = a.decision_method == "foster";

  if (!d.scaled_decides) {
    d.scaled_note =
        "The scaled Pc is of the 2-D Pc (foster), which does not decide this event: "
        "the usage checks chose " +
        a.decision_method +
        ", so the map and the realistic box are shown but not used for the verdict.";
  }
  add_reasons(d);
  if (opt.mitigation && d.verdict != Verdict::green) add_mitigation(d, event, opt);
  return d;
}

nlohmann::json to_json(const Decision& d) {
  nlohmann::json a = to_json(d.assessment);
  a["methods"] = d.assessment.methods;
  nlohmann::json curves = {{"k", d.curves.k},
                           {"pc_combined", d.curves.pc_combined},
                           {"pc_primary", d.curves.pc_primary},
                           {"pc_secondary", d.curves.pc_secondary}};
  nlohmann::json reasons = nlohmann::json::array();
  for (const DecisionReason& r : d.reasons) {
    reasons.push_back({{"metric", r.metric},
                       {"value", number(r.value)},
                       {"threshold", number(r.threshold)},
                       {"effect", r.effect},
                       {"text", r.text}});
  }
  nlohmann::json od = {{"primary", nullptr}, {"secondary", nullptr}};
  if (d.od_quality[0]) od["primary"] = to_json(*d.od_quality[0]);
  if (d.od_quality[1]) od["secondary"] = to_json(*d.od_quality[1]);
  return {{"schema_version", d.schema_version},
          {"assessment", a},
          {"facts", facts_json(d.facts)},
          {"od_quality", od},
          {"consequence", to_json(d.consequence)},
          {"scaled",
           {{"method", "foster"},
            {"decides", d.scaled_decides},
            {"note", d.scaled_note},
            {"box_source", d.box_source},
            {"map", to_json(d.map)},
            {"curves", curves}}},
          {"realism", d.realism ? realism_json(*d.realism) : nlohmann::json()},
          {"mitigation", d.mitigation ? to_json(*d.mitigation) : nlohmann::json()},
          {"history", d.history ? to_json(*d.history) : nlohmann::json()},
          {"verdict",
           {{"level", verdict_name(d.verdict)},
            {"nominal", verdict_name(d.nominal_verdict)},
            {"method", d.assessment.decision_method},
            {"thresholds",
             {{"yellow", d.assessment.thresholds.yellow},
              {"red", d.assessment.thresholds.red},
              {"post", d.assessment.thresholds.post},
              {"screen", d.assessment.thresholds.screen}}},
            {"reasons", reasons}}},
          {"warnings", d.warnings}};
}

}  // namespace apsis::compute
