// render/views/encounter_view.h: the "encounter" view, the close-up at TCA in the primary's
// RTN frame (metres, origin at the primary): both objects' 1- and 3-sigma position ellipsoids
// (translucent, depth-sorted), the objects' models enlarged by a stated factor, the miss vector
// (primary to secondary), the relative velocity (secondary's minus primary's, drawn from the
// secondary), the combined hard-body sphere at the primary, the encounter plane (normal to the
// relative velocity) as a faint disk, the primary's R, T, N axes and a scale bar. The text
// (axis names, the bar's length, the model scale) comes back as labels for the report layer.
#pragma once
#include <Eigen/Dense>
#include <string>

#include "compute/conjunction/conjunction.h"
#include "compute/propagate/two_body.h"
#include "render/context/gl_context.h"
#include "render/views/view.h"

namespace apsis::render {

struct EncounterViewInput {
  compute::CartesianState primary, secondary;  // inertial states at TCA [m, m/s]
  // Position covariances, inertial [m^2].
  Eigen::Matrix3d primary_cov = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d secondary_cov = Eigen::Matrix3d::Identity();
  double hbr_m = 0;                            // combined hard-body radius [m]
  std::string primary_type, secondary_type;    // the CDM's OBJECT_TYPE
  std::string primary_model, secondary_model;  // model files; empty: bundled, by type
};

EncounterViewInput encounter_input(const compute::Conjunction& c);

// Renders off screen; deterministic for the same input on the same machine. Throws
// apsis::InputError when a model file cannot be read, std::runtime_error without GL.
ViewResult render_encounter_view(GlContext& context, const EncounterViewInput& input,
                                 const ViewOptions& options = {});

}  // namespace apsis::render
