// cli/commands.h: the subcommands of `apsis`; each registers its options on the CLI11 app and
// runs with them. Errors propagate as exceptions: main maps InputError to exit 2.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "compute/assessment/assessment.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/decision/decision.h"
#include "compute/pc/pc_method.h"

namespace apsis::cli {

// Options every event-reading subcommand shares.
struct EventOptions {
  std::string path;
  std::optional<double> hbr_m;
  bool lenient_units = false;
  double yellow = 1e-7, red = 1e-4, post = 1e-5;
  std::optional<double> screen;  // defaults to post

  // event_required false: EVENT may be left out (brief --decision FILE needs none).
  void add_to(CLI::App& app, bool thresholds, bool event_required = true);
  compute::Conjunction load() const;  // reads the CDM and builds the event
  compute::Thresholds thresholds() const;
};

// Options choosing and tuning the Pc methods.
struct MethodOptions {
  std::vector<std::string> methods = {"foster"};
  int64_t samples = 0;
  uint64_t seed = 20261214;
  int threads = 0;

  void add_to(CLI::App& app, const std::string& default_methods);
  compute::AssessOptions assess_options() const;
};

// --gl osmesa|egl|auto (the GL backend; default $APSIS_GL, else auto: EGL, else OSMesa), for
// render and brief.
void add_gl_option(CLI::App& app, std::string& gl);
// --model-primary FILE, --model-secondary FILE (glTF 2.0, OBJ, ...; default: the bundled model
// of the CDM's OBJECT_TYPE), for render and brief.
void add_model_options(CLI::App& app, std::string& primary, std::string& secondary);

// A number given to an option, or an InputError naming the option.
double parse_number(const std::string& s, const std::string& option);
// s cut at every sep.
std::vector<std::string> split(const std::string& s, char sep);
// "KPLO:KPHI,KSLO:KSHI" (the --box of dilution and manoeuvre).
compute::RealisticBox parse_box(const std::string& s);

// Reads CDM files (a folder stands for the CDMs in it, in name order) as events. need_hbr: a
// CDM without a hard-body radius is an error (else it is read with HBR 0, for realism).
std::vector<compute::Conjunction> load_cdms(const std::vector<std::string>& paths,
                                            std::optional<double> hbr_m, bool lenient_units,
                                            bool need_hbr);

// The whole decision of one event (compute/decision), the CDM history read from `history`
// (files, or folders standing for their CDMs).
// The masses of the collision consequence (`--mass-primary KG`, `--mass-secondary KG`), each
// overriding the CDM's MASS.
struct MassOptions {
  std::optional<double> primary_kg, secondary_kg;  // [kg]
  void add_to(CLI::App& app);
};

// Decides an event with its history; the briefing's times count from SOURCE_DATE_EPOCH when it
// is set (as the PDF's date), else from the event's latest CDM.
compute::Decision decide_event(const EventOptions& event, const MethodOptions& methods,
                               const std::vector<std::string>& history,
                               const MassOptions& masses = {});

// A CDM given by its bytes, and the name (its path) that messages and the decision use.
struct CdmText {
  std::string name;
  std::string text;
};
// The same decision from CDMs already read (the nightly job decides from the bytes it stored
// and hashed): for texts equal to the files' bytes, the decision of decide_event(event with
// path latest.name, history's names) byte for byte. event.path is not used.
compute::Decision decide_event(const EventOptions& event, const MethodOptions& methods,
                               const CdmText& latest, const std::vector<CdmText>& history,
                               const MassOptions& masses = {});

// Each returns the callback that runs the subcommand after parsing.
std::function<int()> add_pc_command(CLI::App& app);
std::function<int()> add_render_command(CLI::App& app);
std::function<int()> add_brief_command(CLI::App& app);
std::function<int()> add_decide_command(CLI::App& app);
std::function<int()> add_casi_command(CLI::App& app);
std::function<int()> add_dilution_command(CLI::App& app);
std::function<int()> add_realism_command(CLI::App& app);
std::function<int()> add_history_command(CLI::App& app);
std::function<int()> add_mav_command(CLI::App& app);
std::function<int()> add_manoeuvre_command(CLI::App& app);
std::function<int()> add_nightly_command(CLI::App& app);
std::function<int()> add_nightly_summary_command(CLI::App& app);

}  // namespace apsis::cli
