#include "compute/mav/acceptance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>

#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"

namespace apsis::compute {

const char* acceptance_result_name(AcceptanceCheck::Result r) {
  switch (r) {
    case AcceptanceCheck::Result::pass:
      return "pass";
    case AcceptanceCheck::Result::fail:
      return "fail";
    case AcceptanceCheck::Result::inconclusive:
      return "inconclusive";
    default:
      return "not evaluated";
  }
}

namespace {

using Result = AcceptanceCheck::Result;

// Three decimals, or two significant digits below 0.001 (a non-influential input's 5e-4).
std::string f3(double x) {
  char b[32];
  if (x != 0 && std::abs(x) < 0.001)
    std::snprintf(b, sizeof b, "%.1e", x);
  else
    std::snprintf(b, sizeof b, "%.3f", x);
  return b;
}

// An index with its interval at the digits the interval justifies: "0.91 [0.78, 1.02]".
std::string with_interval(double x, double lo, double hi, bool have) {
  if (!have) return f3(x) + " (no bootstrap interval)";
  const int d = sobol_decimals(lo, hi);
  char b[96];
  std::snprintf(b, sizeof b, "%.*f [%.*f, %.*f]", d, x, d, lo, d, hi);
  return b;
}

// Inputs ordered by decreasing value of v.
std::vector<int> ranking(const Eigen::VectorXd& v) {
  std::vector<int> order(static_cast<size_t>(v.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return v[a] > v[b]; });
  return order;
}

bool in_top(const std::vector<int>& order, int input, int top) {
  for (int i = 0; i < top && i < static_cast<int>(order.size()); ++i) {
    if (order[i] == input) return true;
  }
  return false;
}

// "x >= t" (or "x < t" with below) judged on x's 95 % interval [lo, hi]: a threshold inside
// the interval is inconclusive, since a resample of the same design could fall either side.
// Without an interval (no bootstrap) the point decides.
Result judge(double x, double lo, double hi, double t, bool below, bool have_interval) {
  if (!std::isfinite(x)) return Result::fail;
  if (!have_interval) lo = hi = x;
  if (below) return hi < t ? Result::pass : lo >= t ? Result::fail : Result::inconclusive;
  return lo >= t ? Result::pass : hi < t ? Result::fail : Result::inconclusive;
}

// A yes/no statement on several indices at once (a ranking), judged on the bootstrap
// replicates: it passes when it holds on the sample and in at least 97.5 % of the resamples,
// fails when it fails on the sample and holds in at most 2.5 %, else is inconclusive.
Result judge_replicates(bool on_sample, int replicates, const std::function<bool(int)>& holds) {
  if (replicates <= 0) return on_sample ? Result::pass : Result::fail;
  int n = 0;
  for (int b = 0; b < replicates; ++b) n += holds(b) ? 1 : 0;
  const double share = static_cast<double>(n) / replicates;
  if (on_sample && share >= 0.975) return Result::pass;
  if (!on_sample && share <= 0.025) return Result::fail;
  return Result::inconclusive;
}

// Every part must pass: one fail fails the criterion, else one inconclusive part makes it
// inconclusive (Kleene's three-valued and).
Result all_of(std::initializer_list<Result> parts) {
  Result r = Result::pass;
  for (Result p : parts) {
    if (p == Result::fail) return Result::fail;
    if (p != Result::pass) r = Result::inconclusive;
  }
  return r;
}

// The 95 % percentile interval (type 7) of the values v [-].
std::pair<double, double> interval95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {quantile_type7_sorted(v, 0.025), quantile_type7_sorted(v, 0.975)};
}

// What a criterion that needs Sobol indices says when the study has none: "not evaluated" with
// an empty Measured cell left the reader to guess why.
constexpr const char* kNoSobolDesign =
    "S_T not computed: no pick-freeze Sobol design given (apsis mav sobol)";

}  // namespace

