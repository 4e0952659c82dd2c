#include "report/brief/brief.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "compute/core/input_error.h"
#include "compute/pc/pc_method.h"
#include "report/pdf/pdf_document.h"
#include "report/plot/encounter_plane_plot.h"
#include "report/plot/figure.h"
#include "report/plot/ticks.h"
#include "report/template/mustache_fill.h"
#include "report/brief/scaled_pc_figures.h"
#include "compute/history/event_history.h"
#include "compute/realism/realistic_box.h"
#include "compute/scaling/kp_ks_map.h"
#include "render/views/orbits_view.h"

#ifndef APSIS_TEMPLATE_DIR
#define APSIS_TEMPLATE_DIR "templates"
#endif
#ifndef APSIS_VERSION
#define APSIS_VERSION "0.0.0"
#endif

namespace apsis::report {

namespace {

std::string num(double x, int sig = 3) { return format_number(x, sig, true); }

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  std::string s = buf;
  if (!s.empty() && s[0] == '-') s = "\xE2\x88\x92" + s.substr(1);
  return s;
}

// Speeds and angles: one decimal, but three significant digits when small (GEO encounters
// at cm/s).
std::string value(double x) { return std::fabs(x) >= 100 ? fixed(x, 1) : num(x, 3); }

nlohmann::json object_fields(const compute::ConjunctionObject& o) {
  const compute::Vector3d s = o.cov_rtn.diagonal().head<3>().cwiseMax(0).cwiseSqrt();
  return {{"name", o.name},
          {"designator", o.designator},
          {"international_designator", o.international_designator},
          {"object_type", o.object_type.empty() ? "not given" : o.object_type},
          {"maneuverable", o.maneuverable.empty() ? "not given" : o.maneuverable},
          {"covariance_method", o.covariance_method},
          {"sigma_r", fixed(s.x(), 1)},
          {"sigma_t", fixed(s.y(), 1)},
          {"sigma_n", fixed(s.z(), 1)}};
}

// The orbits view with its labels: the objects' names in a legend and "TCA" by the marker.
FigureImage orbits_figure(const compute::Assessment& a, const BriefOptions& opt,
                          std::vector<std::string>& warnings) {
  render::ViewOptions vo;
  vo.width = opt.render_width;
  vo.height = opt.render_height;
  const render::ViewResult view = render::render_orbits_view(render::orbits_input(a.conjunction), vo);
  for (const auto& w : view.warnings) warnings.push_back(w);
  const double scale = vo.width / 250.0;  // the figure is 250 pt wide, as laid out
  Figure fig(250, 250.0 * vo.height / vo.width, scale);
  cairo_t* cr = fig.cr();
  fig.paint_raster(view.image);

  TextStyle ts;
  ts.size_pt = 7.2;
  ts.color = {0.93, 0.94, 0.96, 1};
  ts.valign = VAlign::middle;
  const double tx = view.tca_x / scale, ty = view.tca_y / scale;
  TextStyle tca = ts;
  tca.bold = true;
  const bool right_half = tx > fig.width() * 0.6;
  tca.align = right_half ? Align::right : Align::left;
  fig.text(tx + (right_half ? -8 : 8), ty - 8, "TCA " + a.conjunction.tca.iso(0).substr(11) + " UTC",
           tca);
  // Legend, top left.
  const struct {
    const float* c;
    std::string name;
  } items[2] = {{render::kPrimaryColor, a.conjunction.primary.name + " (primary)"},
                {render::kSecondaryColor, a.conjunction.secondary.name + " (secondary)"}};
  double legend_w = 0;
  for (const auto& it : items) {
    double w = 0, h = 0;
    fig.measure(it.name, ts, w, h);
    legend_w = std::max(legend_w, w);
  }
  cairo_rectangle(cr, 4, 4, legend_w + 28, 2 * 10.5 + 6);
  cairo_set_source_rgba(cr, 0.02, 0.03, 0.06, 0.6);
  cairo_fill(cr);
  double y = 11;
  for (const auto& it : items) {
    cairo_set_source_rgb(cr, it.c[0], it.c[1], it.c[2]);
    cairo_set_line_width(cr, 1.6);
    cairo_move_to(cr, 8, y);
    cairo_line_to(cr, 22, y);
    cairo_stroke(cr);
    fig.text(26, y, it.name, ts);
    y += 10.5;
  }
  TextStyle note = ts;
  note.size_pt = 6;
  note.color = {0.70, 0.73, 0.80, 1};
  note.valign = VAlign::bottom;
  fig.text(8, fig.height() - 5, "faint: behind the Earth", note);
  return {fig.png(), fig.height() / fig.width()};
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string(), 0, "", "cannot read the template");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}


