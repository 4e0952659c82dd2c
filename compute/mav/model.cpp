#include "compute/mav/model.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "compute/mav/aero.h"
#include "compute/mav/gravity.h"
#include "compute/mav/guidance.h"
#include "compute/mav/vehicle.h"

// Readings of spec 4 where it leaves a choice (what a flight-dynamics engineer would expect):
// - Events: the spec's secant on the step-end values, then regula falsi (Illinois) on
//   re-integrations of the step fraction from the step start, so that cutoffs land on their
//   targets to ~1e-9 of the step's change instead of O(dt^2).
// - dtheta = dtheta0 + b_g t in closed form (constant rate: exactly what RK4 would integrate).
// - The navigation integrates the accelerometers in the coast too (f = drag only): the biases
//   act over the whole flight, as in a free-inertial INS.
// - Steering term I_t |u_cmd''|: the burn-1 law evaluated at t -+ 0.5 s with the navigated
//   state frozen ("time dependence only"); near t = 4 s and 20 s the difference sees the law's
//   kinks. Measured share of LITVC: 0.7 % at dpsi_L = 0, 1.3 % at 90 deg, 3.2 % at 180 deg
//   (the spec says < 1 %).
// - Coast aerodynamics: zero incidence, drag only (no thrust axis to define a body attitude).
// - Ground impact is h < -1 mm (the pad itself, |r0| = R_eq to rounding, is not an impact).
// - Failure statuses beyond 4.8: a coast that finds no apoapsis in max_coast_time is a time-out
//   (4); a non-finite state or input is status 5. The worst status wins in this order: 3 and 5
//   override an earlier 1, 2 or 4.
// - Unbound final orbit: apoapsis reported as 1e9 m (finite, far outside any real result).
// - Inputs that would make the arithmetic undefined are clamped: Isp >= 1 s, K >= 0.05,
//   arm >= 0.05 m, thrust >= 0, temperature >= 10 K, mass >= 1 kg as a divisor.
namespace apsis::compute {
namespace {

// Integration state: true position and velocity, navigated position and velocity, true mass and
// the LITVC injectant used so far. The misalignment dtheta = dtheta0 + b_g t is integrated in
// closed form (constant rate), which is what RK4 would give exactly.
using State = Eigen::Matrix<double, 14, 1>;
constexpr int kR = 0, kV = 3, kRn = 6, kVn = 9, kMass = 12, kLitvc = 13;

enum Phase : int { kBurn1 = 0, kCoast = 1, kBurn2 = 2 };

// Event functions g(y): an event happens where g crosses from <= 0 to > 0.
enum Event : int {
  kEvNone = -1,
  kEvApoapsisTarget,  // burn-1 cutoff: navigated apoapsis altitude - h_T [m]
  kEvExhausted,       // burnout mass - mass [kg]
  kEvNavApoapsis,     // coast end: -(r_n . v_n) [m^2/s]
  kEvCircular,        // burn-2 cutoff: navigated horizontal speed - sqrt(mu / r_n) [m/s]
  kEvGround,          // R_eq - |r| [m]
  kEvTimeLimit,       // the phase's time cap was reached
  kEvNonFinite,       // the step gave a non-finite state
};

constexpr double kSteeringHalfStep = 0.5;  // central difference of u_cmd (4.4) [s]
constexpr double kMaxApoapsisOut = 1e9;    // reported apoapsis of an unbound orbit [m]

struct Flight {
  MavOptions opt;
  double j2 = 0;
  // Propulsion and LITVC.
  double thrust_vac = 0;        // [N]
  double isp = 0;               // [s]
  double mdot = 0;              // main-engine mass flow [kg/s]
  double arm = 0;               // nozzle-to-CG arm [m]
  double eps_p = 0, eps_y = 0;  // misalignments [rad]
  double y_cg = 0;              // [m]
  double k_litvc = 0;           // [-]
  double m_burnout = 0;         // [kg]
  // Environment.
  AeroMultipliers aero;
  double k_rho = 1, dT = 0, w_e = 0, w_n = 0;
  // Navigation errors.
  Vector3d dtheta0 = Vector3d::Zero();     // [rad]
  Vector3d gyro_bias = Vector3d::Zero();   // [rad/s]
  Vector3d accel_bias = Vector3d::Zero();  // [m/s^2]
  double accel_scale = 0;                  // [-]
  // Guidance.
  GuidanceTarget target;
  AscentProfile profile;

