#include "cli/commands.h"
#include "compute/core/input_error.h"

namespace apsis::cli {

void EventOptions::add_to(CLI::App& app, bool with_thresholds) {
  app.add_option("EVENT", path, "CDM file (KVN or XML, told apart by content)")->required();
  app.add_option("--hbr", hbr_m, "combined hard-body radius [m]; overrides the CDM's HBR comment")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--lenient-units", lenient_units,
               "drop values whose unit has the wrong dimension on keywords apsis recomputes from "
               "the states (RELATIVE_*), with a warning, instead of refusing the file");
  if (with_thresholds) {
    app.add_option("--yellow", yellow, "Pc from which the verdict is yellow [-]")
        ->capture_default_str()->check(CLI::Range(0.0, 1.0));
    app.add_option("--red", red, "Pc from which the verdict is red [-]")
        ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  }
}

compute::Conjunction EventOptions::load() const {
  compute::CdmReadOptions ro;
  ro.lenient_units = lenient_units;
  const compute::Cdm cdm = compute::read_cdm_file(path, ro);
  compute::ConjunctionOptions co;
  co.hbr_m = hbr_m;
  return compute::conjunction_from_cdm(cdm, co);
}

compute::Thresholds EventOptions::thresholds() const {
  if (!(yellow < red)) {
    throw InputError("--yellow must be below --red (got " + std::to_string(yellow) + " and " +
                     std::to_string(red) + ")");
  }
  return {yellow, red};
}

}  // namespace apsis::cli
