#include "compute/uq/analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "compute/uq/design.h"

namespace apsis::compute {

namespace {

// Sub-streams of a study's seed, one a purpose, so that adding a bootstrap or changing the
// Sobol size leaves the LHS sample as it was (uq-mav.md 2.1).
enum Stream : uint64_t {
  kStreamLhs = 1,
  kStreamSobolA = 2,
  kStreamSobolB = 3,
  kStreamSobolBootstrap = 4,
  kStreamCdfBootstrap = 100,    // + output index
  kStreamTrendBootstrap = 200,  // + requirement index
};

SampleTable run_rows(const UqModel& model, Eigen::MatrixXd x, const RunOptions& run) {
  RunResult r = run_model(model, x, run);
  SampleTable t;
  t.x = std::move(x);
  t.y = std::move(r.y);
  t.status = std::move(r.status);
  return t;
}

}  // namespace

SampleTable run_lhs_sample(const UqModel& model, const std::vector<Distribution>& inputs, int n,
                           uint64_t seed, bool centred, const RunOptions& run) {
  const Eigen::MatrixXd u = latin_hypercube(n, static_cast<int>(inputs.size()), seed, kStreamLhs,
                                            centred ? LhsCentring::Centred : LhsCentring::Random);
  return run_rows(model, map_design(u, inputs), run);
}

SobolSample run_sobol_sample(const UqModel& model, const std::vector<Distribution>& inputs, int n,
                             uint64_t seed, const RunOptions& run) {
  const int k = static_cast<int>(inputs.size());
  // A and B must be independent (OpenTURNS #1000, DAKOTA #207): two Latin hypercubes on
  // their own streams.
  const Eigen::MatrixXd a = latin_hypercube(n, k, seed, kStreamSobolA);
  const Eigen::MatrixXd b = latin_hypercube(n, k, seed, kStreamSobolB);
  SobolSample s;
  s.n = n;
  s.table = run_rows(model, map_design(pick_freeze_design(a, b), inputs), run);
  return s;
}

std::vector<int> sobol_failed_base_rows(const SobolSample& s) {
  const Eigen::Index k = s.table.x.cols();
  std::vector<int> failed;
  for (int j = 0; j < s.n; ++j) {
    for (Eigen::Index b = 0; b < k + 2; ++b) {
      if (s.table.status[static_cast<size_t>(b * s.n + j)] != 0) {
        failed.push_back(j);
        break;
      }
    }
  }
  return failed;
}

std::vector<SobolIndices> sobol_study_indices(const SobolSample& s, int bootstrap, uint64_t seed) {
  SobolOptions o;
  o.bootstrap = bootstrap;
  // One seed for the resampling, derived from the study seed and its stream, so that the
  // bootstrap does not reuse the designs' draws.
  uint64_t state = seed ^ (kStreamSobolBootstrap * 0x9E3779B97F4A7C15ull);
  o.seed = splitmix64_next(state);
  const int k = static_cast<int>(s.table.x.cols());
  const std::vector<int> failed = sobol_failed_base_rows(s);
  if (failed.empty()) return sobol_indices(s.table.y, k, o);
  // Keep the layout: the same base rows in every block.
  std::vector<bool> drop(static_cast<size_t>(s.n), false);
  for (int j : failed) drop[static_cast<size_t>(j)] = true;
  const int kept = s.n - static_cast<int>(failed.size());
  if (kept < 2)
    throw std::invalid_argument("Sobol design: fewer than 2 base rows without a failed run");
  Eigen::MatrixXd y(static_cast<Eigen::Index>(kept) * (k + 2), s.table.y.cols());
  Eigen::Index r = 0;
  for (int b = 0; b < k + 2; ++b) {
    for (int j = 0; j < s.n; ++j) {
      if (!drop[static_cast<size_t>(j)])
        y.row(r++) = s.table.y.row(static_cast<Eigen::Index>(b) * s.n + j);
    }
  }
  return sobol_indices(y, k, o);
}

std::string percent_level(double p) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", 100 * p);
  std::string s = b;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

int top_ks_input(const FilteringResult& f) {
  if (!f.computable) return -1;
  for (size_t i = 0; i < f.inputs.size(); ++i) {
    if (f.inputs[i].rank == 1) return static_cast<int>(i);
  }
  return -1;
}

UqAnalysis analyse_sample(const UqModel& model, const std::vector<Distribution>& inputs,
                          const SampleTable& sample, const UqAnalysisSettings& st) {
  UqAnalysis a;
  const Eigen::Index n = sample.x.rows();
  a.runs = static_cast<int>(n);
  std::map<int, int> counts;
  for (int s : sample.status) counts[s]++;
  for (const auto& [s, c] : counts) {
    a.status_counts.push_back({s, c});
    if (s != 0) a.failures += c;
  }

  // Percentiles and bands over every run, failed ones included: a failed run is a real
  // outcome of the vehicle (its orbit is what it reached), and dropping it would hide it.
  for (size_t i = 0; i < st.outputs.size(); ++i) {
    const int j = st.outputs[i];
    OutputAnalysis o;
    o.output = j;
    const Eigen::VectorXd y = sample.y.col(j);
    o.summary = summarize(y);
    BootstrapOptions bo;
    bo.replicates = st.bootstrap;
    bo.seed = st.seed;
    bo.stream = kStreamCdfBootstrap + static_cast<uint64_t>(j);
    // The band on 200 order statistics (not 200 points over min..max): a failed run hundreds
    // of km low would otherwise leave the nominal runs' CDF between a handful of grid points.
    o.bootstrap = bootstrap_bands(y, cdf_grid_ranks(y, 200), paper_percentile_levels(), bo);
    a.outputs.push_back(std::move(o));
  }

  // Monte Carlo filtering per predicate.
  std::vector<std::string> names;
  for (const UqVariable& v : model.inputs) names.push_back(v.name);
  for (const UqPredicate& p : st.predicates) {
    std::vector<bool> behavioural(static_cast<size_t>(n));
    for (Eigen::Index r = 0; r < n; ++r) {
      const Eigen::VectorXd row = sample.y.row(r).transpose();
      behavioural[static_cast<size_t>(r)] = p.holds(row.data(), sample.status[r]);
    }
    PredicateAnalysis pa;
    pa.predicate = p;
    pa.filtering = mc_filtering(sample.x, names, behavioural, st.alpha);
    a.predicates.push_back(std::move(pa));
  }

  // The classification tree on the first predicate, when both classes are present.
  if (!a.predicates.empty() && a.predicates[0].filtering.computable) {
    std::vector<int> labels(static_cast<size_t>(n));
    const UqPredicate& p = st.predicates[0];
    for (Eigen::Index r = 0; r < n; ++r) {
      const Eigen::VectorXd row = sample.y.row(r).transpose();
      labels[static_cast<size_t>(r)] = p.holds(row.data(), sample.status[r]) ? 1 : 0;
    }
    CartOptions to;
    to.max_depth = st.tree_depth;
    to.min_samples_leaf = std::max(1, static_cast<int>(std::lround(st.tree_min_leaf_fraction * n)));
    to.min_impurity_decrease = 1e-3;  // [bits], spec 2.6: splits below this explain nothing
    // Balanced class weights (N / (2 n_c)): with 98 % behavioural runs an unweighted tree
    // ends in leaves that are all "behavioural" and explains nothing of the rare class the
    // study is about (spec 2.6 allows class-weighted counts for it). Leaves still report the
    // plain counts.
    int n1 = 0;
    for (int l : labels) n1 += l;
    const int n0 = static_cast<int>(n) - n1;
    to.class_weight = {static_cast<double>(n) / (2.0 * n0), static_cast<double>(n) / (2.0 * n1)};
    a.tree = fit_cart(sample.x, labels, 2, to);
  }

  // Trend lines and the requirement solve.
  for (size_t i = 0; i < st.requirements.size(); ++i) {
    const UqRequirement& q = st.requirements[i];
    RequirementAnalysis ra;
    ra.requirement = q;
    TrendOptions to;
    // Bins need runs: at most half the sample's size (a 10-run study still gets its fits).
    const int max_bins = std::max(2, static_cast<int>(n / 2));
    to.bins = std::min(st.trend_bins, max_bins);
    to.levels = {q.p_lo, 0.5, q.p_hi};
    to.seed = st.seed;
    to.stream = kStreamTrendBootstrap + i;
    const Eigen::VectorXd y = sample.y.col(q.output);
    // The ranking of every input by its swing of the tails (the study's table), without a
    // bootstrap; then the requirement's input again with its bootstrap interval on the slope.
    TrendOptions rank_options = to;
    rank_options.replicates = 0;
    ra.ranking = percentile_trends(sample.x, names, y, rank_options);
    std::sort(ra.ranking.begin(), ra.ranking.end(),
              [](const InputTrend& x, const InputTrend& z) { return x.rank < z.rank; });
    const Eigen::MatrixXd xj = sample.x.col(q.input);
    ra.trend = percentile_trends(xj, {names[q.input]}, y, to).front();
    RequirementOptions ro;
    ro.bins = std::min(ro.bins,
                       std::max(2, static_cast<int>(n / 10)));  // 20 by default, >= 10 runs a bin
    ro.p_low = q.p_lo;
    ro.p_high = q.p_hi;
    ra.solve = solve_requirement(sample.x.col(q.input), y, q.min, q.max, ro);
    const Eigen::VectorXd dev = (sample.x.col(q.input).array() - ra.solve.centre).abs().matrix();
    ra.abs_bins = binned_percentiles(dev, y, ro.bins, {q.p_lo, 0.5, q.p_hi});
    a.requirements.push_back(std::move(ra));
  }

  // Polynomial chaos on the reported outputs, when the sample holds enough runs for the basis
  // (least squares wants N >= 2 P; below that the fit is not reported).
  if (st.pce) {
    const int k = static_cast<int>(inputs.size());
    const std::vector<MultiIndex> basis =
        total_degree_indices(k, st.pce_degree, st.pce_interaction);
    // Fitted on the nominal runs only: a smooth metamodel cannot follow a failed run's jump,
    // and one such run would spread its residual over every coefficient.
    std::vector<Eigen::Index> rows;
    for (Eigen::Index r = 0; r < n; ++r) {
      if (sample.status[static_cast<size_t>(r)] == 0) rows.push_back(r);
    }
    const Eigen::Index m = static_cast<Eigen::Index>(rows.size());
    if (static_cast<Eigen::Index>(2 * basis.size()) <= m) {
      Eigen::MatrixXd xi(m, k);
      std::vector<Germ> germs;
      for (int j = 0; j < k; ++j) {
        germs.push_back(inputs[j].germ());
        for (Eigen::Index r = 0; r < m; ++r) xi(r, j) = inputs[j].to_germ(sample.x(rows[r], j));
      }
      Eigen::MatrixXd y(m, static_cast<Eigen::Index>(st.outputs.size()));
      for (size_t i = 0; i < st.outputs.size(); ++i) {
        for (Eigen::Index r = 0; r < m; ++r)
          y(r, static_cast<Eigen::Index>(i)) = sample.y(rows[r], st.outputs[i]);
      }
      a.pce = fit_pce(xi, germs, y, basis);
      a.pce_runs = static_cast<int>(m);
    }
  }
  return a;
}

}  // namespace apsis::compute

