// detail: compute/pc/monte_carlo_shared.h: what the three Monte Carlo methods of
// compute/pc/monte_carlo.h share: stream numbering, the threads that share out the blocks, the
// covariance factor, the relative Gaussian at TCA, the binomial result with its Clopper-Pearson
// interval and the default number of trials. Used only by compute/pc/monte_carlo_*.cpp.
#pragma once
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "compute/pc/pc_method.h"

namespace apsis::compute::mc_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Stream tags: one seed gives unrelated streams to each method (and to the importance pilot),
// so running two methods with one seed does not reuse draws.
inline constexpr uint64_t kTagMc = 1, kTagTwoBody = 2, kTagImportance = 3, kTagPilot = 4;
inline uint64_t stream_id(uint64_t tag, int64_t block) {
  return (tag << 56) ^ static_cast<uint64_t>(block);
}

// The trials are cut into fixed blocks; block b of a method draws from stream b of the seed,
// so the result does not depend on how many threads share the blocks out.
inline int64_t block_count(int64_t trials, int64_t block) { return (trials + block - 1) / block; }

// A number of trials from a real-valued estimate [-]: rounded up and clamped to [lo, hi], or
// nullopt when the estimate is not a finite number. Every float-to-integer conversion of a
// sample count goes through here: std::clamp passes NaN through, and casting NaN (or a value
// beyond int64) to an integer is undefined behaviour (issue 15, item 4: an indefinite
// covariance made mc_importance's pilot NaN, and the cast gave a negative count).
inline std::optional<int64_t> trial_count(double estimate, double lo, double hi) {
  if (!std::isfinite(estimate)) return std::nullopt;
  return static_cast<int64_t>(std::ceil(std::clamp(estimate, lo, hi)));
}

inline int worker_count(int requested, int64_t n_blocks) {
  int t = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  if (t < 1) t = 1;
  return static_cast<int>(std::min<int64_t>(t, std::max<int64_t>(n_blocks, 1)));
}

