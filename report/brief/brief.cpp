#include "report/brief/brief.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <set>
#include <sstream>

#include "compute/core/input_error.h"
#include "compute/core/number_format.h"
#include "compute/core/read_file.h"
#include "compute/frames/rtn.h"
#include "compute/pc/pc_method.h"
#include "compute/time/epoch.h"
#include "render/context/render_thread.h"
#include "render/scene/flat_batch.h"
#include "render/scene/lit_program.h"
#include "render/views/encounter_view.h"
#include "render/views/orbits_view.h"
#include "render/views/ric_view.h"
#include "report/brief/json_read.h"
#include "report/brief/manoeuvre_figures.h"
#include "report/brief/scaled_pc_figures.h"
#include "report/pdf/pdf_document.h"
#include "report/plot/encounter_labels.h"
#include "report/plot/encounter_plane_plot.h"
#include "report/plot/figure.h"
#include "report/plot/orbits_labels.h"
#include "report/plot/ticks.h"
#include "report/template/mustache_fill.h"
#include "report/template/report_pipeline.h"

#ifndef APSIS_VERSION
#define APSIS_VERSION "0.0.0"
#endif

namespace apsis::report {

namespace {

using nlohmann::json;

// The plots are drawn 250 pt wide and laid out at about 200 pt: 3 px a point rasterises them at
// 270-360 dpi on the page, sharp in print, at 56 % of the pixels of 4 px a point (whose
// compression was a quarter of a briefing's time).
constexpr double kPlotScale = 3.0;

std::string num(double x, int sig = 3) { return format_number(x, sig, true); }

// Speeds and angles: one decimal, but three significant digits when small (GEO encounters
// at cm/s).
std::string value(double x) { return std::fabs(x) >= 100 ? fixed(x, 1) : num(x, 3); }

std::string probability(const json& p, const json& log10_p, int sig = 3) {
  const double v = number_or_nan(p);
  double l = number_or_nan(log10_p);
  if (std::isnan(l) && v == 0) l = -INFINITY;  // an exact zero: JSON wrote its -inf as null
  if (std::isnan(l) && v > 0) l = std::log10(v);
  return format_probability(v, l, sig);
}
std::string probability(double p, int sig = 3) { return format_probability(p, sig); }

// The decision JSON's key, or an InputError naming the file and the key.
const json& at(const json& j, const char* key, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(source, 0, key, "missing in the decision JSON");
  return *it;
}

compute::Epoch epoch_at(const json& j, const char* key, const std::string& source) {
  std::string why;
  const auto e = compute::parse_epoch(at(j, key, source).get<std::string>(), &why);
  if (!e) throw InputError(source, 0, key, "not a date: " + why);
  return *e;
}

json object_fields(const json& o) {
  const json& s = o.at("sigma_rtn_m");
  auto given = [&](const char* k) {
    const std::string v = text_at(o, k);
    return v.empty() ? std::string("not given") : v;
  };
  return {{"name", text_at(o, "name")},
          {"designator", text_at(o, "designator")},
          {"international_designator", text_at(o, "international_designator")},
          {"object_type", given("object_type")},
          {"maneuverable", given("maneuverable")},
          {"covariance_method", text_at(o, "covariance_method")},
          {"sigma_r", fixed(number_at(s, "r"), 1)},
          {"sigma_t", fixed(number_at(s, "t"), 1)},
          {"sigma_n", fixed(number_at(s, "n"), 1)}};
}

compute::CartesianState state_of(const json& o) {
  const std::vector<double> r = numbers_of_count(o.at("r_eci_m"), 3),
                            v = numbers_of_count(o.at("v_eci_mps"), 3);
  return {compute::Vector3d(r.at(0), r.at(1), r.at(2)),
          compute::Vector3d(v.at(0), v.at(1), v.at(2))};
}

render::OrbitsViewInput orbits_view_input(const json& a, const compute::Epoch& tca) {
  return {tca, state_of(a.at("primary")), state_of(a.at("secondary"))};
}

// The orbits view with its labels (report/plot/orbits_labels.h): the objects' names in a
// legend and "TCA" by the marker; the page gives the title.
FigureImage orbits_figure(const render::ViewResult& view, const json& a,
                          const compute::Epoch& tca) {
  const LabelledView fig = label_orbits_view(
      view, {"", text_at(a.at("primary"), "name"), text_at(a.at("secondary"), "name"), tca}, 250);
  // A photograph of the globe: JPEG (quality 92, 4:4:4) instead of the PDF's deflate, which
  // took 160 ms for these 800 x 800 pixels (level 6; the plots, mostly flat colour, take 20-60).
  FigureImage out;
  out.aspect = fig.height_pt / fig.width_pt;
  out.jpeg = render::encode_jpeg(fig.image);
  out.width_weight = 0.62;  // the smaller picture, beside the two encounter figures
  return out;
}

// An object's position covariance, inertial [m^2], from its RTN block in the decision JSON
// (sigma_rtn_m's diagonal when a decision JSON of an earlier apsis has no block).
Eigen::Matrix3d position_cov_eci(const json& o, const compute::CartesianState& s) {
  Eigen::Matrix3d rtn = Eigen::Matrix3d::Zero();
  if (o.contains("position_cov_rtn_m2")) {
    const json& c = o.at("position_cov_rtn_m2");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rtn(i, j) = c.at(i).at(j).get<double>();
  } else {
    const json& sg = o.at("sigma_rtn_m");
    rtn.diagonal() << std::pow(number_at(sg, "r"), 2), std::pow(number_at(sg, "t"), 2),
        std::pow(number_at(sg, "n"), 2);
  }
  const Eigen::Matrix3d m = compute::rtn_to_inertial(s.r, s.v);
  return m * rtn * m.transpose();
}

// Both objects at TCA with their covariances, as the 3-D views take them.
render::EncounterViewInput encounter_view_input(const json& a, const BriefOptions& opt) {
  render::EncounterViewInput in;
  const json& p = a.at("primary");
  const json& s = a.at("secondary");
  in.primary = state_of(p);
  in.secondary = state_of(s);
  in.primary_cov = position_cov_eci(p, in.primary);
  in.secondary_cov = position_cov_eci(s, in.secondary);
  in.hbr_m = number_at(a, "hbr_m");
  in.primary_type = text_at(p, "object_type");
  in.secondary_type = text_at(s, "object_type");
  in.primary_model = opt.model_primary;
  in.secondary_model = opt.model_secondary;
  return in;
}

// The 3-D view beside the encounter plane: the close-up at TCA (render/views/encounter_view.h)
// for a short encounter, the RIC view's relative track (render/views/ric_view.h) for a slow,
// long one (render::encounter_shape), with its legend and labels.
FigureImage encounter_figure(const render::ViewResult& view, const json& a,
                             const render::EncounterShape& shape) {
  const LabelledView fig = label_encounter_view(
      view,
      {"", text_at(a.at("primary"), "name"), text_at(a.at("secondary"), "name"),
       shape.ric_view ? EncounterLabels::Kind::ric : EncounterLabels::Kind::encounter},
      250);
  FigureImage out;
  out.aspect = fig.height_pt / fig.width_pt;
  out.jpeg = render::encode_jpeg(fig.image);
  return out;
}

// Both 3-D views of a briefing, each drawn and labelled on a render lane of its own (two cores
// compile their shader variants at once, and the labels and JPEG encoding are off this
// thread's path too): the orbits and, beside the encounter plane, the close-up or the RIC view.
// The render lanes of the two views (render::this_thread_render_thread): prepare_brief_rendering
// builds on each what its view will use.
constexpr int kOrbitsLane = 0, kEncounterLane = 1;

struct DrawnView {
  FigureImage figure;
  std::vector<std::string> warnings;
  double ric_ellipsoid_step_s = 0;  // render::ViewResult's: the RIC view's 3-sigma region
};
struct BriefViews {
  // A briefing left on an exception (a key missing from the decision JSON) skips its views
  // that have not started, so that the lanes do not draw them ahead of the next briefing's: in
  // one process laying out 569 fuzzed decisions, one briefing waited 58 s for the views that
  // malformed ones before it had left.
  render::RenderTasks tasks;
  std::future<DrawnView> orbits, encounter;
};

BriefViews render_brief_views(const json& a, const compute::Epoch& tca,
                              const render::EncounterViewInput& encounter,
                              const render::EncounterShape& shape, const BriefOptions& opt) {
  // Everything by value: a task may outlive this frame when the caller throws.
  BriefViews v;
  v.orbits = v.tasks.run(render::this_thread_render_thread(kOrbitsLane),
                         [in = orbits_view_input(a, tca), labels = a, tca, opt] {
                           render::ViewOptions vo;
                           vo.width = opt.render_width;
                           vo.height = opt.render_height;
                           const render::ViewResult view = render::render_orbits_view(
                               render::thread_offscreen_context(opt.gl), in, vo);
                           return DrawnView{orbits_figure(view, labels, tca), view.warnings};
                         });
  v.encounter = v.tasks.run(
      render::this_thread_render_thread(kEncounterLane), [encounter, shape, labels = a, opt] {
        render::ViewOptions vo;
        vo.width = opt.encounter_width;
        vo.height = opt.encounter_height;
        render::GlContext& gl = render::thread_offscreen_context(opt.gl);
        const render::ViewResult view = shape.ric_view
                                            ? render::render_ric_view(gl, encounter, vo)
                                            : render::render_encounter_view(gl, encounter, vo);
        return DrawnView{encounter_figure(view, labels, shape), view.warnings,
                         view.ric_ellipsoid_step_s};
      });
  return v;
}

// Which 3-D view the first page shows, and why, in one sentence with the measured bend.
json scene_fields(const render::EncounterShape& shape, double ric_ellipsoid_step_s) {
  const std::string bend = format_number(shape.bend_sigma, 2, true) + " \u03c3";
  const std::string lasts = num(shape.duration_s, 3) + " s";
  const std::string cut = format_number(render::kRicViewBendSigma, 1, false) + " \u03c3";
  // Two-body, inertial, over Coppola's 3-sigma bounds: render/views/ric_view.h.
  std::string text;
  if (shape.ric_view) {
    text =
        "3-D view: the relative track in the primary's RIC frame, as the encounter is slow "
        "and long: over the " +
        lasts + " the secondary spends within 3 \u03c3 of the disk its track bends " + bend +
        " from the straight line the 2-D Pc assumes (the RIC view from " + cut + ").";
  } else {
    text = "3-D view: the close-up at TCA, as the encounter is short: over the " + lasts +
           " the secondary spends within 3 \u03c3 of the disk its track stays within " + bend +
           " of a straight line (the RIC view from " + cut + ").";
  }
  return {{"ric", shape.ric_view},
          {"text", text},
          {"ric_region", ric_region_text(ric_ellipsoid_step_s)},
          {"bend_sigma", shape.bend_sigma},
          {"duration_s", shape.duration_s}};
}

json scaled_fields(const json& d) {
  const json& sc = d.at("scaled");
  const json& m = sc.at("map");
  auto p = [](const json& v) { return probability(number_or_nan(v)); };
  auto k = [](const json& v) { return format_number(number_or_nan(v), 3, false); };
  // A maximum found at the edge of the K search (Pc still rising outward) is not a maximum:
  // the value is a lower bound of it, and the row says so.
  auto at_edge = [](const json& r) { return r.value("at_bound", false); };
  auto max_pc = [&](const json& r) {
    return (at_edge(r) ? std::string(compute::kGreaterEqual) + " " : std::string()) +
           p(r.at("pc_max"));
  };
  const char* d3_text[] = {"not diluted", "secondary diluted", "primary diluted", "both diluted"};
  const long long code = integer_at(m.at("d3"), "code", 0, 11);
  const int d3_index = code == 1 ? 1 : code == 10 ? 2 : code == 11 ? 3 : 0;
  const std::string box_source = text_at(sc, "box_source");
  const json& box = m.at("box");
  json j = {
      {"pc_nominal", p(m.at("pc_nominal"))},
      {"combined_k", k(m.at("combined").at("k_star"))},
      {"combined_pc", max_pc(m.at("combined"))},
      {"combined_at_edge", at_edge(m.at("combined"))},
      {"primary_k", k(m.at("primary").at("k_star"))},
      {"primary_pc", max_pc(m.at("primary"))},
      {"primary_at_edge", at_edge(m.at("primary"))},
      {"secondary_k", k(m.at("secondary").at("k_star"))},
      {"secondary_pc", max_pc(m.at("secondary"))},
      {"secondary_at_edge", at_edge(m.at("secondary"))},
      {"d1p", m.at("d1p").get<bool>() ? "yes" : "no"},
      {"d1s", m.at("d1s").get<bool>() ? "yes" : "no"},
      {"d2", m.at("d2").get<bool>() ? "yes" : "no"},
      {"d3_code", code},
      {"d3_text", d3_text[d3_index]},
      {"d3_pc", p(m.at("d3").at("pc_max"))},
      {"d3_sf", k(m.at("d3").at("sf_max"))},
      {"d4", m.at("d4").at("diluted").get<bool>() ? "yes" : "no"},
      {"d4_basis", m.at("d4").at("basis")},
      {"d4_sup", p(m.at("d4").at("sup"))},
      {"has_box", !box.is_null()},
      {"box_source", box_source.empty() ? "none known" : box_source},
      {"decides", sc.at("decides").get<bool>()},
      {"note", text_at(sc, "note")},
  };
  if (!box.is_null()) {
    j["box_kp"] = k(box.at("kp").at(0)) + " " + compute::kEnDash + " " + k(box.at("kp").at(1));
    j["box_ks"] = k(box.at("ks").at(0)) + " " + compute::kEnDash + " " + k(box.at("ks").at(1));
    j["box_max"] = p(box.at("pc_max"));
    j["box_max_at"] = "(" + k(box.at("at").at(0)) + ", " + k(box.at("at").at(1)) + ")";
    j["box_min"] = p(box.at("pc_min"));
    j["box_d2"] = format_number(100 * number_at(box, "fraction_d2"), 2, false) + " %";
  }
  json rows = json::array();
  const json& realism = d.at("realism");
  bool ks_primary = false, ks_secondary = false;
  if (!realism.is_null()) {
    for (const char* name : {"primary", "secondary"}) {
      const json& r = realism.at(name);
      if (r.is_null()) continue;
      (std::string(name) == "primary" ? ks_primary : ks_secondary) = true;
      rows.push_back({{"object", name},
                      {"n", r.at("n")},
                      {"interval", r.at("consistent").get<bool>()
                                       ? "[" + k(r.at("k_min")) + ", " + k(r.at("k_max")) + "]"
                                       : std::string("none consistent")},
                      {"k_hat", k(r.at("k_hat_ks"))},
                      {"k_mom", k(r.at("k_hat_mom"))},
                      {"p1", format_number(number_at(r, "p_at_1"), 2, true)}});
    }
  }
  j["realism"] = rows;
  j["has_realism"] = !rows.empty();
  j["has_ks_primary"] = ks_primary;
  j["has_ks_secondary"] = ks_secondary;
  j["has_ks_plot"] = ks_primary || ks_secondary;
  const json& h = d.at("history");
  j["has_history"] = !h.is_null();
  if (!h.is_null()) {
    j["history_count"] = h.at("count");
    j["pc_trend"] = h.at("trend").at("direction");
    j["trend_text"] = h.at("trend").at("text");
  }
  return j;
}

// An ISO epoch rounded to whole seconds, as compute's sentences write it.
std::string whole_seconds(const std::string& iso) {
  const auto e = compute::parse_epoch(iso);
  return e ? e->iso(0) : iso;
}

// The mitigation page's fields from the decision's trade space (null for green events).
json mitigation_fields(const json& d, double screen) {
  json j = {{"has", false}};
  const auto it = d.find("mitigation");
  if (it == d.end() || it->is_null()) return j;
  const json& t = *it;
  j["has"] = true;
  j["summary"] = t.at("summary");
  j["model"] = t.at("model");
  const std::string direction = t.at("direction").get<std::string>();
  j["direction"] = direction == "best" ? std::string("the best direction at each node")
                                       : "along " + direction + " (RTN at the burn)";
  const std::vector<double> lead = numbers_of_count(t.at("lead_s"), 1, true),
                            dv = numbers_of_count(t.at("dv_mps"), 1, true);
  const double period = number_at(t, "period_s");
  double dv_lo = 1e300, dv_hi = 0;
  for (double v : dv) dv_lo = std::min(dv_lo, std::fabs(v)), dv_hi = std::max(dv_hi, std::fabs(v));
  j["grid"] = std::to_string(lead.size()) + " lead times from " + fixed(lead.front() / 3600, 2) +
              " to " + fixed(lead.back() / 3600, 2) + " h (" + fixed(lead.front() / period, 2) +
              "\xE2\x80\x93" + fixed(lead.back() / period, 2) + " orbits) \xC3\x97 " +
              std::to_string(dv.size()) + " \xCE\x94v from " + num(dv_lo * 1e3, 2) + " to " +
              num(dv_hi * 1e3, 2) + " mm/s" + (direction == "best" ? "" : ", both signs");
  const json& box = t.at("box");
  j["box"] =
      box.is_null()
          ? std::string("none known: Pc\xE2\x80\xB2 box = Pc\xE2\x80\xB2 at nominal covariances")
          : "Kp " + num(number_at(box, "kp_lo"), 3) + "\xE2\x80\x93" +
                num(number_at(box, "kp_hi"), 3) + ", Ks " + num(number_at(box, "ks_lo"), 3) +
                "\xE2\x80\x93" + num(number_at(box, "ks_hi"), 3) + " (" + text_at(box, "source") +
                ")";
  j["post"] = num(number_at(t.at("thresholds"), "post"), 2);
  j["max_dv"] = num(number_at(t.at("thresholds"), "max_dv_mps") * 1e3, 3);
  j["nominal_pc"] = probability(number_at(t.at("nominal"), "pc"));
  j["nominal_pc_box"] = probability(number_at(t.at("nominal"), "pc_box"));
  auto burn = [&](const json& b) {
    const std::vector<double> v = numbers_of_count(b.at("dv_rtn_mps"), 3);
    const double mag = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double lead_s = number_at(b, "lead_s");
    // The direction as its RTN axis when the burn lies along one, else its unit vector.
    std::string dir;
    const char* axes[3] = {"R", "T", "N"};
    for (int i = 0; i < 3; ++i) {
      if (mag > 0 && std::fabs(std::fabs(v[i]) / mag - 1) < 1e-9) {
        dir = std::string(v[i] < 0 ? compute::kMinusSign : "+") + axes[i];
      }
    }
    if (dir.empty() && mag > 0) {
      dir = "(" + fixed(v[0] / mag, 2) + ", " + fixed(v[1] / mag, 2) + ", " + fixed(v[2] / mag, 2) +
            ")";
    }
    json r = {{"dv", num(mag * 1e3, 3) + " " + dir},
              {"epoch", whole_seconds(text_at(b, "burn_epoch"))},
              {"lead", fixed(lead_s / 3600, 2)},
              {"orbits", fixed(lead_s / period, 2)},
              {"pc", probability(number_at(b, "pc"))},
              {"pc_box", probability(number_at(b, "pc_box"))},
              {"pc_combined", probability(number_at(b, "pc_combined"))},
              {"miss", fixed(number_at(b, "miss_m"), 1)},
              {"tca_shift", fixed(number_at(b, "tca_shift_s"), 3)}};
    json rs = json::array();
    if (b.at("rescreen").is_array()) {
      for (const json& c : b.at("rescreen")) {
        const double pc = number_at(c, "pc");
        std::string note = c.at("is_event").get<bool>() ? "this event, after the burn" : "";
        if (pc > screen) {
          note += std::string(note.empty() ? "" : "; ") + "**above the screening threshold " +
                  num(screen, 2) + "**";
        }
        rs.push_back({{"tca", whole_seconds(text_at(c, "tca"))},
                      {"secondary", text_at(c, "secondary")},
                      {"miss", fixed(number_at(c, "miss_m"), 1)},
                      {"pc", probability(pc)},
                      {"note", note.empty() ? compute::kEmDash : note}});
      }
    }
    r["rescreen"] = rs;
    r["has_rescreen"] = !rs.empty();
    return r;
  };
  const json& rec = t.at("recommended");
  j["has_recommended"] = rec.is_object();
  if (rec.is_object()) {
    j["recommended"] = burn(rec);
    j["rescreened"] = rec.at("rescreen").is_array();
  }
  const json& dead = t.at("deadline");
  j["has_deadline"] = dead.is_object();
  if (dead.is_object()) j["deadline"] = burn(dead);
  j["warnings"] = t.at("warnings");
  j["has_warnings"] = !t.at("warnings").empty();
  return j;
}

// A duration as an analyst reads it [s]: minutes under an hour, hours and minutes under two
// days, else days and hours; "TCA passed" is the caller's to say for negative times.
std::string duration_text(double s) {
  const double a = std::fabs(s);
  const long long minutes = std::llround(a / 60);
  std::string t;
  if (minutes < 60) {
    t = std::to_string(minutes) + " min";
  } else if (minutes < 48 * 60) {
    t = std::to_string(minutes / 60) + " h " + std::to_string(minutes % 60) + " min";
  } else {
    const long long hours = std::llround(a / 3600);
    t = std::to_string(hours / 24) + " d " + std::to_string(hours % 24) + " h";
  }
  return (s < 0 && minutes > 0 ? compute::kMinusSign : "") + t;
}

// The top of the briefing: times as of a stated instant, the CDM count, the screening volume,
// emergency comments, who can manoeuvre (compute's EventFacts).
json facts_fields(const json& d) {
  const json& f = d.at("facts");
  const double to_tca = number_at(f, "time_to_tca_s"), age = number_at(f, "cdm_age_s");
  // Without a stated instant (SOURCE_DATE_EPOCH, a later CDM of the event) the times count from
  // this CDM's creation, and the page says so instead of "in ..." and an age of 0 min, which a
  // reader would take as counted from now.
  const bool stated = text_at(f, "as_of_source") != "the CDM's CREATION_DATE";
  const std::string span = duration_text(std::fabs(to_tca));
  const std::string when =
      stated ? (to_tca >= 0 ? "in " + span : "passed " + span + " ago")
             : span + (to_tca >= 0 ? " after" : " before") + " the CDM's creation";
  // An instant stated before this CDM was created (SOURCE_DATE_EPOCH,
  // compute::DecisionOptions::as_of) gives a negative age, which no reader can take as true: the
  // page then says how much later the CDM was created.
  const std::string as_of = whole_seconds(text_at(f, "as_of"));
  const std::string age_text =
      age >= 0 ? "CDM age " + duration_text(age) + " as of " + as_of + " UTC"
               : "CDM created " + duration_text(-age) + " after " + as_of + " UTC";
  json j = {{"tca_when", when},
            {"cdm_age", duration_text(age)},
            {"cdm_age_text", age_text},
            {"as_of", as_of},
            {"as_of_source", text_at(f, "as_of_source")},
            {"cdm_count", f.at("cdm_count")},
            {"maneuverable_text", text_at(f, "maneuverable_text")},
            {"both_can", text_at(f, "maneuverable_text").find("Both can") != std::string::npos},
            // The age and "as of" are said only when the times do not count from this CDM's
            // creation.
            {"as_of_stated", stated},
            {"emergency", f.at("emergency_comments")},
            {"emergency_text",
             [&] {
               std::string t;
               for (const auto& c : f.at("emergency_comments")) {
                 t += (t.empty() ? "" : "; ") + c.get<std::string>();
               }
               return t;
             }()},
            {"has_emergency", !f.at("emergency_comments").empty()}};
  const json& v = f.at("screen_volume_m");
  j["has_screen_volume"] = v.is_array();
  if (v.is_array()) {
    const std::vector<double> x = numbers_of_count(v, 3);
    const std::string frame = text_at(f, "screen_volume_frame"),
                      shape = text_at(f, "screen_volume_shape");
    std::string text = num(x.at(0), 4) + " " + compute::kTimes + " " + num(x.at(1), 4) + " " +
                       compute::kTimes + " " + num(x.at(2), 4) + " m";
    std::string note = (frame.empty() ? std::string("frame not given") : frame) +
                       (shape.empty() ? "" : " " + shape);
    const std::string start = f.at("start_screen_period").is_string()
                                  ? whole_seconds(text_at(f, "start_screen_period"))
                                  : "";
    const std::string stop = f.at("stop_screen_period").is_string()
                                 ? whole_seconds(text_at(f, "stop_screen_period"))
                                 : "";
    if (!start.empty() && !stop.empty()) note += "; screened " + start + " to " + stop + " UTC";
    if (f.at("screen_entry_time").is_string() && f.at("screen_exit_time").is_string()) {
      note += "; inside from " + whole_seconds(text_at(f, "screen_entry_time")) + " to " +
              whole_seconds(text_at(f, "screen_exit_time"));
    }
    j["screen_volume"] = text;
    j["screen_volume_note"] = note;
  }
  return j;
}

// Each object's OD quality (CARA's checks) as a table: one row a check, the value each object's
// CDM gives with its limit and the result.
json od_fields(const json& d) {
  const json& od = d.at("od_quality");
  json j;
  json rows = json::array();
  const json* objects[2] = {&od.at("primary"), &od.at("secondary")};
  bool any = false;
  for (int i = 0; i < 2; ++i) {
    const json& q = *objects[i];
    const char* name = i == 0 ? "primary" : "secondary";
    if (q.is_null()) {
      j[name] = {{"verdict", "not assessed"},
                 {"short", "not assessed"},
                 {"text", std::string("The event did not come from a CDM.")},
                 {"regime", ""}};
      continue;
    }
    const std::string verdict = text_at(q, "verdict");
    const auto failed = integer_at(q, "failed", 0, 14), missing = integer_at(q, "missing", 0, 14);
    std::string brief = verdict;
    if (verdict == "review") {
      std::string parts;
      if (failed > missing) parts = std::to_string(failed - missing) + " of 14 fail";
      if (missing > 0) {
        parts += (parts.empty() ? "" : ", ") + std::to_string(missing) + " of 14 not given";
      }
      brief = "review: " + parts + " (composite " + fixed(number_at(q, "composite"), 2) + ")";
    } else if (verdict == "all checks pass") {
      brief = "all 14 CARA checks pass";
    }
    any |= q.at("assessed").get<bool>();
    j[name] = {{"verdict", verdict},
               {"short", brief},
               {"text", text_at(q, "text")},
               {"regime", text_at(q, "regime")}};
  }
  static const char* kGroups[4] = {"Force model", "OD statistics", "Covariance", "Epoch age"};
  const size_t n = objects[0]->is_null() ? (objects[1]->is_null() ? 0 : 14) : 14;
  for (size_t k = 0; k < n; ++k) {
    json row;
    for (int i = 0; i < 2; ++i) {
      const char* name = i == 0 ? "primary" : "secondary";
      if (objects[i]->is_null()) {
        row[name] = {{"value", compute::kEmDash}, {"limit", ""}, {"result", ""}};
        continue;
      }
      const json& c = objects[i]->at("checks").at(k);
      row["check"] = text_at(c, "title");
      row["group"] = kGroups[integer_at(c, "group", 1, 4) - 1];
      const bool passed = c.at("passed").get<bool>(), missing = c.at("missing").get<bool>();
      row[name] = {{"value", text_at(c, "value")},
                   {"limit", text_at(c, "limit")},
                   {"result", passed    ? "\xE2\x9C\x93"
                              : missing ? "n/a"
                                        : "**fail**"}};
    }
    rows.push_back(row);
  }
  j["checks"] = rows;
  j["has_checks"] = any;
  return j;
}

json consequence_fields(const json& d) {
  const json& c = d.at("consequence");
  json j = {{"known", c.at("known")}, {"text", text_at(c, "text")}};
  if (c.at("known").get<bool>()) {
    j["fragments"] = std::to_string(c.at("fragments").get<long long>());
    j["catastrophic"] = c.at("catastrophic").get<bool>() ? "catastrophic" : "not catastrophic";
    j["energy"] = num(number_at(c, "specific_energy_j_per_kg") / 1000, 3);
    // The masses' sources are in the consequence sentence of the data-quality page.
    auto mass = [&](const char* k) { return num(number_at(c.at(k), "kg"), 4) + " kg"; };
    j["masses"] = mass("primary_mass") + " and " + mass("secondary_mass");
  }
  return j;
}

}  // namespace

std::string default_brief_template_dir() { return bundled_template_dir("brief"); }

json brief_fields(const json& d) {
  const json& a = d.at("assessment");
  const json& verdict_j = d.at("verdict");
  const std::string decision_method = a.at("decision_method").get<std::string>();
  const std::string verdict = verdict_j.at("level").get<std::string>();
  std::string level = verdict;
  for (char& ch : level) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string pc_text =
      probability(a.at("pc").at(decision_method), a.at("log10_pc").at(decision_method), 3);
  std::string title;
  if (verdict == "green")
    title = std::string("GREEN ") + compute::kEmDash + " no action";
  else if (verdict == "yellow")
    title = std::string("YELLOW ") + compute::kEmDash + " watch";
  else
    title = std::string("RED ") + compute::kEmDash + " plan a manoeuvre";
  // The reasons, each a sentence computed with the decision.
  std::string reason;
  json reasons = json::array();
  for (const json& r : verdict_j.at("reasons")) {
    const std::string t = r.at("text").get<std::string>();
    reason += (reason.empty() ? "" : " ") + t;
    reasons.push_back({{"text", t}, {"effect", r.at("effect")}, {"metric", r.at("metric")}});
  }
  const std::string source = a.at("source").get<std::string>();
  const std::string source_name = std::filesystem::path(source).filename().string();
  // On the page: the event's warnings (CDM, geometry) and the decision method's; the other
  // methods' notes are marked in the table and kept whole in the JSON (pc_details). Warnings
  // name the file by its full path; on the page its name is enough.
  std::vector<std::string> warnings;
  std::set<std::string> noted;  // methods with a note that is not on the page
  for (std::string w : d.at("warnings")) {
    if (!source.empty() && w.rfind(source, 0) == 0) w = source_name + w.substr(source.size());
    const size_t colon = w.find(": ");
    bool other_method = false;
    if (colon != std::string::npos) {
      std::string names = w.substr(0, colon);
      bool all_methods = true, has_decision = false;
      size_t start = 0;
      while (start <= names.size()) {
        const size_t comma = names.find(", ", start);
        const std::string name =
            names.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!compute::find_pc_method(name)) all_methods = false;
        if (name == decision_method) has_decision = true;
        if (all_methods) noted.insert(name);
        if (comma == std::string::npos) break;
        start = comma + 2;
      }
      other_method = all_methods && !has_decision;
    }
    if (!other_method) warnings.push_back(w);
  }
  // Every method's value, with its interval or bounds and its distance from the reference.
  const double foster = number_at(a.at("pc"), "foster");
  json pcs = json::array();
  for (const json& name_j : a.at("methods")) {
    const std::string name = name_j.get<std::string>();
    const double pc = number_at(a.at("pc"), name.c_str());
    const json& details = a.at("pc_details").at(name);
    std::string range = compute::kEmDash;
    const auto iv = a.at("pc_interval").find(name);
    const auto bd = a.at("pc_bounds").find(name);
    if (iv != a.at("pc_interval").end()) {
      const double lo = number_or_nan(iv->at(0)), hi = number_or_nan(iv->at(1));
      if (hi == 0) {
        // An interval [0, 0] (importance sampling whose samples all missed the disk) claims a
        // precision the run never had: Pc is below what these samples resolve.
        range = "below resolution (no sample in the disk)";
      } else {
        range = "[" + probability(lo) + ", " + probability(hi) + "]";
      }
      const auto samples = details.find("samples");
      if (samples != details.end()) range += ", " + num(samples->get<double>(), 2) + " samples";
    } else if (bd != a.at("pc_bounds").end()) {
      const double lo = number_or_nan(bd->at(0)), hi = number_or_nan(bd->at(1));
      if (!std::isnan(lo) && !std::isnan(hi)) {
        range = "bounds [" + num(lo, 4) + ", " + num(hi, 4) + "]";
      } else if (!std::isnan(hi)) {
        range = "upper bound " + num(hi, 3);
      }
    }
    std::string vs = compute::kEmDash;
    if (name != "foster" && foster > 0 && std::isfinite(pc) && name != "plausibility") {
      const double ratio = pc / foster, dd = ratio - 1;
      if (std::fabs(dd) < 1e-6) {
        vs = "< 10\xE2\x81\xBB\xE2\x81\xB4 %";
      } else if (ratio > 0.5 && ratio < 2) {
        vs = (dd >= 0 ? "+" : "") + num(100 * dd, 2) + " %";
      } else {
        // Orders of magnitude apart (slow encounters, where the 2-D Pc fails): a factor.
        vs = std::string(compute::kTimes) + " " + format_probability(ratio, std::log10(ratio), 2);
      }
    }
    std::string label = name;
    if (name == decision_method)
      label = "**" + name + "** (decision)";
    else if (noted.count(name))
      label += " \xE2\x80\xA0";  // a dagger: see its note in the JSON
    pcs.push_back({{"method", name},
                   {"label", label},
                   {"pc", probability(a.at("pc").at(name), a.at("log10_pc").at(name), 4)},
                   {"range", range},
                   {"vs_foster", vs},
                   {"log10", fixed(number_at(a.at("log10_pc"), name.c_str()), 2)}});
  }
  json flags = json::array();
  std::string flags_text;
  for (const auto& [fname, f] : a.at("flags").items()) {
    if (!f.at("raised").get<bool>()) continue;
    flags.push_back({{"name", fname}, {"note", f.at("note")}});
    flags_text +=
        (flags_text.empty() ? "" : "; ") + fname + " (" + f.at("note").get<std::string>() + ")";
  }
  const json& miss_rtn = a.at("miss_rtn_m");
  const double miss = number_at(a, "miss_distance_m"),
               miss_plane = number_at(a, "miss_projected_m");
  const double tca_offset = number_at(a, "tca_offset_s");
  // The Pc is computed at the linearly refined TCA: when that moves the miss visibly, both are
  // on the page, and which one the Pc uses.
  const bool refined = std::fabs(tca_offset) >= 0.0005 || std::fabs(miss - miss_plane) >= 0.05;
  const auto cdm_pc = a.find("cdm_pc");
  const double cdm_pc_v = cdm_pc == a.end() ? NAN : number_or_nan(*cdm_pc);
  const std::string cdm_pc_method = text_at(a, "cdm_pc_method");
  json j = {
      {"version", APSIS_VERSION},
      {"schema_version", d.at("schema_version")},
      {"source", source},
      {"source_name", source_name},
      {"message_id", text_at(a, "message_id").empty() ? "not given" : text_at(a, "message_id")},
      {"originator", text_at(a, "originator")},
      {"creation_date", a.at("creation_date")},
      {"tca", a.at("tca")},
      {"primary", object_fields(a.at("primary"))},
      {"secondary", object_fields(a.at("secondary"))},
      {"miss", fixed(miss, 1)},
      {"miss_r", fixed(number_at(miss_rtn, "r"), 1)},
      {"miss_t", fixed(number_at(miss_rtn, "t"), 1)},
      {"miss_n", fixed(number_at(miss_rtn, "n"), 1)},
      {"tca_refined", refined},
      {"miss_refined", fixed(miss_plane, 1)},
      {"tca_offset", (tca_offset >= 0 ? "+" : "") + fixed(tca_offset, 3)},
      {"relative_speed", value(number_at(a, "relative_speed_mps"))},
      {"crossing_angle", value(number_at(a, "crossing_angle_deg"))},
      {"hbr", num(number_at(a, "hbr_m"), 3)},
      {"hbr_source", text_at(a, "hbr_source")},
      {"mahalanobis", format_number(number_at(a, "mahalanobis"), 3)},
      {"pc", pc_text},
      {"pc_method", decision_method},
      {"pcs", pcs},
      {"flags", flags},
      {"flags_text", flags_text},
      {"has_flags", !flags.empty()},
      {"has_method_notes", !noted.empty()},
      {"recommended_method", a.at("recommended_method")},
      {"recommendation_reason", a.at("recommendation_reason")},
      {"cdm_pc", std::isnan(cdm_pc_v) ? std::string("not given") : probability(cdm_pc_v, 4)},
      {"cdm_pc_method", cdm_pc_method.empty() ? "method not given" : cdm_pc_method},
      {"verdict", verdict},
      {"verdict_nominal", verdict_j.at("nominal")},
      {"verdict_level", level},
      {"verdict_title", title},
      {"verdict_reason", reason},
      {"reasons", reasons},
      {"yellow", num(number_at(verdict_j.at("thresholds"), "yellow"), 2)},
      {"red", num(number_at(verdict_j.at("thresholds"), "red"), 2)},
      {"covariance_repaired", a.at("covariance_repaired")},
      {"warnings", warnings},
      {"has_warnings", !warnings.empty()},
  };
  j["facts"] = facts_fields(d);
  return j;
}

