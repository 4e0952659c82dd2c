// compute/uq/runner.h: evaluates a model on every row of an input matrix, on several threads.
// Each row is independent, so the results are the same whatever the number of threads.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "compute/uq/model.h"

namespace apsis::compute {

struct RunOptions {
  int threads = 0;              // worker threads; 0 = std::thread::hardware_concurrency()
  bool progress = false;        // ask for a progress bar on stderr, shown only if it is a terminal
  bool force_progress = false;  // show the bar even when stderr is not a terminal (logs, tests)
  std::string label;            // text before the bar ("MAV LHS 10000")
};

struct RunResult {
  Eigen::MatrixXd y;        // N x outputs, in the outputs' units
  std::vector<int> status;  // the model's flag per row, 0 = nominal
  double elapsed_s = 0;     // wall time of the run [s]
  int threads = 0;          // threads actually used
  int failures() const;     // rows with status != 0
};

// Evaluates model.evaluate on each row of x (N x inputs, in the inputs' units). Rows are handed
// out in chunks through an atomic counter. An exception thrown by evaluate stops the hand-out;
// after the threads have joined it is rethrown on the caller's thread as std::runtime_error
// naming the model, the lowest failing row index and the original message. Throws
// std::invalid_argument when x has the wrong number of columns or the model has no evaluate.
RunResult run_model(const UqModel& model, const Eigen::MatrixXd& x, const RunOptions& options = {});

}  // namespace apsis::compute
