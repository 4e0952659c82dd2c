#include "compute/uq/filtering.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

namespace apsis::compute {

FilteringResult mc_filtering(const Eigen::MatrixXd& x, const std::vector<std::string>& names,
                             const std::vector<bool>& behavioural, double alpha, Ks2Method method) {
  const Eigen::Index N = x.rows(), k = x.cols();
  if (static_cast<Eigen::Index>(names.size()) != k) {
    throw std::invalid_argument("mc_filtering: " + std::to_string(names.size()) + " names for " +
                                std::to_string(k) + " input columns");
  }
  if (static_cast<Eigen::Index>(behavioural.size()) != N) {
    throw std::invalid_argument("mc_filtering: mask of " + std::to_string(behavioural.size()) +
                                " rows for a sample of " + std::to_string(N));
  }
  if (!(alpha > 0 && alpha < 1))
    throw std::invalid_argument("mc_filtering: alpha must be in (0, 1)");

  FilteringResult r;
  r.alpha = alpha;
  r.n_behavioural = static_cast<int>(std::count(behavioural.begin(), behavioural.end(), true));
  r.n_other = static_cast<int>(N) - r.n_behavioural;
  if (r.n_behavioural == 0 || r.n_other == 0) {
    r.computable = false;
    r.reason = r.n_behavioural == 0
                   ? "no behavioural run among " + std::to_string(N) +
                         ": the two-sample test needs both classes"
                   : "every one of the " + std::to_string(N) +
                         " runs is behavioural: the two-sample test needs both classes";
    return r;
  }
  r.computable = true;
  const int n = r.n_behavioural, m = r.n_other;
  r.method = ks2_resolve_method(n, m, method);
  r.d_critical = ks2_critical_value(n, m, alpha);

  std::vector<double> a, b, p;
  a.reserve(static_cast<size_t>(n));
  b.reserve(static_cast<size_t>(m));
  for (Eigen::Index j = 0; j < k; ++j) {
    a.clear();
    b.clear();
    for (Eigen::Index i = 0; i < N; ++i)
      (behavioural[static_cast<size_t>(i)] ? a : b).push_back(x(i, j));
    const Ks2Result t = ks2_test(a, b, r.method);
    FilteringInput in;
    in.name = names[static_cast<size_t>(j)];
    in.d = t.d;
    in.p = t.p;
    r.inputs.push_back(in);
    p.push_back(t.p);
  }
  const std::vector<double> adj = holm_adjust(p);
  std::vector<size_t> order(static_cast<size_t>(k));
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t u, size_t v) { return r.inputs[u].d > r.inputs[v].d; });
  for (size_t q = 0; q < order.size(); ++q) r.inputs[order[q]].rank = static_cast<int>(q) + 1;
  for (size_t j = 0; j < r.inputs.size(); ++j) {
    r.inputs[j].p_holm = adj[j];
    r.inputs[j].significant = adj[j] <= alpha;
  }
  return r;
}

std::vector<bool> behavioural_mask(
    const Eigen::MatrixXd& y, const std::function<bool(const Eigen::RowVectorXd&)>& predicate) {
  std::vector<bool> mask(static_cast<size_t>(y.rows()));
  for (Eigen::Index i = 0; i < y.rows(); ++i) mask[static_cast<size_t>(i)] = predicate(y.row(i));
  return mask;
}

nlohmann::json to_json(const FilteringResult& r) {
  nlohmann::json in = nlohmann::json::array();
  for (const FilteringInput& i : r.inputs) {
    in.push_back({{"name", i.name},
                  {"d", i.d},
                  {"p", i.p},
                  {"p_holm", i.p_holm},
                  {"significant", i.significant},
                  {"rank", i.rank}});
  }
  return {{"computable", r.computable}, {"reason", r.reason}, {"n_behavioural", r.n_behavioural},
          {"n_other", r.n_other},       {"alpha", r.alpha},   {"method", ks2_method_name(r.method)},
          {"d_critical", r.d_critical}, {"inputs", in}};
}

}  // namespace apsis::compute
