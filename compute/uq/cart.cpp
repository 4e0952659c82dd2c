// compute/uq/cart.cpp: see the header.
#include "compute/uq/cart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

namespace apsis::compute {
namespace {

double entropy_bits(const std::vector<double>& w, double total) {
  if (!(total > 0)) return 0;
  double h = 0;
  for (double c : w) {
    if (c > 0) {
      const double p = c / total;
      h -= p * std::log2(p);
    }
  }
  return std::max(0.0, h);
}

struct Builder {
  const Eigen::MatrixXd& X;
  const std::vector<int>& y;
  int n_classes;
  const CartOptions& opt;
  std::vector<double> cw;  // class weights
  double root_weight = 0;
  CartTree tree;
  std::vector<char> goes_left;  // per sample, scratch for partitioning

  void fill(CartNode& node, const std::vector<int>& rows) {
    node.n = static_cast<int>(rows.size());
    node.class_count.assign(n_classes, 0);
    node.class_weighted.assign(n_classes, 0.0);
    for (int r : rows) {
      ++node.class_count[y[r]];
      node.class_weighted[y[r]] += cw[y[r]];
    }
    node.weight = std::accumulate(node.class_weighted.begin(), node.class_weighted.end(), 0.0);
    node.entropy = entropy_bits(node.class_weighted, node.weight);
    node.majority =
        static_cast<int>(std::max_element(node.class_weighted.begin(), node.class_weighted.end()) -
                         node.class_weighted.begin());
  }

