// compute/compute.h: the rooms of the compute layer (apsis_compute: Eigen, Boost.Math, nothing
// graphical). Include the topic headers you need; this list is the map.
#pragma once
#include "compute/assessment/assessment.h"        // one event assessed: Pc, verdict, JSON
#include "compute/casi/casi.h"                    // CASI: simulated events per regime
#include "compute/casi/series.h"                  // CASI: CDM series with k_true
#include "compute/casi/study.h"                   // CASI: study files (TOML distributions)
#include "compute/ccsds/cdm.h"                    // CDM data model (SI units)
#include "compute/ccsds/cdm_reader.h"             // CDM KVN/XML reader
#include "compute/ccsds/cdm_writer.h"             // CDM KVN/XML writer
#include "compute/ccsds/units.h"                  // CDM unit syntax and SI conversion
#include "compute/conjunction/conjunction.h"      // the event: states, covariances, HBR
#include "compute/conjunction/covariance_repair.h"  // CARA eigenvalue clipping
#include "compute/conjunction/encounter.h"        // encounter-plane geometry
#include "compute/core/atomic_file.h"             // write outputs through a rename
#include "compute/core/constants.h"               // physical constants
#include "compute/core/input_error.h"             // apsis::InputError
#include "compute/core/types.h"                   // Eigen typedefs
#include "compute/frames/earth_rotation.h"        // ITRF -> inertial
#include "compute/frames/rtn.h"                   // RTN frame, covariance rotation
#include "compute/frames/sun.h"                   // Sun direction (lighting)
#include "compute/pc/foster.h"                    // 2-D Pc, adaptive reference
#include "compute/pc/pc_result.h"                 // what every Pc method returns
#include "compute/propagate/equinoctial.h"        // equinoctial elements <-> Cartesian
#include "compute/propagate/kepler_elements.h"    // orbital elements -> Cartesian
#include "compute/propagate/two_body.h"           // Kepler propagation
#include "compute/realism/mahalanobis_samples.h"  // M^2 from CDM series or residual CSV
#include "compute/realism/scale_interval.h"       // KS/CvM/AD interval [k_min, k_max]
#include "compute/stats/goodness_of_fit.h"        // KS, CvM, AD statistics; chi-square
#include "compute/stats/kolmogorov.h"             // exact Kolmogorov distribution
#include "compute/scaling/dilution.h"             // CARA dilution flag (PcDilution, D3)
#include "compute/scaling/kp_ks_map.h"            // scaled-Pc Kp-Ks map, D1/D2/D4, box
#include "compute/scaling/scaled_encounter.h"     // Pc(Kp, Ks) with separate covariances
#include "compute/stats/normal.h"                 // normal tails in log form
#include "compute/time/epoch.h"                   // UTC epochs
