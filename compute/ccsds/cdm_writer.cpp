#include "compute/ccsds/cdm_writer.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <pugixml.hpp>
#include <sstream>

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

std::string fmt(double v, int digits) {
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

// Where the values go: KVN lines, or XML elements under the current block.
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void open(const char* block) = 0;  // an XML grouping element (KVN: nothing)
  virtual void close() = 0;
  virtual void line(const std::string& key, const std::string& value, const char* unit) = 0;
  virtual void comment(const std::string& text) = 0;

  void text(const std::string& key, const std::string& value) {
    if (!value.empty()) line(key, value, nullptr);
  }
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
    if (e) line(key, e->iso(3), nullptr);
  }
};

class KvnSink : public Sink {
 public:
  void open(const char*) override {}
  void close() override {}
  void line(const std::string& key, const std::string& value, const char* unit) override {
    char buf[512];
    if (unit) {
      std::snprintf(buf, sizeof buf, "%-32s = %-24s [%s]\n", key.c_str(), value.c_str(), unit);
    } else {
      std::snprintf(buf, sizeof buf, "%-32s = %s\n", key.c_str(), value.c_str());
    }
    out += buf;
  }
  void comment(const std::string& text) override { out += "COMMENT " + text + "\n"; }
  std::string out;
};

class XmlSink : public Sink {
 public:
  explicit XmlSink(pugi::xml_node root) { stack_.push_back(root); }
  void open(const char* block) override { stack_.push_back(stack_.back().append_child(block)); }
  void close() override { stack_.pop_back(); }
  void line(const std::string& key, const std::string& value, const char* unit) override {
    pugi::xml_node n = stack_.back().append_child(key.c_str());
    if (unit) n.append_attribute("units") = unit;
    n.text() = value.c_str();
  }
  void comment(const std::string& text) override {
    stack_.back().append_child("COMMENT").text() = text.c_str();
  }

 private:
  std::vector<pugi::xml_node> stack_;
};

void write_object(Sink& k, const CdmObject& o, bool xml) {
  k.open("segment");
  k.open("metadata");
  for (const auto& c : o.comments) k.copied_comment(c.text);
  k.line("OBJECT", o.object, nullptr);
  k.line("OBJECT_DESIGNATOR", o.object_designator, nullptr);
  k.line("CATALOG_NAME", o.catalog_name, nullptr);
  k.line("OBJECT_NAME", o.object_name, nullptr);
  k.line("INTERNATIONAL_DESIGNATOR", o.international_designator, nullptr);
  k.text("OBJECT_TYPE", o.object_type);
  k.text("OPERATOR_CONTACT_POSITION", o.operator_contact_position);
  k.text("OPERATOR_ORGANIZATION", o.operator_organization);
  k.text("OPERATOR_PHONE", o.operator_phone);
  k.text("OPERATOR_EMAIL", o.operator_email);
  k.line("EPHEMERIS_NAME", o.ephemeris_name.empty() ? "NONE" : o.ephemeris_name, nullptr);
  k.line("COVARIANCE_METHOD", o.covariance_method.empty() ? "CALCULATED" : o.covariance_method,
         nullptr);
  k.line("MANEUVERABLE", o.maneuverable.empty() ? "N/A" : o.maneuverable, nullptr);
  k.text("ORBIT_CENTER", o.orbit_center);
  k.line("REF_FRAME", o.ref_frame.empty() ? "EME2000" : o.ref_frame, nullptr);
  k.text("GRAVITY_MODEL", o.gravity_model);
  k.text("ATMOSPHERIC_MODEL", o.atmospheric_model);
  k.text("N_BODY_PERTURBATIONS", o.n_body_perturbations);
  k.text("SOLAR_RAD_PRESSURE", o.solar_rad_pressure);
  k.text("EARTH_TIDES", o.earth_tides);
  k.text("INTRACK_THRUST", o.intrack_thrust);
  // CARA's comment extensions (in XML a comment opens a block, so they lead the data).
  std::vector<std::string> ext;
  if (o.covariance_scale_factor)
    ext.push_back("COVARIANCE_SCALE_FACTOR = " + fmt(*o.covariance_scale_factor, 6));
  if (o.exclusion_volume_radius_m) {
    ext.push_back("EXCLUSION_VOLUME_RADIUS = " + fmt(*o.exclusion_volume_radius_m, 6) + " [m]");
  }
  if (!xml) {
    for (const auto& e : ext) k.comment(e);
  }
  k.close();
  k.open("data");
  if (xml) {
    for (const auto& e : ext) k.comment(e);
  }
  const bool od = o.time_lastob_start || o.time_lastob_end || o.recommended_od_span_s ||
                  o.actual_od_span_s || o.obs_available || o.obs_used || o.tracks_available ||
                  o.tracks_used || o.residuals_accepted || o.weighted_rms;
  if (od) {
    k.open("odParameters");
    k.epoch("TIME_LASTOB_START", o.time_lastob_start);
    k.epoch("TIME_LASTOB_END", o.time_lastob_end);
    k.opt("RECOMMENDED_OD_SPAN", o.recommended_od_span_s, "d", 86400.0, 6);
    k.opt("ACTUAL_OD_SPAN", o.actual_od_span_s, "d", 86400.0, 6);
    if (o.obs_available) k.line("OBS_AVAILABLE", std::to_string(*o.obs_available), nullptr);
    if (o.obs_used) k.line("OBS_USED", std::to_string(*o.obs_used), nullptr);
    if (o.tracks_available)
      k.line("TRACKS_AVAILABLE", std::to_string(*o.tracks_available), nullptr);
    if (o.tracks_used) k.line("TRACKS_USED", std::to_string(*o.tracks_used), nullptr);
    k.opt("RESIDUALS_ACCEPTED", o.residuals_accepted, "%", 0.01, 4);
    if (o.weighted_rms) k.line("WEIGHTED_RMS", fmt(*o.weighted_rms, 4), nullptr);
    k.close();
  }
  const bool add = o.area_pc || o.area_drg || o.area_srp || o.mass || o.cd_area_over_mass ||
                   o.cr_area_over_mass || o.thrust_acceleration || o.sedr;
  if (add) {
    k.open("additionalParameters");
    k.opt("AREA_PC", o.area_pc, "m**2", 1.0, 6);
    k.opt("AREA_DRG", o.area_drg, "m**2", 1.0, 6);
    k.opt("AREA_SRP", o.area_srp, "m**2", 1.0, 6);
    k.opt("MASS", o.mass, "kg", 1.0, 6);
    k.opt("CD_AREA_OVER_MASS", o.cd_area_over_mass, "m**2/kg", 1.0, 6);
    k.opt("CR_AREA_OVER_MASS", o.cr_area_over_mass, "m**2/kg", 1.0, 6);
    k.opt("THRUST_ACCELERATION", o.thrust_acceleration, "m/s**2", 1.0, 6);
    k.opt("SEDR", o.sedr, "W/kg", 1.0, 6);
    k.close();
  }
  k.open("stateVector");
  const char* pos[3] = {"X", "Y", "Z"};
  const char* vel[3] = {"X_DOT", "Y_DOT", "Z_DOT"};
  for (int i = 0; i < 3; ++i) k.number(pos[i], o.r[i] / 1e3, "km");
  for (int i = 0; i < 3; ++i) k.number(vel[i], o.v[i] / 1e3, "km/s");
  k.close();
  k.open("covarianceMatrix");
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col <= row; ++col) {
      k.number(std::string("C") + kCovAxes[row] + "_" + kCovAxes[col], o.cov_rtn(row, col),
               kCovUnits[row][col]);
    }
  }
  k.close();
  k.close();  // data
  k.close();  // segment
}

