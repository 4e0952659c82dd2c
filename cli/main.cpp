// cli/main.cpp: the `apsis` command. Thin: parses arguments, calls the layers, maps errors to
// exit codes (0 done, 2 bad input, 1 internal error).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"

#ifndef APSIS_VERSION
#define APSIS_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  // Ctrl-C or a kill while an output is being written leaves no *.tmp-<pid> file behind.
  apsis::remove_temporaries_on_signals();
  CLI::App app{
      "apsis: conjunction assessment briefings (Pc, geometry, 3-D views, PDF) and the MAV "
      "uncertainty study"};
  app.set_version_flag("--version", std::string("apsis ") + APSIS_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 done, 2 bad input (the message names file, line and keyword), "
      "1 internal error.");
  const auto run_pc = apsis::cli::add_pc_command(app);
  const auto run_render = apsis::cli::add_render_command(app);
  const auto run_decide = apsis::cli::add_decide_command(app);
  const auto run_brief = apsis::cli::add_brief_command(app);
  const auto run_casi = apsis::cli::add_casi_command(app);
  const auto run_dilution = apsis::cli::add_dilution_command(app);
  const auto run_realism = apsis::cli::add_realism_command(app);
  const auto run_history = apsis::cli::add_history_command(app);
  const auto run_mav = apsis::cli::add_mav_command(app);
  const auto run_manoeuvre = apsis::cli::add_manoeuvre_command(app);
  const auto run_nightly = apsis::cli::add_nightly_command(app);
  const auto run_nightly_summary = apsis::cli::add_nightly_summary_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    const std::string name = app.get_subcommands().front()->get_name();
    if (name == "pc") return run_pc();
    if (name == "render") return run_render();
    if (name == "decide") return run_decide();
    if (name == "brief") return run_brief();
    if (name == "casi") return run_casi();
    if (name == "dilution") return run_dilution();
    if (name == "realism") return run_realism();
    if (name == "history") return run_history();
    if (name == "mav") return run_mav();
    if (name == "manoeuvre") return run_manoeuvre();
    if (name == "nightly") return run_nightly();
    if (name == "nightly-summary") return run_nightly_summary();
    return 1;
  } catch (const apsis::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apsis: internal error: %s\n", e.what());
    return 1;
  }
}