  // Auxiliary quantities of one derivative call.
  struct Aux {
    double q = 0;  // [Pa]
  };

  State derivative(int phase, double t, const State& y, Aux* aux) const;
  State rk4(int phase, double t, const State& y, double h, Aux* aux) const {
    const State k1 = derivative(phase, t, y, aux);
    const State k2 = derivative(phase, t + 0.5 * h, y + 0.5 * h * k1, nullptr);
    const State k3 = derivative(phase, t + 0.5 * h, y + 0.5 * h * k2, nullptr);
    const State k4 = derivative(phase, t + h, y + h * k3, nullptr);
    return y + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4);
  }
  double event_value(int ev, const State& y) const;
};

State Flight::derivative(int phase, double t, const State& y, Aux* aux) const {
  const Vector3d r = y.segment<3>(kR), v = y.segment<3>(kV);
  const Vector3d rn = y.segment<3>(kRn), vn = y.segment<3>(kVn);
  const double m = std::max(y[kMass], 1.0);  // [kg] guard: the mass only dips below burnout
                                             // inside the step that locates exhaustion
  State d;
  d.segment<3>(kR) = v;
  d.segment<3>(kRn) = vn;
  d[kMass] = 0;
  d[kLitvc] = 0;

  const bool thrusting = phase != kCoast;
  const Vector3d dtheta = dtheta0 + gyro_bias * t;
  Vector3d u = Vector3d::Zero();  // true thrust axis (unit)
  double steering = 0;            // |d^2 u_cmd / dt^2| [rad/s^2]
  if (thrusting) {
    const Vector3d up_n = rn * (1.0 / rn.norm());
    Vector3d u_cmd;
    if (phase == kBurn1) {
      const Vector3d g = guidance_heading(target, up_n, vn);
      u_cmd = burn1_command(profile, t, up_n, g);
      // Steering moment: second time derivative of the commanded direction at the current
      // navigated state (time dependence of the law only), central difference.
      const Vector3d u_p = burn1_command(profile, t + kSteeringHalfStep, up_n, g);
      const Vector3d u_m = burn1_command(profile, t - kSteeringHalfStep, up_n, g);
      steering = (u_p - 2.0 * u_cmd + u_m).norm() / (kSteeringHalfStep * kSteeringHalfStep);
    } else {
      // Burn 2: prograde horizontal on the navigated state.
      u_cmd = vn - vn.dot(up_n) * up_n;
      u_cmd *= 1.0 / u_cmd.norm();
    }
    // Commands are in the navigation frame; true = (I + [dtheta x]) nav.
    u = u_cmd + dtheta.cross(u_cmd);
    u *= 1.0 / u.norm();
  }

  const double rnorm = r.norm();
  const double h = rnorm - kMarsRadius;  // [m]
  AtmosphereState atm;
  const bool in_air = opt.atmosphere != MarsAtmosphere::None && h < 200e3;
  if (in_air) atm = mars_atmosphere(h, opt.atmosphere, k_rho, dT);

  Vector3d f = Vector3d::Zero();  // true non-gravitational acceleration [m/s^2]
  double thrust = 0;              // [N]
  if (thrusting) {
    thrust = std::max(0.0, thrust_vac - atm.pressure * kMavNozzleExitArea);
    f += (thrust / m) * u;
  }
  double m_aero_p = 0, m_aero_y = 0;  // [N m]
  if (in_air && atm.rho > 0.0) {
    const Vector3d up = r * (1.0 / rnorm);
    // Air-relative velocity: the atmosphere co-rotates with Mars, plus the wind.
    Vector3d v_rel = v - kMarsRotationRate * Vector3d(-r.y(), r.x(), 0.0);
    if (h < 30000.0 && (w_e != 0.0 || w_n != 0.0)) {
      const LocalLevel l = local_level(r);
      v_rel -= mars_wind(h, w_e, w_n, l.east, l.north);
    }
    if (thrusting) {
      const AeroResult a = mav_aerodynamics(u, up, v_rel, atm.rho, atm.sound_speed, aero);
      f += a.force / m;
      m_aero_p = a.moment_pitch;
      m_aero_y = a.moment_yaw;
      if (aux) aux->q = a.q;
    } else {
      // While coasting the body is taken to fly at zero incidence (drag only; nothing steers
      // it and the coast starts near 80 km where q is a few Pa and falling).
      const double speed = v_rel.norm();
      const double q = 0.5 * atm.rho * speed * speed;  // [Pa]
      const double cd = mav_drag_coefficient(speed / atm.sound_speed) * aero.k_CD;
      f -= (q * kMavRefArea * cd / (m * std::max(speed, 1e-9))) * v_rel;
      if (aux) aux->q = q;
    }
  } else if (aux) {
    aux->q = 0;
  }

  if (thrusting) {
    const LitvcMoments mom =
        litvc_moments(m_aero_p, m_aero_y, thrust, arm, eps_p, eps_y, y_cg, steering);
    const double mdot_inj = litvc_flow(mom, arm, k_litvc, isp);
    d[kMass] = -(mdot + mdot_inj);
    d[kLitvc] = mdot_inj;
  }
  d.segment<3>(kV) = mars_gravity(r, j2) + f;
  // The accelerometers measure f in the navigation frame (I - [dtheta x]) f with scale factor and
  // bias; the navigation adds its own gravity model at its own position.
  const Vector3d f_nav = (1.0 + accel_scale) * (f - dtheta.cross(f)) + accel_bias;
  d.segment<3>(kVn) = mars_gravity(rn, j2) + f_nav;
  return d;
}

double Flight::event_value(int ev, const State& y) const {
  switch (ev) {
    case kEvApoapsisTarget:
      return apoapsis_altitude(y.segment<3>(kRn), y.segment<3>(kVn)) - target.altitude;
    case kEvExhausted:
      return m_burnout - y[kMass];
    case kEvNavApoapsis:
      return -y.segment<3>(kRn).dot(y.segment<3>(kVn));
    case kEvCircular: {
      const Vector3d rn = y.segment<3>(kRn), vn = y.segment<3>(kVn);
      const double r = rn.norm();
      const double v_h = (vn - vn.dot(rn) / (r * r) * rn).norm();
      return v_h - std::sqrt(kMuMars / r);
    }
    case kEvGround:  // 1 mm below the pad, so that the pad itself (|r0| = R_eq to rounding) is not
      return kMarsRadius - 1e-3 - y.segment<3>(kR).norm();
    default:
      return -1.0;
  }
}

void record(MavTrajectory* traj, double t, const State& y, int phase) {
  traj->points.push_back({t, y.segment<3>(kR), y.segment<3>(kV), y[kMass], phase, y.segment<3>(kRn),
                          y.segment<3>(kVn)});
}

// Integrates one phase from (t, y) with step dt until one of `events` happens or the phase has
// lasted `max_time`. Events are located by a secant on the event function's values at the step
// ends, refined by regula falsi (Illinois) on re-integrations of the fraction of the step from
// its start, so that the cutoff lands on its target to well below a metre rather than to the
// O(dt^2) of a single secant.
int integrate_phase(const Flight& fl, int phase, double dt, double max_time,
                    std::initializer_list<int> events, double& t, State& y, double& max_q,
                    MavTrajectory* traj) {
  const double t_start = t;
  long step = 0;
  // An event whose function is already positive at the start of the phase ends it at once
  // (e.g. a burn-1 cutoff past the apoapsis: no coast).
  for (int ev : events)
    if (fl.event_value(ev, y) > 0.0) return ev;
  // Event values at the step start (those of the previous step's end).
  double g0[8], g1s[8];
  {
    int k = 0;
    for (int ev : events) g0[k++] = fl.event_value(ev, y);
  }
  for (;;) {
    // Step ends on a grid of the phase start (no drift of the phase boundaries at 4 and 20 s).
    double t_next = t_start + static_cast<double>(step + 1) * dt;
    bool capped = false;
    if (t_next - t_start >= max_time) {
      t_next = t_start + max_time;
      capped = true;
    }
    const double h = t_next - t;
    Flight::Aux aux;
    State y1 = fl.rk4(phase, t, y, h, &aux);
    max_q = std::max(max_q, aux.q);
    if (!y1.allFinite()) return kEvNonFinite;
    // Earliest event in the step, by the secant estimate of its time.
    int first = kEvNone;
    double first_tau = h;
    int k = 0;
    for (int ev : events) {
      const double g1 = fl.event_value(ev, y1);
      if (g0[k] <= 0.0 && g1 > 0.0) {
        const double tau = h * (-g0[k]) / (g1 - g0[k]);
        if (first == kEvNone || tau < first_tau) {
          first = ev;
          first_tau = tau;
        }
      }
      g1s[k++] = g1;
    }
    if (first != kEvNone) {
      double a = 0, ga = 0, b = h, gb = 0;
      {
        int k = 0;
        for (int ev : events) {
          if (ev == first) ga = g0[k], gb = g1s[k];
          ++k;
        }
      }
      double tau = first_tau;
      State yt = fl.rk4(phase, t, y, tau, nullptr);
      int side = 0;
      for (int it = 0; it < 6; ++it) {
        const double gt = fl.event_value(first, yt);
        if (!std::isfinite(gt) || std::fabs(gt) <= 1e-9 * (std::fabs(ga) + std::fabs(gb)) ||
            b - a < 1e-7)
          break;
        if (gt > 0) {
          b = tau, gb = gt;
          if (side == 1) ga *= 0.5;  // Illinois: the same end twice, halve the other's weight
          side = 1;
        } else {
          a = tau, ga = gt;
          if (side == -1) gb *= 0.5;
          side = -1;
        }
        tau = a + (b - a) * (-ga) / (gb - ga);
        yt = fl.rk4(phase, t, y, tau, nullptr);
      }
      if (!yt.allFinite()) return kEvNonFinite;
      t += tau;
      y = yt;
      if (traj) record(traj, t, y, phase);
      return first;
    }
    t = t_next;
    y = y1;
    std::copy(g1s, g1s + events.size(), g0);
    ++step;
    if (traj) record(traj, t, y, phase);
    if (capped) return kEvTimeLimit;
  }
}

}  // namespace

