#include "report/mav_report/mav_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "compute/core/constants.h"
#include "compute/core/input_error.h"
#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"
#include "compute/propagate/two_body.h"
#include "render/views/mav_ascent_view.h"
#include "report/pdf/pdf_document.h"
#include "report/plot/figure.h"
#include "report/plot/legend.h"
#include "report/plot/ticks.h"
#include "report/plot/uq_plots.h"
#include "report/template/mustache_fill.h"
#include "report/template/report_pipeline.h"

#ifndef APSIS_VERSION
#define APSIS_VERSION "0.0.0"
#endif

namespace apsis::report {

namespace fs = std::filesystem;
using compute::UqVariable;

namespace {

// Table numbers: significant digits chosen so a column of percentiles of one output reads
// at one resolution (decimals from the output's spread).

// Decimals that show a spread `sd` with about 3 significant digits (0 to 6).
int decimals_for(double sd) {
  if (!(sd > 0)) return 3;
  return std::clamp(2 - static_cast<int>(std::floor(std::log10(sd))), 0, 6);
}

std::string idx(double x) { return fixed(x, 3); }

std::string unit_suffix(const std::string& unit) {
  return unit.empty() ? "[\xE2\x88\x92]" : "[" + unit + "]";
}

// The description without its parenthesis: "periapsis altitude" for tables and titles.
std::string short_name(const UqVariable& v) {
  std::string d = v.description.empty() ? v.name : v.description;
  const size_t p = d.find(" (");
  return p == std::string::npos ? d : d.substr(0, p);
}

std::string label(const UqVariable& v) {
  std::string name = short_name(v);
  return name + " " + unit_suffix(v.unit == "deg" ? "\xC2\xB0" : v.unit);
}

FigureImage image_of(Figure& f) { return figure_image(f); }

// The 3-D fan: the first `count` runs of the sample (a Latin hypercube's rows are in random
// order, so the first rows are a fair draw) re-run with their trajectories recorded, drawn
// twice: the whole ascent from the side of the flight plane, and burn 1 close up.
std::pair<FigureImage, FigureImage> fan_figures(const MavReportInput& in,
                                                const MavReportOptions& opt, int& drawn,
                                                int& failed, std::vector<std::string>& warnings) {
  using namespace compute;
  render::MavAscentViewInput view;
  const double lat = in.study.model.launch_latitude;
  view.launch_site = Eigen::Vector3d(kMarsRadius * std::cos(lat), 0, kMarsRadius * std::sin(lat));
  view.planet_radius = kMarsRadius;
  auto track_of = [&](const MavInputs& x, MavTrajectory& t) {
    const MavOutputs o = run_mav(x, in.study.model, &t);
    render::AscentTrack track;
    for (const auto& p : t.points) {
      track.r.push_back(p.r);
      track.phase.push_back(p.phase);
    }
    track.failed = o.status != 0;
    return track;
  };
  MavTrajectory nominal_trajectory;
  view.nominal = track_of(MavInputs{}, nominal_trajectory);
  // The target orbit: one revolution of the nominal's final state (two-body).
  if (!nominal_trajectory.points.empty()) {
    const auto& last = nominal_trajectory.points.back();
    const CartesianState s{last.r, last.v};
    const double period = orbital_period(s, kMuMars);
    if (std::isfinite(period)) {
      for (int k = 0; k <= 360; ++k)
        view.target_orbit.push_back(propagate_two_body(s, period * k / 360.0, kMuMars).r);
    }
  }
  drawn = 0;
  failed = 0;
  const int n = std::min<int>(opt.fan_runs, static_cast<int>(in.sample.x.rows()));
  for (int r = 0; r < n; ++r) {
    const Eigen::VectorXd row = in.sample.x.row(r).transpose();
    MavTrajectory t;
    render::AscentTrack track = track_of(mav_inputs_from(row.data()), t);
    failed += track.failed ? 1 : 0;
    view.tracks.push_back(std::move(track));
    ++drawn;
  }
  const auto draw = [&](render::MavAscentViewInput::Framing framing, bool legend,
                        const char* note) {
    view.framing = framing;
    render::ViewOptions vo;
    vo.width = opt.render_width;
    vo.height = opt.render_height;
    const render::ViewResult rendered = render::render_mav_ascent_view(view, vo);
    for (const auto& w : rendered.warnings) warnings.push_back(w);
    const double width_pt = 250;
    Figure fig(width_pt, width_pt * vo.height / vo.width, vo.width / width_pt);
    fig.paint_raster(rendered.image);
    TextStyle ts;
    ts.size_pt = 6.2;
    ts.color = {0.93, 0.94, 0.96, 1};
    ts.valign = VAlign::middle;
    if (legend) {
      LegendLayout at;
      at.row = 9;
      at.sample = 12;
      at.line_width = 1.5;
      at.plate_width = 62;
      draw_legend(fig,
                  {{render::kBurn1Color, "burn 1"},
                   {render::kCoastColor, "coast"},
                   {render::kBurn2Color, "burn 2"},
                   {render::kFailedColor, "failed run"}},
                  ts, at);
    }
    TextStyle site = ts;
    site.bold = true;
    const double sx = rendered.tca_x * width_pt / vo.width,
                 sy = rendered.tca_y * width_pt / vo.width;
    if (sx > 0 && sx < width_pt && sy > 0 && sy < fig.height())
      fig.text(sx + 7, sy + 8, "launch", site);
    TextStyle ns = ts;
    ns.size_pt = 5.8;
    ns.color = {0.72, 0.75, 0.82, 1};
    ns.valign = VAlign::bottom;
    ns.align = Align::right;
    fig.text(width_pt - 5, fig.height() - 4, note, ns);
    return image_of(fig);
  };
  FigureImage whole =
      draw(render::MavAscentViewInput::Framing::whole_ascent, true, "graticule 15\xC2\xB0");
  FigureImage close = draw(render::MavAscentViewInput::Framing::burn1, false,
                           "burn 1 close up; graticule 1\xC2\xB0 (59 km)");
  return {whole, close};
}

std::string p_text(double p) {
  if (p < 1e-300) return "< 10\xE2\x81\xBB\xC2\xB3\xE2\x81\xB0\xE2\x81\xB0";
  return format_number(p, 2, true);
}

std::string predicate_rule(const compute::UqPredicate& p) {
  const auto outs = compute::mav_output_variables();
  std::string s;
  for (const auto& c : p.conditions) {
    const UqVariable& v = outs[c.output];
    const std::string unit = v.unit == "deg" ? "\xC2\xB0" : v.unit.empty() ? "" : " " + v.unit;
    if (!s.empty()) s += " and ";
    if (std::isfinite(c.min) && std::isfinite(c.max))
      s += fixed(c.min, 1) + " \xE2\x89\xA4 " + v.name + " \xE2\x89\xA4 " + fixed(c.max, 1) + unit;
    else if (std::isfinite(c.min))
      s += v.name + " \xE2\x89\xA5 " + fixed(c.min, 1) + unit;
    else
      s += v.name + " \xE2\x89\xA4 " + fixed(c.max, 1) + unit;
  }
  if (p.require_nominal) s += (s.empty() ? "" : ", ") + std::string("status nominal");
  return s;
}

// A split threshold with its unit, as the tree diagram and the list of leaves both print it:
// 4 significant digits (the thresholds are midpoints between samples, so more digits say
// nothing; fewer made -0.01136 and -0.0114 look like two different splits).
std::string threshold_text(double t, const UqVariable& v) {
  const std::string unit = v.unit == "deg" ? "\xC2\xB0" : v.unit.empty() ? "" : " " + v.unit;
  return format_number(t, 4, true) + unit;
}

void fill_filtering_fields(const MavReportInput& in, nlohmann::json& f, MavReport& rep) {
  using namespace compute;
  const std::vector<UqVariable> ins = mav_input_variables();
  const UqAnalysis& a = in.analysis;
  nlohmann::json pred = {{"name", "none"}, {"description", "no predicate given"}, {"rule", ""}};
  nlohmann::json fj;
  fj["rows"] = nlohmann::json::array();
  fj["figures"] = nlohmann::json::array();
  if (!a.predicates.empty()) {
    const PredicateAnalysis& pa = a.predicates[0];
    pred = {{"name", pa.predicate.name},
            {"description", pa.predicate.description},
            {"rule", predicate_rule(pa.predicate)}};
    const FilteringResult& r = pa.filtering;
    fj["n"] = std::to_string(r.n_behavioural);
    fj["m"] = std::to_string(r.n_other);
    fj["alpha"] = format_number(r.alpha, 2, false);
    fj["d_crit"] = fixed(r.d_critical, 4);
    // Stephens is a name (Stephens 1970): capitalised on the page, lower case in the API.
    const std::string method = ks2_method_name(r.method);
    fj["method"] = method == "stephens" ? "Stephens" : method;
    if (r.computable) {
      std::vector<int> order(r.inputs.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(),
                       [&](int x, int y) { return r.inputs[x].rank < r.inputs[y].rank; });
      for (size_t k = 0; k < order.size() && k < 10; ++k) {
        const FilteringInput& fi = r.inputs[order[k]];
        fj["rows"].push_back({{"rank", std::to_string(fi.rank)},
                              {"name", fi.name},
                              {"d", fixed(fi.d, 3)},
                              {"p", p_text(fi.p)},
                              {"p_holm", p_text(fi.p_holm)},
                              {"significant", fi.significant ? "yes" : "no"}});
      }
      // The classic MCF picture for the two leading inputs.
      std::vector<bool> beh(static_cast<size_t>(in.sample.x.rows()));
      for (Eigen::Index row = 0; row < in.sample.x.rows(); ++row) {
        const Eigen::VectorXd y = in.sample.y.row(row).transpose();
        beh[static_cast<size_t>(row)] = pa.predicate.holds(y.data(), in.sample.status[row]);
      }
      for (size_t k = 0; k < 2 && k < order.size(); ++k) {
        const int j = order[k];
        FilteringCdfData d;
        d.title = "<b>" + ins[j].name + "</b>: behavioural vs not";
        d.xlabel = label(ins[j]);
        for (Eigen::Index row = 0; row < in.sample.x.rows(); ++row) {
          (beh[static_cast<size_t>(row)] ? d.behavioural : d.non_behavioural)
              .push_back(in.sample.x(row, j));
        }
        d.d = r.inputs[j].d;
        d.p = r.inputs[j].p;
        auto fig = filtering_cdf_plot(d, 250, 4.0);
        const std::string name = "mcf_" + ins[j].name;
        rep.figures[name] = image_of(*fig);
        fj["figures"].push_back(
            {{"name", name}, {"caption", "CDFs of " + ins[j].name + " in the two classes"}});
      }
    } else {
      fj["rows"].push_back({{"rank", ""},
                            {"name", r.reason},
                            {"d", ""},
                            {"p", ""},
                            {"p_holm", ""},
                            {"significant", ""}});
    }
  }
  f["predicate"] = pred;
  f["filtering"] = fj;

  f["has_tree"] = a.tree.has_value();
  if (a.tree) {
    const CartTree& t = *a.tree;
    TreeDiagramData td;
    // The predicate's name is the study file's text: escaped for Pango markup.
    td.title = "<b>Classification tree</b> of the " +
               escape_markup(a.predicates[0].predicate.name) + " predicate";
    td.class_name = "behavioural";
    td.max_depth = in.study.analysis.tree_depth;
    for (const CartNode& n : t.nodes) {
      TreeDiagramNode d;
      if (n.input >= 0)
        d.split = ins[n.input].name + " \xE2\x89\xA4 " + threshold_text(n.threshold, ins[n.input]);
      d.n = n.n;
      d.behavioural_fraction =
          n.n > 0 && n.class_count.size() > 1 ? static_cast<double>(n.class_count[1]) / n.n : 0;
      d.left = n.left;
      d.right = n.right;
      td.nodes.push_back(d);
    }
    auto fig = tree_diagram(td, 500, 4.0);
    rep.figures["tree"] = image_of(*fig);
    nlohmann::json splits = nlohmann::json::array();  // the boxes' texts, for the tests
    for (const TreeDiagramNode& d : td.nodes)
      if (!d.split.empty()) splits.push_back(d.split);
    std::vector<std::string> names;
    for (const UqVariable& v : ins) names.push_back(v.name);
    nlohmann::json tj;
    tj["caption"] =
        "CART tree (entropy criterion, classes weighted to balance, depth \xE2\x89\xA4 " +
        std::to_string(td.max_depth) + ", leaves \xE2\x89\xA5 " +
        format_number(100 * in.study.analysis.tree_min_leaf_fraction, 2, false) +
        " % of the runs); yes: the condition holds; boxes give the runs and their behavioural "
        "share";
    // The main leaves: those richest in non-behavioural runs first, each with its lift over the
    // base rate (the conditions of each leaf's path, cart_leaf_conditions).
    {
      const std::vector<int> leaves = cart_leaves(t);
      const CartNode& root = t.nodes[0];
      const double base = root.n > 0 ? static_cast<double>(root.class_count[0]) / root.n : 0;
      std::vector<size_t> order(leaves.size());
      std::iota(order.begin(), order.end(), size_t{0});
      const auto share = [&](size_t i) {
        const CartNode& n = t.nodes[leaves[i]];
        return n.n > 0 ? static_cast<double>(n.class_count[0]) / n.n : 0.0;
      };
      std::stable_sort(order.begin(), order.end(),
                       [&](size_t a, size_t b) { return share(a) > share(b); });
      nlohmann::json lines = nlohmann::json::array();
      for (size_t k = 0; k < order.size() && k < 6; ++k) {
        const size_t i = order[k];
        const CartNode& n = t.nodes[leaves[i]];
        // The same words and numbers as the diagram's boxes (threshold_text).
        std::string cond;
        for (const CartCondition& c : cart_leaf_conditions(t, leaves[i])) {
          cond += (cond.empty() ? "" : " and ") + ins[c.input].name +
                  (c.upper ? " \xE2\x89\xA4 " : " > ") + threshold_text(c.threshold, ins[c.input]);
        }
        if (cond.empty()) cond = "all runs";
        const double sh = share(i);
        std::string line = cond + ": " + std::to_string(n.class_count[0]) + " of " +
                           std::to_string(n.n) + " runs non-behavioural (" + fixed(100 * sh, 1) +
                           " %";
        if (base > 0)
          line +=
              ", " + fixed(sh / base, 1) + "\xC3\x97 the " + fixed(100 * base, 1) + " % base rate";
        lines.push_back(line + ")");
      }
      tj["rules"] = lines;
    }
    std::vector<int> order(t.importance.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int x, int y) { return t.importance[x] > t.importance[y]; });
    std::string imp;
    for (size_t k = 0; k < order.size() && k < 5; ++k) {
      if (t.importance[order[k]] <= 0) break;
      imp += (k ? ", " : "") + names[order[k]] + " " + fixed(t.importance[order[k]], 2);
    }
    tj["importances"] = imp.empty() ? "no split" : imp;
    tj["splits"] = splits;
    f["tree"] = tj;
  }
}

std::string percent_label(double p) { return compute::percent_level(p) + " %"; }

std::string unit_text(const UqVariable& v) { return v.unit == "deg" ? "\xC2\xB0" : v.unit; }

std::string with_unit(double x, const std::string& unit) {
  std::string v = format_number(x, 3, false);
  if (!v.empty() && v[0] == '-') v = "\xE2\x88\x92" + v.substr(1);
  if (unit.empty()) return v;
  return unit == "\xC2\xB0" ? v + unit : v + " " + unit;
}

// "att_pitch must be known to within +-0.148 deg ..." from the solve, honest about its status.
std::string requirement_sentence(const compute::RequirementAnalysis& r, bool with_name = true) {
  using namespace compute;
  const auto ins = mav_input_variables(), outs = mav_output_variables();
  const UqVariable& in = ins[r.requirement.input];
  const UqVariable& out = outs[r.requirement.output];
  const RequirementFit& f = r.solve.chosen();
  const std::string iu = unit_text(in), ou = unit_text(out);
  const std::string band =
      "[" + fixed(r.requirement.min, 1) + ", " + fixed(r.requirement.max, 1) + "] " + ou;
  const std::string tails = percent_label(r.requirement.p_lo) + " and " +
                            percent_label(r.requirement.p_hi) + " tails of " + out.name;
  // The requirement's name is the study file's text: escaped for the Markdown it enters.
  const std::string head = with_name ? "**" + escape_markdown(r.requirement.name) + "**: " : "";
  switch (f.status) {
    case RequirementStatus::NotMetAtNominal:
      return head + "Not met even with " + in.name +
             " at its median: the other inputs alone push the " + tails + " out of " + band + ".";
    case RequirementStatus::Bounded:
      // A side of the signed fit without a crossing ends at the sampled edge: that edge is
      // where the runs stop, not a bound, so it is named as such.
      if (!r.solve.used_abs && f.crossed_lo != f.crossed_hi) {
        const std::string edge =
            f.crossed_hi ? "minimum " + with_unit(f.x_lo, iu) : "maximum " + with_unit(f.x_hi, iu);
        return head + in.name +
               (f.crossed_hi ? " must stay at or below " + with_unit(f.x_hi, iu)
                             : " must stay at or above " + with_unit(f.x_lo, iu)) +
               " (signed fit, " + with_unit(f.d_max, iu) + " from its median) for the " + tails +
               " to stay in " + band +
               "; on the other side the fitted tails never leave the band: no crossing out to the "
               "sampled " +
               edge + ".";
      }
      return head + in.name + " must be known to within \xC2\xB1" + with_unit(f.d_max, iu) +
             (r.solve.used_abs ? ""
                               : " (signed fit: " + with_unit(f.x_lo, iu) + " to " +
                                     with_unit(f.x_hi, iu) + ")") +
             " for the " + tails + " to stay in " + band + ".";
    default:
      return head + "Met over the whole sampled range of " + in.name + " (\xC2\xB1" +
             with_unit(f.d_max, iu) + "): the study does not bound this input.";
  }
}

void fill_requirement_fields(const MavReportInput& in, nlohmann::json& f, MavReport& rep) {
  using namespace compute;
  const auto ins = mav_input_variables(), outs = mav_output_variables();
  nlohmann::json list = nlohmann::json::array();
  f["trend_bins"] = std::to_string(in.study.analysis.trend_bins);
  for (size_t i = 0; i < in.analysis.requirements.size(); ++i) {
    const RequirementAnalysis& r = in.analysis.requirements[i];
    const UqVariable& iv = ins[r.requirement.input];
    const UqVariable& ov = outs[r.requirement.output];
    nlohmann::json j;
    j["name"] = r.requirement.name;
    j["output"] = ov.name;
    j["unit"] = unit_text(ov);
    j["input"] = iv.name;
    j["p_lo"] = percent_label(r.requirement.p_lo);
    j["p_hi"] = percent_label(r.requirement.p_hi);
    j["min"] = fixed(r.requirement.min, 1);
    j["max"] = fixed(r.requirement.max, 1);
    j["verdict"] = requirement_sentence(r, false);
    {
      // Each bin's tail percentile rests on the bin's runs alone: say how many lie beyond it.
      const int bins = std::max<int>(1, static_cast<int>(r.abs_bins.x.size()));
      const int per_bin = in.analysis.runs / bins;
      const double beyond = tail_runs_expected(per_bin, r.requirement.p_lo);
      j["bin_note"] = beyond < kTailRunsResolved
                          ? " Each of the solve's " + std::to_string(bins) + " bins holds about " +
                                std::to_string(per_bin) + " runs, so " +
                                format_number(beyond, 2, false) + " are expected beyond its " +
                                percent_label(r.requirement.p_lo) +
                                " level: the tail lines are fitted through the bins' most extreme "
                                "runs, not through resolved percentiles."
                          : "";
    }
    // The figure: the tails over bins of |x - c| (or x for a signed fit), the fitted lines, the
    // band.
    TrendPlotData d;
    d.title = "<b>" + ov.name + "</b> against |" + iv.name + " \xE2\x88\x92 median|";
    d.xlabel = "|" + iv.name + " \xE2\x88\x92 median| " + unit_suffix(unit_text(iv));
    d.ylabel = label(ov);
    const char* names[3] = {"", "50 %", ""};
    const std::string lo_name = percent_label(r.requirement.p_lo),
                      hi_name = percent_label(r.requirement.p_hi);
    names[0] = lo_name.c_str();
    names[2] = hi_name.c_str();
    {
      for (int l = 0; l < 3; ++l) {
        TrendPlotLine line;
        line.label = names[l];
        line.x = r.abs_bins.x;
        line.q = r.abs_bins.q[l];
        const LineFit lf = l == 0   ? r.solve.abs_fit.low
                           : l == 2 ? r.solve.abs_fit.high
                                    : fit_line(r.abs_bins.x, r.abs_bins.q[1]);
        line.slope = lf.slope;
        line.intercept = lf.intercept;
        d.lines.push_back(line);
      }
    }
    if (std::isfinite(r.requirement.min)) d.requirement_lo = r.requirement.min;
    if (std::isfinite(r.requirement.max)) d.requirement_hi = r.requirement.max;
    TrendPlotData sd = d;  // the signed trend: the study's percentile lines against the input
    sd.title = "<b>" + ov.name + "</b> against " + iv.name;
    sd.xlabel = iv.name + " " + unit_suffix(unit_text(iv));
    sd.lines.clear();
    for (int l = 0; l < 3; ++l) {
      TrendPlotLine line;
      line.label = names[l];
      line.x = r.trend.lines[l].x;
      line.q = r.trend.lines[l].q;
      line.slope = r.trend.lines[l].fit.slope;
      line.intercept = r.trend.lines[l].fit.intercept;
      sd.lines.push_back(line);
    }
    const RequirementFit& abs_fit = r.solve.abs_fit;
    // Where a fitted tail leaves the band the label gives the bound; where none does, it says
    // "no crossing" (the shaded range then ends at the sampled edge, which bounds nothing).
    if (abs_fit.status != RequirementStatus::NotMetAtNominal) {
      d.solved = std::make_pair(0.0, abs_fit.d_max);
      d.solved_label =
          abs_fit.crossed_hi
              ? "allowed by this fit: |" + iv.name + " \xE2\x88\x92 median| \xE2\x89\xA4 " +
                    with_unit(abs_fit.d_max, unit_text(iv))
              : "no crossing up to the sampled edge, " + with_unit(abs_fit.d_max, unit_text(iv));
    }
    const RequirementFit& signed_fit = r.solve.signed_fit;
    if (signed_fit.status != RequirementStatus::NotMetAtNominal) {
      sd.solved = std::make_pair(signed_fit.x_lo, signed_fit.x_hi);
      const std::string iu = unit_text(iv);
      if (signed_fit.crossed_lo && signed_fit.crossed_hi) {
        sd.solved_label = "allowed by this fit: " + with_unit(signed_fit.x_lo, iu) +
                          " \xE2\x89\xA4 " + iv.name + " \xE2\x89\xA4 " +
                          with_unit(signed_fit.x_hi, iu);
      } else if (signed_fit.crossed_hi) {
        sd.solved_label = "allowed by this fit: " + iv.name + " \xE2\x89\xA4 " +
                          with_unit(signed_fit.x_hi, iu) + "; no crossing below";
      } else if (signed_fit.crossed_lo) {
        sd.solved_label = "allowed by this fit: " + iv.name + " \xE2\x89\xA5 " +
                          with_unit(signed_fit.x_lo, iu) + "; no crossing above";
      } else {
        sd.solved_label = "no crossing inside the sampled range";
      }
    }
    // A faint cloud of the nominal runs behind the bins (every 4th, to keep the picture light).
    for (Eigen::Index row = 0; row < in.sample.x.rows(); row += 4) {
      if (in.sample.status[static_cast<size_t>(row)] != 0) continue;
      const double x = in.sample.x(row, r.requirement.input);
      d.scatter_x.push_back(std::abs(x - r.solve.centre));
      d.scatter_y.push_back(in.sample.y(row, r.requirement.output));
      sd.scatter_x.push_back(x);
      sd.scatter_y.push_back(in.sample.y(row, r.requirement.output));
    }
    auto fig = trend_plot(d, 250, 4.0);
    const std::string fname = "requirement_" + std::to_string(i);
    rep.figures[fname] = image_of(*fig);
    j["figure"] = fname;
    auto sfig = trend_plot(sd, 250, 4.0);
    rep.figures[fname + "_signed"] = image_of(*sfig);
    j["figure_signed"] = fname + "_signed";
    j["caption_signed"] = "The same in " + std::to_string(r.trend.lines[0].x.size()) + " bins of " +
                          iv.name +
                          std::string(r.solve.used_abs ? "" : " (the fit the solve kept)");
    j["caption"] = "Tails and median in " + std::to_string(r.abs_bins.x.size()) + " bins of |" +
                   iv.name + " \xE2\x88\x92 median|" +
                   std::string(r.solve.used_abs ? " (the fit the solve kept)" : "");
    nlohmann::json ranking = nlohmann::json::array();
    const double range = std::max(1e-300, 0.0);
    (void)range;
    for (size_t k = 0; k < r.ranking.size() && k < 8; ++k) {
      const InputTrend& t = r.ranking[k];
      const int jn = mav_input_index(t.name);
      const std::string per = " " + ov.unit + "/" + (jn >= 0 ? unit_text(ins[jn]) : "");
      bool nonlinear = false;
      for (const auto& l : t.lines) nonlinear = nonlinear || l.nonlinear;
      ranking.push_back({{"rank", std::to_string(t.rank)},
                         {"input", t.name},
                         {"s_lo", format_number(t.lines[0].fit.slope, 3, true)},
                         {"s_mid", format_number(t.lines[1].fit.slope, 3, true)},
                         {"s_hi", format_number(t.lines[2].fit.slope, 3, true)},
                         {"r2", fixed(t.lines[1].fit.r2, 2)},
                         {"swing", fixed(t.max_normalised_swing, 3)},
                         {"flag", nonlinear ? "nonlinear" : ""}});
    }
    j["ranking"] = ranking;
    list.push_back(j);
  }
  f["requirements"] = list;
}

// An index and its 95 % interval at the decimals the interval justifies (compute::
// sobol_decimals): N = 64 gives intervals of +-0.2, and three decimals would claim 0.001.
std::string index_at(double x, double lo, double hi) {
  return fixed(x, compute::sobol_decimals(lo, hi));
}
std::string interval(double lo, double hi) {
  const int d = compute::sobol_decimals(lo, hi);
  return "[" + fixed(lo, d) + ", " + fixed(hi, d) + "]";
}

// The short mark of a warning in the Sobol table, and the sentence that explains it.
std::string warning_mark(const std::string& kind) {
  if (kind == "wide_interval") return "wide";
  if (kind == "above_total_beyond_noise") return "S > S_T";
  if (kind == "negative_beyond_noise") return "S < 0";
  return "interval outside [0, 1]";
}
std::string warning_sentence(const std::string& kind) {
  if (kind == "wide_interval")
    return "*wide*: the 95 % interval is wider than 0.2, so the index is known no better than "
           "\xC2\xB1 0.1 and only the digits shown are justified";
  if (kind == "above_total_beyond_noise")
    return "*S > S_T*: the first-order estimate exceeds the total by more than 2 bootstrap sd, "
           "which no model allows: the design is too small for this input";
  if (kind == "negative_beyond_noise")
    return "*S < 0*: the first-order estimate is below 0 by more than 2 bootstrap sd";
  return "*interval outside [0, 1]*: the interval reaches below 0 or past 1, where no index lies "
         "(the estimators are not clipped): sampling noise of this size";
}

std::vector<int> order_by(const Eigen::VectorXd& v) {
  std::vector<int> o(static_cast<size_t>(v.size()));
  std::iota(o.begin(), o.end(), 0);
  std::stable_sort(o.begin(), o.end(), [&](int a, int b) { return v[a] > v[b]; });
  return o;
}

void fill_sensitivity_fields(const MavReportInput& in, nlohmann::json& f, MavReport& rep) {
  using namespace compute;
  const std::vector<UqVariable> ins = mav_input_variables(), outs = mav_output_variables();
  const UqAnalysisSettings& st = in.study.analysis;
  const bool have_sobol = in.sobol.has_value() && !in.sobol_indices.empty();
  if (have_sobol) {
    nlohmann::json s;
    s["n"] = std::to_string(in.sobol->n);
    s["runs"] = std::to_string(in.sobol->table.x.rows());
    s["bootstrap"] = std::to_string(in.sobol_bootstrap > 0 ? in.sobol_bootstrap : st.bootstrap);
    // The indices are over the base rows whose k + 2 runs all flew (sobol_study_indices): say
    // how many were left out, or the table reads as N rows' worth of estimates.
    const std::vector<int> excluded = sobol_failed_base_rows(*in.sobol);
    s["excluded"] =
        excluded.empty()
            ? ""
            : " " + std::to_string(excluded.size()) + " of the " + std::to_string(in.sobol->n) +
                  " base rows had a failed run and are left out of every block (N used = " +
                  std::to_string(in.sobol->n - static_cast<int>(excluded.size())) + ").";
    nlohmann::json rows = nlohmann::json::array(), sums = nlohmann::json::array(),
                   figs = nlohmann::json::array();
    nlohmann::json row_figs = nlohmann::json::array();
    std::vector<std::string> kinds_seen;  // the warnings of the quoted rows, in first-seen order
    nlohmann::json warnings_json = nlohmann::json::array();
    for (int o : st.outputs) {
      const SobolIndices& si = in.sobol_indices[o];
      const std::vector<int> order = order_by(si.ST);
      const std::string oname = short_name(outs[o]);
      const std::vector<SobolWarning> warns = sobol_warnings(si);
      for (const SobolWarning& w : warns) {
        warnings_json.push_back({{"output", outs[o].name},
                                 {"input", ins[w.input].name},
                                 {"index", w.index},
                                 {"kind", w.kind}});
      }
      for (int r = 0; r < 4 && r < static_cast<int>(order.size()); ++r) {
        const int j = order[r];
        std::string note;
        for (const SobolWarning& w : warns) {
          if (w.input != j) continue;
          const std::string m =
              (w.kind == "above_total_beyond_noise" || w.kind == "negative_beyond_noise")
                  ? warning_mark(w.kind)
                  : (w.index == "ST" ? "S_T" : w.index) + " " + warning_mark(w.kind);
          if (note.find(m) == std::string::npos) note += (note.empty() ? "" : "; ") + m;
          if (std::find(kinds_seen.begin(), kinds_seen.end(), w.kind) == kinds_seen.end())
            kinds_seen.push_back(w.kind);
        }
        rows.push_back({{"output", r == 0 ? oname : ""},
                        {"input", ins[j].name},
                        {"s", index_at(si.S[j], si.S_lo[j], si.S_hi[j])},
                        {"s_ci", interval(si.S_lo[j], si.S_hi[j])},
                        {"st", index_at(si.ST[j], si.ST_lo[j], si.ST_hi[j])},
                        {"st_ci", interval(si.ST_lo[j], si.ST_hi[j])},
                        {"note", note}});
      }
      // The sums with their intervals; "interactions" only when the 95 % interval of
      // sum S_T - sum S (the same resamples) lies above 0.2, "close to additive" only when
      // that of sum S lies above 0.85.
      double gap_lo = si.sum_ST - si.sum_S, gap_hi = gap_lo;
      if (si.ST_boot.rows() > 0) {
        std::vector<double> g(static_cast<size_t>(si.ST_boot.rows()));
        for (Eigen::Index b = 0; b < si.ST_boot.rows(); ++b)
          g[static_cast<size_t>(b)] = si.ST_boot.row(b).sum() - si.S_boot.row(b).sum();
        std::sort(g.begin(), g.end());
        gap_lo = quantile_type7_sorted(g, 0.025);
        gap_hi = quantile_type7_sorted(g, 0.975);
      }
      (void)gap_hi;
      sums.push_back("**" + oname +
                     "**: \xCE\xA3S = " + index_at(si.sum_S, si.sum_S_lo, si.sum_S_hi) + " " +
                     interval(si.sum_S_lo, si.sum_S_hi) +
                     ", \xCE\xA3S_T = " + index_at(si.sum_ST, si.sum_ST_lo, si.sum_ST_hi) + " " +
                     interval(si.sum_ST_lo, si.sum_ST_hi) +
                     (gap_lo > 0.2         ? " (interactions)"
                      : si.sum_S_lo > 0.85 ? " (close to additive)"
                                           : ""));
      SobolBarsData bd;
      bd.title = "<b>" + oname + "</b>";
      for (const UqVariable& v : ins) bd.names.push_back(v.name);
      bd.s.assign(si.S.data(), si.S.data() + si.S.size());
      bd.st.assign(si.ST.data(), si.ST.data() + si.ST.size());
      bd.s_lo.assign(si.S_lo.data(), si.S_lo.data() + si.S_lo.size());
      bd.s_hi.assign(si.S_hi.data(), si.S_hi.data() + si.S_hi.size());
      bd.st_lo.assign(si.ST_lo.data(), si.ST_lo.data() + si.ST_lo.size());
      bd.st_hi.assign(si.ST_hi.data(), si.ST_hi.data() + si.ST_hi.size());
      bd.top = 8;
      auto fig = sobol_bars_plot(bd, 250, 4.0);
      const std::string name = "sobol_" + outs[o].name;
      rep.figures[name] = image_of(*fig);
      row_figs.push_back({{"name", name}, {"caption", "Sobol indices of " + outs[o].name}});
      if (row_figs.size() == 2) {
        figs.push_back({{"figures", row_figs}});
        row_figs = nlohmann::json::array();
      }
    }
    {  // Additivity at a glance: the sums per output, in the same chart style.
      SobolBarsData sd;
      sd.title = "<b>Sums</b> per output";
      for (int o : st.outputs) {
        sd.names.push_back(outs[o].name);
        const SobolIndices& si = in.sobol_indices[o];
        sd.s.push_back(si.sum_S);
        sd.st.push_back(si.sum_ST);
        sd.s_lo.push_back(si.sum_S_lo);
        sd.s_hi.push_back(si.sum_S_hi);
        sd.st_lo.push_back(si.sum_ST_lo);
        sd.st_hi.push_back(si.sum_ST_hi);
      }
      sd.top = static_cast<int>(sd.names.size());
      sd.axis_max = std::numeric_limits<double>::infinity();  // a sum of S_T may reach k
      auto fig = sobol_bars_plot(sd, 250, 4.0);
      rep.figures["sobol_sums"] = image_of(*fig);
      row_figs.push_back({{"name", "sobol_sums"},
                          {"caption", "\xCE\xA3S and \xCE\xA3S_T: near 1 both when additive"}});
      if (row_figs.size() == 2) {
        figs.push_back({{"figures", row_figs}});
        row_figs = nlohmann::json::array();
      }
    }
    if (!row_figs.empty()) figs.push_back({{"figures", row_figs}});
    s["rows"] = rows;
    s["sums"] = sums;
    nlohmann::json wl = nlohmann::json::array();
    for (const std::string& k : kinds_seen) wl.push_back(warning_sentence(k) + ".");
    s["warnings"] = wl;
    s["has_warnings"] = !kinds_seen.empty();
    s["warning_list"] = warnings_json;  // every output's and input's, as sobol.json gives them
    s["figure_rows"] = figs;
    f["sobol"] = s;
  }
  const UqAnalysis& a = in.analysis;
  f["has_pce"] = a.pce.has_value();
  if (a.pce) {
    const PceFit& p = *a.pce;
    nlohmann::json j;
    j["degree"] = std::to_string(st.pce_degree);
    j["interaction"] = std::to_string(st.pce_interaction);
    j["terms"] = std::to_string(p.indices.size());
    j["runs"] = std::to_string(a.pce_runs);
    j["oversampling"] = fixed(static_cast<double>(p.n) / static_cast<double>(p.indices.size()), 1);
    nlohmann::json rows = nlohmann::json::array();
    for (size_t c = 0; c < st.outputs.size(); ++c) {
      const int o = st.outputs[c];
      const Eigen::VectorXd pst = p.ST.col(static_cast<Eigen::Index>(c));
      const std::vector<int> order = order_by(pst);
      std::string top;
      for (int r = 0; r < 3; ++r) {
        const int k = order[r];
        top += (r ? ", " : "") + ins[k].name + " " + idx(pst[k]);
        if (have_sobol) {
          const SobolIndices& si = in.sobol_indices[o];
          top += " (" + index_at(si.ST[k], si.ST_lo[k], si.ST_hi[k]) + ")";
        }
      }
      rows.push_back({{"output", short_name(outs[o])},
                      {"loo", format_number(p.loo_error[static_cast<Eigen::Index>(c)], 2, true)},
                      {"top", top}});
    }
    j["rows"] = rows;
    // Without a pick-freeze design the PCE's indices are the page's only ones: draw them as
    // the Sobol bars would be (no intervals: the metamodel gives none).
    nlohmann::json figs = nlohmann::json::array(), row_figs = nlohmann::json::array();
    if (!have_sobol) {
      for (size_t c = 0; c < st.outputs.size(); ++c) {
        const int o = st.outputs[c];
        SobolBarsData bd;
        bd.title = "<b>" + short_name(outs[o]) + "</b> (PCE)";
        for (const UqVariable& v : ins) bd.names.push_back(v.name);
        const Eigen::VectorXd ps = p.S.col(static_cast<Eigen::Index>(c)),
                              pt = p.ST.col(static_cast<Eigen::Index>(c));
        bd.s.assign(ps.data(), ps.data() + ps.size());
        bd.st.assign(pt.data(), pt.data() + pt.size());
        bd.top = 8;
        auto fig = sobol_bars_plot(bd, 250, 4.0);
        const std::string name = "pce_" + outs[o].name;
        rep.figures[name] = image_of(*fig);
        row_figs.push_back({{"name", name}, {"caption", "PCE Sobol indices of " + outs[o].name}});
        if (row_figs.size() == 2) {
          figs.push_back({{"figures", row_figs}});
          row_figs = nlohmann::json::array();
        }
      }
      if (!row_figs.empty()) {
        // A lone figure would be laid out at the full width: keep it at half with a blank twin.
        Figure blank(250, 10, 1.0);
        FigureImage twin = figure_image(blank);
        twin.aspect = rep.figures[row_figs[0]["name"].get<std::string>()].aspect;
        rep.figures["blank"] = twin;
        row_figs.push_back({{"name", "blank"}, {"caption", ""}});
        figs.push_back({{"figures", row_figs}});
      }
    }
    j["figure_rows"] = figs;
    f["pce"] = j;
  }
}

// One sentence an output, a predicate and a requirement, from the numbers themselves.
nlohmann::json findings(const MavReportInput& in,
                        const std::vector<compute::AcceptanceCheck>& criteria) {
  using namespace compute;
  (void)criteria;
  const std::vector<UqVariable> ins = mav_input_variables(), outs = mav_output_variables();
  const UqAnalysis& a = in.analysis;
  const UqAnalysisSettings& st = in.study.analysis;
  const bool have_sobol = in.sobol.has_value() && !in.sobol_indices.empty();
  nlohmann::json out = nlohmann::json::array();
  for (size_t c = 0; c < st.outputs.size(); ++c) {
    const int o = st.outputs[c];
    Eigen::VectorXd total;
    std::string source;
    if (have_sobol) {
      total = in.sobol_indices[o].ST;
      source = "pick-freeze";
    } else if (a.pce) {
      total = a.pce->ST.col(static_cast<Eigen::Index>(c));
      source = "PCE";
    } else {
      continue;
    }
    const std::vector<int> order = order_by(total);
    const std::string oname = short_name(outs[o]);
    // Pick-freeze indices at the digits their intervals justify; the PCE's have no interval.
    const auto q = [&](int j) {
      if (!have_sobol) return idx(total[j]);
      const SobolIndices& si = in.sobol_indices[o];
      return index_at(si.ST[j], si.ST_lo[j], si.ST_hi[j]);
    };
    std::string s = "**" + oname + "**: " + ins[order[0]].name + " (S_T " + q(order[0]) + ")";
    if (total[order[1]] > 0.05) s += ", then " + ins[order[1]].name + " (" + q(order[1]) + ")";
    if (total[order[2]] > 0.05) s += " and " + ins[order[2]].name + " (" + q(order[2]) + ")";
    s += ".";
    (void)source;
    out.push_back(s);
  }
  if (!a.predicates.empty() && a.predicates[0].filtering.computable) {
    const FilteringResult& r = a.predicates[0].filtering;
    const int top = top_ks_input(r);
    const double share = 100.0 * r.n_behavioural / std::max(1, r.n_behavioural + r.n_other);
    out.push_back(fixed(share, 1) + " % of the runs meet **" +
                  escape_markdown(a.predicates[0].predicate.name) + "**; the KS ranking puts " +
                  ins[top].name + " first (D = " + fixed(r.inputs[top].d, 3) + ").");
  }
  for (const RequirementAnalysis& r : a.requirements) {
    out.push_back(requirement_sentence(r));
  }
  return out;
}

}  // namespace