  // sorted[f]: the node's rows in ascending order of input f. Returns the node's index.
  int build(const std::vector<std::vector<int>>& sorted, int depth, int parent) {
    const int id = static_cast<int>(tree.nodes.size());
    tree.nodes.emplace_back();
    {
      CartNode& node = tree.nodes[id];
      node.depth = depth;
      node.parent = parent;
      fill(node, sorted[0]);
    }
    const CartNode node = tree.nodes[id];  // copy: tree.nodes grows below
    const int n = node.n;
    const int msl = std::max(1, opt.min_samples_leaf);
    if (depth >= opt.max_depth || n < 2 * msl || node.entropy <= 1e-14) return id;

    int best_input = -1;
    double best_gain = -1, best_threshold = 0;
    std::vector<double> left(n_classes), right(n_classes);
    for (int f = 0; f < static_cast<int>(sorted.size()); ++f) {
      const std::vector<int>& rows = sorted[f];
      std::fill(left.begin(), left.end(), 0.0);
      double wl = 0;
      for (int p = 1; p < n; ++p) {  // left = rows[0..p-1]
        const int prev = rows[p - 1];
        left[y[prev]] += cw[y[prev]];
        wl += cw[y[prev]];
        const double a = X(prev, f), b = X(rows[p], f);
        if (!(b > a) || p < msl || n - p < msl) continue;
        for (int c = 0; c < n_classes; ++c) right[c] = node.class_weighted[c] - left[c];
        const double wr = node.weight - wl;
        const double gain = node.entropy - (wl / node.weight) * entropy_bits(left, wl) -
                            (wr / node.weight) * entropy_bits(right, wr);
        if (gain > best_gain + 1e-12) {
          best_gain = gain;
          best_input = f;
          double t = a / 2.0 + b / 2.0;
          if (t == b || !std::isfinite(t)) t = a;
          best_threshold = t;
        }
      }
    }
    if (best_input < 0 || !(best_gain > 0) ||
        (node.weight / root_weight) * best_gain + 1e-15 < opt.min_impurity_decrease) {
      return id;
    }
    for (int r : sorted[0]) goes_left[r] = X(r, best_input) <= best_threshold;
    std::vector<std::vector<int>> ls(sorted.size()), rs(sorted.size());
    for (size_t f = 0; f < sorted.size(); ++f) {
      for (int r : sorted[f]) (goes_left[r] ? ls[f] : rs[f]).push_back(r);
    }
    tree.nodes[id].input = best_input;
    tree.nodes[id].threshold = best_threshold;
    tree.nodes[id].gain = best_gain;
    const int l = build(ls, depth + 1, id);
    ls.clear();
    const int r = build(rs, depth + 1, id);
    tree.nodes[id].left = l;
    tree.nodes[id].right = r;
    return id;
  }
};

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

CartTree fit_cart(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes,
                  const CartOptions& options) {
  const Eigen::Index n = X.rows(), k = X.cols();
  if (static_cast<Eigen::Index>(y.size()) != n || n < 1 || k < 1 || n_classes < 1) {
    throw std::invalid_argument("fit_cart: X must be N x k with N labels, N, k >= 1");
  }
  for (int c : y) {
    if (c < 0 || c >= n_classes) throw std::invalid_argument("fit_cart: label out of range");
  }
  if (!options.class_weight.empty() && static_cast<int>(options.class_weight.size()) != n_classes) {
    throw std::invalid_argument("fit_cart: one class weight per class");
  }
  Builder b{X, y, n_classes, options, {}, 0, {}, std::vector<char>(n)};
  b.cw = options.class_weight.empty() ? std::vector<double>(n_classes, 1.0) : options.class_weight;
  for (int c : y) b.root_weight += b.cw[c];
  b.tree.n_inputs = static_cast<int>(k);
  b.tree.n_classes = n_classes;
  std::vector<std::vector<int>> sorted(k, std::vector<int>(n));
  for (Eigen::Index f = 0; f < k; ++f) {
    std::iota(sorted[f].begin(), sorted[f].end(), 0);
    std::stable_sort(sorted[f].begin(), sorted[f].end(),
                     [&](int i, int j) { return X(i, f) < X(j, f); });
  }
  b.build(sorted, 0, -1);

  CartTree& t = b.tree;
  t.importance.assign(k, 0.0);
  for (const CartNode& nd : t.nodes) {
    if (nd.input < 0) continue;
    const CartNode& l = t.nodes[nd.left];
    const CartNode& r = t.nodes[nd.right];
    t.importance[nd.input] +=
        (nd.weight * nd.entropy - l.weight * l.entropy - r.weight * r.entropy) / b.root_weight;
  }
  const double total = std::accumulate(t.importance.begin(), t.importance.end(), 0.0);
  if (total > 0) {
    for (double& v : t.importance) v /= total;
  }
  return t;
}

int cart_leaf(const CartTree& tree, const double* x) {
  int i = 0;
  while (tree.nodes[i].input >= 0) {
    const CartNode& nd = tree.nodes[i];
    i = x[nd.input] <= nd.threshold ? nd.left : nd.right;
  }
  return i;
}

std::vector<int> cart_leaves(const CartTree& tree) {
  std::vector<int> v;
  for (size_t i = 0; i < tree.nodes.size(); ++i)
    if (tree.nodes[i].input < 0) v.push_back(static_cast<int>(i));
  return v;
}

std::vector<CartCondition> cart_leaf_conditions(const CartTree& tree, int leaf) {
  // Walk up, then apply the conditions root first, keeping per input the tightest bounds.
  std::vector<int> path;
  for (int i = leaf; tree.nodes[i].parent >= 0; i = tree.nodes[i].parent) path.push_back(i);
  std::reverse(path.begin(), path.end());
  std::vector<int> order;  // inputs in order of first use
  std::map<int, double> upper, lower;
  for (int child : path) {
    const CartNode& p = tree.nodes[tree.nodes[child].parent];
    if (std::find(order.begin(), order.end(), p.input) == order.end()) order.push_back(p.input);
    if (child == p.left) {
      auto it = upper.find(p.input);
      upper[p.input] = it == upper.end() ? p.threshold : std::min(it->second, p.threshold);
    } else {
      auto it = lower.find(p.input);
      lower[p.input] = it == lower.end() ? p.threshold : std::max(it->second, p.threshold);
    }
  }
  std::vector<CartCondition> out;
  for (int in : order) {
    if (lower.count(in)) out.push_back({in, false, lower[in]});
    if (upper.count(in)) out.push_back({in, true, upper[in]});
  }
  return out;
}

std::vector<std::string> cart_rules(const CartTree& tree,
                                    const std::vector<std::string>& input_names,
                                    const std::vector<std::string>& class_names) {
  if (static_cast<int>(input_names.size()) != tree.n_inputs ||
      static_cast<int>(class_names.size()) != tree.n_classes) {
    throw std::invalid_argument("cart_rules: one name per input and per class");
  }
  std::vector<std::string> rules;
  for (int leaf : cart_leaves(tree)) {
    std::string s;
    for (const CartCondition& c : cart_leaf_conditions(tree, leaf)) {
      s += (s.empty() ? "" : " and ") + input_names[c.input] + (c.upper ? " <= " : " > ") +
           fmt(c.threshold);
    }
    const CartNode& nd = tree.nodes[leaf];
    rules.push_back((s.empty() ? "(all)" : s) + " -> " + class_names[nd.majority] + ", " +
                    std::to_string(nd.class_count[nd.majority]) + " of " + std::to_string(nd.n));
  }
  return rules;
}

}  // namespace apsis::compute
