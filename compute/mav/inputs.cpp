#include "compute/mav/inputs.h"

#include <cstddef>

namespace apsis::compute {
namespace {

// One table for names, units, meanings and members, so that the order cannot drift between the
// variable list and the conversions.
struct Field {
  double MavInputs::*member;
  const char* name;
  const char* unit;
  const char* description;
};

constexpr Field kFields[kMavInputCount] = {
    {&MavInputs::k_T, "k_T", "", "thrust multiplier"},
    {&MavInputs::k_Isp, "k_Isp", "", "Isp multiplier"},
    {&MavInputs::dm_p, "dm_p", "kg", "propellant load error"},
    {&MavInputs::eps_p, "eps_p", "deg", "thrust misalignment, pitch"},
    {&MavInputs::eps_y, "eps_y", "deg", "thrust misalignment, yaw"},
    {&MavInputs::K, "K", "", "LITVC amplification factor"},
    {&MavInputs::dm_inert, "dm_inert", "kg", "inert-mass error"},
    {&MavInputs::dx_cg, "dx_cg", "m", "axial CG / moment-arm error"},
    {&MavInputs::y_cg, "y_cg", "mm", "lateral CG offset"},
    {&MavInputs::k_CD, "k_CD", "", "drag coefficient multiplier"},
    {&MavInputs::k_CN, "k_CN", "", "normal-force slope multiplier"},
    {&MavInputs::k_Cm, "k_Cm", "", "pitching-moment slope multiplier (\"aero pitch coefficient\")"},
    {&MavInputs::k_rho, "k_rho", "", "density multiplier"},
    {&MavInputs::dT, "dT", "K", "temperature offset"},
    {&MavInputs::w_E, "w_E", "m/s", "east wind below 20 km"},
    {&MavInputs::w_N, "w_N", "m/s", "north wind below 20 km"},
    {&MavInputs::dpsi_L, "dpsi_L", "deg",
     "launch azimuth offset (lander-fixed heading vs. guidance heading)"},
    {&MavInputs::de0, "de0", "deg", "lander tilt / launch elevation error"},
    {&MavInputs::att_roll, "att_roll", "deg",
     "initial attitude knowledge error about local vertical"},
    {&MavInputs::att_pitch, "att_pitch", "deg",
     "initial attitude knowledge error about cross-range axis"},
    {&MavInputs::att_yaw, "att_yaw", "deg",
     "initial attitude knowledge error about downrange axis"},
    {&MavInputs::b_gx, "b_gx", "deg/h", "gyro bias, inertial x component"},
    {&MavInputs::b_gy, "b_gy", "deg/h", "gyro bias, inertial y component"},
    {&MavInputs::b_gz, "b_gz", "deg/h", "gyro bias, inertial z component"},
    {&MavInputs::b_ax, "b_ax", "ug", "accelerometer bias, inertial x component (micro-g)"},
    {&MavInputs::b_ay, "b_ay", "ug", "accelerometer bias, inertial y component (micro-g)"},
    {&MavInputs::b_az, "b_az", "ug", "accelerometer bias, inertial z component (micro-g)"},
    {&MavInputs::s_a, "s_a", "ppm", "accelerometer scale factor"},
};

}  // namespace

std::vector<UqVariable> mav_input_variables() {
  std::vector<UqVariable> v;
  v.reserve(kMavInputCount);
  for (const Field& f : kFields) v.push_back({f.name, f.unit, f.description});
  return v;
}

MavInputs mav_inputs_from(const double* x) {
  MavInputs in;
  for (int i = 0; i < kMavInputCount; ++i) in.*(kFields[i].member) = x[i];
  return in;
}

void mav_inputs_to(const MavInputs& in, double* x) {
  for (int i = 0; i < kMavInputCount; ++i) x[i] = in.*(kFields[i].member);
}

}  // namespace apsis::compute
