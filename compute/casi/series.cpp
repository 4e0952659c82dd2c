#include "compute/casi/series.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>

#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/core/input_error.h"
#include "compute/frames/rtn.h"
#include "compute/pc/foster.h"
#include "compute/stats/random.h"

namespace apsis::compute {

Vector6d series_sigma_factor(const SeriesSpec& s, double lead) {
  const double rn = (1 + s.g_rn_per_day * lead) / (1 + s.g_rn_per_day * s.last_lead_days);
  const double t =
      (1 + std::pow(lead / s.tau_days, 2)) / (1 + std::pow(s.last_lead_days / s.tau_days, 2));
  Vector6d f;
  f << rn, t, rn, t, rn, rn;
  return f;
}

int series_cdm_count(const SeriesSpec& s) {
  if (!(s.step_hours > 0) || !(s.first_lead_days >= s.last_lead_days) || !(s.last_lead_days >= 0)) {
    throw InputError("casi series: need first lead >= last lead >= 0 [d] and a positive step [h]");
  }
  // Counted in double and bounded before the conversion: a step of 1e-300 h makes the count
  // infinite, and converting that to int is undefined behaviour.
  const double count =
      std::floor((s.first_lead_days - s.last_lead_days) * 24.0 / s.step_hours + 1e-9) + 1;
  if (!(count <= 10000)) throw InputError("casi series: more than 10000 CDMs; widen the step");
  return static_cast<int>(count);
}

std::vector<Cdm> make_cdm_series(const CasiEventSpec& event, const SeriesSpec& s) {
  const int n = series_cdm_count(s);
  if (!(s.k_true_primary > 0) || !(s.k_true_secondary > 0)) {
    throw InputError("casi series: k_true must be > 0");
  }
  const Cdm truth = make_casi_cdm(event, s.last_lead_days * 86400.0);
  std::vector<Cdm> out;
  const ZigguratTables& zt = ziggurat_tables();
  for (int i = 0; i < n; ++i) {
    const double lead = s.first_lead_days - i * s.step_hours / 24.0;
    Cdm c = truth;
    c.creation_date = truth.tca.plus(-lead * 86400.0);
    char id[64];
    std::snprintf(id, sizeof id, "_%03d", i);
    c.message_id = truth.message_id + id;
    const Vector6d f = series_sigma_factor(s, lead);
    Xoshiro256pp rng(s.seed, static_cast<uint64_t>(i));
    for (int k = 0; k < 2; ++k) {
      const RtnUncertainty& u = k == 0 ? event.primary_uncertainty : event.secondary_uncertainty;
      const double k_true = k == 0 ? s.k_true_primary : s.k_true_secondary;
      RtnUncertainty aged = u;
      aged.sigma = u.sigma.cwiseProduct(f);
      const Matrix6d cov = aged.covariance();
      CdmObject& o = c.objects[k];
      o.cov_rtn.topLeftCorner<6, 6>() = cov;
      // The estimate: the truth plus k_true times a draw of the stated covariance. A CDM states
      // its covariance in the RTN frame of its own (estimated) state, so the draw is made in
      // that frame: a fixed point, as the frame depends on the estimate (the tilt is along-track
      // error / radius, up to 6 mrad for 40 km at 7 days in LEO; each pass squares it, 4 reach
      // round-off). Drawn in the true state's frame instead, the tilt would leak along-track
      // variance into the tight radial axis and the stated covariance would be wrong by more
      // than a k_true test can tell from miscalibration. With the draw in the estimate's frame,
      // the squared Mahalanobis distance of the position error under the stated covariance is
      // exactly k_true^2 chi-square(3).
      const Eigen::LLT<Matrix6d> llt(cov);
      Vector6d z;
      for (int j = 0; j < 6; ++j) z(j) = standard_normal(rng, zt);
      const Vector6d err_rtn = k_true * Vector6d(llt.matrixL() * z);
      o.r = truth.objects[k].r;
      o.v = truth.objects[k].v;
      for (int pass = 0; pass < 6; ++pass) {
        const Matrix3d m = rtn_to_inertial(o.r, o.v);
        o.r = truth.objects[k].r + m * err_rtn.head<3>();
        o.v = truth.objects[k].v + m * err_rtn.tail<3>();
      }
    }
    const Vector3d dr = c.objects[1].r - c.objects[0].r, dv = c.objects[1].v - c.objects[0].v;
    const Matrix3d m1 = rtn_to_inertial(c.objects[0].r, c.objects[0].v);
    c.miss_distance = dr.norm();
    c.relative_speed = dv.norm();
    c.relative_position_rtn = m1.transpose() * dr;
    c.relative_velocity_rtn = m1.transpose() * dv;
    const Conjunction conj = conjunction_from_cdm(c);
    c.collision_probability = pc_foster(make_encounter(conj).plane, conj.hbr_m).pc;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace apsis::compute
