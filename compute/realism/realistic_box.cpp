#include "compute/realism/realistic_box.h"

#include <cstdio>

namespace apsis::compute {

RealisticBoxResult realistic_box_from_series(const std::vector<Conjunction>& series,
                                             const ScaleIntervalOptions& options) {
  RealisticBoxResult r;
  RealisticBox b{1, 1, 1, 1};
  bool any = false;
  for (const RealismObject o : {RealismObject::primary, RealismObject::secondary}) {
    SeriesSamplesOptions so;
    so.object = o;
    const MahalanobisSeries s = mahalanobis_samples_from_series(series, so);
    const ScaleInterval iv = scale_interval(s.m2(), options);
    (o == RealismObject::primary ? r.primary : r.secondary) = iv;
    const char* name = realism_object_name(o);
    if (!iv.consistent || !(iv.k_min <= iv.k_max) || !(iv.k_min > 0)) {
      r.notes.push_back(std::string("no single scale factor is consistent with the ") + name +
                        "'s CDM history; its factor is kept at 1");
      continue;
    }
    any = true;
    if (o == RealismObject::primary) {
      b.kp_lo = iv.k_min;
      b.kp_hi = iv.k_max;
    } else {
      b.ks_lo = iv.k_min;
      b.ks_hi = iv.k_max;
    }
  }
  if (any) r.box = b;
  char buf[160];
  std::snprintf(buf, sizeof buf, "CDM history (%zu CDMs, %s, alpha %.2g)", series.size(),
                edf_statistic_name(options.statistic), options.alpha);
  r.source = buf;
  return r;
}

std::optional<RealisticBox> realistic_box_from_cdm(const Conjunction& c) {
  if (!c.cscale_factor_min || !c.cscale_factor_max) return std::nullopt;
  if (!(*c.cscale_factor_min > 0) || !(*c.cscale_factor_min <= *c.cscale_factor_max))
    return std::nullopt;
  return RealisticBox{*c.cscale_factor_min, *c.cscale_factor_max, *c.cscale_factor_min,
                      *c.cscale_factor_max};
}

}  // namespace apsis::compute
