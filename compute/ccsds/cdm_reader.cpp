// CDM builder: turns the lexers' fields into a checked Cdm in SI units.
#include "compute/ccsds/cdm_reader.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>

#include "compute/ccsds/cdm_fields.h"
#include "compute/ccsds/units.h"
#include "compute/core/covariance_bounds.h"
#include "compute/core/hard_body_radius.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "compute/core/utf8_text.h"

namespace apsis::compute {
namespace cdm_detail {

const char* section_name(Section s) {
  switch (s) {
    case Section::header:
      return "header";
    case Section::relative:
      return "relative metadata/data";
    case Section::object1:
      return "OBJECT1";
    case Section::object2:
      return "OBJECT2";
  }
  return "?";
}

bool is_header_keyword(std::string_view k) {
  return k == "CCSDS_CDM_VERS" || k == "CREATION_DATE" || k == "ORIGINATOR" || k == "MESSAGE_FOR" ||
         k == "MESSAGE_ID";
}

bool is_relative_keyword(std::string_view k) {
  static const std::set<std::string_view> keys = {"TCA",
                                                  "MISS_DISTANCE",
                                                  "RELATIVE_SPEED",
                                                  "RELATIVE_POSITION_R",
                                                  "RELATIVE_POSITION_T",
                                                  "RELATIVE_POSITION_N",
                                                  "RELATIVE_VELOCITY_R",
                                                  "RELATIVE_VELOCITY_T",
                                                  "RELATIVE_VELOCITY_N",
                                                  "START_SCREEN_PERIOD",
                                                  "STOP_SCREEN_PERIOD",
                                                  "SCREEN_VOLUME_FRAME",
                                                  "SCREEN_VOLUME_SHAPE",
                                                  "SCREEN_VOLUME_X",
                                                  "SCREEN_VOLUME_Y",
                                                  "SCREEN_VOLUME_Z",
                                                  "SCREEN_ENTRY_TIME",
                                                  "SCREEN_EXIT_TIME",
                                                  "COLLISION_PROBABILITY",
                                                  "COLLISION_PROBABILITY_METHOD",
                                                  "CSCALE_FACTOR_MIN",
                                                  "CSCALE_FACTOR_MAX"};
  return keys.count(k) > 0;
}

}  // namespace cdm_detail

namespace {

using cdm_detail::Field;
using cdm_detail::Fields;
using cdm_detail::Section;

// The rows and columns of the CDM RTN covariance, in order (CDM table 3-4).
const char* const kCovAxes[9] = {"R", "T", "N", "RDOT", "TDOT", "NDOT", "DRG", "SRP", "THR"};

std::string cov_key(int row, int col) {
  return std::string("C") + kCovAxes[row] + "_" + kCovAxes[col];
}

// SI unit of a covariance term: rows/cols 0-2 position [m], 3-5 velocity [m/s], 6-8 drag, SRP
// and thrust coefficients [m^2/kg] (thrust [m/s^2] is not representable here; CTHR terms are
// accepted with whatever unit they carry, converted by dimension check only when consistent).
const char* cov_unit(int row, int col) {
  static const char* const table[9][9] = {
      {"m**2"},
      {"m**2", "m**2"},
      {"m**2", "m**2", "m**2"},
      {"m**2/s", "m**2/s", "m**2/s", "m**2/s**2"},
      {"m**2/s", "m**2/s", "m**2/s", "m**2/s**2", "m**2/s**2"},
      {"m**2/s", "m**2/s", "m**2/s", "m**2/s**2", "m**2/s**2", "m**2/s**2"},
      {"m**3/kg", "m**3/kg", "m**3/kg", "m**3/(kg*s)", "m**3/(kg*s)", "m**3/(kg*s)", "m**4/kg**2"},
      {"m**3/kg", "m**3/kg", "m**3/kg", "m**3/(kg*s)", "m**3/(kg*s)", "m**3/(kg*s)", "m**4/kg**2",
       "m**4/kg**2"},
      {"m**2/s**2", "m**2/s**2", "m**2/s**2", "m**2/s**3", "m**2/s**3", "m**2/s**3",
       "m**3/(kg*s**2)", "m**3/(kg*s**2)", "m**2/s**4"}};
  return table[row][col];
}

// The largest standard deviation of each of the six position-velocity axes [m, m/s]
// (compute/core/covariance_bounds.h says why).
constexpr double kCovSigmaBound[6] = {kMaxPositionSigma, kMaxPositionSigma, kMaxPositionSigma,
                                      kMaxVelocitySigma, kMaxVelocitySigma, kMaxVelocitySigma};

class Builder {
 public:
  Builder(const Fields& fields, const std::string& file, const CdmReadOptions& opt)
      : fields_(fields), file_(file), opt_(opt) {
    for (int s = 0; s < cdm_detail::kSections; ++s) {
      for (const Field& f : fields.fields[s]) {
        auto [it, inserted] = index_[s].emplace(f.key, &f);
        if (!inserted) {
          throw InputError(
              file_, f.line, f.key,
              "duplicate keyword (first given at line " + std::to_string(it->second->line) + ")");
        }
      }
    }
  }

