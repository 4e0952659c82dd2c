// compute/pc/principal_plane.h: what the series 2-D methods (alfano2005, chan1997, patera2005,
// laas2015, alfriend1999) share: the encounter plane in the principal axes of its (repaired)
// covariance, the checks on principal-axis inputs, and Pc carried in log form.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "compute/conjunction/encounter.h"
#include "compute/pc/pc_result.h"

namespace apsis::compute {

// The miss vector and covariance of an encounter plane in the principal axes of the covariance,
// after CARA's eigenvalue clipping: x along the minor axis, so sigma_x <= sigma_y (Orekit's
// convention, which the series rely on: Laas2015's terms are positive and Patera2005 stretches x
// only when sigma_x <= sigma_y).
struct PrincipalPlane {
  double xm = 0, ym = 0;            // miss along the minor and major axes [m]
  double sigma_x = 0, sigma_y = 0;  // standard deviations along them, sigma_x <= sigma_y [m]
  bool usable = true;               // false: no positive eigenvalue, so no Pc (CARA errors out)
  bool repaired = false;            // an eigenvalue was clipped to (1e-4 HBR)^2
};

// plane: miss [m], covariance [m^2]; hbr: combined hard-body radius [m] (sets the clip level).
PrincipalPlane principal_plane(const EncounterPlane& plane, double hbr);

// Validates principal-axis inputs of a method called directly (miss [m], sigmas [m], hbr [m]),
// swapping the axes when sigma_x > sigma_y. Returns false, with `out` filled (pc = 0 for a zero
// or negative HBR, NaN with a warning for a non-finite input or a sigma <= 0), when the caller
// has nothing left to compute.
bool prepare_principal(double& xm, double& ym, double& sigma_x, double& sigma_y, double& hbr,
                       PcResult& out);

// Sets pc, log10_pc from log(pc) [-]; when pc is below the double range it is returned as 0 with a
// warning, log10_pc keeping the value.
void set_log_pc(PcResult& r, double log_pc);

// log P(a, x) of the regularized lower incomplete gamma function (the probability that a Poisson
// variable of mean x reaches a), a >= 1, x >= 0 [-]; accurate where P underflows (tiny x).
double log_gamma_p(double a, double x);

// A method of the plane run in principal axes: `principal(xm, ym, sigma_x, sigma_y, hbr)` returns
// the PcResult, to which the repair flag and warning are added.
template <class F>
PcResult pc_in_principal_axes(const EncounterPlane& plane, double hbr, std::string_view method,
                              F&& principal) {
  const PrincipalPlane p = principal_plane(plane, std::max(hbr, 0.0));
  if (!p.usable) {
    PcResult r;
    r.method = std::string(method);
    r.pc = std::numeric_limits<double>::quiet_NaN();
    r.log10_pc = r.pc;
    r.warnings.push_back("the encounter-plane covariance has no positive eigenvalue: no Pc");
    return r;
  }
  PcResult r = principal(p.xm, p.ym, p.sigma_x, p.sigma_y, hbr);
  if (p.repaired) {
    r.covariance_repaired = true;
    r.warnings.push_back(
        "encounter-plane covariance not positive definite: eigenvalues clipped to (1e-4 HBR)^2 "
        "as CARA does");
  }
  return r;
}

}  // namespace apsis::compute
