// compute/pc/plausibility.h: the plausibility of collision (Balch, Martin and Ferson 2019;
// ../shared/specs/scaled-pc-realism-manoeuvre.md 4.3): exp(-m_min^2 / 2), m_min the smallest
// Mahalanobis distance from the mean miss to the hard-body disk in the encounter plane.
#pragma once
#include "compute/pc/pc_method.h"

namespace apsis::compute {

// Not a probability: a consonant (possibilistic) measure, 1 when the mean miss is inside the
// disk. Manoeuvring when pl > alpha caps at alpha the chance of missing a true collision, which
// Pc cannot do under probability dilution. pc holds pl; hbr [m].
PcResult plausibility_of_collision(const EncounterPlane& plane, double hbr);

// The smallest Mahalanobis distance from the mean miss to the disk of radius hbr [-].
double min_mahalanobis_to_disk(const EncounterPlane& plane, double hbr);

}  // namespace apsis::compute