  Cdm build() {
    Cdm cdm;
    cdm.file = file_;
    warnings_ = fields_.warnings;
    header(cdm);
    relative(cdm);
    for (int i = 0; i < 2; ++i) object(cdm, i);
    comment_extensions(cdm);
    // Anything not consumed is a keyword apsis does not know in that place.
    for (int s = 0; s < cdm_detail::kSections; ++s) {
      for (const Field& f : fields_.fields[s]) {
        if (!used_[s].count(f.key)) {
          warn(f.line, f.key,
               std::string("unknown keyword in the ") + section_name(static_cast<Section>(s)) +
                   " section, ignored");
        }
      }
    }
    cdm.warnings = std::move(warnings_);
    return cdm;
  }

 private:
  const Fields& fields_;
  const std::string& file_;
  const CdmReadOptions& opt_;
  std::map<std::string, const Field*> index_[cdm_detail::kSections];
  std::set<std::string> used_[cdm_detail::kSections];
  std::vector<std::string> warnings_;

  void warn(int line, const std::string& key, const std::string& msg) {
    warnings_.push_back(InputError(file_, line, key, msg).what());
  }

  int section_line(Section s) const { return fields_.section_line[static_cast<int>(s)]; }

  const Field* find(Section s, const std::string& key) {
    auto& idx = index_[static_cast<int>(s)];
    auto it = idx.find(key);
    if (it == idx.end()) return nullptr;
    used_[static_cast<int>(s)].insert(key);
    return it->second;
  }

  [[noreturn]] void missing(Section s, const std::string& key) {
    const int line = section_line(s);
    throw InputError(file_, line, key,
                     std::string("missing: the ") + section_name(s) +
                         " section must give this keyword (CCSDS 508.0-B-1 obligatory)");
  }

  // Text values. Mandatory values must be non-empty.
  std::string text(Section s, const std::string& key, bool mandatory) {
    const Field* f = find(s, key);
    if (!f || f->value.empty()) {
      if (mandatory) {
        if (f) throw InputError(file_, f->line, key, "empty value for an obligatory keyword");
        missing(s, key);
      }
      return "";
    }
    if (f->unit) warn(f->line, key, "a unit [" + *f->unit + "] on a text value, ignored");
    return f->value;
  }

  std::optional<Epoch> epoch(Section s, const std::string& key, bool mandatory) {
    const Field* f = find(s, key);
    if (!f || f->value.empty()) {
      if (mandatory) {
        if (f) throw InputError(file_, f->line, key, "empty value for an obligatory date");
        missing(s, key);
      }
      return std::nullopt;
    }
    std::string why;
    auto e = parse_epoch(f->value, &why);
    if (!e) throw InputError(file_, f->line, key, why);
    return e;
  }

  // Parses a real number; the whole value must be the number.
  double number(const Field& f) {
    const std::string& v = f.value;
    const char* begin = v.c_str();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(begin, &end);
    if (end == begin || *end != '\0') {
      throw InputError(file_, f.line, f.key,
                       "unable to parse '" + v.substr(0, 40) + "' as a number");
    }
    if (errno == ERANGE && std::isinf(x)) {
      throw InputError(file_, f.line, f.key, "number out of range: '" + v.substr(0, 40) + "'");
    }
    return x;
  }

