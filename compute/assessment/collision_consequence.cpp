#include "compute/assessment/collision_consequence.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "compute/core/input_error.h"
#include "compute/core/number_format.h"

namespace apsis::compute {

CollisionConsequence collision_consequence(const ObjectMass& primary, const ObjectMass& secondary,
                                           double v, double lc_m) {
  for (const ObjectMass* m : {&primary, &secondary}) {
    if (m->kg && !(*m->kg >= 0)) {
      throw InputError(m->source, 0, "mass", "must be a number >= 0 kg");
    }
  }
  if (!(v >= 0) || !std::isfinite(v)) {
    throw InputError("collision_consequence: relative speed must be finite and >= 0");
  }
  if (!(lc_m > 0)) throw InputError("collision_consequence: Lc must be > 0");
  CollisionConsequence c;
  c.primary = primary;
  c.secondary = secondary;
  c.relative_speed_mps = v;
  c.lc_m = lc_m;
  if (!primary.kg || !secondary.kg) {
    const std::string which = !primary.kg && !secondary.kg ? "Neither object's mass is known"
                              : !primary.kg                ? "The primary's mass is not known"
                                                           : "The secondary's mass is not known";
    c.text = which +
             " (give --mass-primary / --mass-secondary [kg]): the consequence of a collision is "
             "not computed.";
    return c;
  }
  c.known = true;
  const double m1 = *primary.kg, m2 = *secondary.kg;
  const double small = std::min(m1, m2), large = std::max(m1, m2);
  // The energy of the smaller object's relative motion per unit mass of the larger (ODPO); a
  // zero-mass pair has none.
  c.specific_energy_j_per_kg = large > 0 ? 0.5 * small * v * v / large : 0;
  c.catastrophic = c.specific_energy_j_per_kg > c.catastrophic_threshold_j_per_kg;
  const double v_kms = v / 1000;
  c.big_m = c.catastrophic ? m1 + m2 : small * v_kms * v_kms;
  c.fragments = std::llround(0.1 * std::pow(c.big_m, 0.75) * std::pow(lc_m, -1.71));
  c.text = std::string(c.catastrophic ? "Catastrophic" : "Not catastrophic") + ": " +
           format_number(c.specific_energy_j_per_kg / 1000, 3, true) + " J/g " +
           (c.catastrophic ? "above" : "at or below") + " the 40 J/g of the NASA breakup model; " +
           "about " + std::to_string(c.fragments) + " fragments of " +
           format_number(lc_m * 100, 3, false) + " cm and larger (" + format_number(m1, 4, false) +
           " kg and " + format_number(m2, 4, false) + " kg at " + format_number(v, 4, false) +
           " m/s).";
  return c;
}

nlohmann::json to_json(const CollisionConsequence& c) {
  auto mass = [](const ObjectMass& m) {
    return nlohmann::json{{"kg", m.kg ? nlohmann::json(*m.kg) : nlohmann::json()},
                          {"source", m.source}};
  };
  return {{"known", c.known},
          {"primary_mass", mass(c.primary)},
          {"secondary_mass", mass(c.secondary)},
          {"relative_speed_mps", c.relative_speed_mps},
          {"lc_m", c.lc_m},
          {"specific_energy_j_per_kg", c.specific_energy_j_per_kg},
          {"catastrophic_threshold_j_per_kg", c.catastrophic_threshold_j_per_kg},
          {"catastrophic", c.catastrophic},
          {"big_m", c.big_m},
          {"fragments", c.fragments},
          {"text", c.text}};
}

}  // namespace apsis::compute
