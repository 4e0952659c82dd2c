// `apsis pc EVENT [--hbr M] [--json]`: the geometry and Pc of one event.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"

namespace apsis::cli {

std::function<int()> add_pc_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("pc", "collision probability and encounter geometry of one event");
  auto opt = std::make_shared<EventOptions>();
  auto json = std::make_shared<bool>(false);
  opt->add_to(*sub, true);
  sub->add_flag("--json", *json, "print the result as JSON (the contract between stages)");
  sub->footer("Example: apsis pc data/events/default.cdm --json");
  return [opt, json]() {
    const compute::Assessment a = compute::assess(opt->load(), opt->thresholds());
    const nlohmann::json j = compute::to_json(a);
    if (*json) {
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    const auto& c = a.conjunction;
    const auto& e = a.encounter;
    std::printf("%s vs %s, TCA %s UTC\n", c.primary.name.c_str(), c.secondary.name.c_str(),
                c.tca.iso(3).c_str());
    std::printf("  miss distance     %12.1f m  (R %.1f, T %.1f, N %.1f m)\n", e.miss_distance_m,
                e.miss_rtn.x(), e.miss_rtn.y(), e.miss_rtn.z());
    std::printf("  relative speed    %12.1f m/s\n", e.relative_speed_mps);
    std::printf("  hard-body radius  %12.2f m  (%s)\n", c.hbr_m, c.hbr_source.c_str());
    std::printf("  Mahalanobis dist. %12.3f\n", e.mahalanobis);
    for (const auto& [name, r] : a.pc) {
      std::printf("  Pc (%s)%*s %12.4e  (log10 %.3f)\n", name.c_str(),
                  static_cast<int>(11 - name.size()), "", r.pc, r.log10_pc);
    }
    std::printf("  verdict           %12s  (yellow >= %.0e, red >= %.0e)\n",
                compute::verdict_name(a.verdict), a.thresholds.yellow, a.thresholds.red);
    for (const auto& w : a.warnings) std::printf("  warning: %s\n", w.c_str());
    return 0;
  };
}

}  // namespace apsis::cli