nlohmann::json scaled_fields(const compute::KpKsMap& m, const std::string& box_source,
                             const compute::RealisticBoxResult* realism,
                             const compute::EventHistory* trend) {
  auto p = [](double v) { return format_probability(v, v > 0 ? std::log10(v) : -INFINITY, 3); };
  auto k = [](double v) { return format_number(v, 3, false); };
  const char* d3_text[] = {"not diluted", "secondary diluted", "primary diluted", "both diluted"};
  const int d3_index = m.d3.code == 1 ? 1 : m.d3.code == 10 ? 2 : m.d3.code == 11 ? 3 : 0;
  nlohmann::json j = {
      {"pc_nominal", p(m.nominal.pc)},
      {"combined_k", k(m.combined.k_star)},
      {"combined_pc", p(m.combined.pc_max)},
      {"primary_k", k(m.primary.k_star)},
      {"primary_pc", p(m.primary.pc_max)},
      {"secondary_k", k(m.secondary.k_star)},
      {"secondary_pc", p(m.secondary.pc_max)},
      {"d1p", m.nominal.d1p ? "yes" : "no"},
      {"d1s", m.nominal.d1s ? "yes" : "no"},
      {"d2", m.nominal.d2 ? "yes" : "no"},
      {"d3_code", m.d3.code},
      {"d3_text", d3_text[d3_index]},
      {"d3_pc", p(m.d3.pc_max)},
      {"d3_sf", k(m.d3.sf_max)},
      {"d4", m.d4.diluted ? "yes" : "no"},
      {"d4_basis", m.d4.basis},
      {"d4_sup", p(m.d4.sup)},
      {"has_box", m.box.has_value()},
      {"box_source", box_source.empty() ? "none known" : box_source},
  };
  if (m.box) {
    j["box_kp"] = k(m.box->box.kp_lo) + " \xE2\x80\x93 " + k(m.box->box.kp_hi);
    j["box_ks"] = k(m.box->box.ks_lo) + " \xE2\x80\x93 " + k(m.box->box.ks_hi);
    j["box_max"] = p(m.box->max.pc);
    j["box_max_at"] = "(" + k(m.box->max.kp) + ", " + k(m.box->max.ks) + ")";
    j["box_min"] = p(m.box->min.pc);
    j["box_d2"] = format_number(100 * m.box->fraction_d2, 2, false) + " %";
  }
  nlohmann::json rows = nlohmann::json::array();
  if (realism) {
    const std::pair<const char*, const std::optional<compute::ScaleInterval>*> objects[] = {
        {"primary", &realism->primary}, {"secondary", &realism->secondary}};
    for (const auto& [name, iv] : objects) {
      if (!*iv) continue;
      const compute::ScaleInterval& r = **iv;
      rows.push_back({{"object", name},
                      {"n", r.n},
                      {"interval", r.consistent ? "[" + k(r.k_min) + ", " + k(r.k_max) + "]"
                                                : std::string("none consistent")},
                      {"k_hat", k(r.k_hat_ks)},
                      {"k_mom", k(r.k_hat_mom)},
                      {"p1", format_number(r.p_at_1, 2, true)}});
    }
  }
  j["realism"] = rows;
  j["has_realism"] = !rows.empty();
  j["has_ks_plot"] = realism && realism->secondary;
  j["has_history"] = trend != nullptr;
  if (trend) {
    j["history_count"] = trend->entries.size();
    j["pc_trend"] = trend->pc_trend;
  }
  return j;
}

}  // namespace

std::string default_brief_template_dir() {
  if (const char* env = std::getenv("APSIS_TEMPLATE_DIR")) return std::string(env) + "/brief";
  return std::string(APSIS_TEMPLATE_DIR) + "/brief";
}

