#include "compute/ccsds/cdm_writer.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include "compute/core/atomic_file.h"

namespace apsis::compute {
namespace {

const char* const kCovAxes[9] = {"R", "T", "N", "RDOT", "TDOT", "NDOT", "DRG", "SRP", "THR"};
const char* const kCovUnits[6][6] = {
    {"m**2"},
    {"m**2", "m**2"},
    {"m**2", "m**2", "m**2"},
    {"m**2/s", "m**2/s", "m**2/s", "m**2/s**2"},
    {"m**2/s", "m**2/s", "m**2/s", "m**2/s**2", "m**2/s**2"},
    {"m**2/s", "m**2/s", "m**2/s", "m**2/s**2", "m**2/s**2", "m**2/s**2"}};

// Comments that carry a value the writer emits itself (HBR, exclusion volume radius,
// covariance scale factor) are not copied, so a read-write round trip does not double them.
bool structured_comment(const std::string& text) {
  std::string key;
  for (const char ch : text) {
    if (ch == '=') break;
    if (ch == ' ' || ch == '\t') {
      if (!key.empty() && key.back() != '_') key += '_';
    } else {
      key += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    }
  }
  while (!key.empty() && key.back() == '_') key.pop_back();
  return key == "HBR" || key == "EXCLUSION_VOLUME_RADIUS" || key == "COVARIANCE_SCALE_FACTOR";
}

class Kvn {
 public:
  void line(const std::string& key, const std::string& value, const char* unit = nullptr) {
    char buf[512];
    if (unit) {
      std::snprintf(buf, sizeof buf, "%-32s = %-24s [%s]\n", key.c_str(), value.c_str(), unit);
    } else {
      std::snprintf(buf, sizeof buf, "%-32s = %s\n", key.c_str(), value.c_str());
    }
    out_ += buf;
  }
  void text(const std::string& key, const std::string& value) {
    if (!value.empty()) line(key, value);
  }
  void comment(const std::string& text) { out_ += "COMMENT " + text + "\n"; }
  void copied_comment(const std::string& text) {
    if (!structured_comment(text)) comment(text);
  }
  void number(const std::string& key, double v, const char* unit, int digits = 16) {
    line(key, fmt(v, digits), unit);
  }
  void opt(const std::string& key, const std::optional<double>& v, const char* unit, double scale,
           int digits = 8) {
    if (v) number(key, *v / scale, unit, digits);
  }
  void epoch(const std::string& key, const std::optional<Epoch>& e) {
    if (e) line(key, e->iso(3));
  }
  static std::string fmt(double v, int digits) {
    char buf[64];
    if (v == 0) return "0.0";
    const double a = std::fabs(v);
    if (digits <= 8 && a >= 1e-3 && a < 1e9) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    } else {
      std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    }
    return buf;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

void write_object(Kvn& k, const CdmObject& o) {
  for (const auto& c : o.comments) k.copied_comment(c.text);
  k.line("OBJECT", o.object);
  k.line("OBJECT_DESIGNATOR", o.object_designator);
  k.line("CATALOG_NAME", o.catalog_name);
  k.line("OBJECT_NAME", o.object_name);
  k.line("INTERNATIONAL_DESIGNATOR", o.international_designator);
  k.text("OBJECT_TYPE", o.object_type);
  k.text("OPERATOR_CONTACT_POSITION", o.operator_contact_position);
  k.text("OPERATOR_ORGANIZATION", o.operator_organization);
  k.text("OPERATOR_PHONE", o.operator_phone);
  k.text("OPERATOR_EMAIL", o.operator_email);
  k.line("EPHEMERIS_NAME", o.ephemeris_name.empty() ? "NONE" : o.ephemeris_name);
  k.line("COVARIANCE_METHOD", o.covariance_method.empty() ? "CALCULATED" : o.covariance_method);
  k.line("MANEUVERABLE", o.maneuverable.empty() ? "N/A" : o.maneuverable);
  k.text("ORBIT_CENTER", o.orbit_center);
  k.line("REF_FRAME", o.ref_frame.empty() ? "EME2000" : o.ref_frame);
  k.text("GRAVITY_MODEL", o.gravity_model);
  k.text("ATMOSPHERIC_MODEL", o.atmospheric_model);
  k.text("N_BODY_PERTURBATIONS", o.n_body_perturbations);
  k.text("SOLAR_RAD_PRESSURE", o.solar_rad_pressure);
  k.text("EARTH_TIDES", o.earth_tides);
  k.text("INTRACK_THRUST", o.intrack_thrust);
  if (o.covariance_scale_factor) {
    k.comment("COVARIANCE_SCALE_FACTOR = " + Kvn::fmt(*o.covariance_scale_factor, 6));
  }
  if (o.exclusion_volume_radius_m) {
    k.comment("EXCLUSION_VOLUME_RADIUS = " + Kvn::fmt(*o.exclusion_volume_radius_m, 6) + " [m]");
  }
  k.epoch("TIME_LASTOB_START", o.time_lastob_start);
  k.epoch("TIME_LASTOB_END", o.time_lastob_end);
  k.opt("RECOMMENDED_OD_SPAN", o.recommended_od_span_s, "d", 86400.0, 6);
  k.opt("ACTUAL_OD_SPAN", o.actual_od_span_s, "d", 86400.0, 6);
  if (o.obs_available) k.line("OBS_AVAILABLE", std::to_string(*o.obs_available));
  if (o.obs_used) k.line("OBS_USED", std::to_string(*o.obs_used));
  if (o.tracks_available) k.line("TRACKS_AVAILABLE", std::to_string(*o.tracks_available));
  if (o.tracks_used) k.line("TRACKS_USED", std::to_string(*o.tracks_used));
  k.opt("RESIDUALS_ACCEPTED", o.residuals_accepted, "%", 0.01, 4);
  if (o.weighted_rms) k.line("WEIGHTED_RMS", Kvn::fmt(*o.weighted_rms, 4));
  k.opt("AREA_PC", o.area_pc, "m**2", 1.0, 6);
  k.opt("AREA_DRG", o.area_drg, "m**2", 1.0, 6);
  k.opt("AREA_SRP", o.area_srp, "m**2", 1.0, 6);
  k.opt("MASS", o.mass, "kg", 1.0, 6);
  k.opt("CD_AREA_OVER_MASS", o.cd_area_over_mass, "m**2/kg", 1.0, 6);
  k.opt("CR_AREA_OVER_MASS", o.cr_area_over_mass, "m**2/kg", 1.0, 6);
  k.opt("THRUST_ACCELERATION", o.thrust_acceleration, "m/s**2", 1.0, 6);
  k.opt("SEDR", o.sedr, "W/kg", 1.0, 6);
  const char* pos[3] = {"X", "Y", "Z"};
  const char* vel[3] = {"X_DOT", "Y_DOT", "Z_DOT"};
  for (int i = 0; i < 3; ++i) k.number(pos[i], o.r[i] / 1e3, "km");
  for (int i = 0; i < 3; ++i) k.number(vel[i], o.v[i] / 1e3, "km/s");
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col <= row; ++col) {
      k.number(std::string("C") + kCovAxes[row] + "_" + kCovAxes[col], o.cov_rtn(row, col),
               kCovUnits[row][col]);
    }
  }
}

}  // namespace

