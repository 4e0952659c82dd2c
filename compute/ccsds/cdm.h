// compute/ccsds/cdm.h: a Conjunction Data Message (CCSDS 508.0-B-1) as read, in SI units.
#pragma once
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "compute/core/types.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

// Where a value came from in its file (1-based line; 0 when unknown).
struct SourceLine {
  int line = 0;
};

struct CdmComment {
  std::string text;  // the comment without the COMMENT keyword, white space kept
  int line = 0;
};

// One object's metadata and data (CDM tables 3-3 and 3-4). Optional numbers are nullopt when
// absent or given as NaN (CARA writes NaN for "not available").
struct CdmObject {
  // Metadata.
  std::string object;  // OBJECT1 or OBJECT2
  std::string object_designator, catalog_name, object_name, international_designator;
  std::string object_type, operator_contact_position, operator_organization, operator_phone,
      operator_email;
  std::string ephemeris_name, covariance_method, maneuverable, orbit_center, ref_frame;
  std::string gravity_model, atmospheric_model, n_body_perturbations, solar_rad_pressure,
      earth_tides, intrack_thrust;
  // OD parameters.
  std::optional<Epoch> time_lastob_start, time_lastob_end;
  std::optional<double> recommended_od_span_s, actual_od_span_s;  // [s]
  std::optional<int> obs_available, obs_used, tracks_available, tracks_used;
  std::optional<double> residuals_accepted;  // fraction [-] (the CDM writes percent)
  std::optional<double> weighted_rms;        // [-]
  // Additional parameters.
  std::optional<double> area_pc, area_drg, area_srp;           // [m^2]
  std::optional<double> mass;                                  // [kg]
  std::optional<double> cd_area_over_mass, cr_area_over_mass;  // [m^2/kg]
  std::optional<double> thrust_acceleration;                   // [m/s^2]
  std::optional<double> sedr;                                  // [W/kg]
  // State vector at TCA in REF_FRAME: position [m], velocity [m/s].
  Vector3d r = Vector3d::Zero();
  Vector3d v = Vector3d::Zero();
  // RTN covariance, lower triangle mirrored; rows and columns R, T, N, RDOT, TDOT, NDOT, DRG,
  // SRP, THR. Units SI ([m^2], [m^2/s], [m^2/s^2], [m^3/kg], ...). Entries not given are NaN.
  Matrix9d cov_rtn = Matrix9d::Constant(std::numeric_limits<double>::quiet_NaN());
  int cov_dimension = 6;  // 6, 7, 8 or 9: the complete rows given

  // CARA / CSpOC comment extensions.
  std::optional<double> exclusion_volume_radius_m;  // "Exclusion Volume Radius = 5 [m]" [m]
  std::optional<double> covariance_scale_factor;    // "COVARIANCE_SCALE_FACTOR = 1.000" [-]
  std::vector<CdmComment> comments;
  int line = 0;  // line of the OBJECT keyword

  Matrix6d cov_rtn6() const { return cov_rtn.topLeftCorner<6, 6>(); }
};

struct Cdm {
  std::string file;  // the name used in error messages
  enum class Format { kvn, xml } format = Format::kvn;

  // Header.
  std::string ccsds_cdm_vers;
  Epoch creation_date;
  std::string originator, message_for, message_id;
  // Relative metadata and data.
  Epoch tca;
  int tca_line = 0;
  double miss_distance = 0;                       // [m]
  std::optional<double> relative_speed;           // [m/s]
  std::optional<Vector3d> relative_position_rtn;  // object 2 - object 1, object 1's RTN [m]
  std::optional<Vector3d> relative_velocity_rtn;  // [m/s]
  std::optional<Epoch> start_screen_period, stop_screen_period, screen_entry_time, screen_exit_time;
  std::string screen_volume_frame, screen_volume_shape;
  std::optional<Vector3d> screen_volume;        // X, Y, Z [m]
  std::optional<double> collision_probability;  // [-]
  std::string collision_probability_method;
  // Covariance scale-factor interval when the originator gives one (apsis extension keys
  // CSCALE_FACTOR_MIN / CSCALE_FACTOR_MAX, scaling standard deviations) [-].
  std::optional<double> cscale_factor_min, cscale_factor_max;

  // Combined hard-body radius from a comment ("HBR = 15.0 [m]"), when one is given [m].
  std::optional<double> hbr_comment_m;
  int hbr_comment_line = 0;

  std::vector<CdmComment> header_comments, relative_comments;
  std::array<CdmObject, 2> objects;
  // Things that were accepted but deserve a look (unknown keywords, dropped partial rows, ...),
  // each as "FILE:LINE: KEYWORD: message".
  std::vector<std::string> warnings;
};

}  // namespace apsis::compute
