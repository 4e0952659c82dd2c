#include "compute/pc/pc_method.h"

#include <utility>

#include "compute/pc/pc_methods.h"

namespace apsis::compute {

PcInput pc_input(const Conjunction& c, const Encounter& e) {
  PcInput in;
  in.plane = e.plane;
  in.hbr = c.hbr_m;
  in.has_states = true;
  in.r1 = c.primary.r_eci;
  in.v1 = c.primary.v_eci;
  in.r2 = c.secondary.r_eci;
  in.v2 = c.secondary.v_eci;
  in.c1 = c.primary.cov_eci;
  in.c2 = c.secondary.cov_eci;
  in.tca = c.tca;
  return in;
}

PcInput pc_input_principal(double xm, double ym, double sx, double sy, double hbr) {
  PcInput in;
  in.plane.miss = Vector2d(xm, ym);
  in.plane.cov = Vector2d(sx * sx, sy * sy).asDiagonal();
  in.plane.axes.row(0) = Vector3d::UnitX().transpose();
  in.plane.axes.row(1) = Vector3d::UnitY().transpose();
  in.hbr = hbr;
  return in;
}

FunctionPcMethod::FunctionPcMethod(std::string name, std::string description,
                                   PlaneFunction plane_pc)
    : name_(std::move(name)),
      description_(std::move(description)),
      compute_([f = std::move(plane_pc)](const PcInput& in, const PcOptions&) {
        return f(in.plane, in.hbr);
      }) {}

FunctionPcMethod::FunctionPcMethod(std::string name, std::string description,
                                   EventFunction event_pc, bool needs_states)
    : name_(std::move(name)),
      description_(std::move(description)),
      compute_(std::move(event_pc)),
      needs_states_(needs_states) {}

std::vector<PcResult> PcMethod::compute_batch(std::span<const PcInput> in,
                                              const PcOptions& opt) const {
  std::vector<PcResult> out;
  out.reserve(in.size());
  for (const PcInput& i : in) out.push_back(compute(i, opt));
  return out;
}

const std::vector<const PcMethod*>& pc_methods() {
  static const std::vector<std::unique_ptr<PcMethod>> owned = [] {
    std::vector<std::unique_ptr<PcMethod>> v;
    for (auto* make :
         {make_foster_method, make_elrod_method, make_alfano2005_method, make_chan1997_method,
          make_patera2005_method, make_laas2015_method, make_alfriend1999_method,
          make_alfriend1999max_method, make_square_method, make_hall3d_method, make_mc_method,
          make_mc_twobody_method, make_mc_importance_method, make_plausibility_method}) {
      if (auto m = make()) v.push_back(std::move(m));
    }
    return v;
  }();
  static const std::vector<const PcMethod*> view = [] {
    std::vector<const PcMethod*> v;
    for (const auto& m : owned) v.push_back(m.get());
    return v;
  }();
  return view;
}

const PcMethod* find_pc_method(std::string_view name) {
  for (const PcMethod* m : pc_methods()) {
    if (m->name() == name) return m;
  }
  return nullptr;
}

}  // namespace apsis::compute
