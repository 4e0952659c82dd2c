// compute/uq/sobol.cpp: see the header.
#include "compute/uq/sobol.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "compute/stats/random.h"

namespace apsis::compute {
namespace {

// Type-7 quantile (Hyndman and Fan 1996; NumPy's default) of sorted values, 0 <= p <= 1.
double quantile_type7(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// mu, V, S and ST of one output over the rows idx (each in 0..N-1, the same in every block) of
// z, the output already centred by the full sample's mean (so that the sums below are of
// centred values and lose no digits when the mean is large against the sd). Returns false,
// leaving S and ST at 0, when V is at or below `v_floor` (a constant output).
struct Estimate {
  double mu = 0, v = 0;
  bool constant = false;
};
Estimate estimate(const double* z, int n, int k, const std::vector<int>& idx, double v_floor,
                  double* S, double* ST) {
  const double* fa = z;
  const double* fb = z + n;
  double sa = 0, sb = 0, qa = 0, qb = 0;
  for (int j : idx) {
    sa += fa[j];
    sb += fb[j];
    qa += fa[j] * fa[j];
    qb += fb[j] * fb[j];
  }
  Estimate e;
  const double two_n = 2.0 * n;
  e.mu = (sa + sb) / two_n;
  e.v = (qa + qb) / two_n - e.mu * e.mu;
  if (!(e.v > v_floor)) {
    e.constant = true;
    std::fill(S, S + k, 0.0);
    std::fill(ST, ST + k, 0.0);
    return e;
  }
  for (int i = 0; i < k; ++i) {
    const double* fab = z + static_cast<size_t>(n) * (2 + i);
    double sbd = 0, sd = 0, sdd = 0;
    for (int j : idx) {
      const double d = fab[j] - fa[j];
      sbd += fb[j] * d;
      sd += d;
      sdd += d * d;
    }
    // mean((fB - mu*)(fAB_i - fA)) with fB re-centred by this resample's mean.
    S[i] = (sbd - e.mu * sd) / n / e.v;
    ST[i] = sdd / two_n / e.v;
  }
  return e;
}

}  // namespace

const char* sobol_check_name(SobolCheck c) {
  switch (c) {
    case SobolCheck::ok:
      return "ok";
    case SobolCheck::negative_within_noise:
      return "negative_within_noise";
    case SobolCheck::negative_beyond_noise:
      return "negative_beyond_noise";
    case SobolCheck::above_total_within_noise:
      return "above_total_within_noise";
    case SobolCheck::above_total_beyond_noise:
      return "above_total_beyond_noise";
  }
  return "?";
}

Eigen::MatrixXd pick_freeze_design(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  if (A.rows() != B.rows() || A.cols() != B.cols()) {
    throw std::invalid_argument("pick_freeze_design: A and B must have the same shape");
  }
  const Eigen::Index n = A.rows(), k = A.cols();
  Eigen::MatrixXd X(n * (k + 2), k);
  X.topRows(n) = A;
  X.middleRows(n, n) = B;
  for (Eigen::Index i = 0; i < k; ++i) {
    X.middleRows(n * (2 + i), n) = A;
    X.block(n * (2 + i), i, n, 1) = B.col(i);
  }
  return X;
}

std::vector<SobolIndices> sobol_indices(const Eigen::MatrixXd& y, int k,
                                        const SobolOptions& options) {
  if (k < 1 || y.rows() % (k + 2) != 0 || y.rows() / (k + 2) < 2) {
    throw std::invalid_argument("sobol_indices: y needs N(k+2) rows with N >= 2");
  }
  if (options.bootstrap < 0) throw std::invalid_argument("sobol_indices: bootstrap < 0");
  const int n = static_cast<int>(y.rows() / (k + 2));
  const Eigen::Index outputs = y.cols();
  const int R = options.bootstrap;

  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);

  // Centre each output by its own pooled mean first (a column copy, so y stays untouched).
  Eigen::MatrixXd z = y;
  std::vector<double> v_floor(outputs);
  std::vector<SobolIndices> res(outputs);
  for (Eigen::Index o = 0; o < outputs; ++o) {
    const double mu = y.col(o).head(2 * n).mean();
    z.col(o).array() -= mu;
    // Below this V is round-off of values of size max|y| (SALib guards the same 0/0).
    const double round_off =
        64 * std::numeric_limits<double>::epsilon() * y.col(o).cwiseAbs().maxCoeff();
    v_floor[o] = round_off * round_off;
    SobolIndices& r = res[o];
    r.n = n;
    r.S.setZero(k);
    r.ST.setZero(k);
    const Estimate e = estimate(z.col(o).data(), n, k, all, v_floor[o], r.S.data(), r.ST.data());
    r.mean = mu + e.mu;
    r.variance = e.constant ? 0 : e.v;
    r.constant = e.constant;
    r.sum_S = r.S.sum();
    r.sum_ST = r.ST.sum();
  }

