// `apsis decide EVENT [--history CDM...|DIR] [--json] [-o FILE]`: the whole decision of one event
// (compute/decision): the assessment, the scaled Pc, the realism of its history, the trend and
// the verdict with its reasons. --json prints the object `apsis brief --decision` lays out.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "compute/core/atomic_file.h"

namespace apsis::cli {

namespace {
struct DecideArgs {
  EventOptions event;
  MethodOptions methods;
  std::vector<std::string> history;
  MassOptions masses;
  bool json = false;
  std::string out;
};
}  // namespace

std::function<int()> add_decide_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "decide", "decide one event: verdict with its reasons, scaled Pc, realism, trend (JSON)");
  auto a = std::make_shared<DecideArgs>();
  a->event.add_to(*sub, true);
  a->methods.add_to(*sub, "fast");
  a->masses.add_to(*sub);
  sub->add_option("--history", a->history,
                  "the event's CDM history (files, or a folder of them): realism, box and trend");
  sub->add_flag("--json", a->json,
                "print the decision as JSON (schema: compute/decision/decision.schema.json)");
  sub->add_option("-o,--output", a->out, "write the JSON to this file instead (atomically)");
  sub->footer(
      "Example: apsis decide data/events/default.cdm --json > out/default.json\n"
      "         apsis brief --decision out/default.json -o out/brief.pdf");
  return [a]() {
    const compute::Decision d = decide_event(a->event, a->methods, a->history, a->masses);
    // Bytes of the CDM's text that are not UTF-8 become U+FFFD: the JSON is always valid UTF-8.
    const std::string text =
        compute::to_json(d).dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    if (!a->out.empty()) {
      write_file_atomically(a->out, text);
      std::printf("%s\n", a->out.c_str());
      return 0;
    }
    if (a->json) {
      std::fwrite(text.data(), 1, text.size(), stdout);
      return 0;
    }
    const compute::Assessment& as = d.assessment;
    std::printf("%s vs %s, TCA %s UTC\n", as.conjunction.primary.name.c_str(),
                as.conjunction.secondary.name.c_str(), as.conjunction.tca.iso(3).c_str());
    std::printf("verdict: %s (nominal %s, decided on %s)\n", compute::verdict_name(d.verdict),
                compute::verdict_name(d.nominal_verdict), as.decision_method.c_str());
    for (const auto& r : d.reasons) std::printf("  - %s\n", r.text.c_str());
    for (const auto& w : d.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    return 0;
  };
}

}  // namespace apsis::cli
