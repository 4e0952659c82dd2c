// compute/uq/design_io.h: a UQ design and its outputs as CSV, and Sobol / PCE indices as JSON,
// for independent peers (bench/openturns_sobol.py) and for the report. Written through
// write_file_atomically, so a reader never sees half a file.
#pragma once
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compute/uq/model.h"
#include "compute/uq/pce.h"
#include "compute/uq/sobol.h"

namespace apsis::compute {

// The names of a model's inputs or outputs, in order.
std::vector<std::string> variable_names(const std::vector<UqVariable>& v);

// CSV text: a header line "<input names>,<output names>" and one line per row of X (points,
// inputs in the model's units) and Y (outputs), every value with 17 significant digits (exact
// round trip). For a pick-freeze design, pass the rows in block order [A; B; AB_1..AB_k].
// Throws std::invalid_argument when shapes disagree or a name holds ',', '"' or a line break.
std::string design_csv(const std::vector<std::string>& input_names,
                       const std::vector<std::string>& output_names, const Eigen::MatrixXd& X,
                       const Eigen::MatrixXd& Y);
void write_design_csv(const std::string& path, const std::vector<std::string>& input_names,
                      const std::vector<std::string>& output_names, const Eigen::MatrixXd& X,
                      const Eigen::MatrixXd& Y);

// {"N": N, "inputs": [...], "outputs": {"<name>": {"mean", "variance", "constant", "S", "ST",
// "S_lo", "S_hi", "ST_lo", "ST_hi", "S_sd", "ST_sd", "S_conf", "ST_conf", "check",
// "sum_S", "sum_ST"}}}: one entry per output, arrays in input order.
nlohmann::json sobol_indices_json(const std::vector<std::string>& input_names,
                                  const std::vector<std::string>& output_names,
                                  const std::vector<SobolIndices>& indices);

// {"N": N, "terms": P, "degree": max total degree, "inputs": [...], "germs": ["legendre" |
// "hermite", ...], "outputs": {"<name>": {"mean", "variance", "loo_error", "empirical_error",
// "S", "ST"}}}.
nlohmann::json pce_indices_json(const std::vector<std::string>& input_names,
                                const std::vector<std::string>& output_names, const PceFit& fit);

// j.dump(2) to path, atomically.
void write_json(const std::string& path, const nlohmann::json& j);

}  // namespace apsis::compute
