// compute/conjunction/conjunction.h: the event model: both objects' inertial states and
// covariances at TCA, the combined hard-body radius and where it came from.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compute/ccsds/cdm.h"
#include "compute/core/types.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

struct ConjunctionObject {
  std::string name, designator, international_designator, catalog_name, object_type;
  std::string maneuverable, covariance_method, ref_frame;  // ref_frame as the CDM gave it
  Vector3d r_eci = Vector3d::Zero();                       // inertial position at TCA [m]
  Vector3d v_eci = Vector3d::Zero();                       // inertial velocity at TCA [m/s]
  Matrix6d cov_rtn = Matrix6d::Zero();                     // own RTN frame [m^2, m^2/s, m^2/s^2]
  Matrix6d cov_eci = Matrix6d::Zero();                     // inertial, rotated as CARA's RIC2ECI
};

struct Conjunction {
  std::string source;  // file the event came from
  std::string message_id, originator, message_for;
  Epoch creation_date, tca;
  ConjunctionObject primary, secondary;  // OBJECT1, OBJECT2
  double hbr_m = 0;                      // combined hard-body radius [m]
  std::string hbr_source;                // "CDM COMMENT HBR (line 18)", "--hbr", ...
  double cdm_miss_distance_m = 0;        // MISS_DISTANCE as written [m]
  std::optional<double> cdm_pc;          // COLLISION_PROBABILITY as written [-]
  std::string cdm_pc_method;
  // CSCALE_FACTOR_MIN / MAX when the CDM gives them: a realistic sigma-scale interval [-].
  std::optional<double> cscale_factor_min, cscale_factor_max;
  std::string inertial_frame;  // frame of r_eci/v_eci: EME2000, GCRF, or "TOD (from ITRF)"
  std::vector<std::string> warnings;
  // The message as read, when the event came from one: what the briefing shows beyond the
  // states (OD parameters, masses, screening volume, comments). Shared, not copied, by the
  // assessment and the history.
  std::shared_ptr<const Cdm> cdm;
};

struct ConjunctionOptions {
  std::optional<double> hbr_m;  // overrides the CDM's hard-body radius [m]
};

// Builds the event from a CDM: km to m (done by the reader), ITRF states to inertial with the
// omega x r velocity term, RTN covariances rotated to inertial. The hard-body radius comes from
// options.hbr_m, else the CDM's HBR comment, else the sum of both objects' CSpOC "Exclusion
// Volume Radius" comments; with none of them it throws InputError naming the file.
Conjunction conjunction_from_cdm(const Cdm& cdm, const ConjunctionOptions& options = {});

}  // namespace apsis::compute
