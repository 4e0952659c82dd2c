// compute/mav/vehicle.h: the MAV-lite vehicle, propulsion and liquid-injection TVC (spec 4.4).
// Our own self-consistent sizing (ideal delta-v 4.38 km/s), not a flight design.
#pragma once

namespace apsis::compute {

inline constexpr double kMavGrossMass = 550.0;          // lift-off mass [kg]
inline constexpr double kMavPropellant = 420.0;         // usable propellant, LITVC included [kg]
inline constexpr double kMavBurnoutMass = 130.0;        // inert + payload [kg]
inline constexpr double kMavVacuumThrust = 6000.0;      // [N]
inline constexpr double kMavVacuumIsp = 310.0;          // [s]
inline constexpr double kMavNozzleExitArea = 0.196;     // A_e [m^2]
inline constexpr double kMavNozzleArm = 1.5;            // nozzle-to-CG arm l [m]
inline constexpr double kMavTransverseInertia = 260.0;  // I_t [kg m^2]

// Moments LITVC must balance [N m] (body pitch and yaw components, spec 4.4).
struct LitvcMoments {
  double pitch = 0, yaw = 0;
};

// M_p = M_aero,p + T l eps_p + T y_cg + I_t |u''|, M_y = M_aero,y + T l eps_y: thrust T [N],
// arm l [m], misalignments [rad], lateral CG offset [m], steering angular acceleration [rad/s^2].
inline LitvcMoments litvc_moments(double aero_pitch, double aero_yaw, double thrust, double arm,
                                  double eps_p, double eps_y, double y_cg, double steering_accel) {
  return {
      aero_pitch + thrust * arm * eps_p + thrust * y_cg + kMavTransverseInertia * steering_accel,
      aero_yaw + thrust * arm * eps_y};
}

// Injectant flow [kg/s]: the side force |M| / l at a side-specific impulse K Isp [s]:
// mdot_inj = sqrt(M_p^2 + M_y^2) / (l g0 K Isp).
double litvc_flow(const LitvcMoments& m, double arm, double k_amplification, double isp);

}  // namespace apsis::compute
