#include "report/nightly/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "compute/core/constants.h"
#include "compute/core/input_error.h"
#include "compute/core/number_format.h"
#include "compute/time/epoch.h"
#include "report/brief/json_read.h"
#include "report/plot/figure.h"
#include "report/template/mustache_fill.h"
#include "report/template/report_pipeline.h"

#ifndef APSIS_VERSION
#define APSIS_VERSION "0.0.0"
#endif

namespace apsis::report {

namespace {

using nlohmann::json;

int verdict_rank(const std::string& v) { return v == "red" ? 2 : v == "yellow" ? 1 : 0; }

// The key of the decision JSON, or an InputError naming the source and the key.
const json& need(const json& j, const char* key, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(source, 0, key, "missing in the decision JSON");
  return *it;
}

std::optional<double> optional_number(const json& j, const char* key) {
  const double v = number_at(j, key);
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

// Days from the reference date to the TCA [d] (NaN when either is not a date).
double days_to(const std::string& tca, const std::string& reference) {
  const auto t = compute::parse_epoch(tca), r = compute::parse_epoch(reference);
  if (!t || !r) return std::nan("");
  return t->seconds_since(*r) / 86400.0;
}

std::string time_to_tca(double days) {
  if (std::isnan(days)) return "";
  if (days < 0) return "passed";
  // A no-break space: the number and its unit stay on one line.
  if (days < 1)
    return compute::fixed(days * 24, 1) +
           "\xC2\xA0"
           "h";
  return compute::fixed(days, 1) +
         "\xC2\xA0"
         "d";
}

std::string arrow(const std::string& trend) {
  if (trend == "rising") return "\xE2\x86\x91";   // ↑
  if (trend == "falling") return "\xE2\x86\x93";  // ↓
  return "\xE2\x86\x92";                          // →
}

// The sparkline of one event: log10 Pc of its CDMs by creation order on a fixed scale (1e-12 to
// 1), so that rows compare at a glance, with the yellow and red thresholds as faint lines and
// the latest point in the verdict's colour. 48 x 12 pt at 4 px a point (sharp in print).
FigureImage sparkline(const SummaryRow& r) {
  constexpr double kW = 48, kH = 12, kLo = -12, kHi = 0;
  Figure fig(kW, kH, 4.0);
  cairo_t* cr = fig.cr();
  auto y_of = [&](double pc) {
    const double l = std::clamp(pc > 0 ? std::log10(pc) : kLo, kLo, kHi);
    return kH - 1 - (l - kLo) / (kHi - kLo) * (kH - 2);
  };
  cairo_set_line_width(cr, 0.4);
  for (const auto& [t, c] :
       {std::pair{r.yellow, hex("#d4a017", 0.6)}, std::pair{r.red, hex("#c21c21", 0.6)}}) {
    fig.set_color(c);
    cairo_move_to(cr, 0, y_of(t));
    cairo_line_to(cr, kW, y_of(t));
    cairo_stroke(cr);
  }
  const size_t n = r.pc_history.size();
  if (n == 0) return figure_image(fig);
  auto x_of = [&](size_t i) { return n == 1 ? kW - 3 : 2 + (kW - 5) * i / double(n - 1); };
  fig.set_color(hex("#2a3f6b"));
  cairo_set_line_width(cr, 1.1);
  for (size_t i = 0; i < n; ++i) {
    const double x = x_of(i), y = y_of(r.pc_history[i].second);
    if (i == 0) {
      cairo_move_to(cr, x, y);
    } else {
      cairo_line_to(cr, x, y);
    }
  }
  cairo_stroke(cr);
  fig.set_color(r.verdict == "red"      ? hex("#c21c21")
                : r.verdict == "yellow" ? hex("#d4a017")
                                        : hex("#1a8745"));
  cairo_arc(cr, x_of(n - 1), y_of(r.pc_history.back().second), 1.4, 0, 2 * compute::kPi);
  cairo_fill(cr);
  return figure_image(fig);
}

std::string csv_number(double x) {
  if (!std::isfinite(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace

SummaryRow summary_row(const json& d, const std::string& event_id, const std::string& source) {
  SummaryRow r;
  r.event_id = event_id;
  try {
    const json& a = need(d, "assessment", source);
    const json& v = need(d, "verdict", source);
    r.verdict = need(v, "level", source).get<std::string>();
    r.primary = text_at(need(a, "primary", source), "designator");
    r.secondary = text_at(need(a, "secondary", source), "designator");
    r.primary_name = text_at(a.at("primary"), "name");
    r.secondary_name = text_at(a.at("secondary"), "name");
    r.tca = text_at(a, "tca");
    r.miss_m = number_at(a, "miss_distance_m");
    r.method = text_at(v, "method");
    r.pc = number_at(need(a, "pc", source), r.method.c_str());
    if (const auto t = v.find("thresholds"); t != v.end()) {
      r.yellow = number_at(*t, "yellow");
      r.red = number_at(*t, "red");
    }
    for (const auto& reason : need(v, "reasons", source)) {
      if (text_at(reason, "metric") == "pc_box_max")
        r.pc_box_max = optional_number(reason, "value");
    }
    const json& h = need(d, "history", source);
    if (h.is_object()) {
      const json& t = need(h, "trend", source);
      r.trend = text_at(t, "direction");
      r.trend_slope = number_at(t, "slope_log10_per_day");
      r.cdm_count = static_cast<int>(h.at("cdms").size());
      for (const auto& c : h.at("cdms")) {
        r.pc_history.emplace_back(text_at(c, "creation_date"), number_at(c, "pc"));
      }
    } else {
      r.trend = "single CDM";
      r.cdm_count = 1;
      r.pc_history.emplace_back(text_at(a, "creation_date"), r.pc);
    }
  } catch (const json::exception& e) {
    throw InputError(source, 0, "", std::string("not a decision JSON: ") + e.what());
  }
  return r;
}

json to_json(const SummaryRow& r) {
  json hist = json::array();
  for (const auto& [t, pc] : r.pc_history) hist.push_back({t, pc});
  return {{"event_id", r.event_id},
          {"verdict", r.verdict},
          {"primary", r.primary},
          {"secondary", r.secondary},
          {"primary_name", r.primary_name},
          {"secondary_name", r.secondary_name},
          {"tca", r.tca},
          {"miss_m", r.miss_m},
          {"pc", r.pc},
          {"method", r.method},
          {"pc_box_max", r.pc_box_max ? json(*r.pc_box_max) : json()},
          {"trend", r.trend},
          {"trend_slope_log10_per_day", r.trend_slope},
          {"cdm_count", r.cdm_count},
          {"pc_history", hist},
          {"thresholds", {{"yellow", r.yellow}, {"red", r.red}}},
          {"brief", r.brief}};
}

SummaryRow summary_row_from_json(const json& j, const std::string& source) {
  SummaryRow r;
  try {
    r.event_id = j.at("event_id").get<std::string>();
    r.verdict = j.at("verdict").get<std::string>();
    r.primary = j.at("primary").get<std::string>();
    r.secondary = j.at("secondary").get<std::string>();
    r.primary_name = j.at("primary_name").get<std::string>();
    r.secondary_name = j.at("secondary_name").get<std::string>();
    r.tca = j.at("tca").get<std::string>();
    r.miss_m = number_or_nan(j.at("miss_m"));
    r.pc = number_or_nan(j.at("pc"));
    r.method = j.at("method").get<std::string>();
    r.pc_box_max = optional_number(j, "pc_box_max");
    r.trend = j.at("trend").get<std::string>();
    r.trend_slope = number_or_nan(j.at("trend_slope_log10_per_day"));
    r.cdm_count = static_cast<int>(integer_at(j, "cdm_count", 0, std::numeric_limits<int>::max()));
    for (const auto& p : j.at("pc_history")) {
      r.pc_history.emplace_back(p.at(0).get<std::string>(), number_or_nan(p.at(1)));
    }
    r.yellow = number_or_nan(j.at("thresholds").at("yellow"));
    r.red = number_or_nan(j.at("thresholds").at("red"));
    r.brief = j.at("brief").get<std::string>();
  } catch (const json::exception& e) {
    throw InputError(source, 0, "", std::string("not a summary row: ") + e.what());
  }
  return r;
}

std::string change_of(const SummaryEvent& e, const std::string& reference_date) {
  if (days_to(e.row.tca, reference_date) < 0) return "closed";
  if (!e.previous_verdict) return "new";
  const int now = verdict_rank(e.row.verdict), before = verdict_rank(*e.previous_verdict);
  return now > before ? "escalated" : now < before ? "de-escalated" : "unchanged";
}

std::vector<SummaryEvent> ranked(std::vector<SummaryEvent> events,
                                 const std::string& reference_date) {
  std::stable_sort(events.begin(), events.end(), [&](const SummaryEvent& a, const SummaryEvent& b) {
    const bool ca = change_of(a, reference_date) == "closed";
    const bool cb = change_of(b, reference_date) == "closed";
    if (ca != cb) return cb;
    const int va = verdict_rank(a.row.verdict), vb = verdict_rank(b.row.verdict);
    if (va != vb) return va > vb;
    // NaN Pc (not computable) after every number.
    const double pa = std::isnan(a.row.pc) ? -1 : a.row.pc,
                 pb = std::isnan(b.row.pc) ? -1 : b.row.pc;
    if (pa != pb) return pa > pb;
    return a.row.event_id < b.row.event_id;
  });
  return events;
}

std::string csv_field(const std::string& text) {
  std::string t = text;
  if (!t.empty() &&
      (t[0] == '=' || t[0] == '+' || t[0] == '-' || t[0] == '@' || t[0] == '\t' || t[0] == '\r')) {
    t = "'" + t;
  }
  if (t.find_first_of(",\"\r\n") == std::string::npos) return t;
  std::string q = "\"";
  for (const char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

namespace {

using Counts = std::map<std::string, int>;

// summary.json and events.csv of the ranked events, and the counts they give.
SummaryFiles tables_of(const SummaryInput& in, const std::vector<SummaryEvent>& events,
                       Counts& counts) {
  counts = {{"red", 0}, {"yellow", 0},    {"green", 0},        {"closed", 0},
            {"new", 0}, {"escalated", 0}, {"de-escalated", 0}, {"unchanged", 0}};
  SummaryFiles out;

  // summary.json and events.csv: every number as computed.
  json rows = json::array();
  std::string csv =
      "rank,event_id,verdict,change,primary,secondary,primary_name,secondary_name,tca_utc,"
      "days_to_tca,miss_m,pc,pc_method,pc_box_max,trend,trend_slope_log10_per_day,cdms,brief\n";
  int rank = 0;
  for (const SummaryEvent& e : events) {
    const std::string change = change_of(e, in.reference_date);
    ++counts[change];
    if (change != "closed") ++counts[e.row.verdict];
    json j = to_json(e.row);
    j["rank"] = ++rank;
    j["change"] = change;
    j["previous_verdict"] = e.previous_verdict ? json(*e.previous_verdict) : json();
    const double days = days_to(e.row.tca, in.reference_date);
    j["days_to_tca"] = std::isnan(days) ? json() : json(days);
    rows.push_back(j);
    csv += std::to_string(rank) + "," + csv_field(e.row.event_id) + "," + e.row.verdict + "," +
           change + "," + csv_field(e.row.primary) + "," + csv_field(e.row.secondary) + "," +
           csv_field(e.row.primary_name) + "," + csv_field(e.row.secondary_name) + "," +
           csv_field(e.row.tca) + "," + csv_number(days) + "," + csv_number(e.row.miss_m) + "," +
           csv_number(e.row.pc) + "," + csv_field(e.row.method) + "," +
           (e.row.pc_box_max ? csv_number(*e.row.pc_box_max) : "") + "," + csv_field(e.row.trend) +
           "," + csv_number(e.row.trend_slope) + "," + std::to_string(e.row.cdm_count) + "," +
           csv_field(e.row.brief) + "\n";
  }
  json bad = json::array();
  for (const BadCdm& b : in.bad_cdms) bad.push_back({{"path", b.path}, {"error", b.error}});
  json summary = {{"reference_date", in.reference_date},
                  {"events", rows},
                  {"counts", counts},
                  {"cdm_files", in.cdm_files},
                  {"bad_cdms", bad}};
  out.json = summary.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
  out.csv = csv;
  return out;
}

}  // namespace

SummaryFiles make_summary_tables(const SummaryInput& in) {
  Counts counts;
  return tables_of(in, ranked(in.events, in.reference_date), counts);
}

SummaryFiles make_summary(const SummaryInput& in, const SummaryOptions& opt) {
  const std::vector<SummaryEvent> events = ranked(in.events, in.reference_date);
  Counts counts;
  SummaryFiles out = tables_of(in, events, counts);
  int rank = 0;

  // summary.pdf: the same rows, preformatted for reading.
  json pdf_counts = counts;  // Mustache names cannot hold '-'
  pdf_counts["de_escalated"] = counts["de-escalated"];
  json fields = {{"reference_date", in.reference_date}, {"counts", pdf_counts},
                 {"event_count", events.size()},        {"cdm_files", in.cdm_files},
                 {"bad_count", in.bad_cdms.size()},     {"has_bad", !in.bad_cdms.empty()},
                 {"has_events", !events.empty()}};
  std::map<std::string, FigureImage> figures;
  json table = json::array();
  for (const SummaryEvent& e : events) {
    const SummaryRow& r = e.row;
    const std::string spark = "spark" + std::to_string(++rank);
    figures[spark] = sparkline(r);
    const std::string change = change_of(e, in.reference_date);
    std::string verdict = r.verdict;
    for (char& c : verdict) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    table.push_back(
        {{"rank", rank},
         {"verdict", verdict},
         {"event_id", r.event_id},
         {"primary", r.primary_name.empty() ? r.primary : r.primary_name},
         {"secondary", r.secondary_name.empty() ? r.secondary : r.secondary_name},
         {"primary_designator", r.primary},
         {"secondary_designator", r.secondary},
         // "2027-04-15 11:57": minutes are enough to rank, and the blank lets the cell wrap.
         {"tca", r.tca.size() >= 16 ? r.tca.substr(0, 10) + " " + r.tca.substr(11, 5) : r.tca},
         {"to_tca", time_to_tca(days_to(r.tca, in.reference_date))},
         {"miss", compute::format_number(r.miss_m, 3, true) + "\xC2\xA0"
                                                              "m"},  // no-break space
         {"pc", compute::format_probability(r.pc, 3)},
         {"method", r.method},
         {"box_max", r.pc_box_max ? compute::format_probability(*r.pc_box_max, 2) : "\xE2\x80\x94"},
         // An arrow and its measure when there is a fit; else what the history lacks.
         {"trend",
          r.trend == "single CDM" || r.trend == "too few CDMs" || !std::isfinite(r.trend_slope)
              ? r.trend
              : arrow(r.trend) + " " + compute::fixed(r.trend_slope, 2) + "/d"},
         {"cdms", r.cdm_count},
         {"change", change},
         {"spark", spark}});
  }
  fields["events"] = table;
  fields["callout"] = counts["red"] > 0 ? "RED" : counts["yellow"] > 0 ? "YELLOW" : "GREEN";
  json bad_rows = json::array();
  for (const BadCdm& b : in.bad_cdms) bad_rows.push_back({{"path", b.path}, {"error", b.error}});
  fields["bad"] = bad_rows;

  const TemplateFile tpl = read_template(opt.template_dir, "nightly", "summary.md");
  const std::string markdown = fill_template(tpl.text, fields, tpl.path);
  PdfInfo info;
  info.title = "Nightly conjunction summary";
  info.subject = "Events as of " + in.reference_date + " UTC";
  info.author = "apsis " APSIS_VERSION;
  info.creation_unix_seconds = in.document_date;
  LayoutStyle style;
  style.footer = "apsis " APSIS_VERSION " " + std::string(compute::kEmDash) +
                 " nightly summary as of " + in.reference_date + " UTC";
  out.pdf = markdown_to_pdf(markdown, figures, info, style, tpl.path, false);
  return out;
}

}  // namespace apsis::report
