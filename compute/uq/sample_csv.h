// compute/uq/sample_csv.h: a Monte Carlo sample as CSV, one row a run: its index, its status
// flag, every input and every output, values with 17 significant digits so that reading the
// file back gives the same doubles (the report is built from this file alone).
//
//   run,status,k_T,k_Isp,...,periapsis_alt,apoapsis_alt,...
//   0,0,1.0031...,0.99872...,...,465.21...,474.87...,...
#pragma once
#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <vector>

#include "compute/uq/model.h"

namespace apsis::compute {

struct SampleTable {
  Eigen::MatrixXd x;        // runs x inputs, in the model's input units
  Eigen::MatrixXd y;        // runs x outputs
  std::vector<int> status;  // 0 = nominal
};

// The CSV text of a sample (header from the model's names).
std::string sample_csv(const UqModel& model, const SampleTable& sample);

// Reads a sample written by sample_csv for the same model: the header must name the model's
// inputs and outputs in order. Throws InputError "FILE:LINE: COLUMN: message" on anything else
// (a missing or extra column, a value that is not a finite number, a short row, a run index
// out of order: a pick-freeze design's blocks are known by row position alone).
SampleTable read_sample_csv(const std::string& path, const UqModel& model);

// The same from the file's text; `source` names it in messages.
SampleTable parse_sample_csv(std::string_view text, const std::string& source,
                             const UqModel& model);

// Bounds of a sample file: 1e7 runs is `apsis mav run`'s own limit on --samples, and a row of
// the MAV model's 22 columns at %.17g is under 600 bytes [bytes, rows].
inline constexpr size_t kMaxSampleCsvBytes = size_t{8} << 30;  // 8 GiB
inline constexpr size_t kMaxSampleRows = 10000000;

}  // namespace apsis::compute