namespace apsis::compute {

namespace {

nlohmann::json line_json(const LineFit& f) {
  return {{"slope", f.slope}, {"intercept", f.intercept}, {"r2", f.r2}};
}

nlohmann::json fit_json(const RequirementFit& f) {
  return {{"low", line_json(f.low)}, {"high", line_json(f.high)},
          {"score", f.score},        {"status", requirement_status_name(f.status)},
          {"d_max", f.d_max},        {"x_lo", f.x_lo},
          {"x_hi", f.x_hi},          {"extrapolated", f.extrapolated}};
}

nlohmann::json requirement_json(const UqModel& model, const RequirementAnalysis& r) {
  const UqRequirement& q = r.requirement;
  nlohmann::json j;
  j["name"] = q.name;
  j["input"] = model.inputs[q.input].name;
  j["output"] = model.outputs[q.output].name;
  j["min"] = q.min;
  j["max"] = q.max;
  j["p_lo"] = q.p_lo;
  j["p_hi"] = q.p_hi;
  j["centre"] = r.solve.centre;
  j["fit"] = r.solve.used_abs ? "abs" : "signed";
  j["abs_fit"] = fit_json(r.solve.abs_fit);
  j["signed_fit"] = fit_json(r.solve.signed_fit);
  const RequirementFit& c = r.solve.chosen();
  j["status"] = requirement_status_name(c.status);
  j["d_max"] = c.d_max;
  nlohmann::json lines = nlohmann::json::array();
  for (const TrendLine& l : r.trend.lines) {
    lines.push_back({{"level", l.level},
                     {"fit", line_json(l.fit)},
                     {"swing", l.swing},
                     {"normalised_swing", l.normalised_swing},
                     {"slope_ci", {l.slope_ci_lo, l.slope_ci_hi}},
                     {"nonlinear", l.nonlinear}});
  }
  j["trend"] = lines;
  nlohmann::json ranking = nlohmann::json::array();
  for (const InputTrend& t : r.ranking)
    ranking.push_back(
        {{"input", t.name}, {"rank", t.rank}, {"max_normalised_swing", t.max_normalised_swing}});
  j["ranking"] = ranking;
  return j;
}

}  // namespace

nlohmann::json analysis_json(const UqModel& model, const std::vector<Distribution>& inputs,
                             const UqAnalysis& a, const UqAnalysisSettings& st) {
  nlohmann::json j;
  j["runs"] = a.runs;
  j["failures"] = a.failures;
  nlohmann::json sc = nlohmann::json::object();
  for (const auto& [s, c] : a.status_counts) sc[std::to_string(s)] = c;
  j["status_counts"] = sc;
  nlohmann::json in = nlohmann::json::object();
  for (size_t i = 0; i < model.inputs.size(); ++i) {
    in[model.inputs[i].name] = {{"unit", model.inputs[i].unit},
                                {"distribution", inputs[i].describe()},
                                {"mean", inputs[i].mean()},
                                {"sd", inputs[i].sd()}};
  }
  j["inputs"] = in;
  nlohmann::json outs = nlohmann::json::object();
  for (const OutputAnalysis& o : a.outputs) {
    nlohmann::json e;
    e["unit"] = model.outputs[o.output].unit;
    e["mean"] = o.summary.mean;
    e["sd"] = o.summary.sd;
    e["min"] = o.summary.min;
    e["max"] = o.summary.max;
    nlohmann::json p = nlohmann::json::object(), b = nlohmann::json::object(),
                   beyond = nlohmann::json::object();
    nlohmann::json unresolved = nlohmann::json::array();
    for (size_t i = 0; i < o.summary.p.size(); ++i) {
      const std::string key = percent_level(o.summary.p[i]);
      p[key] = o.summary.q[i];
      if (i < o.bootstrap.percentiles.sd.size()) b[key] = 3 * o.bootstrap.percentiles.sd[i];
      // n min(p, 1 - p): 2.7 runs beyond the 0.135 % level of 2,000; below kTailRunsResolved
      // the level is read between the few most extreme runs (the report marks it).
      const double t = tail_runs_expected(o.summary.n, o.summary.p[i]);
      beyond[key] = t;
      if (t < kTailRunsResolved) unresolved.push_back(key);
    }
    e["percentiles"] = p;
    e["percentiles_3sigma"] = b;
    e["runs_expected_beyond"] = beyond;
    e["unresolved_percentiles"] = unresolved;
    e["bootstrap_replicates"] = o.bootstrap.replicates;
    outs[model.outputs[o.output].name] = e;
  }
  j["outputs"] = outs;
  nlohmann::json filt = nlohmann::json::array();
  for (const PredicateAnalysis& p : a.predicates) {
    nlohmann::json e;
    e["predicate"] = p.predicate.name;
    e["description"] = p.predicate.description;
    e["computable"] = p.filtering.computable;
    if (!p.filtering.computable) e["reason"] = p.filtering.reason;
    e["behavioural"] = p.filtering.n_behavioural;
    e["non_behavioural"] = p.filtering.n_other;
    e["alpha"] = p.filtering.alpha;
    e["d_critical"] = p.filtering.d_critical;
    e["method"] = ks2_method_name(p.filtering.method);
    nlohmann::json ins = nlohmann::json::object();
    for (const FilteringInput& fi : p.filtering.inputs) {
      ins[fi.name] = {{"D", fi.d},
                      {"p", fi.p},
                      {"p_holm", fi.p_holm},
                      {"significant", fi.significant},
                      {"rank", fi.rank}};
    }
    e["inputs"] = ins;
    filt.push_back(e);
  }
  j["filtering"] = filt;
  if (a.tree) {
    std::vector<std::string> names;
    for (const UqVariable& v : model.inputs) names.push_back(v.name);
    nlohmann::json t;
    t["predicate"] = st.predicates.empty() ? "" : st.predicates[0].name;
    t["rules"] = cart_rules(*a.tree, names, {"non-behavioural", "behavioural"});
    nlohmann::json imp = nlohmann::json::object();
    for (size_t i = 0; i < a.tree->importance.size(); ++i) {
      if (a.tree->importance[i] > 0) imp[names[i]] = a.tree->importance[i];
    }
    t["importance"] = imp;
    nlohmann::json nodes = nlohmann::json::array();
    for (const CartNode& n : a.tree->nodes) {
      nlohmann::json e = {
          {"n", n.n}, {"class_count", n.class_count}, {"entropy", n.entropy}, {"depth", n.depth}};
      if (n.input >= 0) {
        e["input"] = names[n.input];
        e["threshold"] = n.threshold;
        e["gain"] = n.gain;
        e["left"] = n.left;
        e["right"] = n.right;
      }
      nodes.push_back(e);
    }
    t["nodes"] = nodes;
    j["tree"] = t;
  }
  nlohmann::json reqs = nlohmann::json::array();
  for (const RequirementAnalysis& r : a.requirements) reqs.push_back(requirement_json(model, r));
  j["requirements"] = reqs;
  if (a.pce) {
    nlohmann::json p;
    p["degree"] = st.pce_degree;
    p["interaction"] = st.pce_interaction;
    p["terms"] = a.pce->indices.size();
    p["runs"] = a.pce->n;  // the nominal runs it was fitted on
    nlohmann::json po = nlohmann::json::object();
    for (size_t c = 0; c < st.outputs.size(); ++c) {
      const Eigen::Index cc = static_cast<Eigen::Index>(c);
      nlohmann::json e = {{"loo_error", a.pce->loo_error[cc]},
                          {"mean", a.pce->mean[cc]},
                          {"variance", a.pce->variance[cc]}};
      nlohmann::json s = nlohmann::json::object(), t = nlohmann::json::object();
      for (size_t i = 0; i < model.inputs.size(); ++i) {
        s[model.inputs[i].name] = a.pce->S(static_cast<Eigen::Index>(i), cc);
        t[model.inputs[i].name] = a.pce->ST(static_cast<Eigen::Index>(i), cc);
      }
      e["S"] = s;
      e["ST"] = t;
      po[model.outputs[st.outputs[c]].name] = e;
    }
    p["outputs"] = po;
    j["pce"] = p;
  }
  return j;
}

nlohmann::json sobol_json(const UqModel& model, const SobolSample& s,
                          const std::vector<SobolIndices>& indices) {
  nlohmann::json j = nlohmann::json::object();
  nlohmann::json design;
  design["N"] = s.n;
  design["runs"] = s.table.x.rows();
  int failures = 0;
  for (int st : s.table.status) failures += st != 0;
  design["failures"] = failures;
  const std::vector<int> excluded = sobol_failed_base_rows(s);
  design["excluded_base_rows"] = excluded;
  design["N_used"] = s.n - static_cast<int>(excluded.size());
  design["layout"] = "rows [A; B; AB_1..AB_k], AB_i = A with column i from B";
  design["estimators"] =
      "S: Saltelli 2010 on outputs centred by the pooled mean of A and B; ST: Jansen 1999; "
      "intervals: bootstrap percentile 2.5/97.5 % of the base rows";
  nlohmann::json outs = nlohmann::json::object();
  for (size_t o = 0; o < indices.size() && o < model.outputs.size(); ++o) {
    const SobolIndices& si = indices[o];
    outs[model.outputs[o].name] = {
        {"mean", si.mean},         {"variance", si.variance},   {"constant", si.constant},
        {"sum_S", si.sum_S},       {"sum_ST", si.sum_ST},       {"sum_S_lo", si.sum_S_lo},
        {"sum_S_hi", si.sum_S_hi}, {"sum_ST_lo", si.sum_ST_lo}, {"sum_ST_hi", si.sum_ST_hi}};
    // The caveats of each index (sobol_warnings), so that a reader of the JSON is told what the
    // report's page says: a wide interval, S above S_T beyond noise, an interval past [0, 1].
    std::vector<nlohmann::json> warn(model.inputs.size(), nlohmann::json::array());
    for (const SobolWarning& w : sobol_warnings(si)) {
      if (w.input >= 0 && static_cast<size_t>(w.input) < warn.size())
        warn[static_cast<size_t>(w.input)].push_back(w.index + ": " + w.kind);
    }
    nlohmann::json e = nlohmann::json::object();
    for (size_t i = 0; i < model.inputs.size(); ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      e[model.inputs[i].name] = {
          {"S", si.S[k]},         {"S_lo", si.S_lo[k]},   {"S_hi", si.S_hi[k]},
          {"S_sd", si.S_sd[k]},   {"ST", si.ST[k]},       {"ST_lo", si.ST_lo[k]},
          {"ST_hi", si.ST_hi[k]}, {"ST_sd", si.ST_sd[k]}, {"check", sobol_check_name(si.check[i])},
          {"warnings", warn[i]}};
    }
    j[model.outputs[o].name] = e;
  }
  design["outputs"] = outs;
  j["design"] = design;
  return j;
}

}  // namespace apsis::compute
