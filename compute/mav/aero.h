// compute/mav/aero.h: MAV-lite aerodynamics (spec 4.3): drag from a Mach table, a small-angle
// normal force and the pitching/yawing moment about the CG that LITVC has to balance.
#pragma once
#include "compute/core/constants.h"
#include "compute/core/types.h"

namespace apsis::compute {

inline constexpr double kMavRefArea = kPi * 0.285 * 0.285;  // pi (0.285 m)^2 [m^2]
inline constexpr double kMavRefLength = 0.57;               // body diameter [m]
inline constexpr double kMavCNalpha = 2.5;                  // normal-force slope [1/rad]
inline constexpr double kMavCmalpha = 4.0;  // moment slope, statically unstable [1/rad]

// Drag coefficient of Mach number [-]: linear in the 4.3 table, flat outside [0, 10].
double mav_drag_coefficient(double mach);

struct AeroMultipliers {
  double k_CD = 1, k_CN = 1, k_Cm = 1;  // [-]
};

struct AeroResult {
  Vector3d force = Vector3d::Zero();  // drag + normal force, inertial [N]
  double q = 0;                       // dynamic pressure [Pa]
  double mach = 0;                    // [-]
  double alpha = 0, beta = 0;         // angle of attack, sideslip [rad]
  double moment_pitch = 0;            // q S d Cm_alpha k_Cm alpha [N m]
  double moment_yaw = 0;              // q S d Cm_alpha k_Cm beta [N m]
};

// Aerodynamics of the body whose x axis is `x_body` (unit, the true thrust axis) at local
// vertical `up` (unit), air-relative velocity v_rel [m/s], density rho [kg/m^3] and speed of
// sound a [m/s]. Roll is held so that y_b = unit(up x x_b) stays horizontal, z_b = x_b x y_b;
// alpha = atan2(-v.z_b, v.x_b), beta = atan2(v.y_b, v.x_b) for v = unit(v_rel).
AeroResult mav_aerodynamics(const Vector3d& x_body, const Vector3d& up, const Vector3d& v_rel,
                            double rho, double sound_speed, const AeroMultipliers& k);

}  // namespace apsis::compute