  // A real value converted to SI from its unit; `unit` is the standard unit of the keyword.
  // Returns nullopt for an absent optional value, NaN included (CARA's "not available").
  std::optional<double> real(Section s, const std::string& key, const char* unit, bool mandatory,
                             bool lenient_unit = false) {
    const Field* f = find(s, key);
    if (!f || f->value.empty()) {
      if (mandatory) {
        if (f) throw InputError(file_, f->line, key, "empty value for an obligatory number");
        missing(s, key);
      }
      return std::nullopt;
    }
    double x = number(*f);
    if (!std::isfinite(x)) {
      if (mandatory) {
        throw InputError(file_, f->line, key, "'" + f->value + "' is not a finite number");
      }
      return std::nullopt;
    }
    std::string why;
    const auto expected = parse_unit(unit, &why);
    double to_si = expected->to_si;
    if (f->unit && !f->unit->empty()) {
      const auto given = parse_unit(*f->unit, &why);
      if (!given) {
        throw InputError(file_, f->line, key, "unknown unit [" + *f->unit + "]: " + why);
      }
      if (!given->same_dimension(*expected)) {
        std::string msg = "unit [" + *f->unit + "] is " + given->dimension_name() +
                          ", but this keyword is " + expected->dimension_name() + " [" + unit + "]";
        if (lenient_unit && opt_.lenient_units) {
          warn(f->line, key, msg + "; value dropped (lenient units)");
          return std::nullopt;
        }
        if (lenient_unit)
          msg +=
              " (apsis recomputes this value from the states: --lenient-units "
              "drops it instead)";
        throw InputError(file_, f->line, key, msg);
      }
      to_si = given->to_si;
    }
    return x * to_si;
  }

  std::optional<int> integer(Section s, const std::string& key) {
    const Field* f = find(s, key);
    if (!f || f->value.empty()) return std::nullopt;
    const double x = number(*f);
    if (std::isnan(x)) return std::nullopt;  // CARA writes NaN for "not available"
    if (!std::isfinite(x) || x != std::floor(x) || std::fabs(x) > 2147483647.0) {
      throw InputError(file_, f->line, key, "'" + f->value + "' is not an integer");
    }
    return static_cast<int>(x);
  }

  void header(Cdm& c) {
    const Section h = Section::header;
    c.ccsds_cdm_vers = text(h, "CCSDS_CDM_VERS", true);
    if (c.ccsds_cdm_vers.rfind("1.", 0) != 0) {
      warn(find(h, "CCSDS_CDM_VERS")->line, "CCSDS_CDM_VERS",
           "version " + c.ccsds_cdm_vers + " read as 1.0 (CCSDS 508.0-B-1)");
    }
    c.creation_date = *epoch(h, "CREATION_DATE", true);
    c.originator = text(h, "ORIGINATOR", true);
    c.message_for = text(h, "MESSAGE_FOR", false);
    c.message_id = text(h, "MESSAGE_ID", false);
    if (c.message_id.empty()) {
      warn(section_line(h), "MESSAGE_ID", "missing (obligatory in CCSDS 508.0-B-1)");
    }
    for (const auto& cm : fields_.comments[0]) c.header_comments.push_back({cm.text, cm.line});
  }

