// compute/propagate/numerical.h: numerical propagation of an Earth orbit (two-body + J2, drag
// optional) with its 6x6 state transition matrix from the variational equations, on
// Boost.Odeint (Runge-Kutta-Fehlberg 7(8)); and the Clohessy-Wiltshire linear model as one of the
// dynamics (spec 5.1-5.2).
#pragma once
#include <span>
#include <string_view>
#include <vector>

#include "compute/core/types.h"
#include "compute/propagate/two_body.h"

namespace apsis::compute {

// The dynamics of an event's manoeuvre study. cw: the Clohessy-Wiltshire closed form about the
// circular reference orbit of the initial state (near-circular orbits only, e <= 0.01);
// two_body: point-mass Earth; j2: point mass + J2 (the default).
enum class DynamicsModel { cw, two_body, j2 };

// "cw" | "two-body" | "j2"; anything else is an InputError that lists the three.
DynamicsModel parse_dynamics_model(std::string_view name);
// The name parse_dynamics_model reads.
std::string_view dynamics_model_name(DynamicsModel m);

struct PropagationOptions {
  DynamicsModel model = DynamicsModel::j2;
  // Integrator tolerances: relative [-], and absolute on position [m]. The integration runs in
  // canonical units (length |r0|, time 1/n0), so the absolute tolerance applies to velocity
  // as abs_tol_m * n0 [m/s] and to the STM entries as abs_tol_m / |r0| [-].
  double rel_tol = 1e-12;
  double abs_tol_m = 1e-6;
  // Atmospheric drag (off by default): a = -1/2 B rho |v_rel| v_rel, B = Cd A / m [m^2/kg],
  // v_rel relative to an atmosphere that turns with the Earth, rho from an exponential model.
  bool drag = false;
  double ballistic_coefficient_m2_per_kg = 0.01;
};

// Eccentricity [-] of an inertial state under mu [m^3/s^2].
double eccentricity(const CartesianState& s, double mu = kMuEarth);

// The eccentricity above which the cw model is refused.
inline constexpr double kCwMaxEccentricity = 0.01;

// State after dt [s] (negative goes back). cw refuses e > 0.01 with an InputError.
CartesianState propagate(const CartesianState& s0, double dt, const PropagationOptions& o = {});

// State and 6x6 STM d x(t0+dt) / d x(t0) [position m, velocity m/s], from the variational
// equations integrated with the state (cw: the closed form in the RTN frame of s0's circular
// reference orbit, mapped to inertial).
struct StateWithStm {
  CartesianState state;
  Matrix6d stm;
};
StateWithStm propagate_with_stm(const CartesianState& s0, double dt,
                                const PropagationOptions& o = {});

// For a trade space: from the state at an epoch (TCA) and many lead times tau_i > 0 [s], in ONE
// backward integration whose steps end on the leads: the state at epoch - tau_i and the STM
// Phi(epoch, epoch - tau_i) that maps a perturbation at the burn time to the epoch (the inverse
// of the backward STM: the symplectic inverse for the conservative models, an LU inverse with
// drag or cw). Results are in the order of lead_s; a lead <= 0 or not finite is an InputError.
struct BurnPoint {
  double lead_s;
  CartesianState state_at_burn;
  Matrix6d stm_to_epoch;
};
std::vector<BurnPoint> burn_points(const CartesianState& at_epoch, std::span<const double> lead_s,
                                   const PropagationOptions& o = {});

// Spec 5.1's displacement at the epoch [m, inertial] of an impulsive dv_rtn [m/s] given in the
// RTN frame of the state at the burn: Phi_rv(epoch, burn) R_burn dv_rtn.
Vector3d epoch_displacement(const BurnPoint& p, const Vector3d& dv_rtn);

// The symplectic inverse of a 6x6 STM [[A, B], [C, D]] of Hamiltonian dynamics in (r, v):
// [[D^T, -B^T], [-C^T, A^T]] (exact for two-body and J2, not with drag).
Matrix6d symplectic_inverse(const Matrix6d& stm);

}  // namespace apsis::compute
