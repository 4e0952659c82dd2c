// compute/casi/casi.h: CASI, the close-approach simulator: conjunction events for any regime
// without a CDM (../shared/specs/scaled-pc-realism-manoeuvre.md section 7). The secondary is
// placed so that TCA is exact: the relative position is normal to the relative velocity.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "compute/ccsds/cdm.h"
#include "compute/core/types.h"
#include "compute/propagate/kepler_elements.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

enum class Regime { leo, meo, geo, heo };
const char* regime_name(Regime r);  // "leo", ...
std::optional<Regime> parse_regime(const std::string& s);

// One object's uncertainty at TCA in its own RTN frame: standard deviations of R, T, N [m] and
// RDOT, TDOT, NDOT [m/s], and the correlations that orbit determination produces (the strong
// negative one between radial position and along-track velocity first of all). The 6x6 is
// checked to be positive definite.
struct RtnUncertainty {
  Vector6d sigma = (Vector6d() << 10, 100, 10, 0.1, 0.01, 0.01).finished();
  Matrix6d correlation = Matrix6d::Identity();

  Matrix6d covariance() const;  // diag(sigma) C diag(sigma) [m^2, m^2/s, m^2/s^2]
  // An OD-like correlation structure: rho(R, T), rho(R, TDOT), rho(T, RDOT).
  static Matrix6d od_correlation(double rho_r_t, double rho_r_tdot, double rho_t_rdot);
};

struct CasiEventSpec {
  Regime regime = Regime::leo;
  // The primary's orbit at TCA; the secondary's velocity either from its own elements or from
  // the crossing geometry below.
  KeplerElements primary;
  std::optional<KeplerElements> secondary;   // when given, only its velocity at TCA is used
  double crossing_angle_rad = 1.0;           // angle between the velocities (ignored when
                                             // relative_speed_mps or secondary is given) [rad]
  std::optional<double> relative_speed_mps;  // sets the crossing angle instead [m/s]
  double miss_m = 100;                       // miss distance at TCA [m]
  double miss_angle_rad = 0;  // direction of the miss in the encounter plane, from the
                              // horizontal axis towards the projected radial one [rad]
  RtnUncertainty primary_uncertainty, secondary_uncertainty;
  double hbr_m = 20;  // combined hard-body radius [m]
  Epoch tca;
  std::string id;  // event id, used in names and MESSAGE_ID
};

// A spec with everything the regime leaves open drawn from `seed` (orbit elements within the
// regime, crossing angle, miss, miss direction, sigmas and correlations, HBR, TCA in 2027).
CasiEventSpec draw_event_spec(Regime regime, uint64_t seed, uint64_t index);

// The event as a CDM (KVN/XML writable; creation date `lead_s` before TCA). Throws InputError
// when the spec cannot be built (a covariance not positive definite, a relative speed the two
// orbits cannot reach, the primary's elements unbound).
Cdm make_casi_cdm(const CasiEventSpec& spec, double lead_s = 2 * 86400.0);

}  // namespace apsis::compute
