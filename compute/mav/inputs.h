// compute/mav/inputs.h: the 28 uncertain inputs of the MAV-lite model (spec 4.9), in the
// spec's units (deg, deg/h, micro-g, ppm, mm, kg, K, m/s); the model converts to SI itself.
#pragma once
#include <vector>

#include "compute/uq/model.h"

namespace apsis::compute {

inline constexpr int kMavInputCount = 28;

// Default = nominal: multipliers 1, errors 0, K = 2, dpsi_L = 0.
struct MavInputs {
  double k_T = 1.0;        // thrust multiplier [-]
  double k_Isp = 1.0;      // Isp multiplier [-]
  double dm_p = 0.0;       // propellant load error [kg]
  double eps_p = 0.0;      // thrust misalignment, pitch [deg]
  double eps_y = 0.0;      // thrust misalignment, yaw [deg]
  double K = 2.0;          // LITVC amplification factor [-]
  double dm_inert = 0.0;   // inert-mass error [kg]
  double dx_cg = 0.0;      // axial CG / moment-arm error [m]
  double y_cg = 0.0;       // lateral CG offset [mm]
  double k_CD = 1.0;       // drag coefficient multiplier [-]
  double k_CN = 1.0;       // normal-force slope multiplier [-]
  double k_Cm = 1.0;       // pitching-moment slope multiplier [-]
  double k_rho = 1.0;      // density multiplier [-]
  double dT = 0.0;         // temperature offset [K]
  double w_E = 0.0;        // east wind below 20 km [m/s]
  double w_N = 0.0;        // north wind below 20 km [m/s]
  double dpsi_L = 0.0;     // launch azimuth offset, lander-fixed vs guidance heading [deg]
  double de0 = 0.0;        // lander tilt / launch elevation error [deg]
  double att_roll = 0.0;   // initial attitude knowledge error about local vertical [deg]
  double att_pitch = 0.0;  // initial attitude knowledge error about cross-range axis [deg]
  double att_yaw = 0.0;    // initial attitude knowledge error about downrange axis [deg]
  double b_gx = 0.0, b_gy = 0.0, b_gz = 0.0;  // gyro biases, inertial components [deg/h]
  double b_ax = 0.0, b_ay = 0.0, b_az = 0.0;  // accelerometer biases, inertial [micro-g]
  double s_a = 0.0;                           // accelerometer scale factor [ppm]
};

// The inputs' names, units and meanings, in the order of spec 4.9 (= the order of x below).
std::vector<UqVariable> mav_input_variables();

// x[0..27] in the order of mav_input_variables() (spec units) to and from the struct.
MavInputs mav_inputs_from(const double* x);
void mav_inputs_to(const MavInputs& in, double* x);

}  // namespace apsis::compute
