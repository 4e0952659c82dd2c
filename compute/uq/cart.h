// compute/uq/cart.h: a CART classification tree with the entropy criterion (Breiman, Friedman,
// Olshen and Stone 1984; spec uq-mav.md 2.6), used on a Monte Carlo sample to explain which
// inputs separate behavioural from non-behavioural runs. Semantics follow scikit-learn's
// DecisionTreeClassifier(criterion="entropy") so that it can serve as the oracle.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace apsis::compute {

struct CartOptions {
  int max_depth = 4;         // the root has depth 0; 3-5 keeps the rules readable
  int min_samples_leaf = 1;  // samples (unweighted) each child must keep, e.g. 1 % of N
  // A split is made only when (W_node / W_root) * gain >= this [bits] (scikit-learn's weighted
  // min_impurity_decrease; W = sum of sample weights) and gain > 0.
  double min_impurity_decrease = 0;
  // Weight of each class (empty: all 1), e.g. to give a rare failure class more say; entropies,
  // gains and importances use the weighted counts, min_samples_leaf the plain counts.
  std::vector<double> class_weight;
};

struct CartNode {
  int input = -1;                      // split input, -1 for a leaf
  double threshold = 0;                // left child: x[input] <= threshold (input's units)
  int n = 0;                           // samples in the node
  double weight = 0;                   // their summed class weights
  std::vector<int> class_count;        // samples of each class
  std::vector<double> class_weighted;  // class_count * class_weight
  double entropy = 0;                  // -sum p_c log2 p_c of the weighted frequencies [bits]
  double gain = 0;  // H - (W_L/W) H_L - (W_R/W) H_R of the split [bits]; 0 for a leaf
  int left = -1, right = -1, parent = -1, depth = 0;
  int majority = 0;  // class with the largest weighted count (lowest index on ties)
};

struct CartTree {
  int n_inputs = 0, n_classes = 0;
  // Depth-first preorder, left child first: the root is nodes[0] (scikit-learn's node order).
  std::vector<CartNode> nodes;
  // Impurity-based importance of each input: sum over its splits of
  // (W_node H - W_L H_L - W_R H_R) / W_root, normalised to sum 1 (all 0 when nothing split).
  std::vector<double> importance;
};

// The tree of X (N x k, any units) and classes y (N values in 0..n_classes-1). Candidate
// thresholds are the midpoints between consecutive distinct sorted values of each input
// (computed as a/2 + b/2, b's predecessor a when that rounds to b, like scikit-learn); the best
// gain wins, ties (within 1e-12 bits) to the lowest input index, then the lowest threshold.
// Each input is sorted once; a node passes its rows on to its children stably partitioned, so a
// level costs O(N k) (10,000 x 28 in a few ms). A node is a leaf when it is pure, at max_depth,
// has fewer than 2 min_samples_leaf samples, or has no admissible split.
// Throws std::invalid_argument on inconsistent sizes or labels.
CartTree fit_cart(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes,
                  const CartOptions& options = {});

// Index of the leaf that x (k values) falls in.
int cart_leaf(const CartTree& tree, const double* x);

// Indices of the leaves, in node order.
std::vector<int> cart_leaves(const CartTree& tree);

// The conditions of the path to a leaf: per input the tightest bounds, inputs in order of first
// use, the lower bound (x > threshold) before the upper (x <= threshold).
struct CartCondition {
  int input = -1;
  bool upper = true;  // true: x <= threshold (the "yes" side of a split), false: x > threshold
  double threshold = 0;
};
std::vector<CartCondition> cart_leaf_conditions(const CartTree& tree, int leaf);

// One line per leaf: the path's conditions (per input the tightest bounds, in order of first
// use; values with 4 significant digits), the leaf's majority class and how many of its samples
// are of that class: "att_pitch <= 0.21 and k_Cm > 1.1 -> non-behavioural, 412 of 480".
// The root alone reads "(all) -> ...".
std::vector<std::string> cart_rules(const CartTree& tree,
                                    const std::vector<std::string>& input_names,
                                    const std::vector<std::string>& class_names);

}  // namespace apsis::compute
