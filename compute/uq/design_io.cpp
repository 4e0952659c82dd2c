// compute/uq/design_io.cpp: see the header.
#include "compute/uq/design_io.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "compute/core/atomic_file.h"

namespace apsis::compute {
namespace {

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

void check_names(const std::vector<std::string>& names, Eigen::Index expected, const char* what) {
  if (static_cast<Eigen::Index>(names.size()) != expected) {
    throw std::invalid_argument(std::string("design_csv: ") + what + " names and columns differ");
  }
  for (const std::string& n : names) {
    if (n.empty() || n.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument("design_csv: name '" + n + "' is empty or needs CSV quoting");
    }
  }
}

}  // namespace

std::vector<std::string> variable_names(const std::vector<UqVariable>& v) {
  std::vector<std::string> names;
  for (const UqVariable& x : v) names.push_back(x.name);
  return names;
}

std::string design_csv(const std::vector<std::string>& input_names,
                       const std::vector<std::string>& output_names, const Eigen::MatrixXd& X,
                       const Eigen::MatrixXd& Y) {
  if (X.rows() != Y.rows()) throw std::invalid_argument("design_csv: X and Y differ in rows");
  check_names(input_names, X.cols(), "input");
  check_names(output_names, Y.cols(), "output");
  std::string s;
  for (size_t i = 0; i < input_names.size() + output_names.size(); ++i) {
    if (i) s += ',';
    s += i < input_names.size() ? input_names[i] : output_names[i - input_names.size()];
  }
  s += '\n';
  char buf[32];
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    for (Eigen::Index c = 0; c < X.cols() + Y.cols(); ++c) {
      const double v = c < X.cols() ? X(r, c) : Y(r, c - X.cols());
      std::snprintf(buf, sizeof buf, "%.17g", v);
      if (c) s += ',';
      s += buf;
    }
    s += '\n';
  }
  return s;
}

void write_design_csv(const std::string& path, const std::vector<std::string>& input_names,
                      const std::vector<std::string>& output_names, const Eigen::MatrixXd& X,
                      const Eigen::MatrixXd& Y) {
  write_file_atomically(path, design_csv(input_names, output_names, X, Y));
}

nlohmann::json sobol_indices_json(const std::vector<std::string>& input_names,
                                  const std::vector<std::string>& output_names,
                                  const std::vector<SobolIndices>& indices) {
  if (output_names.size() != indices.size()) {
    throw std::invalid_argument("sobol_indices_json: one name per output");
  }
  nlohmann::json j;
  j["N"] = indices.empty() ? 0 : indices.front().n;
  j["inputs"] = input_names;
  j["outputs"] = nlohmann::json::object();
  for (size_t o = 0; o < indices.size(); ++o) {
    const SobolIndices& r = indices[o];
    if (static_cast<size_t>(r.S.size()) != input_names.size()) {
      throw std::invalid_argument("sobol_indices_json: one name per input");
    }
    nlohmann::json& e = j["outputs"][output_names[o]];
    e["mean"] = r.mean;
    e["variance"] = r.variance;
    e["constant"] = r.constant;
    e["S"] = to_vector(r.S);
    e["ST"] = to_vector(r.ST);
    e["S_lo"] = to_vector(r.S_lo);
    e["S_hi"] = to_vector(r.S_hi);
    e["ST_lo"] = to_vector(r.ST_lo);
    e["ST_hi"] = to_vector(r.ST_hi);
    e["S_sd"] = to_vector(r.S_sd);
    e["ST_sd"] = to_vector(r.ST_sd);
    e["S_conf"] = to_vector(r.S_conf);
    e["ST_conf"] = to_vector(r.ST_conf);
    std::vector<std::string> check;
    for (SobolCheck c : r.check) check.push_back(sobol_check_name(c));
    e["check"] = check;
    e["sum_S"] = r.sum_S;
    e["sum_ST"] = r.sum_ST;
  }
  return j;
}

nlohmann::json pce_indices_json(const std::vector<std::string>& input_names,
                                const std::vector<std::string>& output_names, const PceFit& fit) {
  if (static_cast<Eigen::Index>(output_names.size()) != fit.coefficients.cols() ||
      static_cast<Eigen::Index>(input_names.size()) != fit.S.rows()) {
    throw std::invalid_argument("pce_indices_json: names and fit differ in size");
  }
  nlohmann::json j;
  j["N"] = fit.n;
  j["terms"] = fit.indices.size();
  int degree = 0;
  for (const MultiIndex& a : fit.indices) {
    int d = 0;
    for (int x : a) d += x;
    degree = std::max(degree, d);
  }
  j["degree"] = degree;
  j["inputs"] = input_names;
  std::vector<std::string> germs;
  for (Germ g : fit.germs) germs.push_back(g == Germ::Hermite ? "hermite" : "legendre");
  j["germs"] = germs;
  j["outputs"] = nlohmann::json::object();
  for (size_t o = 0; o < output_names.size(); ++o) {
    nlohmann::json& e = j["outputs"][output_names[o]];
    const Eigen::Index c = static_cast<Eigen::Index>(o);
    e["mean"] = fit.mean[c];
    e["variance"] = fit.variance[c];
    e["loo_error"] = fit.loo_error[c];
    e["empirical_error"] = fit.empirical_error[c];
    e["S"] = to_vector(fit.S.col(c));
    e["ST"] = to_vector(fit.ST.col(c));
  }
  return j;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  write_file_atomically(path, j.dump(2) + "\n");
}

}  // namespace apsis::compute
