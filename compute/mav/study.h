// compute/mav/study.h: a MAV-lite uncertainty study: the 28 inputs' distributions (the spec's
// table unless the study changes them), the model options, the designs' sizes and seeds, and
// what the analysis reports (outputs, behavioural predicates, requirements, tree and PCE).
//
// Study file (TOML; every key optional, defaults are those of the bundled data/mav/study.toml):
//
//   samples   = 10000      # LHS runs for UQ, filtering, the tree, trend fits and the PCE
//   seed      = 2027
//   lhs       = "random"   # random | centred (midpoint) Latin hypercube
//   sobol_n   = 315        # pick-freeze base size: N (k + 2) runs
//   bootstrap = 1000       # resamples for CDF/percentile bands and Sobol intervals
//   outputs   = ["periapsis_alt", "apoapsis_alt", "inclination", "litvc_propellant"]
//
//   [target]               # the orbit guidance aims at
//   altitude_km = 475
//   inclination_deg = 93
//
//   [inputs]               # any of the 28 inputs: its distribution (inputs cannot be fixed)
//   att_roll = { distribution = "normal", mean = 0, sd = 0.3 }
//   K        = { distribution = "uniform", min = 1.8, max = 2.2 }
//   k_rho    = { distribution = "lognormal", mean = 1, sd = 0.1 }       # of the variable
//   dT       = { distribution = "truncated_normal", mean = 0, sd = 5, min = -10, max = 10 }
//   w_E      = { distribution = "triangular", min = -15, mode = 0, max = 15 }
//
//   [[predicate]]          # behavioural: every listed output inside [min, max], status 0
//   name = "orbit"
//   description = "periapsis and apoapsis within 25 km of the target"
//   periapsis_alt = { min = 450, max = 500 }
//   apoapsis_alt  = { min = 450, max = 500 }
//
//   [[requirement]]        # the trend-line solve: how well must `input` be known?
//   input = "att_pitch"
//   output = "apoapsis_alt"
//   min = 450
//   max = 500
//
//   [tree]                 # CART on the first predicate
//   max_depth = 3
//   min_leaf_fraction = 0.01
//
//   [pce]
//   degree = 3
//   interaction = 2
//
// Errors are InputError "FILE:LINE: KEY: message".
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "compute/mav/model.h"
#include "compute/uq/analysis.h"
#include "compute/uq/distribution.h"

namespace apsis::compute {

struct MavStudy {
  int64_t samples = 10000;
  uint64_t seed = 2027;
  bool centred_lhs = false;
  int64_t sobol_n = 315;
  MavOptions model;
  std::vector<Distribution> inputs;  // one per mav_input_variables(), same order
  UqAnalysisSettings analysis;       // outputs, predicates, requirements, tree, PCE, bootstrap
  std::string source;                // the study file ("" for the built-in default)
};

// The spec's distributions of the 28 inputs (uq-mav.md 4.9), in mav_input_variables() order.
std::vector<Distribution> mav_default_distributions();

// The built-in study (the same as the bundled data/mav/study.toml).
MavStudy default_mav_study();

// Largest study file apsis reads [bytes]; a study is a few dozen lines.
inline constexpr size_t kMaxMavStudyBytes = 1u << 20;

// Reads a study file over the defaults.
MavStudy read_mav_study(const std::string& path);

// The same from the file's text; `source` names it in messages and in MavStudy::source.
MavStudy parse_mav_study(std::string_view text, const std::string& source);

// A run status (MavStatus) in words for tables and JSON: "propellant exhausted in burn 2", ...
const char* mav_status_name(int status);

// Index of an output or input by name; -1 when unknown.
int mav_output_index(const std::string& name);
int mav_input_index(const std::string& name);

}  // namespace apsis::compute
