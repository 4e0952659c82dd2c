// compute/mav/atmosphere.h: the Mars atmosphere and wind of the MAV-lite model (spec 4.2).
#pragma once
#include "compute/core/types.h"

namespace apsis::compute {

enum class MarsAtmosphere {
  Glenn,        // NASA Glenn (MGS 1996) fit to 60 km, isothermal continuation to 200 km
  Exponential,  // rho = 0.020 exp(-h / 11.1 km), isothermal (unit tests, ablation)
  None,         // vacuum (integrator tests)
};

// The CO2 gas constant of Glenn's fit [J/(kg K)] (0.1921 kJ) and its ratio of heats [-].
inline constexpr double kMarsGasConstant = 192.1;
inline constexpr double kMarsGamma = 1.29;

struct AtmosphereState {
  double rho = 0;          // density, perturbed [kg/m^3]
  double pressure = 0;     // static pressure, unperturbed [Pa] (nozzle back-pressure)
  double temperature = 0;  // temperature, perturbed [K]
  double sound_speed = 0;  // sqrt(gamma R T) [m/s]
};

// Atmosphere at geometric altitude h [m] above the R_eq sphere; h < 0 is taken as 0. The
// perturbations follow 4.2: rho is multiplied by k_rho [-], dT [K] is added to the temperature
// and changes rho (through p / (R T)) and the speed of sound, never the pressure. rho = 0 above
// 200 km.
AtmosphereState mars_atmosphere(double h, MarsAtmosphere model = MarsAtmosphere::Glenn,
                                double k_rho = 1.0, double dT = 0.0);

// Horizontal wind [m/s] at altitude h [m]: (w_E east, w_N north) below 20 km, a linear taper to 0
// at 30 km; `east` and `north` are the local unit vectors at the vehicle.
Vector3d mars_wind(double h, double w_east, double w_north, const Vector3d& east,
                   const Vector3d& north);

}  // namespace apsis::compute