void write_cdm(Sink& k, const Cdm& c, bool xml) {
  k.open("header");
  for (const auto& cm : c.header_comments) k.copied_comment(cm.text);
  k.line("CREATION_DATE", c.creation_date.iso(3), nullptr);
  k.line("ORIGINATOR", c.originator, nullptr);
  k.text("MESSAGE_FOR", c.message_for);
  k.line("MESSAGE_ID", c.message_id, nullptr);
  k.close();
  k.open("body");
  k.open("relativeMetadataData");
  for (const auto& cm : c.relative_comments) k.copied_comment(cm.text);
  const std::string hbr = c.hbr_comment_m ? "HBR = " + fmt(*c.hbr_comment_m, 6) + " [m]" : "";
  if (xml && !hbr.empty()) k.comment(hbr);
  k.line("TCA", c.tca.iso(3), nullptr);
  k.number("MISS_DISTANCE", c.miss_distance, "m", 8);
  k.opt("RELATIVE_SPEED", c.relative_speed, "m/s", 1.0, 8);
  if (c.relative_position_rtn || c.relative_velocity_rtn) {
    k.open("relativeStateVector");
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
    k.close();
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
    k.line("COLLISION_PROBABILITY", fmt(*c.collision_probability, 6), nullptr);
  }
  k.text("COLLISION_PROBABILITY_METHOD", c.collision_probability_method);
  if (!xml && !hbr.empty()) k.comment(hbr);
  k.close();
  write_object(k, c.objects[0], xml);
  write_object(k, c.objects[1], xml);
  k.close();  // body
}

}  // namespace

std::string cdm_to_kvn(const Cdm& c) {
  KvnSink k;
  k.line("CCSDS_CDM_VERS", c.ccsds_cdm_vers.empty() ? "1.0" : c.ccsds_cdm_vers, nullptr);
  write_cdm(k, c, false);
  return k.out;
}

std::string cdm_to_xml(const Cdm& c) {
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node root = doc.append_child("cdm");
  root.append_attribute("xmlns:xsi") = "http://www.w3.org/2001/XMLSchema-instance";
  root.append_attribute("xsi:noNamespaceSchemaLocation") =
      "http://sanaregistry.org/r/ndmxml/ndmxml-1.0-master.xsd";
  root.append_attribute("id") = "CCSDS_CDM_VERS";
  root.append_attribute("version") = c.ccsds_cdm_vers.empty() ? "1.0" : c.ccsds_cdm_vers.c_str();
  XmlSink k(root);
  write_cdm(k, c, true);
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

void write_cdm_file(const std::string& path, const Cdm& cdm, Cdm::Format format) {
  write_file_atomically(path, format == Cdm::Format::xml ? cdm_to_xml(cdm) : cdm_to_kvn(cdm));
}

}  // namespace apsis::compute
