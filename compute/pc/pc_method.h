// compute/pc/pc_method.h: the one interface every Pc method implements: an encounter in, a value
// with its error bound, bounds or confidence interval out; one at a time or many at once.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "compute/conjunction/conjunction.h"
#include "compute/conjunction/encounter.h"
#include "compute/core/types.h"
#include "compute/pc/pc_result.h"
#include "compute/time/epoch.h"

namespace apsis::compute {

// One encounter as the methods see it.
struct PcInput {
  EncounterPlane plane;  // projected miss [m] and combined position covariance [m^2]
  double hbr = 0;        // combined hard-body radius [m]
  // The full event, for methods that need more than the plane (3-D Nc, Monte Carlo).
  bool has_states = false;
  Vector3d r1 = Vector3d::Zero(), v1 = Vector3d::Zero();  // primary, inertial [m, m/s]
  Vector3d r2 = Vector3d::Zero(), v2 = Vector3d::Zero();  // secondary
  Matrix6d c1 = Matrix6d::Zero(), c2 = Matrix6d::Zero();  // inertial 6x6 [m^2, m^2/s, m^2/s^2]
  Epoch tca;
};

// The input of a whole event (states included).
PcInput pc_input(const Conjunction& c, const Encounter& e);
// A plane-only input (the 2-D methods need no more): principal-axis form of Orekit's cases.
PcInput pc_input_principal(double xm, double ym, double sigma_x, double sigma_y, double hbr);

struct PcOptions {
  int64_t samples = 0;       // Monte Carlo trials; 0 = the method's default
  uint64_t seed = 20261214;  // every random draw is seeded; same seed, same result
  int threads = 0;           // worker threads for Monte Carlo; 0 = every core
  int order = 0;             // quadrature order (elrod); 0 = the method's default
  // An estimate of the Pc for the Monte Carlo sample-size rules; 0 = the method takes the 2-D
  // Pc. Set it from the 3-D Nc on slow encounters, where the 2-D Pc understates the risk and
  // would send the trial count to its cap [-].
  double pc_hint = 0;
};

class PcMethod {
 public:
  virtual ~PcMethod() = default;
  virtual std::string name() const = 0;         // "foster"
  virtual std::string description() const = 0;  // one line for --help, JSON and the briefing
  // True for methods that need PcInput::has_states (3-D Nc, Monte Carlo).
  virtual bool needs_states() const { return false; }
  virtual PcResult compute(const PcInput& in, const PcOptions& opt = {}) const = 0;
  // Many encounters at once; the default loops, methods that vectorise override it.
  virtual std::vector<PcResult> compute_batch(std::span<const PcInput> in,
                                              const PcOptions& opt = {}) const;
};

// A method that is one function of the encounter (Orekit's AbstractShortTermEncounter2DPOCMethod):
// the name, the description and the function are all a method is, so the 2-D methods (and the
// 3-D and Monte Carlo ones, which take the whole event) are instances of this one class rather
// than one adapter class each. A method with its own batch path derives from it and overrides
// compute_batch.
class FunctionPcMethod : public PcMethod {
 public:
  using EventFunction = std::function<PcResult(const PcInput& in, const PcOptions& opt)>;
  // The 2-D methods: the encounter plane [m, m^2] and the hard-body radius [m].
  using PlaneFunction = std::function<PcResult(const EncounterPlane& plane, double hbr_m)>;

  // A 2-D method: compute() calls plane_pc(in.plane, in.hbr); PcOptions are not used.
  FunctionPcMethod(std::string name, std::string description, PlaneFunction plane_pc);
  // A method of the whole event (needs_states() is true): compute() calls event_pc(in, opt).
  FunctionPcMethod(std::string name, std::string description, EventFunction event_pc,
                   bool needs_states);

  std::string name() const override { return name_; }
  std::string description() const override { return description_; }
  bool needs_states() const override { return needs_states_; }
  PcResult compute(const PcInput& in, const PcOptions& opt = {}) const override {
    return compute_(in, opt);
  }

 private:
  std::string name_, description_;
  EventFunction compute_;
  bool needs_states_ = false;
};

// Every method, in the order apsis reports them (foster first).
const std::vector<const PcMethod*>& pc_methods();
// The method of that name, or nullptr.
const PcMethod* find_pc_method(std::string_view name);

}  // namespace apsis::compute
