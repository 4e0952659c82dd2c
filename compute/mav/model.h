// compute/mav/model.h: the MAV-lite Mars ascent model (spec uq-mav.md 4): a single-stage,
// restartable vehicle with liquid-injection TVC flying burn 1 (apoapsis-targeted cutoff), a coast
// to the navigated apoapsis and a circularisation burn 2, all steered on an inertial navigation
// solution that carries attitude-knowledge and IMU errors. 3-DOF, deterministic.
#pragma once
#include <vector>

#include "compute/core/types.h"
#include "compute/mav/atmosphere.h"
#include "compute/mav/constants.h"
#include "compute/mav/inputs.h"

namespace apsis::compute {

struct MavOptions {
  double target_altitude = 475e3;           // h_T [m]
  double target_inclination = 93.0 * kDeg;  // i_T [rad]
  double launch_latitude = 18.44 * kDeg;    // phi [rad]
  // Burn-1 steering tuning (4.5): elevation at the end of the pitch-over, final elevation of the
  // linear-tangent law and its end time.
  double elevation_pitchover = 40.0 * kDeg;  // [rad]
  double elevation_final = 3.0 * kDeg;       // [rad]
  double t_final = 190.0;                    // [s]
  double dt_thrust = 0.2;                    // RK4 step while thrusting [s]
  double dt_coast = 2.0;                     // RK4 step while coasting [s]
  double max_powered_time = 600.0;           // burn 1 + burn 2 time-out [s]
  double max_coast_time = 20000.0;           // coast time-out [s] (about 3 orbits)
  MarsAtmosphere atmosphere = MarsAtmosphere::Glenn;
  bool j2 = true;  // J2 in the true and the navigated gravity
  // Added to target_inclination when the guidance builds its target plane [rad]. The spec's
  // guidance nulls the cross-plane velocity but not the cross-plane position that the planet's
  // rotation builds up during the near-vertical rise, so it ends 0.24 deg below the target;
  // calibrate_inclination_aim() sets this offset so that the nominal ascent ends on it, as a
  // real targeting process would.
  double inclination_aim_offset = 0;
};

// Status flags (4.8). Every value is reported with finite outputs.
enum MavStatus : int {
  kMavOk = 0,
  kMavExhaustedBurn2 = 1,  // propellant ran out in burn 2: orbit reached at exhaustion
  kMavExhaustedBurn1 = 2,  // ran out in burn 1: coasted to apoapsis, no burn 2
  kMavGroundImpact = 3,    // h < 0: last state
  kMavTimeout = 4,         // > 600 s powered (or a coast that never reaches apoapsis)
  kMavNumerical = 5,       // a non-finite state (an input outside any plausible range): last
                           // finite state
};

struct MavOutputs {
  double periapsis_alt = 0;         // osculating two-body, true state at the end, above R_eq [m]
  double apoapsis_alt = 0;          // [m]
  double inclination = 0;           // [rad]
  double eccentricity = 0;          // [-]
  double litvc_propellant = 0;      // injectant used, burns 1 and 2 [kg]
  double propellant_remaining = 0;  // [kg]
  double max_q = 0;                 // maximum dynamic pressure [Pa]
  double burn1_duration = 0;        // [s]
  double burn1_cutoff_alt = 0;      // true altitude at burn-1 cutoff [m]
  double coast_duration = 0;        // [s]
  double burn2_duration = 0;        // [s]
  int status = kMavOk;
};

// The true trajectory, one point per accepted integration step (event points included), in the
// Mars-centred inertial frame of 4.1 (z = spin axis, x through the launch meridian at t = 0).
struct MavTrajectory {
  struct Point {
    double t;               // [s] since lift-off
    Eigen::Vector3d r;      // [m]
    Eigen::Vector3d v;      // [m/s]
    double mass;            // [kg]
    int phase;              // 0 = burn 1, 1 = coast, 2 = burn 2
    Eigen::Vector3d r_nav;  // navigated position [m] (what the guidance believes)
    Eigen::Vector3d v_nav;  // navigated velocity [m/s]
  };
  std::vector<Point> points;
};

// One flight. Never throws; outputs are always finite (a failed flight sets `status`).
// Nominal (all inputs at their defaults): 469.3 x 477.2 km, i = 92.756 deg (the 4.5 guidance
// nulls the cross-plane velocity, not the ~30 km cross-plane drift the planet's rotation gives,
// hence -0.24 deg), 10.26 kg propellant left, 0.50 kg LITVC, burn 1 197.2 s to 79.0 km,
// coast 1121 s, burn 2 10.2 s, max q 1435 Pa. About 1 ms of CPU a run.
// Options whose inclination_aim_offset makes the nominal ascent (all errors zero) end on
// target_inclination to 1e-6 deg (a few secant steps, each one nominal run).
MavOptions calibrate_inclination_aim(MavOptions options);

MavOutputs run_mav(const MavInputs& inputs, const MavOptions& options = {},
                   MavTrajectory* trajectory = nullptr);

}  // namespace apsis::compute
