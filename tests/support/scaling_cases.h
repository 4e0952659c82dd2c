// tests/support/scaling_cases.h: the spec's worked encounters for scaled Pc, shared by the
// compute and report tests.
#pragma once
#include "compute/scaling/scaled_encounter.h"

namespace apsis::test {

// ../shared/specs/scaled-pc-realism-manoeuvre.md 2.5 case A: b = (300, 0) m, Ap = 100^2 I,
// As = 200^2 I, R = 10 m. (The numbers are the spec's; the test needs no ../shared to run.)
inline compute::ScaledEncounter scaling_case_a() {
  return compute::make_scaled_encounter(compute::Vector2d(300, 0),
                                        1e4 * compute::Matrix2d::Identity(),
                                        4e4 * compute::Matrix2d::Identity(), 10.0);
}

}  // namespace apsis::test