nlohmann::json brief_fields(const compute::Assessment& a) {
  const auto& c = a.conjunction;
  const auto& e = a.encounter;
  const compute::PcResult& pc = a.pc.at(a.decision_method);
  const std::string verdict = compute::verdict_name(a.verdict);
  std::string level = verdict;
  for (char& ch : level) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string pc_text = format_probability(pc.pc, pc.log10_pc, 3);
  std::string title, reason;
  switch (a.verdict) {
    case compute::Verdict::green:
      title = "GREEN \xE2\x80\x94 no action";
      reason = "Pc " + pc_text + " is below the watch threshold " + num(a.thresholds.yellow, 2) + ".";
      break;
    case compute::Verdict::yellow:
      title = "YELLOW \xE2\x80\x94 watch";
      reason = "Pc " + pc_text + " lies between the watch threshold " + num(a.thresholds.yellow, 2) +
               " and the action threshold " + num(a.thresholds.red, 2) +
               ": ask for more tracking and follow the next CDMs.";
      break;
    case compute::Verdict::red:
      title = "RED \xE2\x80\x94 plan a manoeuvre";
      reason = std::isnan(pc.pc) ? "Pc could not be computed, so the event cannot be cleared."
                                 : "Pc " + pc_text + " is at or above the action threshold " +
                                       num(a.thresholds.red, 2) + ".";
      break;
  }
  if (pc.covariance_repaired) reason += " The covariance was repaired (see warnings).";
  const std::string source_name = std::filesystem::path(c.source).filename().string();
  // On the page: the event's warnings (CDM, geometry) and the decision method's; the other
  // methods' notes are marked in the table and kept whole in the JSON (pc_details). Warnings
  // name the file by its full path; on the page its name is enough.
  std::vector<std::string> warnings;
  std::set<std::string> noted;  // methods with a note that is not on the page
  for (std::string w : a.warnings) {
    if (!c.source.empty() && w.rfind(c.source, 0) == 0) w = source_name + w.substr(c.source.size());
    const size_t colon = w.find(": ");
    bool other_method = false;
    if (colon != std::string::npos) {
      std::string names = w.substr(0, colon);
      bool all_methods = true, has_decision = false;
      size_t start = 0;
      while (start <= names.size()) {
        const size_t comma = names.find(", ", start);
        const std::string name = names.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!compute::find_pc_method(name)) all_methods = false;
        if (name == a.decision_method) has_decision = true;
        if (all_methods) noted.insert(name);
        if (comma == std::string::npos) break;
        start = comma + 2;
      }
      other_method = all_methods && !has_decision;
    }
    if (!other_method) warnings.push_back(w);
  }
  // Every method's value, with its interval or bounds and its distance from the reference.
  const double foster = a.pc.at("foster").pc;
  nlohmann::json pcs = nlohmann::json::array();
  for (const std::string& name : a.methods) {
    const compute::PcResult& r = a.pc.at(name);
    std::string range = "\xE2\x80\x94";
    if (r.interval) {
      range = "[" + format_probability(r.interval->lo, std::log10(r.interval->lo), 3) + ", " +
              format_probability(r.interval->hi, std::log10(r.interval->hi), 3) + "]";
      if (r.samples) range += ", " + num(static_cast<double>(r.samples), 2) + " samples";
    } else if (r.lower_bound && r.upper_bound) {
      range = "bounds [" + num(*r.lower_bound, 4) + ", " + num(*r.upper_bound, 4) + "]";
    } else if (r.upper_bound) {
      range = "upper bound " + num(*r.upper_bound, 3);
    }
    std::string vs = "\xE2\x80\x94";
    if (name != "foster" && foster > 0 && std::isfinite(r.pc) && name != "plausibility") {
      const double ratio = r.pc / foster, d = ratio - 1;
      if (std::fabs(d) < 1e-6) {
        vs = "< 10\xE2\x81\xBB\xE2\x81\xB4 %";
      } else if (ratio > 0.5 && ratio < 2) {
        vs = (d >= 0 ? "+" : "") + num(100 * d, 2) + " %";
      } else {
        // Orders of magnitude apart (slow encounters, where the 2-D Pc fails): a factor.
        vs = "\xC3\x97 " + format_probability(ratio, std::log10(ratio), 2);
      }
    }
    std::string label = name;
    if (name == a.decision_method) label = "**" + name + "** (decision)";
    else if (noted.count(name)) label += " \xE2\x80\xA0";  // a dagger: see its note in the JSON
    pcs.push_back({{"method", name},
                   {"label", label},
                   {"pc", format_probability(r.pc, r.log10_pc, 4)},
                   {"range", range},
                   {"vs_foster", vs},
                   {"log10", fixed(r.log10_pc, 2)}});
  }
  nlohmann::json flags = nlohmann::json::array();
  std::string flags_text;
  for (const auto& f : a.usage.flags) {
    if (!f.raised) continue;
    flags.push_back({{"name", f.name}, {"note", f.note}});
    flags_text += (flags_text.empty() ? "" : "; ") + f.name + " (" + f.note + ")";
  }
  return {
      {"version", APSIS_VERSION},
      {"source", c.source},
      {"source_name", source_name},
      {"message_id", c.message_id.empty() ? "not given" : c.message_id},
      {"originator", c.originator},
      {"creation_date", c.creation_date.iso(3)},
      {"tca", c.tca.iso(3)},
      {"primary", object_fields(c.primary)},
      {"secondary", object_fields(c.secondary)},
      {"miss", fixed(e.miss_distance_m, 1)},
      {"miss_r", fixed(e.miss_rtn.x(), 1)},
      {"miss_t", fixed(e.miss_rtn.y(), 1)},
      {"miss_n", fixed(e.miss_rtn.z(), 1)},
      {"relative_speed", value(e.relative_speed_mps)},
      {"crossing_angle", value(e.crossing_angle_rad * 180.0 / M_PI)},
      {"hbr", num(c.hbr_m, 3)},
      {"hbr_source", c.hbr_source},
      {"mahalanobis", fixed(e.mahalanobis, 2)},
      {"pc", pc_text},
      {"pc_method", a.decision_method},
      {"pcs", pcs},
      {"flags", flags},
      {"flags_text", flags_text},
      {"has_flags", !flags.empty()},
      {"has_method_notes", !noted.empty()},
      {"recommended_method", a.usage.recommended_method},
      {"recommendation_reason", a.usage.reason},
      {"cdm_pc", c.cdm_pc ? format_probability(*c.cdm_pc, std::log10(*c.cdm_pc), 4) : "not given"},
      {"cdm_pc_method", c.cdm_pc_method.empty() ? "method not given" : c.cdm_pc_method},
      {"verdict", verdict},
      {"verdict_level", level},
      {"verdict_title", title},
      {"verdict_reason", reason},
      {"yellow", num(a.thresholds.yellow, 2)},
      {"red", num(a.thresholds.red, 2)},
      {"covariance_repaired", e.covariance_repaired},
      {"warnings", warnings},
      {"has_warnings", !warnings.empty()},
  };
}

