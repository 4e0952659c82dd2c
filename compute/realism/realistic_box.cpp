#include "compute/realism/realistic_box.h"

#include <cstdio>

#include "compute/core/input_error.h"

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

EventBox event_box(const Conjunction& event, const std::vector<Conjunction>& history) {
  EventBox b;
  if (history.size() >= 3) {
    try {
      b.realism = realistic_box_from_series(history);
      b.box = b.realism->box;
      b.source = "each object's 95 % KS interval from the event's " +
                 std::to_string(history.size()) + " CDMs";
      for (const auto& n : b.realism->notes) b.notes.push_back(n);
    } catch (const InputError& e) {
      b.notes.push_back(std::string("no realism test on the history: ") + e.what());
      b.realism.reset();
    }
  }
  if (!b.box) {
    if (const auto cb = realistic_box_from_cdm(event)) {
      b.box = cb;
      b.source = "the CDM's CSCALE_FACTOR_MIN/MAX";
    }
  }
  return b;
}

}  // namespace apsis::compute
