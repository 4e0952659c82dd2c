// compute/mav/mav_uq.h: the MAV-lite model as a UqModel: inputs in the spec's units (4.9),
// outputs in reporting units (km, deg, kg, Pa, s).
#pragma once
#include <vector>

#include "compute/mav/model.h"
#include "compute/uq/model.h"

namespace apsis::compute {

inline constexpr int kMavOutputCount = 11;

// periapsis_alt [km], apoapsis_alt [km], inclination [deg], eccentricity [-],
// litvc_propellant [kg], propellant_remaining [kg], max_q [Pa], burn1_duration [s],
// burn1_cutoff_alt [km], coast_duration [s], burn2_duration [s].
std::vector<UqVariable> mav_output_variables();

// MavOutputs to y[0..10] in the order and units of mav_output_variables().
void mav_outputs_to(const MavOutputs& out, double* y);

// evaluate(x, y): x in the order of mav_input_variables() -> run_mav -> y; returns the status of
// 4.8 (0 = nominal flight). Thread-safe (run_mav has no shared state).
UqModel mav_uq_model(const MavOptions& options = {});

}  // namespace apsis::compute
