#include "compute/conjunction/covariance_repair.h"

#include <Eigen/Eigenvalues>

namespace apsis::compute {

RepairedCovariance2d repair_covariance_2d(const Matrix2d& cov, double hbr) {
  RepairedCovariance2d out;
  const Matrix2d sym = 0.5 * (cov + cov.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix2d> es(sym);
  out.eigenvalues = es.eigenvalues();
  out.positive_definite = out.eigenvalues(0) > 0;
  out.usable = out.eigenvalues(1) > 0;
  const double clip = (kClipFactor * hbr) * (kClipFactor * hbr);
  Vector2d ev = out.eigenvalues;
  for (int i = 0; i < 2; ++i) {
    if (ev(i) < clip) {
      ev(i) = clip;
      out.repaired = true;
    }
  }
  out.cov = out.repaired
                ? Matrix2d(es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose())
                : sym;
  out.eigenvalues_used = ev;
  out.eigenvectors = es.eigenvectors();
  return out;
}

}  // namespace apsis::compute