Brief make_brief(const compute::Assessment& a, const BriefOptions& opt) {
  namespace fs = std::filesystem;
  Brief b;
  const fs::path dir = opt.template_dir.empty() ? fs::path(default_brief_template_dir())
                                                : fs::path(opt.template_dir);
  const fs::path md = dir / "brief.md";
  if (!fs::exists(md)) {
    throw InputError(md.string(), 0, "", "no briefing template here (--template DIR needs brief.md)");
  }
  b.warnings = a.warnings;
  b.figures["orbits"] = orbits_figure(a, opt, b.warnings);
  compute::Assessment with_render_warnings = a;
  with_render_warnings.warnings = b.warnings;

  // The second page: scaled Pc, dilution, realism and history.
  const compute::Thresholds& t = a.thresholds;
  compute::KpKsMapOptions mo;
  mo.threshold = t.red;
  std::string box_source, box_note;
  std::optional<compute::RealisticBoxResult> realism;
  std::vector<compute::Conjunction> history = opt.history;
  if (history.size() >= 3) {
    try {
      realism = compute::realistic_box_from_series(history);
      mo.box = realism->box;
      box_source = "each object's 95 % KS interval from the event's " + std::to_string(history.size()) + " CDMs";
      for (const auto& n : realism->notes) b.warnings.push_back(n);
    } catch (const InputError& e) {
      b.warnings.push_back(std::string("no realism test on the history: ") + e.what());
      realism.reset();
    }
  }
  if (!mo.box) {
    if (const auto cb = compute::realistic_box_from_cdm(a.conjunction)) {
      mo.box = cb;
      box_source = "the CDM's CSCALE_FACTOR_MIN/MAX";
    }
  }
  const compute::KpKsMap map = compute::kp_ks_map(compute::make_scaled_encounter(a.conjunction), mo);
  auto fig_map = kp_ks_map_figure(map, t.yellow, t.red, 250, 4.0);
  b.figures["kp_ks_map"] = {fig_map->png(), fig_map->height() / fig_map->width()};
  auto fig_curves = pc_curves_figure(map, t.yellow, t.red, 250, 4.0);
  b.figures["pc_curves"] = {fig_curves->png(), fig_curves->height() / fig_curves->width()};
  if (realism && realism->secondary) {
    auto f = ks_figure(*realism->secondary, 250, 4.0);
    b.figures["ks_secondary"] = {f->png(), f->height() / f->width()};
  }
  std::optional<compute::EventHistory> trend;
  if (history.size() >= 2) {
    compute::HistoryOptions ho;
    ho.box = mo.box;
    const auto groups = compute::group_into_events(history, ho);
    for (const auto& g : groups) {
      if (g.primary == a.conjunction.primary.designator && g.secondary == a.conjunction.secondary.designator) {
        trend = g;
        break;
      }
    }
    if (trend) {
      auto f = history_figure(*trend, t.yellow, t.red, 250, 4.0);
      b.figures["history"] = {f->png(), f->height() / f->width()};
    }
  }
  // The verdict on the box maximum: raised, never lowered.
  compute::Assessment decided = with_render_warnings;
  decided.warnings = b.warnings;
  std::string box_line;
  if (map.box) {
    const double nominal = a.pc.at(a.decision_method).pc;
    const compute::Verdict vbox = compute::verdict_for(map.box->max.pc, t);
    if (static_cast<int>(vbox) > static_cast<int>(a.verdict)) {
      decided.verdict = vbox;
      box_line = "Raised to " + std::string(compute::verdict_name(vbox)) + " on the realistic box: Pc reaches " +
                 format_probability(map.box->max.pc, std::log10(map.box->max.pc), 3) + " at Kp " +
                 format_number(map.box->max.kp, 3, false) + ", Ks " + format_number(map.box->max.ks, 3, false) +
                 " (" + box_source + "), nominal " + format_probability(nominal, std::log10(nominal), 3) + ".";
    } else {
      box_line = "The realistic box (" + box_source + ") keeps Pc between " +
                 format_probability(map.box->min.pc, std::log10(map.box->min.pc), 3) + " and " +
                 format_probability(map.box->max.pc, std::log10(map.box->max.pc), 3) + ": same verdict.";
    }
  } else if (map.d4.diluted) {
    box_line = "Diluted: with smaller covariances Pc could reach " +
               format_probability(map.d4.sup, std::log10(map.d4.sup), 3) +
               " (above the action threshold); no realistic box is known, so the verdict stays on the nominal Pc.";
  }
  b.fields = brief_fields(decided);
  if (!box_line.empty()) b.fields["verdict_reason"] = b.fields["verdict_reason"].get<std::string>() + " " + box_line;
  b.fields["scaled"] = scaled_fields(map, box_source, realism ? &*realism : nullptr, trend ? &*trend : nullptr);

  EncounterPlaneData d;
  d.miss = a.encounter.plane.miss;
  d.cov = a.encounter.cov_plane_used;
  d.hbr_m = a.conjunction.hbr_m;
  auto plot = encounter_plane_plot(d, 250, 4.0);
  b.figures["encounter_plane"] = {plot->png(), plot->height() / plot->width()};

  const std::string markdown = fill_template(read_text(md), b.fields, md.string());
  PdfInfo info;
  info.title = "Conjunction briefing: " + a.conjunction.primary.name + " vs " +
               a.conjunction.secondary.name;
  info.subject = "TCA " + a.conjunction.tca.iso(3) + " UTC";
  info.author = "apsis " APSIS_VERSION;
  // Same input, same bytes: the date is the CDM's, or SOURCE_DATE_EPOCH when set.
  info.creation_unix_seconds = a.conjunction.creation_date.unix_seconds();
  if (const char* sde = std::getenv("SOURCE_DATE_EPOCH")) {
    char* end = nullptr;
    const long long v = std::strtoll(sde, &end, 10);
    if (end != sde && *end == '\0') info.creation_unix_seconds = v;
  }
  LayoutStyle style;
  style.footer = "apsis " APSIS_VERSION " \xE2\x80\x94 " + fs::path(a.conjunction.source).filename().string() +
                 " \xE2\x80\x94 CDM created " + a.conjunction.creation_date.iso(0) + " UTC";
  // A briefing has as many pages as the template asks (<!-- page --> breaks): when warnings push
  // it over, lay it out again slightly smaller (down to 77 %) before accepting one more.
  int pages = 1;
  for (size_t at = markdown.find("<!-- page -->"); at != std::string::npos;
       at = markdown.find("<!-- page -->", at + 1)) {
    ++pages;
  }
  for (const double scale : {1.0, 0.94, 0.88, 0.82, 0.77}) {
    PdfDocument doc;
    doc.set_info(info);
    style.scale = scale;
    layout_markdown(doc, markdown, b.figures, style, md.string());
    b.pdf = doc.bytes();
    if (doc.page_count() <= pages) break;
  }
  return b;
}

}  // namespace apsis::report
