// compute/mav/guidance.h: MAV-lite guidance (spec 4.5). Everything here works on the navigated
// state: the vehicle only knows where it thinks it is.
#pragma once
#include "compute/core/types.h"

namespace apsis::compute {

// Local level at r: up = r/|r|, east = unit(z x up), north = up x east.
struct LocalLevel {
  Vector3d up, east, north;
};
LocalLevel local_level(const Vector3d& r);

// Target orbit: circular at altitude h_T [m], inclination i_T [rad], seen from the launch site.
struct GuidanceTarget {
  double altitude = 0;                        // h_T [m]
  double circular_speed = 0;                  // sqrt(mu / (R_eq + h_T)) [m/s]
  Vector3d plane_normal = Vector3d::UnitZ();  // n_T (unit, inertial)
  double launch_azimuth = 0;                  // beta_I, from north toward east [rad]
};
// beta_I = asin(cos i_T / cos phi), n_T = unit(r0 x (cos beta_I N + sin beta_I E)).
GuidanceTarget make_guidance_target(double altitude, double inclination, const Vector3d& r0);

// Guidance heading g (horizontal unit vector) at navigated r, v: the horizontal part of
// dv = v_cT unit(n_T x up) - v_horizontal. Falls back on the in-plane direction when dv ~ 0.
Vector3d guidance_heading(const GuidanceTarget& target, const Vector3d& up, const Vector3d& v);

// The burn-1 steering law of 4.5 and its tuning.
struct AscentProfile {
  Vector3d launch_axis = Vector3d::UnitX();  // x_b0, held inertially fixed for t < t_hold
  double launch_elevation = 0;               // e0 = 80 deg + de0 [rad]
  double azimuth_offset = 0;                 // dpsi_L [rad]
  double elevation_pitchover = 0;            // elevation reached at t_pitchover (40 deg) [rad]
  double elevation_final = 0;                // linear-tangent end elevation (3 deg) [rad]
  double t_hold = 4.0;                       // [s]
  double t_pitchover = 20.0;                 // [s]
  double t_final = 190.0;                    // end of the linear-tangent law [s]
  // tan(elevation_pitchover), tan(elevation_final), set by set_tangents() (kept out of the
  // inner loop: three commands per derivative call).
  double tan_pitchover = 0, tan_final = 0;
  void set_tangents();
};

// Commanded thrust direction (unit, navigation frame) of burn 1 at time t [s], for the current
// navigated up vector and guidance heading g (both unit).
Vector3d burn1_command(const AscentProfile& p, double t, const Vector3d& up, const Vector3d& g);

// Navigated two-body apoapsis altitude above R_eq [m]; +1e12 m for an unbound state.
double apoapsis_altitude(const Vector3d& r, const Vector3d& v);

}  // namespace apsis::compute