// body(block) for every block in [0, n_blocks), shared out over the workers by an atomic
// counter; the results must be stored per block so that their reduction is in block order.
template <class Body>
void for_each_block(int64_t n_blocks, int threads, Body&& body) {
  const int t = worker_count(threads, n_blocks);
  if (t == 1) {
    for (int64_t b = 0; b < n_blocks; ++b) body(b);
    return;
  }
  std::atomic<int64_t> next{0};
  auto worker = [&] {
    for (;;) {
      const int64_t b = next.fetch_add(1, std::memory_order_relaxed);
      if (b >= n_blocks) break;
      body(b);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (int i = 0; i + 1 < t; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
}

// A factor L with L L^T = c for a symmetric positive-semidefinite c; lower triangular (Cholesky
// when c is positive definite; otherwise the eigenvalues are clipped to >= 0 and the square-root
// factor made triangular by a QR step). The work is done on the correlation matrix (c scaled by
// its standard deviations), since the entries mix units (m^2 beside m^2/s^2, or a mean motion
// beside a mean longitude) and differ by 20 orders of magnitude. clipped is set when an
// eigenvalue of the correlation matrix below -1e-12 had to be raised (a covariance that is not
// positive semidefinite).
template <int N>
Eigen::Matrix<double, N, N> psd_factor(const Eigen::Matrix<double, N, N>& c_in, bool* clipped) {
  using M = Eigen::Matrix<double, N, N>;
  using V = Eigen::Matrix<double, N, 1>;
  const M c = 0.5 * (c_in + c_in.transpose());
  V scale;
  for (int i = 0; i < N; ++i) scale(i) = c(i, i) > 0 ? std::sqrt(c(i, i)) : 0.0;
  V inv = V::Zero();
  for (int i = 0; i < N; ++i) inv(i) = scale(i) > 0 ? 1.0 / scale(i) : 0.0;
  const M rho = inv.asDiagonal() * c * inv.asDiagonal();
  Eigen::LLT<M> llt(rho);
  if (llt.info() == Eigen::Success) {
    const M l = llt.matrixL();
    if (l.diagonal().minCoeff() > 0 && l.allFinite()) return scale.asDiagonal() * l;
  }
  // A negative variance is itself a clipped eigenvalue.
  for (int i = 0; i < N; ++i) {
    if (c(i, i) < 0 && clipped) *clipped = true;
  }
  Eigen::SelfAdjointEigenSolver<M> es(rho);
  V ev = es.eigenvalues();
  for (int i = 0; i < N; ++i) {
    if (ev(i) < 0) {
      if (ev(i) < -1e-12 && clipped) *clipped = true;
      ev(i) = 0;
    }
  }
  const M a = es.eigenvectors() * ev.cwiseSqrt().asDiagonal();
  Eigen::HouseholderQR<M> qr(a.transpose());
  M r = qr.matrixQR().template triangularView<Eigen::Upper>();
  return scale.asDiagonal() * r.transpose();
}

// Why the objects' covariances are beyond physical sense (compute/core/covariance_bounds.h: a
// position sigma above 10 Earth radii or a velocity sigma above 100 km/s, or not finite), or
// nullopt. The trace of each 3x3 block is compared with 3 sigma_max^2, so that no covariance the
// CDM reader accepts (each RTN variance within its bound) is refused after its rotation.
std::optional<std::string> beyond_physical_sense(const PcInput& in);

// Clopper-Pearson interval of k successes in n trials at confidence conf [-].
PcInterval clopper_pearson(int64_t k, int64_t n, double conf = 0.95);

// A binomial estimate as a PcResult.
PcResult binomial_result(std::string method, int64_t hits, int64_t n);

// The result of a method called without both objects' states and 6x6 covariances.
PcResult no_states(std::string method);

// Trials for a 95 % interval of +-10 % at the expected Pc (the caller's hint, else the 2-D Pc of
// the input), clamped to [lo, hi].
int64_t default_trials(const PcInput& in, const PcOptions& opt, double lo, double hi);

// Rows: an orthonormal frame whose z axis is the nominal relative velocity (any frame when it
// is zero). Working in it keeps the hit test's cross product well scaled (v is mostly along z).
Matrix3d encounter_frame(const Vector3d& v_rel);

// The relative 6-D state (secondary minus primary) in the encounter frame: mean [m, m/s] and
// covariance c1 + c2 rotated [m^2, m^2/s, m^2/s^2].
struct RelativeGaussian {
  Vector6d mean;
  Matrix6d cov;
};

RelativeGaussian relative_gaussian(const PcInput& in);

inline constexpr const char* kClipWarning =
    "a 6x6 covariance is not positive semidefinite: its negative eigenvalues were clipped to 0";

// The straight line through a drawn state tilts with the drawn velocity, and in an orbit-
// determination covariance the velocity error is tied to the along-track error (a shift ds
// along the orbit turns the velocity by ds / r): the line then misses the orbit by about
// z v_perp / |v| in the encounter plane, z the position along the relative velocity. 2-D Pc
// has no such term. Its root mean square (Isserlis: E[z^2 v^2] = (C_zz + m_z^2) C_vv +
// 2 C_zv^2 for v of mean 0, which it has in the encounter frame) against the plane's smaller
// standard deviation says how far linear motion may stray from 2-D Pc; from a tenth on, a
// warning says so (of CARA's 53 CDMs with 2-D Pc > 1e-5, every one where "mc" left the 2-D
// value outside its 95 % interval is flagged).
void warn_linear_tilt(const RelativeGaussian& g, std::vector<std::string>& warnings);

// The PcMethod of one Monte Carlo entry point: its name, its one-line description and the
// function; every Monte Carlo method needs the states.
class MonteCarloMethod : public PcMethod {
 public:
  using Entry = PcResult (*)(const PcInput&, const PcOptions&);
  MonteCarloMethod(std::string name, std::string description, Entry entry)
      : name_(std::move(name)), description_(std::move(description)), entry_(entry) {}
  std::string name() const override { return name_; }
  std::string description() const override { return description_; }
  bool needs_states() const override { return true; }
  PcResult compute(const PcInput& in, const PcOptions& opt) const override {
    return entry_(in, opt);
  }

 private:
  std::string name_, description_;
  Entry entry_;
};

}  // namespace apsis::compute::mc_detail
