#include "compute/conjunction/conjunction.h"

#include <cmath>
#include <cstdio>

#include "compute/conjunction/encounter.h"
#include "compute/core/hard_body_radius.h"
#include "compute/core/input_error.h"
#include "compute/frames/earth_rotation.h"
#include "compute/frames/rtn.h"

namespace apsis::compute {
namespace {

ConjunctionObject object_from_cdm(const Cdm& cdm, const CdmObject& o) {
  ConjunctionObject c;
  c.name = o.object_name;
  c.designator = o.object_designator;
  c.international_designator = o.international_designator;
  c.catalog_name = o.catalog_name;
  c.object_type = o.object_type;
  c.maneuverable = o.maneuverable;
  c.covariance_method = o.covariance_method;
  c.ref_frame = o.ref_frame;
  if (o.ref_frame == "ITRF") {
    itrf_to_inertial(cdm.tca, o.r, o.v, c.r_eci, c.v_eci);
  } else {
    c.r_eci = o.r;
    c.v_eci = o.v;
  }
  c.cov_rtn = o.cov_rtn6();
  c.cov_eci = covariance_rtn_to_inertial(c.cov_rtn, c.r_eci, c.v_eci);
  return c;
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace

Conjunction conjunction_from_cdm(const Cdm& cdm, const ConjunctionOptions& options) {
  Conjunction c;
  c.source = cdm.file;
  c.message_id = cdm.message_id;
  c.originator = cdm.originator;
  c.message_for = cdm.message_for;
  c.creation_date = cdm.creation_date;
  c.tca = cdm.tca;
  c.cdm_miss_distance_m = cdm.miss_distance;
  c.cdm_pc = cdm.collision_probability;
  c.cdm_pc_method = cdm.collision_probability_method;
  c.cscale_factor_min = cdm.cscale_factor_min;
  c.cscale_factor_max = cdm.cscale_factor_max;
  c.warnings = cdm.warnings;
  c.cdm = std::make_shared<const Cdm>(cdm);
  c.primary = object_from_cdm(cdm, cdm.objects[0]);
  c.secondary = object_from_cdm(cdm, cdm.objects[1]);
  const std::string& f1 = cdm.objects[0].ref_frame;
  const std::string& f2 = cdm.objects[1].ref_frame;
  if (f1 != f2) {
    c.warnings.push_back(cdm.file + ": REF_FRAME: objects are in different frames (" + f1 + ", " +
                         f2 + "); the standard requires one frame");
  }
  c.inertial_frame = f1 == "ITRF" ? "TOD (from ITRF by Earth rotation)" : f1;

  if (options.hbr_m) {
    if (!(*options.hbr_m >= 0) || !std::isfinite(*options.hbr_m)) {
      throw InputError("", 0, "--hbr", "the hard-body radius must be a finite number >= 0 [m]");
    }
    if (*options.hbr_m > kMaxHardBodyRadius) {
      throw InputError("", 0, "--hbr",
                       fmt(*options.hbr_m) + " m is beyond any object in orbit (limit 10 km)");
    }
    c.hbr_m = *options.hbr_m;
    c.hbr_source = "--hbr";
  } else if (cdm.hbr_comment_m) {
    c.hbr_m = *cdm.hbr_comment_m;
    c.hbr_source = "CDM comment HBR (line " + std::to_string(cdm.hbr_comment_line) + ")";
  } else if (cdm.objects[0].exclusion_volume_radius_m && cdm.objects[1].exclusion_volume_radius_m) {
    c.hbr_m = *cdm.objects[0].exclusion_volume_radius_m + *cdm.objects[1].exclusion_volume_radius_m;
    if (c.hbr_m > kMaxHardBodyRadius) {
      throw InputError(cdm.file, cdm.objects[0].line, "COMMENT EXCLUSION_VOLUME_RADIUS",
                       "the radii add up to " + fmt(c.hbr_m) +
                           " m, beyond any object in orbit (limit 10 km for the hard-body radius)");
    }
    c.hbr_source = "sum of the CDM's exclusion volume radii (" +
                   fmt(*cdm.objects[0].exclusion_volume_radius_m) + " m + " +
                   fmt(*cdm.objects[1].exclusion_volume_radius_m) + " m)";
  } else {
    // Nothing to point at but where the comment would go: OBJECT1's line, which it precedes
    // (an error without a line was the only one of its kind: issue 14).
    throw InputError(cdm.file, cdm.objects[0].line, "HBR",
                     "no hard-body radius: the CDM has no 'COMMENT HBR = ... [m]' line before "
                     "OBJECT1's; give one with --hbr METRES");
  }

  // The miss distance recomputed from the states should match the written one (which CDMs round
  // to a metre).
  const double miss = (c.secondary.r_eci - c.primary.r_eci).norm();
  if (std::fabs(miss - cdm.miss_distance) > 1.0 + 0.01 * cdm.miss_distance) {
    c.warnings.push_back(cdm.file + ":" + std::to_string(cdm.tca_line) +
                         ": MISS_DISTANCE: the states give " + fmt(miss) + " m, the CDM says " +
                         fmt(cdm.miss_distance) + " m; apsis uses the states");
  }
  // An event without an encounter plane (identical velocities, a plane covariance with no
  // positive eigenvalue) is refused here, where the file's lines are known: found later, by
  // make_encounter, its message named no file (issue 15, item 8). The error points at OBJECT2's
  // segment, the second of the pair, and names OBJECT1's line too.
  try {
    (void)make_encounter(c);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(
        cdm.file, cdm.objects[1].line, e.keyword(),
        "OBJECT2 with OBJECT1 (line " + std::to_string(cdm.objects[0].line) + "): " + e.message());
  }
  for (const auto* o : {&cdm.objects[0], &cdm.objects[1]}) {
    if (o->covariance_method == "DEFAULT") {
      c.warnings.push_back(cdm.file + ":" + std::to_string(o->line) + ": COVARIANCE_METHOD: " +
                           o->object + " has a DEFAULT covariance: the Pc is not meaningful");
    }
  }
  return c;
}

}  // namespace apsis::compute