std::string cdm_to_kvn(const Cdm& c) {
  Kvn k;
  k.line("CCSDS_CDM_VERS", c.ccsds_cdm_vers.empty() ? "1.0" : c.ccsds_cdm_vers);
  for (const auto& cm : c.header_comments) k.copied_comment(cm.text);
  k.line("CREATION_DATE", c.creation_date.iso(3));
  k.line("ORIGINATOR", c.originator);
  k.text("MESSAGE_FOR", c.message_for);
  k.line("MESSAGE_ID", c.message_id);
  for (const auto& cm : c.relative_comments) k.copied_comment(cm.text);
  k.line("TCA", c.tca.iso(3));
  k.number("MISS_DISTANCE", c.miss_distance, "m", 8);
  k.opt("RELATIVE_SPEED", c.relative_speed, "m/s", 1.0, 8);
  if (c.relative_position_rtn) {
    k.number("RELATIVE_POSITION_R", c.relative_position_rtn->x(), "m", 8);
    k.number("RELATIVE_POSITION_T", c.relative_position_rtn->y(), "m", 8);
    k.number("RELATIVE_POSITION_N", c.relative_position_rtn->z(), "m", 8);
  }
  if (c.relative_velocity_rtn) {
    k.number("RELATIVE_VELOCITY_R", c.relative_velocity_rtn->x(), "m/s", 8);
    k.number("RELATIVE_VELOCITY_T", c.relative_velocity_rtn->y(), "m/s", 8);
    k.number("RELATIVE_VELOCITY_N", c.relative_velocity_rtn->z(), "m/s", 8);
  }
  k.epoch("START_SCREEN_PERIOD", c.start_screen_period);
  k.epoch("STOP_SCREEN_PERIOD", c.stop_screen_period);
  k.text("SCREEN_VOLUME_FRAME", c.screen_volume_frame);
  k.text("SCREEN_VOLUME_SHAPE", c.screen_volume_shape);
  if (c.screen_volume) {
    k.number("SCREEN_VOLUME_X", c.screen_volume->x(), "m", 6);
    k.number("SCREEN_VOLUME_Y", c.screen_volume->y(), "m", 6);
    k.number("SCREEN_VOLUME_Z", c.screen_volume->z(), "m", 6);
  }
  k.epoch("SCREEN_ENTRY_TIME", c.screen_entry_time);
  k.epoch("SCREEN_EXIT_TIME", c.screen_exit_time);
  if (c.collision_probability) {
    k.line("COLLISION_PROBABILITY", Kvn::fmt(*c.collision_probability, 6));
  }
  k.text("COLLISION_PROBABILITY_METHOD", c.collision_probability_method);
  if (c.hbr_comment_m) k.comment("HBR = " + Kvn::fmt(*c.hbr_comment_m, 6) + " [m]");
  write_object(k, c.objects[0]);
  write_object(k, c.objects[1]);
  return k.take();
}

void write_cdm_file(const std::string& path, const Cdm& cdm) {
  write_file_atomically(path, cdm_to_kvn(cdm));
}

}  // namespace apsis::compute
