#include "compute/mav/aero.h"

#include <cmath>

#include "compute/mav/constants.h"

namespace apsis::compute {

static_assert(kMavRefArea > 0.2551 && kMavRefArea < 0.2552);

double mav_drag_coefficient(double mach) {
  static constexpr double kM[] = {0, 0.6, 0.9, 1.1, 1.3, 2, 3, 5, 10};
  static constexpr double kCd[] = {0.30, 0.30, 0.40, 0.62, 0.60, 0.45, 0.36, 0.30, 0.28};
  constexpr int n = 9;
  if (!(mach > kM[0])) return kCd[0];
  if (mach >= kM[n - 1]) return kCd[n - 1];
  int i = 1;
  while (mach > kM[i]) ++i;
  const double f = (mach - kM[i - 1]) / (kM[i] - kM[i - 1]);
  return kCd[i - 1] + f * (kCd[i] - kCd[i - 1]);
}

AeroResult mav_aerodynamics(const Vector3d& x_body, const Vector3d& up, const Vector3d& v_rel,
                            double rho, double sound_speed, const AeroMultipliers& k) {
  AeroResult a;
  const double speed = v_rel.norm();
  // Below 1e-3 m/s the flow direction is undefined and q < 1e-8 Pa: no aerodynamics.
  if (!(rho > 0.0) || !(speed > 1e-3)) return a;
  a.q = 0.5 * rho * speed * speed;
  a.mach = speed / sound_speed;
  const Vector3d v_hat = v_rel * (1.0 / speed);
  Vector3d y_b = up.cross(x_body);
  const double ny = y_b.norm();
  // Exactly vertical body axis: any horizontal y_b will do (the roll angle is then arbitrary);
  // take the one of the up vector's smallest component.
  if (ny < 1e-12) {
    Vector3d any = Vector3d::Zero();
    int imin;
    up.cwiseAbs().minCoeff(&imin);
    any[imin] = 1.0;
    y_b = up.cross(any).normalized();
  } else {
    y_b *= 1.0 / ny;
  }
  const Vector3d z_b = x_body.cross(y_b);
  const double vx = v_hat.dot(x_body);
  a.alpha = std::atan2(-v_hat.dot(z_b), vx);
  a.beta = std::atan2(v_hat.dot(y_b), vx);
  const double qs = a.q * kMavRefArea;  // [N]
  const Vector3d drag = -qs * mav_drag_coefficient(a.mach) * k.k_CD * v_hat;
  // Small-angle normal force, pushing the body away from its cross-flow velocity.
  const Vector3d normal = qs * kMavCNalpha * k.k_CN * (a.alpha * z_b - a.beta * y_b);
  a.force = drag + normal;
  const double qsdc = qs * kMavRefLength * kMavCmalpha * k.k_Cm;  // [N m/rad]
  a.moment_pitch = qsdc * a.alpha;
  a.moment_yaw = qsdc * a.beta;
  return a;
}

}  // namespace apsis::compute
