#include "compute/mav/atmosphere.h"

#include <cmath>

#include "compute/mav/constants.h"

namespace apsis::compute {
namespace {

// Glenn's fit: T [deg C] and p [kPa] of h [m]; 273.1 K is Glenn's own offset.
double glenn_temperature_k(double h) {
  return (h < 7000.0 ? -31.0 - 0.000998 * h : -23.4 - 0.00222 * h) + 273.1;
}
double glenn_pressure_pa(double h) { return 699.0 * std::exp(-0.00009 * h); }

constexpr double kGlennTop = 60000.0;   // [m] the fit reaches 0 K near 112 km: stop at 60 km
constexpr double kSpaceAlt = 200000.0;  // [m] vacuum above
// 60 km values and the isothermal scale height R T / g_ref (~6.03 km) that continues them.
const double kT60 = glenn_temperature_k(kGlennTop);       // [K] 116.5
const double kP60 = glenn_pressure_pa(kGlennTop);         // [Pa]
const double kH60 = kMarsGasConstant * kT60 / kMarsGRef;  // [m]

// Exponential alternative: fact-sheet surface values; the temperature follows from p = rho R T
// (165.5 K) so that the model stays an ideal gas.
constexpr double kRho0Exp = 0.020;  // [kg/m^3]
constexpr double kP0Exp = 636.0;    // [Pa] 6.36 mb
constexpr double kHExp = 11100.0;   // [m]

}  // namespace

AtmosphereState mars_atmosphere(double h, MarsAtmosphere model, double k_rho, double dT) {
  AtmosphereState a;
  if (model == MarsAtmosphere::None) return a;
  if (!(h > 0.0)) h = 0.0;  // also maps NaN to the surface
  double t_k, p;
  if (model == MarsAtmosphere::Glenn) {
    if (h <= kGlennTop) {
      t_k = glenn_temperature_k(h);
      p = glenn_pressure_pa(h);
    } else {
      t_k = kT60;
      p = kP60 * std::exp(-(h - kGlennTop) / kH60);
    }
  } else {
    t_k = kP0Exp / (kRho0Exp * kMarsGasConstant);
    p = kP0Exp * std::exp(-h / kHExp);
  }
  // A temperature offset must never drive T through 0 K (dT = -116 K at 60 km): 10 K floor.
  a.temperature = std::fmax(t_k + dT, 10.0);
  a.sound_speed = std::sqrt(kMarsGamma * kMarsGasConstant * a.temperature);
  if (h > kSpaceAlt) return a;  // rho = 0, p = 0
  a.pressure = p;
  a.rho = k_rho * p / (kMarsGasConstant * a.temperature);
  return a;
}

Vector3d mars_wind(double h, double w_east, double w_north, const Vector3d& east,
                   const Vector3d& north) {
  double f = 1.0;  // [-] taper factor
  if (h >= 30000.0) return Vector3d::Zero();
  if (h > 20000.0) f = (30000.0 - h) / 10000.0;
  return f * (w_east * east + w_north * north);
}

}  // namespace apsis::compute