  void relative(Cdm& c) {
    const Section r = Section::relative;
    c.tca = *epoch(r, "TCA", true);
    c.tca_line = find(r, "TCA")->line;
    c.miss_distance = *real(r, "MISS_DISTANCE", "m", true);
    if (c.miss_distance < 0) {
      throw InputError(file_, find(r, "MISS_DISTANCE")->line, "MISS_DISTANCE",
                       "a distance cannot be negative");
    }
    c.relative_speed = real(r, "RELATIVE_SPEED", "m/s", false, true);
    auto vec = [&](const char* prefix, const char* unit) -> std::optional<Vector3d> {
      const auto a = real(r, std::string(prefix) + "_R", unit, false, true);
      const auto b = real(r, std::string(prefix) + "_T", unit, false, true);
      const auto d = real(r, std::string(prefix) + "_N", unit, false, true);
      if (a && b && d) return Vector3d(*a, *b, *d);
      return std::nullopt;
    };
    c.relative_position_rtn = vec("RELATIVE_POSITION", "m");
    c.relative_velocity_rtn = vec("RELATIVE_VELOCITY", "m/s");
    c.start_screen_period = epoch(r, "START_SCREEN_PERIOD", false);
    c.stop_screen_period = epoch(r, "STOP_SCREEN_PERIOD", false);
    c.screen_volume_frame = text(r, "SCREEN_VOLUME_FRAME", false);
    c.screen_volume_shape = text(r, "SCREEN_VOLUME_SHAPE", false);
    const auto sx = real(r, "SCREEN_VOLUME_X", "m", false);
    const auto sy = real(r, "SCREEN_VOLUME_Y", "m", false);
    const auto sz = real(r, "SCREEN_VOLUME_Z", "m", false);
    if (sx && sy && sz) c.screen_volume = Vector3d(*sx, *sy, *sz);
    c.screen_entry_time = epoch(r, "SCREEN_ENTRY_TIME", false);
    c.screen_exit_time = epoch(r, "SCREEN_EXIT_TIME", false);
    c.collision_probability = real(r, "COLLISION_PROBABILITY", "1", false);
    if (c.collision_probability && (*c.collision_probability < 0 || *c.collision_probability > 1)) {
      throw InputError(file_, find(r, "COLLISION_PROBABILITY")->line, "COLLISION_PROBABILITY",
                       "a probability must lie in [0, 1]");
    }
    c.collision_probability_method = text(r, "COLLISION_PROBABILITY_METHOD", false);
    c.cscale_factor_min = real(r, "CSCALE_FACTOR_MIN", "1", false);
    c.cscale_factor_max = real(r, "CSCALE_FACTOR_MAX", "1", false);
    for (const auto& cm : fields_.comments[1]) c.relative_comments.push_back({cm.text, cm.line});
  }

