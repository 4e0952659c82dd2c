#include "compute/mav/guidance.h"

#include <algorithm>
#include <cmath>

#include "compute/mav/constants.h"

namespace apsis::compute {

LocalLevel local_level(const Vector3d& r) {
  LocalLevel l;
  l.up = r.normalized();
  Vector3d e = Vector3d::UnitZ().cross(l.up);
  const double n = e.norm();
  // Over a pole east is undefined; any horizontal direction will do.
  l.east = n > 1e-12 ? Vector3d(e / n) : Vector3d(l.up.cross(Vector3d::UnitX()).normalized());
  l.north = l.up.cross(l.east);
  return l;
}

GuidanceTarget make_guidance_target(double altitude, double inclination, const Vector3d& r0) {
  GuidanceTarget t;
  t.altitude = altitude;
  t.circular_speed = std::sqrt(kMuMars / (kMarsRadius + altitude));
  const LocalLevel l = local_level(r0);
  const double cos_phi = std::hypot(l.up.x(), l.up.y());
  // An inclination below the latitude cannot be reached directly: aim due east/west instead.
  const double s = std::clamp(std::cos(inclination) / cos_phi, -1.0, 1.0);
  t.launch_azimuth = std::asin(s);
  const Vector3d dir = std::cos(t.launch_azimuth) * l.north + std::sin(t.launch_azimuth) * l.east;
  t.plane_normal = r0.cross(dir).normalized();
  return t;
}

Vector3d guidance_heading(const GuidanceTarget& target, const Vector3d& up, const Vector3d& v) {
  Vector3d in_plane = target.plane_normal.cross(up);
  in_plane *= 1.0 / in_plane.norm();  // one division, not Eigen's three
  const Vector3d v_h = v - v.dot(up) * up;
  Vector3d dv = target.circular_speed * in_plane - v_h;
  dv -= dv.dot(up) * up;  // already horizontal up to rounding; keep it exact
  const double n = dv.norm();
  return n > 1e-9 ? Vector3d(dv * (1.0 / n)) : in_plane;
}

void AscentProfile::set_tangents() {
  tan_pitchover = std::tan(elevation_pitchover);
  tan_final = std::tan(elevation_final);
}

Vector3d burn1_command(const AscentProfile& p, double t, const Vector3d& up, const Vector3d& g) {
  if (t < p.t_hold) return p.launch_axis;
  if (t < p.t_pitchover) {
    const double s = (t - p.t_hold) / (p.t_pitchover - p.t_hold);  // [-] 0..1
    // Rotate the heading about up by the decaying offset c dpsi_L (never blend the two heading
    // vectors: at |dpsi_L| ~ 180 deg their sum passes through 0).
    const double c = 0.5 * (1.0 + std::cos(kPi * s));
    const double psi = c * p.azimuth_offset;
    const Vector3d heading = std::cos(psi) * g + std::sin(psi) * up.cross(g);
    const double e = p.launch_elevation + (p.elevation_pitchover - p.launch_elevation) * s;
    return std::sin(e) * up + std::cos(e) * heading;
  }
  // Linear-tangent elevation: tan e linear in time from tan(40 deg) to tan(3 deg).
  const double x = std::min(1.0, (t - p.t_pitchover) / (p.t_final - p.t_pitchover));
  const double tan_e = (1.0 - x) * p.tan_pitchover + x * p.tan_final;
  const double ce = 1.0 / std::sqrt(1.0 + tan_e * tan_e);
  return ce * tan_e * up + ce * g;
}

double apoapsis_altitude(const Vector3d& r, const Vector3d& v) {
  const double rn = r.norm();
  const double inv_a = 2.0 / rn - v.squaredNorm() / kMuMars;  // [1/m]
  if (!(inv_a > 0.0)) return 1e12;
  const double a = 1.0 / inv_a;
  const double h2 = r.cross(v).squaredNorm();
  const double e = std::sqrt(std::max(0.0, 1.0 - h2 / (kMuMars * a)));
  return a * (1.0 + e) - kMarsRadius;
}

}  // namespace apsis::compute