json decision_json(const compute::Decision& decision) {
  // Text from the CDM that is not UTF-8 (an OBJECT_NAME in Latin-1) is written with U+FFFD in
  // its place, as `apsis decide --json` writes it, instead of failing the briefing.
  return json::parse(
      compute::to_json(decision).dump(-1, ' ', false, json::error_handler_t::replace));
}

void prepare_brief_rendering(const BriefOptions& opt) {
  // Not waited for: make_brief's views queue behind these on the same render lanes. A failure
  // (no GL context) is left for the views to report. Lane 0 draws the orbits (the Earth maps),
  // lane 1 the close-up or RIC view (its context and programs; the models depend on the event).
  render::this_thread_render_thread(kOrbitsLane).run([backend = opt.gl] {
    render::prepare_orbits_view(render::thread_offscreen_context(backend));
  });
  render::this_thread_render_thread(kEncounterLane).run([backend = opt.gl] {
    render::GlContext& gl = render::thread_offscreen_context(backend);
    render::lit_program(gl);
    render::flat_program(gl);
  });
}

Brief make_brief(const compute::Decision& decision, const BriefOptions& opt) {
  return make_brief(decision_json(decision), opt, decision.assessment.conjunction.source);
}

Brief make_brief(const json& d, const BriefOptions& opt, const std::string& source) {
  namespace fs = std::filesystem;
  const auto version = d.find("schema_version");
  if (version == d.end() || !version->is_number_integer() ||
      version->get<int>() != compute::kDecisionSchemaVersion) {
    throw InputError(source, 0, "schema_version",
                     "not a decision of schema version " +
                         std::to_string(compute::kDecisionSchemaVersion) +
                         " (write it again with this apsis: apsis decide EVENT --json)");
  }
  Brief b;
  const TemplateFile tpl = read_template(opt.template_dir, "brief", "brief.md");
  try {
    const json& a = at(d, "assessment", source);
    const compute::Epoch tca = epoch_at(a, "tca", source);
    const compute::Epoch created = epoch_at(a, "creation_date", source);
    const json& verdict = at(d, "verdict", source);
    const double yellow = number_at(verdict.at("thresholds"), "yellow");
    const double red = number_at(verdict.at("thresholds"), "red");
    for (const auto& w : d.at("warnings")) b.warnings.push_back(w.get<std::string>());
    // The 3-D views are drawn on this thread's two render lanes (a GL context each, kept
    // for the thread's next briefing) while the plots below are drawn here.
    const render::EncounterViewInput view_input = encounter_view_input(a, opt);
    const render::EncounterShape shape = render::encounter_shape(view_input);
    BriefViews views = render_brief_views(a, tca, view_input, shape, opt);
    const json& sc = at(d, "scaled", source);
    auto fig_map = kp_ks_map_figure(sc.at("map"), yellow, red, 250, kPlotScale);
    b.figures["kp_ks_map"] = figure_image(*fig_map);
    auto fig_curves = pc_curves_figure(sc.at("curves"), sc.at("map"), yellow, red, 250, kPlotScale);
    b.figures["pc_curves"] = figure_image(*fig_curves);
    const json& realism = at(d, "realism", source);
    // Both objects' KS plots when both were tested (CDM histories give both).
    for (const char* name : {"primary", "secondary"}) {
      if (!realism.is_null() && !realism.at(name).is_null()) {
        auto f = ks_figure(realism.at(name), 250, kPlotScale);
        b.figures[std::string("ks_") + name] = figure_image(*f);
      }
    }
    const json& history = at(d, "history", source);
    if (!history.is_null()) {
      auto f = history_figure(history, yellow, red, 250, kPlotScale);
      b.figures["history"] = figure_image(*f);
      // The first page's sparkline: the Pc of each CDM against the thresholds, full width.
      auto spark = pc_trend_sparkline_figure(history, yellow, red, 500, kPlotScale);
      b.figures["pc_trend"] = figure_image(*spark);
    }
    if (d.contains("mitigation") && d.at("mitigation").is_object()) {
      auto f = manoeuvre_figure(d.at("mitigation"), yellow, red, 500, kPlotScale);
      b.figures["manoeuvre"] = figure_image(*f);
    }

    EncounterPlaneData ep;
    const json& plane = a.at("encounter_plane");
    ep.miss = compute::Vector2d(plane.at("miss_m").at(0).get<double>(),
                                plane.at("miss_m").at(1).get<double>());
    const json& cov = plane.at("cov_m2");
    ep.cov << cov.at(0).at(0).get<double>(), cov.at(0).at(1).get<double>(),
        cov.at(1).at(0).get<double>(), cov.at(1).at(1).get<double>();
    ep.hbr_m = number_at(a, "hbr_m");
    auto plot = encounter_plane_plot(ep, 250, kPlotScale);
    b.figures["encounter_plane"] = figure_image(*plot);

    // The 3-D views, last: the render lanes drew them while the plots above were drawn.
    const DrawnView orbits = views.orbits.get();
    b.figures["orbits"] = orbits.figure;
    const DrawnView encounter = views.encounter.get();
    b.figures["encounter"] = encounter.figure;
    json with_render = d;
    for (const auto& w : orbits.warnings) {
      b.warnings.push_back(w);
      with_render["warnings"].push_back(w);
    }
    b.fields = brief_fields(with_render);
    b.fields["scaled"] = scaled_fields(d);
    b.fields["mitigation"] = mitigation_fields(d, number_at(verdict.at("thresholds"), "screen"));
    b.fields["od"] = od_fields(d);
    b.fields["consequence"] = consequence_fields(d);
    b.fields["scene"] = scene_fields(shape, encounter.ric_ellipsoid_step_s);

    const std::string markdown = fill_template(tpl.text, b.fields, tpl.path);
    PdfInfo info;
    info.title = "Conjunction briefing: " + text_at(a.at("primary"), "name") + " vs " +
                 text_at(a.at("secondary"), "name");
    info.subject = "TCA " + tca.iso(3) + " UTC";
    info.author = "apsis " APSIS_VERSION;
    // Same input, same bytes: the date is the CDM's, or SOURCE_DATE_EPOCH when set.
    info.creation_unix_seconds = document_date(created.unix_seconds());
    LayoutStyle style;
    style.footer = "apsis " APSIS_VERSION " " + std::string(compute::kEmDash) + " " +
                   fs::path(text_at(a, "source")).filename().string() + " " + compute::kEmDash +
                   " CDM created " + created.iso(0) + " UTC";
    b.pdf = markdown_to_pdf(markdown, b.figures, info, style, tpl.path);
  } catch (const json::exception& e) {
    throw InputError(source, 0, "",
                     std::string("not a decision JSON apsis can lay out: ") + e.what());
  }
  return b;
}

}  // namespace apsis::report
