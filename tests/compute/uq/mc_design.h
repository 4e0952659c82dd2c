// tests/compute/uq/mc_design.h: plain Monte Carlo designs for the UQ tests (the LHS and the
// input distributions live elsewhere; these tests only need independent uniform draws).
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <functional>

#include "compute/stats/random.h"
#include "compute/uq/model.h"

namespace apsis::compute::test_uq {

// N x k uniforms on (0, 1) from Xoshiro256pp(seed, stream), row by row.
inline Eigen::MatrixXd mc_uniform(int n, int k, uint64_t seed, uint64_t stream) {
  Xoshiro256pp g(seed, stream);
  Eigen::MatrixXd u(n, k);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < k; ++c) u(r, c) = g.uniform_open();
  return u;
}

// N x k standard normals (ziggurat) from Xoshiro256pp(seed, stream).
inline Eigen::MatrixXd mc_normal(int n, int k, uint64_t seed, uint64_t stream) {
  Xoshiro256pp g(seed, stream);
  const ZigguratTables& t = ziggurat_tables();
  Eigen::MatrixXd z(n, k);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < k; ++c) z(r, c) = standard_normal(g, t);
  return z;
}

// The model's outputs at every row of X (rows x outputs).
inline Eigen::MatrixXd evaluate(const UqModel& m, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd Y(X.rows(), static_cast<Eigen::Index>(m.outputs.size()));
  Eigen::VectorXd x(X.cols()), y(Y.cols());
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    x = X.row(r).transpose();
    m.evaluate(x.data(), y.data());
    Y.row(r) = y.transpose();
  }
  return Y;
}

}  // namespace apsis::compute::test_uq