  void object(Cdm& c, int i) {
    const Section s = i == 0 ? Section::object1 : Section::object2;
    CdmObject& o = c.objects[i];
    if (fields_.fields[static_cast<int>(s)].empty()) {
      throw InputError(file_, 0, "OBJECT",
                       std::string("missing: the CDM has no ") + section_name(s) + " segment");
    }
    o.line = section_line(s);
    o.object = text(s, "OBJECT", true);
    const std::string expect = i == 0 ? "OBJECT1" : "OBJECT2";
    if (o.object != expect) {
      throw InputError(file_, find(s, "OBJECT")->line, "OBJECT",
                       "expected " + expect + " (segment " + std::to_string(i + 1) + "), got '" +
                           o.object + "'");
    }
    o.object_designator = text(s, "OBJECT_DESIGNATOR", true);
    o.catalog_name = text(s, "CATALOG_NAME", true);
    o.object_name = text(s, "OBJECT_NAME", true);
    o.international_designator = text(s, "INTERNATIONAL_DESIGNATOR", true);
    o.object_type = text(s, "OBJECT_TYPE", false);
    o.operator_contact_position = text(s, "OPERATOR_CONTACT_POSITION", false);
    o.operator_organization = text(s, "OPERATOR_ORGANIZATION", false);
    o.operator_phone = text(s, "OPERATOR_PHONE", false);
    o.operator_email = text(s, "OPERATOR_EMAIL", false);
    o.ephemeris_name = text(s, "EPHEMERIS_NAME", true);
    o.covariance_method = text(s, "COVARIANCE_METHOD", true);
    o.maneuverable = text(s, "MANEUVERABLE", true);
    o.orbit_center = text(s, "ORBIT_CENTER", false);
    o.ref_frame = text(s, "REF_FRAME", true);
    const int frame_line = find(s, "REF_FRAME")->line;
    if (o.ref_frame.rfind("ITRF", 0) == 0) {
      o.ref_frame = "ITRF";
    } else if (o.ref_frame != "EME2000" && o.ref_frame != "GCRF") {
      throw InputError(file_, frame_line, "REF_FRAME",
                       "'" + o.ref_frame + "' is not a CDM frame (EME2000, GCRF or ITRF)");
    }
    if (!o.orbit_center.empty() && o.orbit_center != "EARTH") {
      throw InputError(file_, find(s, "ORBIT_CENTER")->line, "ORBIT_CENTER",
                       "'" + o.orbit_center + "': apsis handles Earth-centred CDMs only");
    }
    for (const char* key : {"GRAVITY_MODEL", "ATMOSPHERIC_MODEL", "N_BODY_PERTURBATIONS",
                            "SOLAR_RAD_PRESSURE", "EARTH_TIDES", "INTRACK_THRUST"}) {
      const std::string v = text(s, key, false);
      if (std::string_view(key) == "GRAVITY_MODEL")
        o.gravity_model = v;
      else if (std::string_view(key) == "ATMOSPHERIC_MODEL")
        o.atmospheric_model = v;
      else if (std::string_view(key) == "N_BODY_PERTURBATIONS")
        o.n_body_perturbations = v;
      else if (std::string_view(key) == "SOLAR_RAD_PRESSURE")
        o.solar_rad_pressure = v;
      else if (std::string_view(key) == "EARTH_TIDES")
        o.earth_tides = v;
      else
        o.intrack_thrust = v;
    }

    // OD parameters.
    o.time_lastob_start = epoch(s, "TIME_LASTOB_START", false);
    o.time_lastob_end = epoch(s, "TIME_LASTOB_END", false);
    o.recommended_od_span_s = real(s, "RECOMMENDED_OD_SPAN", "d", false);
    o.actual_od_span_s = real(s, "ACTUAL_OD_SPAN", "d", false);
    o.obs_available = integer(s, "OBS_AVAILABLE");
    o.obs_used = integer(s, "OBS_USED");
    o.tracks_available = integer(s, "TRACKS_AVAILABLE");
    o.tracks_used = integer(s, "TRACKS_USED");
    o.residuals_accepted = real(s, "RESIDUALS_ACCEPTED", "%", false);
    o.weighted_rms = real(s, "WEIGHTED_RMS", "1", false);
    // Additional parameters.
    o.area_pc = real(s, "AREA_PC", "m**2", false);
    o.area_drg = real(s, "AREA_DRG", "m**2", false);
    o.area_srp = real(s, "AREA_SRP", "m**2", false);
    o.mass = real(s, "MASS", "kg", false);
    o.cd_area_over_mass = real(s, "CD_AREA_OVER_MASS", "m**2/kg", false);
    o.cr_area_over_mass = real(s, "CR_AREA_OVER_MASS", "m**2/kg", false);
    o.thrust_acceleration = real(s, "THRUST_ACCELERATION", "m/s**2", false);
    o.sedr = real(s, "SEDR", "W/kg", false);

    // State vector.
    const char* pos[3] = {"X", "Y", "Z"};
    const char* vel[3] = {"X_DOT", "Y_DOT", "Z_DOT"};
    for (int k = 0; k < 3; ++k) {
      o.r[k] = *real(s, pos[k], "km", true);
      o.v[k] = *real(s, vel[k], "km/s", true);
    }
    if (o.r.norm() < 1.0) {
      throw InputError(file_, find(s, "X")->line, "X",
                       "the position is at the centre of the Earth: not a state at TCA");
    }

    // Covariance: the 21 position-velocity terms are obligatory, rows 7-9 optional but whole.
    for (int row = 0; row < 9; ++row) {
      bool any = false, all = true;
      std::string first_missing;
      for (int col = 0; col <= row; ++col) {
        const std::string key = cov_key(row, col);
        const bool mandatory = row < 6;
        const auto x = real(s, key, cov_unit(row, col), mandatory);
        if (x) {
          any = true;
          o.cov_rtn(row, col) = o.cov_rtn(col, row) = *x;
        } else {
          all = false;
          if (first_missing.empty()) first_missing = key;
        }
        if (row == col && x && *x < 0) {
          throw InputError(file_, find(s, key)->line, key,
                           "negative variance " + find(s, key)->value +
                               ": a covariance diagonal cannot be negative");
        }
        if (row < 6 && x && !(std::fabs(*x) <= kCovSigmaBound[row] * kCovSigmaBound[col])) {
          // |C_ij| <= sigma_i sigma_j for any covariance, so an off-diagonal term beyond the
          // product of the bounds is as impossible as a variance beyond its bound's square.
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "covariance term %s exceeds what a tracked object's error can be "
                        "(sigmas up to %.3g m in position, %.3g m/s in velocity)",
                        find(s, key)->value.substr(0, 40).c_str(), kCovSigmaBound[0],
                        kCovSigmaBound[3]);
          throw InputError(file_, find(s, key)->line, key, buf);
        }
      }
      if (row >= 6) {
        if (all && o.cov_dimension == row) {
          o.cov_dimension = row + 1;
        } else if (any) {
          warn(o.line, first_missing,
               "covariance row " + std::string(kCovAxes[row]) +
                   " is incomplete or follows an incomplete row; rows 7-9 dropped (5.2.8)");
          for (int col = 0; col <= row; ++col) {
            o.cov_rtn(row, col) = o.cov_rtn(col, row) = std::numeric_limits<double>::quiet_NaN();
          }
        }
      }
    }
    for (const auto& cm : fields_.comments[static_cast<int>(s)]) {
      o.comments.push_back({cm.text, cm.line});
    }
  }

