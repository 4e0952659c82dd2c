// compute/pc/hall3d.h: Hall (2021) 3-D expected number of collisions with curvilinear two-body
// relative motion, as NASA CARA's Pc3D_Hall computes it.
#pragma once
#include <optional>

#include "compute/conjunction/coppola.h"
#include "compute/core/constants.h"
#include "compute/core/types.h"
#include "compute/pc/pc_method.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// The unit-sphere rule of the surface integral (see hall3d.cpp).
enum class Hall3dSphere {
  kLebedev5810,   // CARA's rule in CARA's axes: reproduces Pc3D_Hall, its error included
  kGaussProduct,  // 18432-node product rule split at the inward-speed kink; 3x slower
};

struct Hall3dOptions {
  double gamma = kCoppolaGamma;  // Coppola's gamma for the first time window [-]
  // Points of the first uniform grid of the time window (CARA's Neph) [-].
  int neph = 101;
  // The encounter segment the window may grow into, relative to TCA [s]. Unset: the maxima of
  // the two-body distance |r2 - r1| that bracket TCA (half the shorter period if none).
  std::optional<double> tmin_limit, tmax_limit;
  // The first window [s]. Unset: the Coppola bounds; -inf / +inf: the whole segment. A first
  // grid whose step exceeds a tenth of the Coppola duration also gets the Coppola window's
  // uniform grid, so that a wide window cannot step over the peak a narrower one finds.
  std::optional<double> tmin_initial, tmax_initial;
  double mu = kMuEarth;  // gravitational parameter [m^3/s^2]
  double fclip = 1e-4;   // position covariances are clipped to eigenvalues >= (fclip HBR)^2 [-]
  Hall3dSphere sphere = Hall3dSphere::kLebedev5810;
};

struct Hall3dResult {
  PcResult pc;            // pc = min(1, Nc), abs_error = |Nc - nc_simpson|; NaN when not converged
  double nc = 0;          // expected number of collisions: trapezoid sum over the grid, as CARA [-]
  double nc_simpson = 0;  // the same grid summed by a non-uniform Simpson rule (more accurate) [-]
  CoppolaBounds coppola;  // linear-motion bounds at TCA [s]
  double tmin_limit = 0, tmax_limit = 0;  // encounter segment used [s from TCA]
  double tmin = 0, tmax = 0;              // time window summed over [s from TCA]
  int ephemeris_points = 0;  // points of the final time grid (pc.terms: all Ncdot evaluations)
  double period1 = 0, period2 = 0;  // two-body periods [s]
  double peak_time = 0;             // time of the largest Ncdot [s from TCA]
  bool converged = true;       // peak-overlap points converged next to the peak; refinement ended
  bool reoriented = false;     // axes permuted because an orbit was near-retrograde
  bool whole_segment = false;  // the Coppola window missed the encounter: segment integrated
};

// Nc from both objects' inertial states at TCA (r [m], v [m/s]) and 6x6 inertial covariances
// [m^2, m^2/s, m^2/s^2]; hbr: combined hard-body radius [m].
//
// Each object is a Gaussian in mean equinoctial elements (hall3d_elements.h), mapped at TCA from
// its Cartesian covariance. At each time t, both element Gaussians are pushed to Cartesian space
// linearised about the peak-overlap point (where the two position densities overlap most, found
// by fixed-point iteration), giving the relative-state Gaussian; the collision rate Ncdot(t) is
// its flux into the hard-body sphere (Coppola 2012a; Hall 2021 eq. 36), a surface integral on
// the 5810-point Lebedev rule. Nc is the sum of Ncdot over a time grid that starts on the
// Coppola bounds and is grown and refined as CARA's is (hall3d.cpp), by the trapezoid rule.
// When the encounter comes much closer outside that window (low relative velocity), the whole
// encounter segment is integrated instead, with a warning; that grid starts from the window's
// points, so widening never loses the window's Nc.
Hall3dResult nc_hall3d(const Vector3d& r1, const Vector3d& v1, const Matrix6d& c1,
                       const Vector3d& r2, const Vector3d& v2, const Matrix6d& c2, double hbr,
                       const Hall3dOptions& options = {});
Hall3dResult nc_hall3d(const PcInput& in, const Hall3dOptions& options = {});

}  // namespace apsis::compute
