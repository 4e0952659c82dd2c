// `apsis pc EVENT [--method NAME|all] [--hbr M] [--json]`: the geometry, the Pc by one or more
// methods, the usage checks and the recommended method of one event.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"

namespace apsis::cli {

namespace {
struct PcArgs {
  EventOptions event;
  MethodOptions methods;
  bool json = false;
};
}  // namespace

std::function<int()> add_pc_command(CLI::App& app) {
  CLI::App* sub =
      app.add_subcommand("pc", "collision probability and encounter geometry of one event");
  auto a = std::make_shared<PcArgs>();
  a->event.add_to(*sub, true);
  a->methods.add_to(*sub, "foster");
  sub->add_flag("--json", a->json, "print the result as JSON (the contract between stages)");
  sub->footer(
      "Examples: apsis pc data/events/default.cdm --json\n"
      "          apsis pc data/events/default.cdm --method all --seed 7");
  return [a]() {
    const compute::Assessment as =
        compute::assess(a->event.load(), a->event.thresholds(), a->methods.assess_options());
    if (a->json) {
      std::printf("%s\n", compute::to_json(as).dump(2).c_str());
      return 0;
    }
    const auto& c = as.conjunction;
    const auto& e = as.encounter;
    std::printf("%s vs %s, TCA %s UTC\n", c.primary.name.c_str(), c.secondary.name.c_str(),
                c.tca.iso(3).c_str());
    std::printf("  miss distance     %12.1f m  (R %.1f, T %.1f, N %.1f m)\n", e.miss_distance_m,
                e.miss_rtn.x(), e.miss_rtn.y(), e.miss_rtn.z());
    std::printf("  relative speed    %12.4g m/s\n", e.relative_speed_mps);
    std::printf("  hard-body radius  %12.2f m  (%s)\n", c.hbr_m, c.hbr_source.c_str());
    std::printf("  Mahalanobis dist. %12.3f\n", e.mahalanobis);
    for (const std::string& name : as.methods) {
      const compute::PcResult& r = as.pc.at(name);
      std::printf("  %-16s %12.4e", name.c_str(), r.pc);
      if (r.interval)
        std::printf("  [%.4e, %.4e] %s", r.interval->lo, r.interval->hi, r.interval->kind.c_str());
      if (r.lower_bound || r.upper_bound) {
        char lo[32] = "-", hi[32] = "-";
        if (r.lower_bound) std::snprintf(lo, sizeof lo, "%.4e", *r.lower_bound);
        if (r.upper_bound) std::snprintf(hi, sizeof hi, "%.4e", *r.upper_bound);
        std::printf("  bounds [%s, %s]", lo, hi);
      }
      std::printf("\n");
    }
    for (const auto& f : as.usage.flags) {
      if (f.raised) std::printf("  flag %-22s %s\n", f.name.c_str(), f.note.c_str());
    }
    std::printf("  recommended       %12s  (%s)\n", as.usage.recommended_method.c_str(),
                as.usage.reason.c_str());
    std::printf("  verdict           %12s  on %s (yellow >= %.0e, red >= %.0e)\n",
                compute::verdict_name(as.verdict), as.decision_method.c_str(), as.thresholds.yellow,
                as.thresholds.red);
    for (const auto& w : as.warnings) std::printf("  warning: %s\n", w.c_str());
    return 0;
  };
}

}  // namespace apsis::cli