  // "KEY = value [unit]" inside a comment; the key is upper-cased with blanks as '_'.
  struct CommentValue {
    std::string key;
    std::string value;
    std::optional<std::string> unit;
  };
  static std::optional<CommentValue> comment_value(const std::string& text) {
    const size_t eq = text.find('=');
    if (eq == std::string::npos) return std::nullopt;
    std::string key;
    for (size_t i = 0; i < eq; ++i) {
      const char ch = text[i];
      if (ch == ' ' || ch == '\t') {
        if (!key.empty() && key.back() != '_') key += '_';
      } else {
        key += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      }
    }
    while (!key.empty() && key.back() == '_') key.pop_back();
    std::string rest = text.substr(eq + 1);
    auto trim = [](std::string& s) {
      while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.erase(s.begin());
      while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.pop_back();
    };
    trim(rest);
    CommentValue cv{key, rest, std::nullopt};
    if (!rest.empty() && rest.back() == ']') {
      const size_t open = rest.rfind('[');
      if (open != std::string::npos) {
        cv.unit = rest.substr(open + 1, rest.size() - open - 2);
        cv.value = rest.substr(0, open);
        trim(cv.value);
      }
    }
    return cv;
  }

  // A length in a comment, in metres; throws on a malformed value or a wrong unit.
  double comment_length(const CommentValue& cv, int line) {
    const char* begin = cv.value.c_str();
    char* end = nullptr;
    const double x = std::strtod(begin, &end);
    if (end == begin || *end != '\0' || !std::isfinite(x)) {
      throw InputError(file_, line, "COMMENT " + cv.key,
                       "unable to parse '" + cv.value + "' as a length");
    }
    double to_si = 1.0;
    if (cv.unit) {
      std::string why;
      const auto u = parse_unit(*cv.unit, &why);
      if (!u || !u->same_dimension(Unit{1, 0, 0, 1.0})) {
        throw InputError(file_, line, "COMMENT " + cv.key,
                         "unit [" + *cv.unit + "] is not a length");
      }
      to_si = u->to_si;
    }
    return x * to_si;
  }