  // Bootstrap replicates: boot_S[o](r, i).
  std::vector<Eigen::MatrixXd> boot_S(outputs, Eigen::MatrixXd::Zero(R, k));
  std::vector<Eigen::MatrixXd> boot_ST(outputs, Eigen::MatrixXd::Zero(R, k));
  std::vector<int> idx(n);
  std::vector<double> s(k), st(k);
  for (int b = 0; b < R; ++b) {
    Xoshiro256pp g(options.seed, static_cast<uint64_t>(b));
    // Row index in 0..N-1 by Lemire's multiply-shift (bias N / 2^64: nil).
    for (int& j : idx) j = static_cast<int>((static_cast<unsigned __int128>(g()) * n) >> 64);
    for (Eigen::Index o = 0; o < outputs; ++o) {
      if (res[o].constant) continue;
      estimate(z.col(o).data(), n, k, idx, v_floor[o], s.data(), st.data());
      for (int i = 0; i < k; ++i) {
        boot_S[o](b, i) = s[i];
        boot_ST[o](b, i) = st[i];
      }
    }
  }

  for (Eigen::Index o = 0; o < outputs; ++o) {
    SobolIndices& r = res[o];
    for (Eigen::VectorXd* v :
         {&r.S_lo, &r.S_hi, &r.ST_lo, &r.ST_hi, &r.S_sd, &r.ST_sd, &r.S_conf, &r.ST_conf}) {
      v->setZero(k);
    }
    r.check.assign(k, SobolCheck::ok);
    if (r.constant) continue;
    if (R > 0) {
      r.S_boot = boot_S[o];
      r.ST_boot = boot_ST[o];
      std::vector<double> sum_s(R), sum_st(R);
      for (int b = 0; b < R; ++b) {
        sum_s[b] = boot_S[o].row(b).sum();
        sum_st[b] = boot_ST[o].row(b).sum();
      }
      std::sort(sum_s.begin(), sum_s.end());
      std::sort(sum_st.begin(), sum_st.end());
      r.sum_S_lo = quantile_type7(sum_s, 0.025);
      r.sum_S_hi = quantile_type7(sum_s, 0.975);
      r.sum_ST_lo = quantile_type7(sum_st, 0.025);
      r.sum_ST_hi = quantile_type7(sum_st, 0.975);
    } else {
      r.sum_S_lo = r.sum_S_hi = r.sum_S;
      r.sum_ST_lo = r.sum_ST_hi = r.sum_ST;
    }
    for (int i = 0; i < k; ++i) {
      std::vector<double> bs(R), bst(R), diff(R);
      for (int b = 0; b < R; ++b) {
        bs[b] = boot_S[o](b, i);
        bst[b] = boot_ST[o](b, i);
        diff[b] = bs[b] - bst[b];
      }
      r.S_sd[i] = sample_sd(bs);
      r.ST_sd[i] = sample_sd(bst);
      const double diff_sd = sample_sd(diff);
      if (R > 0) {
        std::sort(bs.begin(), bs.end());
        std::sort(bst.begin(), bst.end());
        r.S_lo[i] = quantile_type7(bs, 0.025);
        r.S_hi[i] = quantile_type7(bs, 0.975);
        r.ST_lo[i] = quantile_type7(bst, 0.025);
        r.ST_hi[i] = quantile_type7(bst, 0.975);
      }
      r.S_conf[i] = kSobolZ95 * r.S_sd[i];
      r.ST_conf[i] = kSobolZ95 * r.ST_sd[i];
      // ST_i >= 0 always (a mean of squares), so the two violations exclude each other.
      if (r.S[i] < 0) {
        r.check[i] = -r.S[i] <= 2 * r.S_sd[i] ? SobolCheck::negative_within_noise
                                              : SobolCheck::negative_beyond_noise;
      } else if (r.S[i] > r.ST[i]) {
        r.check[i] = r.S[i] - r.ST[i] <= 2 * diff_sd ? SobolCheck::above_total_within_noise
                                                     : SobolCheck::above_total_beyond_noise;
      }
    }
  }
  return res;
}

std::vector<SobolWarning> sobol_warnings(const SobolIndices& s, double wide) {
  std::vector<SobolWarning> out;
  if (s.constant) return out;
  for (Eigen::Index i = 0; i < s.S.size(); ++i) {
    const int in = static_cast<int>(i);
    const SobolCheck c =
        s.check.size() > static_cast<size_t>(i) ? s.check[static_cast<size_t>(i)] : SobolCheck::ok;
    if (c == SobolCheck::above_total_beyond_noise)
      out.push_back({in, "S", "above_total_beyond_noise"});
    if (c == SobolCheck::negative_beyond_noise) out.push_back({in, "S", "negative_beyond_noise"});
    const bool have_ci = s.S_lo.size() == s.S.size() && s.ST_lo.size() == s.ST.size();
    if (!have_ci) continue;
    if (s.S_hi[i] - s.S_lo[i] > wide) out.push_back({in, "S", "wide_interval"});
    if (s.S_lo[i] < 0 || s.S_hi[i] > 1) out.push_back({in, "S", "interval_outside_unit"});
    if (s.ST_hi[i] - s.ST_lo[i] > wide) out.push_back({in, "ST", "wide_interval"});
    if (s.ST_lo[i] < 0 || s.ST_hi[i] > 1) out.push_back({in, "ST", "interval_outside_unit"});
  }
  return out;
}

int sobol_decimals(double lo, double hi) {
  const double half = 0.5 * (hi - lo);
  if (!(half > 0) || !std::isfinite(half)) return 3;
  return std::clamp(-static_cast<int>(std::floor(std::log10(half))), 1, 3);
}

SobolIndices sobol_indices_single(const Eigen::VectorXd& y, int k, const SobolOptions& options) {
  return sobol_indices(Eigen::MatrixXd(y), k, options).front();
}

}  // namespace apsis::compute
