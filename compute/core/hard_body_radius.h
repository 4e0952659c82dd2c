// compute/core/hard_body_radius.h: the largest combined hard-body radius apsis takes, checked
// where an HBR comes in (the CDM's HBR and exclusion volume comments, --hbr, CASI studies).
#pragma once

namespace apsis::compute {

// [m]: 10 km. The largest structures in orbit (the ISS, about 110 m across) are two orders of
// magnitude smaller; an HBR of 1e12 m gave foster 1, hall3d 0 and a green verdict, and 1e308
// made the briefing's PNG encoder fail (issue 15, item 7).
inline constexpr double kMaxHardBodyRadius = 1e4;

}  // namespace apsis::compute
