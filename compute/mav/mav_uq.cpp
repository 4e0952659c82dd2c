#include "compute/mav/mav_uq.h"

#include "compute/mav/inputs.h"

namespace apsis::compute {

std::vector<UqVariable> mav_output_variables() {
  return {
      {"periapsis_alt", "km", "periapsis altitude (osculating, at burn-2 cutoff)"},
      {"apoapsis_alt", "km", "apoapsis altitude (osculating, at burn-2 cutoff)"},
      {"inclination", "deg", "orbit inclination"},
      {"eccentricity", "", "orbit eccentricity"},
      {"litvc_propellant", "kg", "LITVC injectant used"},
      {"propellant_remaining", "kg", "propellant remaining at the end"},
      {"max_q", "Pa", "maximum dynamic pressure"},
      {"burn1_duration", "s", "burn-1 duration"},
      {"burn1_cutoff_alt", "km", "altitude at burn-1 cutoff"},
      {"coast_duration", "s", "coast duration"},
      {"burn2_duration", "s", "burn-2 duration"},
  };
}

void mav_outputs_to(const MavOutputs& o, double* y) {
  y[0] = o.periapsis_alt * 1e-3;
  y[1] = o.apoapsis_alt * 1e-3;
  y[2] = o.inclination / kDeg;
  y[3] = o.eccentricity;
  y[4] = o.litvc_propellant;
  y[5] = o.propellant_remaining;
  y[6] = o.max_q;
  y[7] = o.burn1_duration;
  y[8] = o.burn1_cutoff_alt * 1e-3;
  y[9] = o.coast_duration;
  y[10] = o.burn2_duration;
}

UqModel mav_uq_model(const MavOptions& options) {
  UqModel m;
  m.name = "mav";
  m.inputs = mav_input_variables();
  m.outputs = mav_output_variables();
  m.evaluate = [options](const double* x, double* y) {
    const MavOutputs o = run_mav(mav_inputs_from(x), options);
    mav_outputs_to(o, y);
    return o.status;
  };
  return m;
}

}  // namespace apsis::compute
