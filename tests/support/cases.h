// tests/support/cases.h: reading the reference cases of ../shared/reference/*.json into apsis
// types, and the comparisons every Pc test uses.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>

#include "compute/conjunction/encounter.h"
#include "compute/core/types.h"
#include "compute/pc/pc_method.h"

namespace apsis::test {

inline compute::Vector3d vec3(const nlohmann::json& j, double scale = 1.0) {
  return compute::Vector3d(j[0], j[1], j[2]) * scale;
}

// The top-left N x N block of a JSON matrix (a 3x3 from a 6x6 case too).
template <int N>
Eigen::Matrix<double, N, N> json_matrix(const nlohmann::json& j) {
  Eigen::Matrix<double, N, N> m;
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k) m(i, k) = j[i][k];
  return m;
}
inline compute::Matrix3d mat3(const nlohmann::json& j) { return json_matrix<3>(j); }
inline compute::Matrix6d mat6(const nlohmann::json& j) { return json_matrix<6>(j); }

// |a - b| / |b| (|a| when b = 0).
inline double rel(double a, double b) {
  return b == 0 ? std::fabs(a) : std::fabs(a - b) / std::fabs(b);
}

// The encounter of a pc_cara.json case from its inertial states and covariances.
inline compute::Encounter encounter_of(const nlohmann::json& c) {
  return compute::make_encounter(vec3(c["r1"]), vec3(c["v1"]), mat3(c["C1"]), vec3(c["r2"]),
                                 vec3(c["v2"]), mat3(c["C2"]), c["hbr"]);
}

// CARA's PcCircle keeps the whole |r2 - r1| as the in-plane miss (along the projected
// direction) instead of projecting it: this plane reproduces its "as given" numbers.
inline compute::EncounterPlane cara_as_given(const compute::Encounter& e) {
  compute::EncounterPlane p = e.plane;
  if (e.miss_projected_m > 0) p.miss *= e.miss_distance_m / e.miss_projected_m;
  return p;
}

// A PcInput from a pc_cara.json case with 6x6 covariances (states, covariances, HBR); the plane
// (projected miss) when the relative velocity allows one.
inline compute::PcInput pc_input_from_case(const nlohmann::json& c) {
  compute::PcInput in;
  in.has_states = true;
  in.r1 = vec3(c["r1"]);
  in.v1 = vec3(c["v1"]);
  in.r2 = vec3(c["r2"]);
  in.v2 = vec3(c["v2"]);
  in.c1 = mat6(c["C1"]);
  in.c2 = mat6(c["C2"]);
  in.hbr = c["hbr"];
  if ((in.v2 - in.v1).norm() > 1e-6) {
    in.plane = compute::make_encounter(in.r1, in.v1, in.c1.topLeftCorner<3, 3>(), in.r2, in.v2,
                                       in.c2.topLeftCorner<3, 3>(), in.hbr)
                   .plane;
  }
  return in;
}

}  // namespace apsis::test