MavOutputs run_mav(const MavInputs& in, const MavOptions& opt, MavTrajectory* traj) {
  {
    // A non-finite input has no flight: report it as a numerical failure, outputs all zero.
    double x[kMavInputCount];
    mav_inputs_to(in, x);
    for (double xi : x) {
      if (!std::isfinite(xi)) {
        if (traj) traj->points.clear();
        MavOutputs bad;
        bad.status = kMavNumerical;
        return bad;
      }
    }
  }
  Flight fl;
  fl.opt = opt;
  fl.j2 = opt.j2 ? kMarsJ2 : 0.0;
  // Inputs outside any physical range are clamped where they would make the arithmetic
  // undefined (zero Isp, K or arm); everything else is taken as given.
  fl.thrust_vac = std::max(0.0, kMavVacuumThrust * in.k_T);
  fl.isp = std::max(1.0, kMavVacuumIsp * in.k_Isp);
  fl.mdot = fl.thrust_vac / (kG0 * fl.isp);
  fl.arm = std::max(0.05, kMavNozzleArm + in.dx_cg);
  fl.eps_p = in.eps_p * kDeg;
  fl.eps_y = in.eps_y * kDeg;
  fl.y_cg = in.y_cg * 1e-3;
  fl.k_litvc = std::max(0.05, in.K);
  fl.m_burnout = kMavBurnoutMass + in.dm_inert;
  fl.aero = {in.k_CD, in.k_CN, in.k_Cm};
  fl.k_rho = in.k_rho;
  fl.dT = in.dT;
  fl.w_e = in.w_E;
  fl.w_n = in.w_N;
  fl.gyro_bias = Vector3d(in.b_gx, in.b_gy, in.b_gz) * (kDeg / 3600.0);
  fl.accel_bias = Vector3d(in.b_ax, in.b_ay, in.b_az) * (1e-6 * kG0);
  fl.accel_scale = in.s_a * 1e-6;

  // Launch state on the R_eq sphere, at rest on the rotating planet.
  const double phi = opt.launch_latitude;
  const Vector3d r0 = kMarsRadius * Vector3d(std::cos(phi), 0.0, std::sin(phi));
  const Vector3d v0 = kMarsRotationRate * Vector3d(-r0.y(), r0.x(), 0.0);
  fl.target = make_guidance_target(opt.target_altitude,
                                   opt.target_inclination + opt.inclination_aim_offset, r0);

  // Launch attitude toward the lander-fixed heading, and the attitude-knowledge errors in the
  // launch local-level frame aligned with the guidance heading (not the body: 4.6).
  const Vector3d up0 = r0.normalized();
  const Vector3d g0 = guidance_heading(fl.target, up0, v0);
  const double dpsi = in.dpsi_L * kDeg;
  const Vector3d heading_l = std::cos(dpsi) * g0 + std::sin(dpsi) * up0.cross(g0);
  AscentProfile& p = fl.profile;
  p.launch_elevation = (80.0 + in.de0) * kDeg;
  p.azimuth_offset = dpsi;
  p.elevation_pitchover = opt.elevation_pitchover;
  p.elevation_final = opt.elevation_final;
  p.t_final = opt.t_final;
  p.set_tangents();
  p.launch_axis =
      (std::sin(p.launch_elevation) * up0 + std::cos(p.launch_elevation) * heading_l).normalized();
  const Vector3d c0 = up0.cross(g0).normalized();
  fl.dtheta0 = (in.att_roll * up0 + in.att_pitch * c0 + in.att_yaw * g0) * kDeg;

  State y;
  y.segment<3>(kR) = r0;
  y.segment<3>(kV) = v0;
  y.segment<3>(kRn) = r0;
  y.segment<3>(kVn) = v0;
  y[kMass] = kMavGrossMass + in.dm_inert + in.dm_p;
  y[kLitvc] = 0;
  if (traj) {
    traj->points.clear();
    traj->points.reserve(2048);
    record(traj, 0.0, y, kBurn1);
  }

  MavOutputs out;
  double t = 0, max_q = 0;
  auto set_status = [&](int s) {
    if (out.status == kMavOk || s == kMavGroundImpact || s == kMavNumerical) out.status = s;
  };

  // Burn 1.
  int ev = integrate_phase(fl, kBurn1, opt.dt_thrust, opt.max_powered_time,
                           {kEvApoapsisTarget, kEvExhausted, kEvGround}, t, y, max_q, traj);
  out.burn1_duration = t;
  out.burn1_cutoff_alt = y.segment<3>(kR).norm() - kMarsRadius;
  bool coast = false;
  switch (ev) {
    case kEvApoapsisTarget:
      coast = true;
      break;
    case kEvExhausted:
      set_status(kMavExhaustedBurn1);
      coast = true;
      break;
    case kEvGround:
      set_status(kMavGroundImpact);
      break;
    case kEvTimeLimit:
      set_status(kMavTimeout);
      break;
    default:
      set_status(kMavNumerical);
      break;
  }
  bool burn2 = out.status == kMavOk;
  // Coast to the navigated apoapsis (also after a burn-1 exhaustion, to report that orbit).
  if (coast) {
    const double t0 = t;
    ev = integrate_phase(fl, kCoast, opt.dt_coast, opt.max_coast_time, {kEvNavApoapsis, kEvGround},
                         t, y, max_q, traj);
    out.coast_duration = t - t0;
    if (ev != kEvNavApoapsis) {
      burn2 = false;
      set_status(ev == kEvGround      ? kMavGroundImpact
                 : ev == kEvTimeLimit ? kMavTimeout
                                      : kMavNumerical);
    }
  }
  if (burn2) {
    const double t0 = t;
    ev = integrate_phase(fl, kBurn2, opt.dt_thrust, opt.max_powered_time - out.burn1_duration,
                         {kEvCircular, kEvExhausted, kEvGround}, t, y, max_q, traj);
    out.burn2_duration = t - t0;
    switch (ev) {
      case kEvCircular:
        break;
      case kEvExhausted:
        set_status(kMavExhaustedBurn2);
        break;
      case kEvGround:
        set_status(kMavGroundImpact);
        break;
      case kEvTimeLimit:
        set_status(kMavTimeout);
        break;
      default:
        set_status(kMavNumerical);
        break;
    }
  }

  // Osculating two-body elements of the true final state (4.1).
  const Vector3d r = y.segment<3>(kR), v = y.segment<3>(kV);
  const double rn = r.norm();
  const Vector3d hv = r.cross(v);
  const double h2 = hv.squaredNorm();
  const double energy = 0.5 * v.squaredNorm() - kMuMars / rn;  // [m^2/s^2]
  const double e = std::sqrt(std::max(0.0, 1.0 + 2.0 * energy * h2 / (kMuMars * kMuMars)));
  out.eccentricity = e;
  // Periapsis from the semi-latus rectum (defined for any conic), apoapsis only when bound.
  out.periapsis_alt = h2 / (kMuMars * (1.0 + e)) - kMarsRadius;
  out.apoapsis_alt = kMaxApoapsisOut;
  if (energy < 0.0 && e < 1.0)
    out.apoapsis_alt =
        std::min(kMaxApoapsisOut, -kMuMars / (2.0 * energy) * (1.0 + e) - kMarsRadius);
  const double hn = std::sqrt(h2);
  out.inclination = hn > 0 ? std::acos(std::clamp(hv.z() / hn, -1.0, 1.0)) : 0.0;
  out.litvc_propellant = y[kLitvc];
  out.propellant_remaining = y[kMass] - fl.m_burnout;
  out.max_q = max_q;

  // Last line of defence: every output finite, whatever the inputs.
  double* fields[] = {&out.periapsis_alt,  &out.apoapsis_alt,     &out.inclination,
                      &out.eccentricity,   &out.litvc_propellant, &out.propellant_remaining,
                      &out.max_q,          &out.burn1_duration,   &out.burn1_cutoff_alt,
                      &out.coast_duration, &out.burn2_duration};
  for (double* f : fields) {
    if (!std::isfinite(*f)) {
      *f = 0.0;
      out.status = kMavNumerical;
    }
  }
  return out;
}

MavOptions calibrate_inclination_aim(MavOptions o) {
  // Secant on the aim offset: the final inclination is close to linear in it (slope ~1), so
  // two or three nominal runs reach 1e-8 deg.
  const auto miss = [&](double offset) {
    o.inclination_aim_offset = offset;
    return run_mav(MavInputs{}, o).inclination - o.target_inclination;
  };
  double x0 = 0, f0 = miss(x0);
  double x1 = -f0, f1 = miss(x1);
  for (int it = 0; it < 8 && std::abs(f1) > 1e-8 * kDeg && f1 != f0; ++it) {
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = miss(x1);
  }
  o.inclination_aim_offset = x1;
  return o;
}

}  // namespace apsis::compute
