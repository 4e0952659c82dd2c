#include "compute/mav/acceptance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"

namespace apsis::compute {

const char* acceptance_result_name(AcceptanceCheck::Result r) {
  switch (r) {
    case AcceptanceCheck::Result::pass: return "pass";
    case AcceptanceCheck::Result::fail: return "fail";
    default: return "not evaluated";
  }
}

namespace {

// Three decimals, or two significant digits below 0.001 (a non-influential input's 5e-4).
std::string f3(double x) {
  char b[32];
  if (x != 0 && std::abs(x) < 0.001) std::snprintf(b, sizeof b, "%.1e", x);
  else std::snprintf(b, sizeof b, "%.3f", x);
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

AcceptanceCheck::Result result(bool ok) { return ok ? AcceptanceCheck::Result::pass : AcceptanceCheck::Result::fail; }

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
  std::vector<AcceptanceCheck> out;

  {  // 1. inclination
    AcceptanceCheck c{1, "inclination: S_T(att_roll) \xE2\x89\xA5 0.75 and 3\xCF\x83 range (P0.135-P99.865) < 2\xC2\xB0", "", {}};
    std::vector<double> y(sample.y.rows());
    for (Eigen::Index r = 0; r < sample.y.rows(); ++r) y[r] = sample.y(r, inc);
    const std::vector<double> q = percentiles_type7(Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())),
                                                    {0.00135, 0.99865});
    const double range = q[1] - q[0];
    c.measured = "3\xCF\x83 range " + f3(range) + "\xC2\xB0";
    if (have_sobol) {
      const double st = sobol[inc].ST[roll];
      c.measured += ", S_T(att_roll) " + f3(st);
      c.result = result(st >= 0.75 && range < 2.0);
    }
    out.push_back(c);
  }
  {  // 2. periapsis and apoapsis
    AcceptanceCheck c{2, "hp, ha: S_T of the three attitude errors sum \xE2\x89\xA5 0.6; att_pitch top driver of ha; att_pitch first in the KS ranking", "", {}};
    bool ok = true;
    if (have_sobol) {
      for (int o : {hp, ha}) {
        const double sum = sobol[o].ST[roll] + sobol[o].ST[pitch] + sobol[o].ST[yaw];
        c.measured += std::string(o == hp ? "hp" : "ha") + " \xCE\xA3S_T(att) " + f3(sum) + "; ";
        ok = ok && sum >= 0.6;
      }
      const std::vector<int> order = ranking(sobol[ha].ST);
      c.measured += "top driver of ha " + names[order[0]].name + "; ";
      ok = ok && order[0] == pitch;
    }
    if (!analysis.predicates.empty()) {
      const int first = top_ks_input(analysis.predicates[0].filtering);
      c.measured += "KS first " + (first >= 0 ? names[first].name : std::string("none"));
      ok = ok && first == pitch;
    }
    if (have_sobol) c.result = result(ok);
    out.push_back(c);
  }
  {  // 3. LITVC
    AcceptanceCheck c{3, "LITVC: top-3 S_T hold k_Cm and dpsi_L, top-4 an engine misalignment; \xCE\xA3S_T \xE2\x88\x92 \xCE\xA3S > 0.2", "", {}};
    if (have_sobol) {
      const std::vector<int> order = ranking(sobol[litvc].ST);
      const int kcm = mav_input_index("k_Cm"), dpsi = mav_input_index("dpsi_L");
      const int ep = mav_input_index("eps_p"), ey = mav_input_index("eps_y");
      std::string top;
      for (int i = 0; i < 4; ++i) top += (i ? ", " : "") + names[order[i]].name;
      const double gap = sobol[litvc].sum_ST - sobol[litvc].sum_S;
      c.measured = "top 4: " + top + "; \xCE\xA3S_T \xE2\x88\x92 \xCE\xA3S = " + f3(gap);
      c.result = result(in_top(order, kcm, 3) && in_top(order, dpsi, 3) &&
                        (in_top(order, ep, 4) || in_top(order, ey, 4)) && gap > 0.2);
    }
    out.push_back(c);
  }
  {  // 4. non-influential inputs
    AcceptanceCheck c{4, "non-influential inputs (b_gx, b_gz, b_ay, dx_cg, w_E): S_T < 0.02 for hp, ha and i", "", {}};
    if (have_sobol) {
      double worst = -1;
      bool finite = true;  // a NaN index must fail the criterion, not slip past the comparison
      std::string where;
      for (const char* in : {"b_gx", "b_gz", "b_ay", "dx_cg", "w_E"}) {
        for (int o : {hp, ha, inc}) {
          const double st = sobol[o].ST[mav_input_index(in)];
          finite = finite && std::isfinite(st);
          if (st > worst) {
            worst = st;
            where = std::string(in) + " on " + mav_output_variables()[o].name;
          }
        }
      }
      c.measured = "largest " + f3(worst) + " (" + where + ")";
      c.result = result(finite && worst < 0.02);
    }
    out.push_back(c);
  }
  {  // 5. PCE against pick-freeze
    AcceptanceCheck c{5, "PCE (degree \xE2\x89\xA4 3, interaction \xE2\x89\xA4 2) S_T within 0.05 of pick-freeze S_T for i; LOO reported for all outputs", "", {}};
    if (analysis.pce) {
      int col = -1;
      for (size_t i = 0; i < study.analysis.outputs.size(); ++i) {
        if (study.analysis.outputs[i] == inc) col = static_cast<int>(i);
      }
      if (have_sobol && col >= 0) {
        double worst = 0;
        int at = 0;
        for (Eigen::Index j = 0; j < sobol[inc].ST.size(); ++j) {
          const double d = std::abs(analysis.pce->ST(j, col) - sobol[inc].ST[j]);
          if (d > worst) {
            worst = d;
            at = static_cast<int>(j);
          }
        }
        c.measured = "largest |\xCE\x94S_T| " + f3(worst) + " (" + names[at].name + "); LOO";
        for (size_t i = 0; i < study.analysis.outputs.size(); ++i) {
          c.measured += std::string(i ? ", " : " ") + mav_output_variables()[study.analysis.outputs[i]].name + " " +
                        f3(analysis.pce->loo_error[static_cast<Eigen::Index>(i)]);
        }
        c.result = result(worst <= 0.05);
      } else {
        c.measured = "inclination not among the reported outputs or no Sobol design";
      }
    } else {
      c.measured = "no PCE (too few runs for the basis, or disabled)";
    }
    out.push_back(c);
  }
  out.push_back({6, "reproducibility: identical outputs for identical seeds on two compilers",
                 "checked by the test MavReproducibility.SameBytesWithGccAndClang, not in a run", AcceptanceCheck::Result::not_evaluated});
  return out;
}

}  // namespace apsis::compute