  void comment_extensions(Cdm& c) {
    // Combined hard-body radius: CARA's "COMMENT HBR = 15.0 [m]", anywhere before the objects'
    // data; the first one counts.
    auto scan_hbr = [&](const std::vector<CdmComment>& comments) {
      for (const auto& cm : comments) {
        const auto cv = comment_value(cm.text);
        if (!cv || cv->key != "HBR") continue;
        const double hbr = comment_length(*cv, cm.line);
        if (hbr < 0) {
          throw InputError(file_, cm.line, "COMMENT HBR", "a hard-body radius cannot be negative");
        }
        if (hbr > kMaxHardBodyRadius) {
          throw InputError(file_, cm.line, "COMMENT HBR",
                           "a hard-body radius of " + cv->value +
                               " is beyond any object in orbit (limit 10 km)");
        }
        if (!c.hbr_comment_m) {
          c.hbr_comment_m = hbr;
          c.hbr_comment_line = cm.line;
        } else if (*c.hbr_comment_m != hbr) {
          warn(cm.line, "COMMENT HBR",
               "a second HBR comment differs from the one at line " +
                   std::to_string(c.hbr_comment_line) + "; the first is used");
        }
      }
    };
    scan_hbr(c.header_comments);
    scan_hbr(c.relative_comments);
    scan_hbr(c.objects[0].comments);
    scan_hbr(c.objects[1].comments);
    for (auto& o : c.objects) {
      for (const auto& cm : o.comments) {
        const auto cv = comment_value(cm.text);
        if (!cv) continue;
        if (cv->key == "EXCLUSION_VOLUME_RADIUS") {
          o.exclusion_volume_radius_m = comment_length(*cv, cm.line);
          if (!(*o.exclusion_volume_radius_m >= 0 &&
                *o.exclusion_volume_radius_m <= kMaxHardBodyRadius)) {
            throw InputError(file_, cm.line, "COMMENT EXCLUSION_VOLUME_RADIUS",
                             "must lie in 0 to 10 km (the hard-body radius is the sum of both)");
          }
        } else if (cv->key == "COVARIANCE_SCALE_FACTOR") {
          char* end = nullptr;
          const double x = std::strtod(cv->value.c_str(), &end);
          if (end != cv->value.c_str() && *end == '\0' && std::isfinite(x)) {
            o.covariance_scale_factor = x;
          }
        }
      }
    }
  }
};

// CDM text is UTF-8 (CCSDS 508.0-B-1 allows ASCII; UTF-8 is what apsis writes and prints). A
// value, unit, keyword or comment that is not (an OBJECT_NAME in Latin-1) is read with U+FFFD
// in place of each bad byte and a warning naming the line: the event can still be assessed,
// and nothing downstream (JSON, Pango, the PDF) meets bytes it cannot print.
void make_text_valid_utf8(Fields& fields, const std::string& file) {
  auto check = [&](std::string& text, int line, const std::string& key) {
    const auto bad = first_invalid_utf8(text);
    if (!bad) return;
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[*bad]));
    text = make_valid_utf8(text);
    fields.warnings.push_back(InputError(file, line, make_valid_utf8(key),
                                         std::string("not UTF-8 text (byte ") + byte +
                                             " at offset " + std::to_string(*bad) +
                                             "); read with U+FFFD in place of each bad byte")
                                  .what());
  };
  for (int s = 0; s < cdm_detail::kSections; ++s) {
    for (Field& f : fields.fields[s]) {
      check(f.value, f.line, f.key);
      if (f.unit) check(*f.unit, f.line, f.key);
      check(f.key, f.line, "");
    }
    for (auto& c : fields.comments[s]) check(c.text, c.line, "COMMENT");
  }
}

bool looks_like_xml(std::string_view text) {
  size_t i = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;
  while (i < text.size() &&
         (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) {
    ++i;
  }
  return i < text.size() && text[i] == '<';
}

}  // namespace

Cdm parse_cdm(std::string_view text, const std::string& name, const CdmReadOptions& options) {
  if (text.size() > kMaxCdmBytes) {
    throw InputError(name, 0, "",
                     "text is " + std::to_string(text.size()) +
                         " bytes; a CDM is a few kilobytes (limit 16 MiB)");
  }
  const bool xml = looks_like_xml(text);
  cdm_detail::Fields fields =
      xml ? cdm_detail::lex_xml(text, name) : cdm_detail::lex_kvn(text, name);
  make_text_valid_utf8(fields, name);
  Builder b(fields, name, options);
  Cdm cdm = b.build();
  cdm.format = xml ? Cdm::Format::xml : Cdm::Format::kvn;
  return cdm;
}

Cdm read_cdm_file(const std::string& path, const CdmReadOptions& options) {
  return parse_cdm(read_input_file(path, kMaxCdmBytes, "CDM"), path, options);
}

}  // namespace apsis::compute
