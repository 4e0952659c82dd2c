// compute/manoeuvre/trade_space.h: the collision-avoidance trade space of impulsive burns over
// lead time and delta-v, judged on the post-burn Pc and on its maximum over the realistic box of
// covariance scale factors, with the recommended burn, the decision deadline and a re-screen
// (../shared/specs/scaled-pc-realism-manoeuvre.md 5.1-5.4, thresholds 6.1).
//
// Model (spec 5.1): a burn dv (the primary's RTN at the burn epoch TCA - tau) displaces the
// primary at TCA by dr = Phi_rv(TCA, TCA - tau) dv and changes its velocity by Phi_vv dv. The
// new relative state r' = r - dr, v' = v - dv_tca gives the new miss b' = P r' on the nominal
// encounter plane P, the TCA shift -(r'.v_hat)/|v| and, where that shift exceeds a tolerance,
// the TCA refined as the root of r.v on the propagated states. Execution error (Gates' model)
// adds Phi_rv Q Phi_rv' to the primary's position covariance.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/core/types.h"
#include "compute/propagate/numerical.h"
#include "compute/scaling/kp_ks_map.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

// The burn direction in the primary's RTN frame at the burn epoch.
struct BurnDirection {
  enum class Kind { fixed, best } kind = Kind::fixed;
  Vector3d rtn = Vector3d::UnitY();  // unit vector (R, T, N); T by default
  std::string label = "T";           // "T", "R", "N", "best" or "x,y,z"
};
// "T", "R", "N" (either case), "best", or three numbers "x,y,z" (normalised). InputError else.
BurnDirection parse_burn_direction(std::string_view text);

// Gates' execution-error model (PATRIUS GatesModel): a 1-sigma magnitude error proportional to
// |dv| and a 1-sigma pointing error, isotropic about the burn direction.
struct ExecutionError {
  double magnitude_fraction = 0;  // sigma of |dv| / |dv| [-]
  double pointing_rad = 0;        // sigma of the pointing angle [rad]
};
// The 3x3 covariance [m^2/s^2] of the delivered dv about the commanded dv_rtn [m/s], in the
// frame of dv_rtn: magnitude_fraction^2 |dv|^2 along it, pointing^2 |dv|^2 across it.
Matrix3d execution_covariance(const Vector3d& dv, const ExecutionError& e);

struct TradeSpaceOptions {
  std::vector<double> lead_s;  // burn lead times before TCA [s], each > 0
  std::vector<double> dv_mps;  // signed delta-v magnitudes along the direction [m/s], non-zero
  BurnDirection direction;
  PropagationOptions propagation;  // dynamics of the STM (j2 by default)
  // The realistic box of sigma scale factors (spec 3); without one, Pc'_box is Pc'(1, 1) and a
  // warning says so.
  std::optional<RealisticBox> box;
  std::string box_source;
  int box_nodes_kp = 10, box_nodes_ks = 31;  // box sampled on a log grid (2..64 each)
  double t_post = 1e-5;                      // post-remediation threshold (spec 6.1) [-]
  double max_dv_mps = 1.0;                   // largest |dv| a recommendation may use [m/s]
  std::optional<ExecutionError> execution_error;
  // Other events of the same primary: every burn's combined risk 1 - prod(1 - Pc_i).
  std::vector<Conjunction> also;
  // Nodes where the linear relative motion would be off by more than this at the new TCA get
  // their TCA refined on the propagated states [m].
  double tca_refine_error_m = 1.0;
  bool rescreen = true;
  double rescreen_window_s = 86400;  // re-screen the recommended burn over TCA +- this [s]
  double rescreen_miss_m = 5000;     // close approaches under this are listed [m]
};

// One close approach of the manoeuvred primary found by the re-screen.
struct CloseApproach {
  std::string secondary;  // the secondary's name
  Epoch tca;
  double miss_m = 0;      // [m]
  double pc = 0;          // foster, covariances propagated with the STM [-]
  bool is_event = false;  // the approach of the event itself (or of an --also event)
};

struct BurnSolution {
  size_t i_lead = 0, i_dv = 0;  // grid node
  Epoch burn_epoch;
  double lead_s = 0;                   // [s]
  Vector3d dv_rtn = Vector3d::Zero();  // [m/s], the primary's RTN at the burn epoch
  double pc = 0, pc_box = 0;           // post-burn Pc'(1, 1) and its box maximum [-]
  double pc_combined = 0;              // with --also: 1 - prod(1 - Pc'_box,i) [-]
  double miss_m = 0;                   // post-burn miss [m]
  double tca_shift_s = 0;              // new TCA minus the CDM's [s]
  std::vector<CloseApproach> rescreen;
  bool rescreened = false;
};

struct TradeSpace {
  std::vector<double> lead_s, dv_mps;  // axes: rows over lead, columns over dv
  std::string model;                   // "cw", "two-body", "j2"
  std::string direction;               // BurnDirection::label
  double period_s = 0;                 // the primary's orbital period [s]
  double t_post = 1e-5, max_dv_mps = 1;
  std::optional<RealisticBox> box;
  std::string box_source;
  double nominal_pc = 0, nominal_pc_box = 0;  // before any burn [-]
  // Node values, row-major: index i_lead * dv_mps.size() + i_dv.
  std::vector<double> pc, pc_box, miss_m, mahalanobis, plausibility, tca_shift_s;
  std::vector<double> pc_combined;          // with --also: combined risk over every event [-]
  std::vector<uint8_t> geometry_changed;    // the TCA was refined on the propagated states
  std::vector<Vector3d> dv_rtn;             // the burn of each node [m/s]
  std::vector<std::string> also_events;     // the secondaries of the --also events
  std::optional<BurnSolution> recommended;  // smallest |dv| with Pc'_box <= T_post
  std::optional<BurnSolution> deadline;     // the latest burn that still reaches T_post
  std::string summary;                      // one sentence: the burn, or "no feasible burn"
  std::vector<std::string> warnings;

  size_t index(size_t i_lead, size_t i_dv) const { return i_lead * dv_mps.size() + i_dv; }
  // The selection metric of a node: the combined risk with --also, else Pc'_box.
  double selection_pc(size_t i) const { return pc_combined.empty() ? pc_box[i] : pc_combined[i]; }
};

// The trade space of one event. Throws InputError for an empty or bad grid (a lead <= 0, a burn
// before the CDM's creation, a zero dv), a model that does not fit the orbit (cw above e = 0.01),
// a bad box or threshold, or an --also event of another primary.
TradeSpace manoeuvre_trade_space(const Conjunction& event, const TradeSpaceOptions& options);

// The default grid: leads from 0.25 to 5 orbits (never before the CDM's creation), signed |dv|
// log-spaced from 0.1 mm/s to max_dv.
std::vector<double> default_lead_grid(const Conjunction& event, int n = 60);
std::vector<double> default_dv_grid(double max_dv_mps = 1.0, int n_per_sign = 32);

// JSON form: lead_s, dv_mps, pc, pc_box, miss_m (rows over lead, columns over dv), recommended,
// deadline, model, thresholds, warnings (see trade_space.cpp). Non-finite numbers are null.
nlohmann::json to_json(const TradeSpace& t);

}  // namespace apsis::compute
