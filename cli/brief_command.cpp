// `apsis brief EVENT -o OUT.pdf [--template DIR]`: the one-page decision briefing.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "compute/core/atomic_file.h"
#include "report/brief/brief.h"

namespace apsis::cli {

namespace {
struct BriefArgs {
  EventOptions event;
  MethodOptions methods;
  std::string out;
  std::string template_dir;
  std::vector<std::string> history;
};
}  // namespace

std::function<int()> add_brief_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("brief", "write the decision briefing of one event as PDF");
  auto a = std::make_shared<BriefArgs>();
  a->event.add_to(*sub, true);
  a->methods.add_to(*sub, "all");
  sub->add_option("-o,--output", a->out, "output PDF file")->required();
  sub->add_option("--template", a->template_dir,
                  "template folder holding brief.md (default: the bundled templates/brief)");
  sub->add_option("--history", a->history,
                  "the event's earlier CDMs (or a folder of them): the second page gains the KS "
                  "realism test, the realistic box and the trend");
  sub->footer("Example: apsis brief data/events/default.cdm -o out/brief.pdf\n"
              "         apsis brief data/events/casi/series-leo/leo000000/leo000000_018.cdm "
              "--history data/events/casi/series-leo/leo000000 -o out/series.pdf");
  return [a]() {
    const compute::Assessment as =
        compute::assess(a->event.load(), a->event.thresholds(), a->methods.assess_options());
    report::BriefOptions bo;
    bo.template_dir = a->template_dir;
    if (!a->history.empty()) {
      bo.history = load_cdms(a->history, a->event.hbr_m, a->event.lenient_units, false);
    }
    const report::Brief b = report::make_brief(as, bo);
    for (const auto& w : b.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    write_file_atomically(a->out, b.pdf);
    std::printf("%s\n", a->out.c_str());
    return 0;
  };
}

}  // namespace apsis::cli
