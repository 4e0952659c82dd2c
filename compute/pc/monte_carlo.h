// compute/pc/monte_carlo.h: Monte Carlo collision probability: plain sampling with linear
// relative motion ("mc"), two-body motion over an encounter window ("mc_twobody", CARA's SDMC),
// and importance sampling for small Pc ("mc_importance").
//
// All three draw Gaussian TCA states from the inertial 6x6 covariances of PcInput (c1, c2) and
// are seeded and deterministic: the trials are cut into fixed blocks, block b draws from stream
// b of PcOptions::seed (xoshiro256++, compute/stats/random.h), and the threads (PcOptions::
// threads, 0 = every core) only share out the blocks. The same seed gives the same bits
// whatever the number of threads. A non-positive-semidefinite covariance has its negative
// eigenvalues clipped to zero, with a warning.
#pragma once
#include <optional>

#include "compute/pc/pc_method.h"

namespace apsis::compute {

// ---- "mc": linear relative motion ---------------------------------------------------------
//
// The objects are independent, so the relative state (r2 - r1, v2 - v1) is Gaussian with the
// nominal difference as mean and c1 + c2 as covariance: each trial draws that 6-D state (six
// ziggurat normals, a triangular factor) and counts a hit when the closest approach of the
// straight line r + v t (over all t) is below the HBR: |r x v|^2 < HBR^2 |v|^2. This is the
// quantity 2-D Pc approximates (equal to it when the velocity is certain).
//
// Its limit: in an orbit-determination covariance a large along-track error comes with a turn of
// the velocity (ds / r), and the straight line through such a draw leaves the orbit by about
// z v_perp / |v_rel| in the encounter plane (z: the position along the relative velocity). When
// the rms of that shift passes a tenth of the plane's smaller standard deviation, the result
// carries a warning: the linear Pc may then be far from 2-D Pc (on 7 of CARA's 53 CDMs it is 0
// or nearly so against 2-D Pc of 2e-5 to 3e-4, CARA's SDMC agreeing with 2-D Pc), and
// mc_twobody, which draws along the orbit, is the faithful estimate.
//
// Default number of trials: enough for a 95 % interval of +-10 % of Pc, n = 1.96^2 (1 - p) /
// (0.1^2 p) (about 384 / p, CARA's EstimateRequiredSamples), with p PcOptions::pc_hint or else
// the 2-D Pc (pc_foster) of the input, clamped to [1e6, 2e7]: Pc >= 1.9e-5 gets its 10 %;
// below, 2e7 trials (about 0.15 s on two cores) give an upper limit near 1.8e-7 when no trial
// hits (mc_importance reaches tiny Pc; --samples asks for more). Interval: Clopper-Pearson 95 %
// (exact binomial, from Boost.Math's beta quantiles).
PcResult pc_mc(const PcInput& in, const PcOptions& opt = {});

// ---- "mc_twobody": two-body motion over an encounter window (CARA's SDMC) ------------------

// A time window about TCA [s] (t_min < 0 < t_max normally).
struct EncounterWindow {
  double t_min = 0, t_max = 0;
};

// The default window: +-P/4 about TCA, P the shorter orbital period of the two objects (one
// hour each way if neither is bound). Why a quarter period: two orbits of similar period come
// close at most twice a revolution, near the two points where their paths cross, half a period
// apart; +-P/4 holds the approach at TCA and stops short of the neighbouring ones, which are
// conjunctions of their own. It is also CARA's Pc_SDMC default (its time span when no 3-D Nc
// bounds are passed) and about the span of Alfano's (2009) test cases (+-1419 s in LEO, +-6 h
// in GEO), which those cases pass explicitly.
EncounterWindow mc_twobody_default_window(const PcInput& in);

// Each trial draws both objects' TCA states, moves each along its own Kepler orbit and counts
// a hit when the two come within the HBR during the window:
// - Draws: one normal per object in equinoctial elements (n, af, ag, chi, psi, lambda_M), the
//   covariance mapped from c1 or c2 by the Jacobian at the nominal state, each draw turned back
//   into a Cartesian state exactly (Cartesian draws for unbound or e > 0.99 orbits). This is
//   how CARA's Monte Carlo draws (Pc_MC_Kep2body_parallel; its 3-D Nc assumes the same), and it
//   matters: an along-track error is a shift along the orbit, while a Cartesian normal puts the
//   trial on the tangent line, off the orbit by ds^2 / (2 r) (19 m for 16 km in LEO), which
//   empties a thin encounter-plane covariance's hard-body disk (4 of CARA's 53 CDMs with SDMC
//   Pc >= 1e-4 then give no hit in 2e6 trials where SDMC and 2-D Pc give 1e-4 to 3e-4).
// - Motion: f and g functions in the eccentric-anomaly difference (no singularity at e = 0,
//   so GEO and leader-follower orbits are fine; Halley steps from the nominal anomaly, no trig
//   call on the way), universal variables for unbound orbits.
// - Hit: the trial enters the hard-body sphere within the window, CARA's "time of first
//   contact": the distance passes from >= HBR at one search node to < HBR at the next, or dips
//   below between two outside nodes at a minimum, a root of the range rate r.v bracketed by
//   its sign change and refined by safeguarded Newton (d/dt (r.v) = |v|^2 + r.a). Nodes are at
//   most P/64 apart (two extrema of a two-body relative distance closer than that need the
//   origin at the centre of curvature of the relative path, where the distance is stationary
//   anyway). A trial already inside the sphere when the window opens met the other object
//   before it and is not counted (collisions are destructive), as in CARA's count.
//
// Speed without approximation: before sampling, the nominal relative motion and the first-order
// spread of each object about it (sigma points propagated, 12 columns) mark the "core" of the
// window, where |r_rel| could come within HBR + 10 sigma_max(t) (sigma_max: the largest
// standard deviation of the relative position at t, 25 % margin for second-order terms). A trial
// whose twelve standard normals have norm <= 8 cannot come closer than that outside the core,
// so only the core is searched (seconds long in a fast encounter); the others (4.2e-9 of trials,
// chi-square with 12 degrees of freedom) search the whole window.
//
// Default number of trials: the "mc" rule with Pc from PcOptions::pc_hint (apsis passes the 3-D
// Nc when it has it: where 2-D Pc fails, the encounters this method is for, it understates Pc),
// else pc_foster, clamped to [1e5, 4e6]: a few seconds on two cores, so that a briefing with
// every method stays interactive; Pc >= 1e-4 gets its 10 %. CARA's default and cap is 3.7e7:
// ask for it with --samples. Interval: Clopper-Pearson 95 %.
PcResult pc_mc_twobody(const PcInput& in, const PcOptions& opt = {},
                       std::optional<EncounterWindow> window = std::nullopt);

// ---- "mc_importance": importance sampling of the linear-motion Pc --------------------------
//
// The same 6-D relative state and hit test as "mc", but the two encounter-plane coordinates
// xi of the relative position (axes x, y of the nominal plane) are drawn from a defensive
// mixture concentrated on the hard-body disk (Hesterberg 1995, Owen and Zhou 2000):
//   q(xi) = 0.45 U(xi) + 0.45 G(xi) + 0.10 p(xi),
// U uniform on a disk of radius HBR plus four times the rms spread of a trial's own miss about
// xi (its along-track position times its velocity tilt; at most 2 HBR in all), G a normal
// centred on the point of the HBR disk closest to the mean in the Mahalanobis metric, with the
// plane covariance's principal variances clipped to (HBR/2)^2, and p the true plane marginal. The
// other four coordinates (along-track position, velocity) come from their exact conditional normal
// given xi, so the likelihood ratio is w = p(xi) / q(xi) and Pc = E_q[w hit] exactly: the estimator
// is unbiased. U suits a disk small against the covariance, G one far out in the tail or in a thin
// covariance; since q is at least 0.45 of either, the second moment of w hit is within a factor 2.2
// of the better one's, and the p share bounds every weight by 10.
//
// Interval: Pc +- 1.96 s / sqrt(n), s the sample standard deviation of w hit (normal
// approximation, sound here because the weights are bounded and a run holds hundreds of hits).
// Default number of trials: a pilot of 2^14 trials (its own stream, then discarded, so n does
// not depend on the trials it scores) estimates the relative variance V of w hit, and
// n = 1.96^2 V / 0.08^2 aims at +-8 %, so the reported interval is within +-10 % with margin;
// n is clamped to [2^14, 1e8]. At Pc = 1e-7 the floor of 2^14 trials already gives +-1.5 to
// +-2.5 % in milliseconds, where plain sampling would need 4e9 trials for +-10 % (40 s of "mc",
// hours of two-body SDMC); at Pc = 1e-60 in a thin covariance, 7e4 trials give +-8 %.
PcResult pc_mc_importance(const PcInput& in, const PcOptions& opt = {});

}  // namespace apsis::compute