std::string default_mav_template_dir() { return bundled_template_dir("mav"); }

MavReport make_mav_report(const MavReportInput& in, const MavReportOptions& opt) {
  using namespace compute;
  MavReport rep;
  const TemplateFile tpl = read_template(opt.template_dir, "mav", "report.md");
  const std::vector<UqVariable> ins = mav_input_variables(), outs = mav_output_variables();
  const UqAnalysis& a = in.analysis;
  const UqAnalysisSettings& st = in.study.analysis;
  nlohmann::json f;
  const bool have_sobol = in.sobol.has_value() && !in.sobol_indices.empty();
  f["has_sobol"] = have_sobol;
  f["runs"] = std::to_string(a.runs);
  f["seed"] = std::to_string(in.study.seed);
  f["bootstrap"] = std::to_string(st.bootstrap);
  f["target"] = fixed(in.study.model.target_altitude / 1000.0, 0) + " km circular, " +
                fixed(in.study.model.target_inclination * 180.0 / kPi, 1) + "\xC2\xB0";
  f["input_count"] = std::to_string(ins.size());
  f["model_description"] =
      "single-stage restartable vehicle with liquid-injection TVC, 3-DOF RK4; burn 1 cut off on "
      "the navigated "
      "apoapsis, coast to it, burn 2 cut off on the navigated circular speed; guidance on an "
      "inertial navigation "
      "solution with attitude-knowledge and IMU errors";
  {
    int normals = 0, uniforms = 0, others = 0;
    for (const Distribution& d : in.study.inputs) {
      if (d.kind() == Distribution::Kind::Normal)
        ++normals;
      else if (d.kind() == Distribution::Kind::Uniform)
        ++uniforms;
      else
        ++others;
    }
    f["input_kinds"] = std::to_string(normals) + " normal, " + std::to_string(uniforms) +
                       " uniform" + (others ? ", " + std::to_string(others) + " other" : "");
  }
  f["lhs_kind"] = in.study.centred_lhs ? "centred" : "random";
  {
    std::string t = a.failures == 0 ? "no failed runs"
                                    : std::to_string(a.failures) +
                                          (a.failures == 1 ? " failed run (" : " failed runs (");
    if (a.failures > 0) {
      bool first = true;
      for (const auto& [s, c] : a.status_counts) {
        if (s == 0) continue;
        t += (first ? "" : ", ") + std::to_string(c) + " " + mav_status_name(s);
        first = false;
      }
      // Where they are used and where not, as the analysis does it (compute/uq/analysis.h).
      t += std::string("), kept in the percentiles, filtering and tree (counted non-behavioural)") +
           (a.pce ? ", left out of the PCE fit" : "");
    }
    f["failures_text"] = t;
  }
  {
    // Only what was computed: a PCE is named when one was fitted, and why not otherwise.
    const std::string no_pce =
        st.pce ? "no polynomial chaos metamodel (too few nominal runs for its basis)"
               : "no polynomial chaos metamodel (disabled in the study)";
    const std::string pce = a.pce ? "a polynomial chaos metamodel on the LHS runs" : no_pce;
    f["sensitivity_design"] = have_sobol
                                  ? "pick-freeze Sobol, N = " + std::to_string(in.sobol->n) + " (" +
                                        std::to_string(in.sobol->table.x.rows()) + " runs); " + pce
                                  : pce + "; no pick-freeze design given";
  }

  // Table 1 and the distribution figures.
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json cdf_rows = nlohmann::json::array();
  nlohmann::json pending = nlohmann::json::array();
  std::optional<double> band_median;
  {
    // A percentile with fewer than kTailRunsResolved runs expected beyond it is read between
    // the few most extreme runs: marked in the header and said in the caption.
    const std::vector<double> levels = paper_percentile_levels();
    std::vector<std::string> unresolved;
    for (size_t i = 0; i < levels.size(); ++i) {
      const bool ok = tail_runs_expected(a.runs, levels[i]) >= kTailRunsResolved;
      f["h" + std::to_string(i)] = percent_label(levels[i]) + (ok ? "" : "\xE2\x80\xA0");
      if (!ok) unresolved.push_back(percent_label(levels[i]));
    }
    std::string note;
    if (!unresolved.empty()) {
      // By symmetric pairs of levels (the table's are 0.135/99.865, 1/99, 5/95 and 50).
      std::string pairs;
      int parts = 0;
      for (size_t i = 0; i < levels.size() / 2; ++i) {
        const double t = tail_runs_expected(a.runs, levels[i]);
        if (t >= kTailRunsResolved) continue;
        pairs += std::string(parts++ ? "; " : "") + format_number(t, 2, false) + " beyond the " +
                 percent_label(levels[i]) + " and the same above the " +
                 percent_label(levels[levels.size() - 1 - i]);
      }
      note = " \xE2\x80\xA0 Not resolved: of the " + std::to_string(a.runs) +
             " runs, n p are expected beyond a level (" + pairs + "), fewer than " +
             fixed(kTailRunsResolved, 0) +
             ", so the percentile is interpolated between the sample's few most extreme runs and "
             "its \xC2\xB1 3\xCF\x83, resampled from those "
             "same runs, understates that. About " +
             fixed(std::ceil(kTailRunsResolved / levels.front()), 0) +
             " runs resolve the 0.135 % level.";
    }
    f["tail_note"] = note;
  }
  for (const OutputAnalysis& o : a.outputs) {
    const UqVariable& v = outs[o.output];
    const int dec = decimals_for(o.summary.sd);
    nlohmann::json r;
    r["name"] = short_name(v);
    r["unit"] = v.unit == "deg" ? "\xC2\xB0" : v.unit.empty() ? "\xE2\x88\x92" : v.unit;
    for (size_t i = 0; i < o.summary.q.size() && i < 7; ++i) {
      r["p" + std::to_string(i)] = fixed(o.summary.q[i], dec);
      const double sd = o.bootstrap.percentiles.sd.size() > i ? o.bootstrap.percentiles.sd[i] : 0;
      r["b" + std::to_string(i)] = fixed(3 * sd, dec);
    }
    r["mean"] = fixed(o.summary.mean, dec);
    r["sd"] = fixed(o.summary.sd, dec + 1);
    rows.push_back(r);
    // The requirement band drawn on this output, if one is set on it.
    std::optional<std::pair<double, double>> req;
    for (const UqRequirement& q : st.requirements) {
      if (q.output == o.output) req = std::make_pair(q.min, q.max);
    }
    for (const UqPredicate& p : st.predicates) {
      for (const auto& c : p.conditions) {
        if (!req && c.output == o.output) req = std::make_pair(c.min, c.max);
      }
    }
    CdfBandPlotData cd;
    cd.title = "<b>" + short_name(v) + "</b>";
    cd.xlabel = label(v);
    cd.values.assign(in.sample.y.col(o.output).data(),
                     in.sample.y.col(o.output).data() + in.sample.y.rows());
    cd.grid = o.bootstrap.cdf.at;
    cd.lo = o.bootstrap.cdf.lower;
    cd.hi = o.bootstrap.cdf.upper;
    cd.markers = {{o.summary.q.front(), "0.135 %"}, {o.summary.q.back(), "99.865 %"}};
    cd.requirement = req;
    // Draw the nominal runs' range: a failed run's orbit (hundreds of km low) would squash the
    // rest into one line; those runs are counted in a note on the plot instead.
    {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (Eigen::Index r = 0; r < in.sample.y.rows(); ++r) {
        if (in.sample.status[static_cast<size_t>(r)] != 0) continue;
        lo = std::min(lo, in.sample.y(r, o.output));
        hi = std::max(hi, in.sample.y(r, o.output));
      }
      if (lo < hi) cd.x_range = std::make_pair(lo, hi);
    }
    cd.unit = unit_text(v);
    auto cdf = cdf_band_plot(cd, 250, 4.0);
    const std::string cname = "cdf_" + v.name;
    rep.figures[cname] = image_of(*cdf);
    HistogramPlotData hd;
    hd.title = "<b>" + short_name(v) + "</b>";
    hd.xlabel = label(v);
    hd.values = cd.values;
    hd.bins = 40;
    hd.requirement = req;
    hd.x_range = cd.x_range;
    hd.unit = cd.unit;
    auto hist = histogram_plot(hd, 250, 4.0);
    const std::string hname = "hist_" + v.name;
    rep.figures[hname] = image_of(*hist);
    cdf_rows.push_back({{"figures",
                         {{{"name", cname}, {"caption", "CDF of " + v.name}},
                          {{"name", hname}, {"caption", "histogram of " + v.name}}}}});
    if (!band_median) {
      // The band's half-width at the grid point nearest the median beside 3 sqrt(F(1-F)/n) at
      // that same F (the exact bootstrap sd). Comparing with F = 1/2 while reading the band at
      // another grid point made it look 13 % narrower than it is.
      const BandAtMedian m = band_at_median(o.bootstrap);
      if (m.found) {
        band_median = m.sd;
        f["band_median"] = "\xC2\xB1" + fixed(3 * m.sd, 4) + " at F = " + fixed(m.f, 3) + " of " +
                           outs[o.output].name +
                           " (3 \xE2\x88\x9A(F(1\xE2\x88\x92"
                           "F)/n) = \xC2\xB1" +
                           fixed(3 * m.binomial_sd, 4) + ")";
      }
    }
  }
  (void)pending;
  f["percentiles"] = rows;
  f["cdf_rows"] = cdf_rows;
  f["hist_bins"] = "40";
  if (!band_median) f["band_median"] = "not computed";

  // The 3-D fan.
  {
    int drawn = 0, failed = 0;
    auto [whole, close] = fan_figures(in, opt, drawn, failed, rep.warnings);
    rep.figures["fan"] = whole;
    rep.figures["fan_burn1"] = close;
    f["fan_count"] = std::to_string(drawn);
    f["fan_failed"] = failed ? "; red: " + std::to_string(failed) + " failed" : "";
  }

  fill_filtering_fields(in, f, rep);
  fill_sensitivity_fields(in, f, rep);
  fill_requirement_fields(in, f, rep);

  // Acceptance criteria.
  rep.criteria = mav_acceptance(in.study, in.sample, a, in.sobol_indices);
  nlohmann::json crit = nlohmann::json::array();
  for (const AcceptanceCheck& c : rep.criteria) {
    crit.push_back({{"id", std::to_string(c.id)},
                    {"text", c.text},
                    {"measured", c.measured},
                    {"result", acceptance_result_name(c.result)}});
  }
  f["criteria"] = crit;
  f["tail_resolved"] = fixed(kTailRunsResolved, 0);

  // Inputs table.
  nlohmann::json inputs = nlohmann::json::array();
  for (size_t i = 0; i < ins.size(); ++i) {
    const std::string unit = ins[i].unit.empty() ? "" : " " + ins[i].unit;
    inputs.push_back({{"index", std::to_string(i + 1)},
                      {"name", ins[i].name},
                      {"description", ins[i].description},
                      {"distribution", in.study.inputs[i].describe() + unit}});
  }
  f["inputs"] = inputs;
  f["findings"] = findings(in, rep.criteria);

  rep.fields = f;
  const std::string markdown = fill_template(tpl.text, f, tpl.path);
  PdfInfo info;
  info.title = "Mars ascent vehicle: uncertainty and sensitivity study";
  info.subject =
      "MAV-lite, " + std::to_string(a.runs) + " LHS runs, seed " + std::to_string(in.study.seed);
  info.author = "apsis " APSIS_VERSION;
  // A study has no date of its own: the epoch, or SOURCE_DATE_EPOCH when set.
  info.creation_unix_seconds = document_date(0);
  LayoutStyle style;
  style.footer = "apsis " APSIS_VERSION " \xE2\x80\x94 MAV-lite study \xE2\x80\x94 " + in.run_name;
  rep.pdf = markdown_to_pdf(markdown, rep.figures, info, style, tpl.path, false);
  return rep;
}

}  // namespace apsis::report
