// compute/assessment/collision_consequence.h: what a collision would make, by the NASA standard
// breakup model as CARA's CollisionConsequenceNumPieces applies it (nasa/CARA_Analysis_Tools;
// Johnson et al. 2001, "NASA's new breakup model of EVOLVE 4.0", with Krisko's 2011 correction
// in ODQN 15-4): catastrophic when the specific energy exceeds 40 J/g, and the number of
// fragments of a characteristic length and larger.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

namespace apsis::compute {

// Where a mass came from: "--mass-primary", "CDM MASS (line 42)", or "" when unknown.
struct ObjectMass {
  std::optional<double> kg;  // [kg]
  std::string source;
};

struct CollisionConsequence {
  bool known = false;  // false when a mass is unknown: the rest is then not computed
  ObjectMass primary, secondary;
  double relative_speed_mps = 0;        // [m/s]
  double lc_m = 0.05;                   // smallest fragment counted (characteristic length) [m]
  double specific_energy_j_per_kg = 0;  // 1/2 m_small v^2 / m_large [J/kg]
  double catastrophic_threshold_j_per_kg = 40000;  // 40 J/g [J/kg]
  bool catastrophic = false;
  // The breakup model's M: the sum of both masses when catastrophic, else the smaller mass times
  // the relative speed in km/s squared (Krisko 2011) [kg, or kg (km/s)^2].
  double big_m = 0;
  long long fragments = 0;  // round(0.1 M^0.75 Lc^-1.71), fragments of Lc and larger [-]
  std::string text;         // one sentence for the briefing
};

// The consequence of a collision at `relative_speed_mps` [m/s] between masses [kg] (either
// absent: not known, and the text says which mass is missing). Throws InputError for a negative
// mass or speed, or lc_m <= 0.
CollisionConsequence collision_consequence(const ObjectMass& primary, const ObjectMass& secondary,
                                           double relative_speed_mps, double lc_m = 0.05);

nlohmann::json to_json(const CollisionConsequence& c);

}  // namespace apsis::compute
