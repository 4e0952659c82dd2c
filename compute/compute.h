// compute/compute.h: the rooms of the compute layer (apsis_compute: Eigen, Boost.Math, nothing
// graphical). Include the topic headers you need; this list is the map.
#pragma once
#include "compute/assessment/assessment.h"             // one event assessed: Pc, verdict, JSON
#include "compute/assessment/collision_consequence.h"  // NASA breakup model: fragments
#include "compute/assessment/od_quality.h"             // CARA's OD quality checks of a CDM
#include "compute/assessment/usage_checks.h"           // CARA's 2-D Pc usage checks, method advice
#include "compute/casi/casi.h"                         // CASI: simulated events per regime
#include "compute/casi/series.h"                       // CASI: CDM series with k_true
#include "compute/casi/study.h"                        // CASI: study files (TOML distributions)
#include "compute/ccsds/cdm.h"                         // CDM data model (SI units)
#include "compute/ccsds/cdm_fields.h"         // the CDM lexers' fields (internal to the reader)
#include "compute/ccsds/cdm_inbox.h"          // which files of a folder are CDMs
#include "compute/ccsds/cdm_reader.h"         // CDM KVN/XML reader
#include "compute/ccsds/cdm_writer.h"         // CDM KVN/XML writer
#include "compute/ccsds/units.h"              // CDM unit syntax and SI conversion
#include "compute/conjunction/conjunction.h"  // the event: states, covariances, HBR
#include "compute/conjunction/coppola.h"      // Coppola (2012) time bounds of an encounter
#include "compute/conjunction/covariance_repair.h"  // CARA eigenvalue clipping
#include "compute/conjunction/encounter.h"          // encounter-plane geometry
#include "compute/core/atomic_file.h"               // write outputs through a rename
#include "compute/core/constants.h"                 // physical constants
#include "compute/core/covariance_bounds.h"         // the largest sigmas a covariance may have
#include "compute/core/hard_body_radius.h"          // the largest hard-body radius accepted
#include "compute/core/input_error.h"               // apsis::InputError
#include "compute/core/number_format.h"             // numbers as people read them (one formatter)
#include "compute/core/read_file.h"                 // read an input file whole, regular files only
#include "compute/core/toml_fields.h"               // TOML field readers with FILE:LINE errors
#include "compute/core/types.h"                     // Eigen typedefs
#include "compute/core/utf8_text.h"                 // input text as UTF-8 (U+FFFD and a warning)
#include "compute/decision/decision.h"      // the decision: verdict, reasons, scaled Pc, JSON
#include "compute/frames/earth_rotation.h"  // ITRF -> inertial
#include "compute/frames/rtn.h"             // RTN frame, covariance rotation
#include "compute/frames/sun.h"             // Sun direction (lighting)
#include "compute/history/event_history.h"  // CDMs grouped by event, the Pc trend
#include "compute/history/event_key.h"      // event ids, shard hash, the grouping rule
#include "compute/manoeuvre/trade_space.h"  // burn trade space, recommended burn, re-screen
#include "compute/mav/acceptance.h"         // MAV study acceptance criteria (uq-mav 4.11)
#include "compute/mav/aero.h"               // MAV-lite aerodynamics (spec 4.3)
#include "compute/mav/atmosphere.h"         // Mars atmosphere and wind (MAV-lite)
#include "compute/mav/constants.h"          // Mars and launch-site constants
#include "compute/mav/gravity.h"            // Mars point mass + J2 gravity
#include "compute/mav/guidance.h"           // MAV-lite guidance and cutoffs
#include "compute/mav/inputs.h"             // the 28 uncertain inputs of MAV-lite
#include "compute/mav/mav_uq.h"             // MAV-lite as a UQ model
#include "compute/mav/model.h"              // the MAV-lite Mars ascent model
#include "compute/mav/study.h"              // a MAV-lite study file (TOML)
#include "compute/mav/vehicle.h"            // the MAV-lite vehicle: stages, thrust, LITVC
#include "compute/numerics/log_peak.h"      // the peak of a log-integrand and its widths
#include "compute/numerics/quadrature.h"    // adaptive Gauss-Kronrod quadrature
#include "compute/numerics/vector_math.h"   // exp, erfc, sin, cos over arrays (libmvec)
#include "compute/pc/alfano2005.h"          // 2-D Pc, Alfano's series (Orekit)
#include "compute/pc/alfriend1999.h"        // 2-D Pc, Alfriend's small-disk approximation
#include "compute/pc/chan1997.h"            // 2-D Pc, Chan's series (Orekit)
#include "compute/pc/elrod.h"               // 2-D Pc, Gauss-Chebyshev (CARA's PcCircle)
#include "compute/pc/foster.h"              // 2-D Pc, adaptive reference
#include "compute/pc/foster_rules.h"        // the fixed rules shared by foster and its batch forms
#include "compute/pc/hall3d.h"              // 3-D Nc, Hall 2021 (CARA's Pc3D_Hall)
#include "compute/pc/hall3d_elements.h"     // equinoctial elements of the 3-D Nc
#include "compute/pc/laas2015.h"            // 2-D Pc, Serra et al. positive series with bounds
#include "compute/pc/lebedev.h"             // the 5810-point Lebedev rule on the sphere
#include "compute/pc/monte_carlo.h"         // Monte Carlo Pc: linear, two-body, importance
#include "compute/pc/patera2005.h"          // 2-D Pc, Patera's contour integral (Orekit)
#include "compute/pc/pc_method.h"           // the one interface of every Pc method
#include "compute/pc/pc_methods.h"          // the factories of the Pc methods
#include "compute/pc/pc_result.h"           // what every Pc method returns
#include "compute/pc/plausibility.h"        // plausibility of collision exp(-m^2/2)
#include "compute/pc/principal_plane.h"     // encounter plane in principal axes
#include "compute/pc/square.h"              // 2-D Pc over the equal-area square
#include "compute/propagate/clohessy_wiltshire.h"  // Clohessy-Wiltshire closed form, RTN
#include "compute/propagate/equinoctial.h"         // equinoctial elements <-> Cartesian
#include "compute/propagate/kepler_elements.h"     // orbital elements -> Cartesian
#include "compute/propagate/kepler_orbit.h"        // fast Kepler motion for Monte Carlo trials
#include "compute/propagate/numerical.h"           // two-body + J2 propagator, STM, burn points
#include "compute/propagate/two_body.h"            // Kepler propagation
#include "compute/realism/mahalanobis_samples.h"   // M^2 from CDM series or residual CSV
#include "compute/realism/realistic_box.h"         // the realistic Kp-Ks box from realism
#include "compute/realism/scale_interval.h"        // KS/CvM/AD interval [k_min, k_max]
#include "compute/scaling/dilution.h"              // CARA dilution flag (PcDilution, D3)
#include "compute/scaling/kp_ks_map.h"             // scaled-Pc Kp-Ks map, D1/D2/D4, box
#include "compute/scaling/pc_gradient.h"           // 2-D Pc and its gradient in Kp, Ks
#include "compute/scaling/scaled_encounter.h"      // Pc(Kp, Ks) with separate covariances
#include "compute/stats/goodness_of_fit.h"         // KS, CvM, AD statistics; chi-square
#include "compute/stats/kolmogorov.h"              // exact Kolmogorov distribution
#include "compute/stats/normal.h"                  // normal tails in log form
#include "compute/stats/random.h"                  // seeded random streams of the Monte Carlo
#include "compute/time/epoch.h"                    // UTC epochs
#include "compute/uq/analysis.h"                   // the study analysis of one Monte Carlo sample
#include "compute/uq/cart.h"                       // CART classification tree (entropy)
#include "compute/uq/design.h"          // sampling designs: LHS, Monte Carlo, pick-freeze
#include "compute/uq/design_io.h"       // UQ designs and outputs as CSV / JSON
#include "compute/uq/distribution.h"    // marginal distributions of uncertain inputs
#include "compute/uq/empirical.h"       // CDFs, percentiles, bootstrap bands
#include "compute/uq/filtering.h"       // Monte Carlo filtering with KS tests
#include "compute/uq/germ.h"            // the germ of an input in a polynomial chaos
#include "compute/uq/ks2.h"             // two-sample Kolmogorov-Smirnov test
#include "compute/uq/model.h"           // what the UQ methods need of a model
#include "compute/uq/pce.h"             // polynomial chaos by least squares, LOO, Sobol
#include "compute/uq/runner.h"          // evaluates a model on every design row
#include "compute/uq/sample_csv.h"      // a Monte Carlo sample as CSV (runs.csv)
#include "compute/uq/sobol.h"           // pick-freeze Sobol indices with bootstrap
#include "compute/uq/test_functions.h"  // analytic UQ test functions (Ishigami, ...)
#include "compute/uq/trend.h"           // linear trends and requirement solves
