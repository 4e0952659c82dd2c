// tests/repro/mav_repro_main.cpp: acceptance criterion 6 of uq-mav.md 4.11 (identical outputs
// for identical seeds on two compilers). Built by two_compilers.sh with g++ and with clang++
// from the same sources; each prints a Latin hypercube of MAV-lite runs and a pick-freeze
// block with every double in hexadecimal (%a), and the script compares the two outputs byte
// for byte. The design (own uniform and inverse-CDF transforms, uq-mav.md 2.1) and the model
// must not depend on the standard library's distributions or on the compiler.
#include <cstdio>

#include "compute/mav/mav_uq.h"
#include "compute/mav/study.h"
#include "compute/uq/design.h"
#include "compute/uq/runner.h"
#include "compute/uq/sobol.h"

int main() {
  using namespace apsis::compute;
  const MavStudy s = default_mav_study();
  const UqModel model = mav_uq_model(s.model);
  const int k = static_cast<int>(s.inputs.size());
  const Eigen::MatrixXd lhs = map_design(latin_hypercube(120, k, s.seed, 1), s.inputs);
  const Eigen::MatrixXd a = latin_hypercube(8, k, s.seed, 2), b = latin_hypercube(8, k, s.seed, 3);
  const Eigen::MatrixXd pf = map_design(pick_freeze_design(a, b), s.inputs);
  RunOptions ro;
  ro.threads = 1;
  for (const Eigen::MatrixXd* x : {&lhs, &pf}) {
    const RunResult r = run_model(model, *x, ro);
    for (Eigen::Index i = 0; i < x->rows(); ++i) {
      std::printf("%d", r.status[i]);
      for (Eigen::Index j = 0; j < x->cols(); ++j) std::printf(" %a", (*x)(i, j));
      for (Eigen::Index j = 0; j < r.y.cols(); ++j) std::printf(" %a", r.y(i, j));
      std::printf("\n");
    }
  }
  return 0;
}