std::vector<AcceptanceCheck> mav_acceptance(const MavStudy& study, const SampleTable& sample,
                                            const UqAnalysis& analysis,
                                            const std::vector<SobolIndices>& sobol) {
  const auto names = mav_input_variables();
  const int hp = mav_output_index("periapsis_alt"), ha = mav_output_index("apoapsis_alt");
  const int inc = mav_output_index("inclination"), litvc = mav_output_index("litvc_propellant");
  const int roll = mav_input_index("att_roll"), pitch = mav_input_index("att_pitch"),
            yaw = mav_input_index("att_yaw");
  const bool have_sobol = !sobol.empty();
  // Replicates behind the intervals (0 without a bootstrap: then the estimates decide).
  const int reps = have_sobol
                       ? static_cast<int>(std::min(
                             std::min(sobol[hp].ST_boot.rows(), sobol[ha].ST_boot.rows()),
                             std::min(sobol[inc].ST_boot.rows(), sobol[litvc].ST_boot.rows())))
                       : 0;
  const bool boot = reps > 0;
  std::vector<AcceptanceCheck> out;

  {  // 1. inclination
    AcceptanceCheck c{1,
                      "inclination: S_T(att_roll) \xE2\x89\xA5 0.75 and 3\xCF\x83 range "
                      "(P0.135-P99.865) < 2\xC2\xB0",
                      "", Result::not_evaluated};
    std::vector<double> y(sample.y.rows());
    for (Eigen::Index r = 0; r < sample.y.rows(); ++r) y[r] = sample.y(r, inc);
    const std::vector<double> q = percentiles_type7(
        Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())),
        {0.00135, 0.99865});
    const double range = q[1] - q[0];
    // The range's 95 % interval from the percentiles' bootstrap sd (the two tails rest on
    // disjoint order statistics, so their errors add as independent).
    double range_sd = -1;
    for (const OutputAnalysis& o : analysis.outputs) {
      const auto& sd = o.bootstrap.percentiles.sd;
      if (o.output == inc && sd.size() >= 2 && o.bootstrap.replicates > 0)
        range_sd = std::hypot(sd.front(), sd.back());
    }
    const double tail_runs = tail_runs_expected(static_cast<int>(y.size()), 0.00135);
    const bool resolved = tail_runs >= kTailRunsResolved;
    c.measured = "3\xCF\x83 range " + f3(range) + "\xC2\xB0";
    if (range_sd >= 0) c.measured += " \xC2\xB1 " + f3(kSobolZ95 * range_sd) + " (95 %)";
    char runs[96];
    std::snprintf(runs, sizeof runs, " (%.1f runs expected beyond each tail%s)", tail_runs,
                  resolved ? "" : ": not resolved");
    c.measured += runs;
    if (have_sobol) {
      const SobolIndices& s = sobol[inc];
      c.measured +=
          ", S_T(att_roll) " + with_interval(s.ST[roll], s.ST_lo[roll], s.ST_hi[roll], boot);
      Result range_ok = judge(range, range - kSobolZ95 * std::max(0.0, range_sd),
                              range + kSobolZ95 * std::max(0.0, range_sd), 2.0, true, range_sd > 0);
      // A tail with fewer than kTailRunsResolved runs beyond it cannot pass the range: its
      // percentile is read between the sample's few most extreme runs.
      if (!resolved && range_ok == Result::pass) range_ok = Result::inconclusive;
      c.result =
          all_of({judge(s.ST[roll], s.ST_lo[roll], s.ST_hi[roll], 0.75, false, boot), range_ok});
    } else {
      c.measured += "; " + std::string(kNoSobolDesign);
    }
    out.push_back(c);
  }
  {  // 2. periapsis and apoapsis
    AcceptanceCheck c{2,
                      "hp, ha: S_T of the three attitude errors sum \xE2\x89\xA5 0.6; att_pitch "
                      "top driver of ha; att_pitch first in the KS ranking",
                      "", Result::not_evaluated};
    if (have_sobol) {
      std::vector<Result> parts;
      for (int o : {hp, ha}) {
        const SobolIndices& s = sobol[o];
        const double sum = s.ST[roll] + s.ST[pitch] + s.ST[yaw];
        std::vector<double> b(static_cast<size_t>(reps));
        for (int r = 0; r < reps; ++r)
          b[static_cast<size_t>(r)] = s.ST_boot(r, roll) + s.ST_boot(r, pitch) + s.ST_boot(r, yaw);
        const auto [lo, hi] = boot ? interval95(b) : std::make_pair(sum, sum);
        c.measured += std::string(o == hp ? "hp" : "ha") + " \xCE\xA3S_T(att) " +
                      with_interval(sum, lo, hi, boot) + "; ";
        parts.push_back(judge(sum, lo, hi, 0.6, false, boot));
      }
      const SobolIndices& s = sobol[ha];
      const std::vector<int> order = ranking(s.ST);
      c.measured += "top driver of ha " + names[order[0]].name;
      const Result top = judge_replicates(order[0] == pitch, reps, [&](int b) {
        Eigen::Index best = 0;
        s.ST_boot.row(b).maxCoeff(&best);
        return best == pitch;
      });
      if (top == Result::inconclusive) c.measured += " (changes between resamples)";
      c.measured += "; ";
      parts.push_back(top);
      Result ks = Result::not_evaluated;
      if (!analysis.predicates.empty()) {
        const int first = top_ks_input(analysis.predicates[0].filtering);
        c.measured += "KS first " + (first >= 0 ? names[first].name : std::string("none"));
        ks = first == pitch ? Result::pass : Result::fail;
      } else {
        c.measured += "KS ranking not evaluated (no predicate)";
      }
      c.result = all_of({parts[0], parts[1], parts[2], ks});
    } else {
      c.measured = kNoSobolDesign;
    }
    out.push_back(c);
  }
  {  // 3. LITVC
    AcceptanceCheck c{3,
                      "LITVC: top-3 S_T hold k_Cm and dpsi_L, top-4 an engine misalignment; "
                      "\xCE\xA3S_T \xE2\x88\x92 \xCE\xA3S > 0.2",
                      "", Result::not_evaluated};
    if (have_sobol) {
      const SobolIndices& s = sobol[litvc];
      const int kcm = mav_input_index("k_Cm"), dpsi = mav_input_index("dpsi_L");
      const int ep = mav_input_index("eps_p"), ey = mav_input_index("eps_y");
      const auto ranks_hold = [&](const Eigen::VectorXd& st) {
        const std::vector<int> order = ranking(st);
        return in_top(order, kcm, 3) && in_top(order, dpsi, 3) &&
               (in_top(order, ep, 4) || in_top(order, ey, 4));
      };
      const std::vector<int> order = ranking(s.ST);
      std::string top;
      for (int i = 0; i < 4; ++i) top += (i ? ", " : "") + names[order[i]].name;
      const Result ranks = judge_replicates(
          ranks_hold(s.ST), reps, [&](int b) { return ranks_hold(s.ST_boot.row(b).transpose()); });
      const double gap = s.sum_ST - s.sum_S;
      std::vector<double> g(static_cast<size_t>(reps));
      for (int r = 0; r < reps; ++r)
        g[static_cast<size_t>(r)] = s.ST_boot.row(r).sum() - s.S_boot.row(r).sum();
      const auto [lo, hi] = boot ? interval95(g) : std::make_pair(gap, gap);
      c.measured = "top 4: " + top +
                   (ranks == Result::inconclusive ? " (changes between resamples)" : "") +
                   "; \xCE\xA3S_T \xE2\x88\x92 \xCE\xA3S = " + with_interval(gap, lo, hi, boot);
      // The gap must exceed 0.2: "above" is judge's x >= t, the same for a continuous index.
      c.result = all_of({ranks, judge(gap, lo, hi, 0.2, false, boot)});
    } else {
      c.measured = kNoSobolDesign;
    }
    out.push_back(c);
  }
  {  // 4. non-influential inputs
    AcceptanceCheck c{
        4, "non-influential inputs (b_gx, b_gz, b_ay, dx_cg, w_E): S_T < 0.02 for hp, ha and i", "",
        Result::not_evaluated};
    if (have_sobol) {
      double worst = -1;
      bool finite = true;  // a NaN index must fail the criterion, not slip past the comparison
      std::string where;
      std::vector<Result> parts;
      for (const char* in : {"b_gx", "b_gz", "b_ay", "dx_cg", "w_E"}) {
        for (int o : {hp, ha, inc}) {
          const int j = mav_input_index(in);
          const double st = sobol[o].ST[j];
          finite = finite && std::isfinite(st);
          parts.push_back(judge(st, sobol[o].ST_lo[j], sobol[o].ST_hi[j], 0.02, true, boot));
          // The input whose upper bound (or estimate, without a bootstrap) comes closest.
          const double key = boot ? sobol[o].ST_hi[j] : st;
          if (key > worst) {
            worst = key;
            where = std::string(in) + " on " + mav_output_variables()[o].name + " " +
                    with_interval(st, sobol[o].ST_lo[j], sobol[o].ST_hi[j], boot);
          }
        }
      }
      c.measured = "closest to 0.02: " + where;
      Result r = Result::pass;
      for (Result p : parts) r = all_of({r, p});
      c.result = finite ? r : Result::fail;
    } else {
      c.measured = kNoSobolDesign;
    }
    out.push_back(c);
  }
  {  // 5. PCE against pick-freeze
    AcceptanceCheck c{5,
                      "PCE (degree \xE2\x89\xA4 3, interaction \xE2\x89\xA4 2) S_T within 0.05 of "
                      "pick-freeze S_T for i; LOO reported for all outputs",
                      "", Result::not_evaluated};
    if (analysis.pce) {
      int col = -1;
      for (size_t i = 0; i < study.analysis.outputs.size(); ++i) {
        if (study.analysis.outputs[i] == inc) col = static_cast<int>(i);
      }
      if (have_sobol && col >= 0) {
        double worst = 0;
        int at = 0;
        bool finite = true;  // a NaN PCE index must not pass as "no difference"
        std::vector<Result> parts;
        for (Eigen::Index j = 0; j < sobol[inc].ST.size(); ++j) {
          const double p = analysis.pce->ST(j, col);
          const double d = std::abs(p - sobol[inc].ST[j]);
          finite = finite && std::isfinite(d);
          // |PCE - MC| <= 0.05 on the MC index's interval: pass when the whole interval is
          // within 0.05 of the PCE value, fail when none of it is.
          const double lo = sobol[inc].ST_lo[j], hi = sobol[inc].ST_hi[j];
          const double near =
              boot ? std::max({0.0, lo - p, p - hi}) : d;  // smallest |d| in the interval
          const double far = boot ? std::max(std::abs(p - lo), std::abs(p - hi)) : d;  // largest
          parts.push_back(far <= 0.05   ? Result::pass
                          : near > 0.05 ? Result::fail
                                        : Result::inconclusive);
          if (d > worst) {
            worst = d;
            at = static_cast<int>(j);
          }
        }
        c.measured =
            "largest |\xCE\x94S_T| " + f3(worst) + " (" + names[at].name + ", pick-freeze " +
            with_interval(sobol[inc].ST[at], sobol[inc].ST_lo[at], sobol[inc].ST_hi[at], boot) +
            "); LOO";
        for (size_t i = 0; i < study.analysis.outputs.size(); ++i) {
          const double loo = analysis.pce->loo_error[static_cast<Eigen::Index>(i)];
          finite = finite && std::isfinite(loo);
          c.measured += std::string(i ? ", " : " ") +
                        mav_output_variables()[study.analysis.outputs[i]].name + " " + f3(loo);
        }
        Result r = Result::pass;
        for (Result p : parts) r = all_of({r, p});
        c.result = finite ? r : Result::fail;
      } else {
        c.measured = col < 0 ? "inclination not among the reported outputs"
                             : "no Sobol design: nothing to compare the PCE with";
      }
    } else {
      c.measured =
          study.analysis.pce
              ? "no PCE: too few nominal runs for the basis (least squares wants 2 runs a term)"
              : "no PCE: disabled in the study";
    }
    out.push_back(c);
  }
  out.push_back({6, "reproducibility: identical outputs for identical seeds on two compilers",
                 "checked by the test MavReproducibility.SameBytesWithGccAndClang, not in a run",
                 AcceptanceCheck::Result::not_evaluated});
  return out;
}

}  // namespace apsis::compute
