#include <algorithm>
#include <filesystem>

#include "cli/commands.h"
#include "compute/ccsds/cdm_inbox.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/core/input_error.h"

namespace apsis::cli {

void EventOptions::add_to(CLI::App& app, bool with_thresholds, bool event_required) {
  app.add_option("EVENT", path, "CDM file (KVN or XML, told apart by content)")
      ->required(event_required);
  app.add_option("--hbr", hbr_m, "combined hard-body radius [m]; overrides the CDM's HBR comment")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--lenient-units", lenient_units,
               "drop values whose unit has the wrong dimension on keywords apsis recomputes from "
               "the states (RELATIVE_*), with a warning, instead of refusing the file");
  if (with_thresholds) {
    app.add_option("--yellow", yellow, "Pc from which the verdict is yellow [-]")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    app.add_option("--red", red, "Pc from which the verdict is red [-]")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    app.add_option("--post", post,
                   "post-manoeuvre threshold: the Pc a burn is sized to (CARA's post-remediation "
                   "threshold) [-]")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    app.add_option("--screen", screen,
                   "re-screen threshold for the manoeuvred orbit [-] (default: --post)")
        ->check(CLI::Range(0.0, 1.0));
  }
}

namespace {

// The event of a CDM of an event's history. need_hbr: a CDM without a hard-body radius is an
// error (else it is read with HBR 0: the realism test does not use it).
compute::Conjunction history_conjunction(const compute::Cdm& cdm, std::optional<double> hbr_m,
                                         bool need_hbr) {
  compute::ConjunctionOptions co;
  co.hbr_m = hbr_m;
  if (!need_hbr && !co.hbr_m && !cdm.hbr_comment_m) co.hbr_m = 0.0;
  return compute::conjunction_from_cdm(cdm, co);
}

// An event's history is tens of CDMs (one every 8 h over a week); 10,000 bounds the time and
// memory a mistaken folder (a whole archive) would take.
constexpr size_t kMaxHistoryCdms = 10000;
void check_history_size(size_t n, const std::string& first) {
  if (n > kMaxHistoryCdms) {
    throw InputError(first, 0, "",
                     std::to_string(n) + " CDMs; an event's history is limited to " +
                         std::to_string(kMaxHistoryCdms));
  }
}

compute::DecisionOptions decision_options(const EventOptions& event, const MethodOptions& methods,
                                          const MassOptions& masses) {
  compute::DecisionOptions o;
  o.mass_primary_kg = masses.primary_kg;
  o.mass_secondary_kg = masses.secondary_kg;
  // Same input, same bytes: the times of the briefing count from SOURCE_DATE_EPOCH (an integer
  // of Unix seconds, as reproducible-builds.org defines it), never from the clock.
  if (const auto t = compute::source_date_epoch()) {
    o.as_of = compute::epoch_from_unix(*t);
    o.as_of_source = "SOURCE_DATE_EPOCH";
  }
  o.thresholds = event.thresholds();
  o.assess = methods.assess_options();
  return o;
}

}  // namespace

compute::Conjunction EventOptions::load() const {
  compute::CdmReadOptions ro;
  ro.lenient_units = lenient_units;
  const compute::Cdm cdm = compute::read_cdm_file(path, ro);
  compute::ConjunctionOptions co;
  co.hbr_m = hbr_m;
  return compute::conjunction_from_cdm(cdm, co);
}

compute::Thresholds EventOptions::thresholds() const {
  if (!(yellow < red)) {
    throw InputError("--yellow must be below --red (got " + std::to_string(yellow) + " and " +
                     std::to_string(red) + ")");
  }
  if (!(post > 0 && post < 1)) throw InputError("", 0, "--post", "must lie in (0, 1)");
  return {yellow, red, post, screen.value_or(post)};
}

void MethodOptions::add_to(CLI::App& app, const std::string& default_methods) {
  methods = {default_methods};
  std::string names;
  for (const compute::PcMethod* m : compute::pc_methods()) names += " " + m->name();
  app.add_option("--method", methods, "Pc method(s), comma-separated, or 'all'; known:" + names)
      ->delimiter(',')
      ->capture_default_str();
  // 1e9 trials: minutes of the fastest method on every core; beyond it a run is a mistake.
  app.add_option("--samples", samples, "Monte Carlo trials (0: the method's default; at most 1e9)")
      ->check(CLI::Range(int64_t{0}, int64_t{1000000000}));
  app.add_option("--seed", seed, "seed of every random draw")->capture_default_str();
  app.add_option("--threads", threads, "Monte Carlo threads (0: every core)")
      ->check(CLI::NonNegativeNumber);
}

compute::AssessOptions MethodOptions::assess_options() const {
  compute::AssessOptions o;
  o.methods = methods;
  o.pc.samples = samples;
  o.pc.seed = seed;
  o.pc.threads = threads;
  return o;
}

void MassOptions::add_to(CLI::App& app) {
  app.add_option("--mass-primary", primary_kg,
                 "the primary's mass [kg] for the collision consequence (overrides the CDM's MASS)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--mass-secondary", secondary_kg,
                 "the secondary's mass [kg] for the collision consequence (overrides the CDM's "
                 "MASS)")
      ->check(CLI::NonNegativeNumber);
}

compute::Decision decide_event(const EventOptions& event, const MethodOptions& methods,
                               const std::vector<std::string>& history, const MassOptions& masses) {
  compute::DecisionOptions o = decision_options(event, methods, masses);
  if (!history.empty()) o.history = load_cdms(history, event.hbr_m, event.lenient_units, false);
  return compute::decide(event.load(), o);
}

compute::Decision decide_event(const EventOptions& event, const MethodOptions& methods,
                               const CdmText& latest, const std::vector<CdmText>& history,
                               const MassOptions& masses) {
  compute::DecisionOptions o = decision_options(event, methods, masses);
  compute::CdmReadOptions ro;
  ro.lenient_units = event.lenient_units;
  if (!history.empty()) check_history_size(history.size(), history.front().name);
  for (const CdmText& c : history) {
    o.history.push_back(
        history_conjunction(compute::parse_cdm(c.text, c.name, ro), event.hbr_m, false));
  }
  compute::ConjunctionOptions co;
  co.hbr_m = event.hbr_m;
  return compute::decide(
      compute::conjunction_from_cdm(compute::parse_cdm(latest.text, latest.name, ro), co), o);
}

}  // namespace apsis::cli

namespace apsis::cli {

std::vector<compute::Conjunction> load_cdms(const std::vector<std::string>& paths,
                                            std::optional<double> hbr_m, bool lenient_units,
                                            bool need_hbr) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    // A folder stands for its CDM files (*.cdm, *.xml, *.txt, *.kvn), in name order.
    if (fs::is_directory(p)) {
      std::vector<std::string> in;
      for (const auto& f : fs::directory_iterator(p)) {
        if (f.is_regular_file() && compute::is_cdm_file_name(f.path().filename().string())) {
          in.push_back(f.path().string());
        }
      }
      std::sort(in.begin(), in.end());
      if (in.empty())
        throw InputError(p, 0, "", "no CDM files (*.cdm, *.xml, *.kvn, *.txt) in this folder");
      files.insert(files.end(), in.begin(), in.end());
    } else {
      files.push_back(p);
    }
  }
  check_history_size(files.size(), paths.front());
  std::vector<compute::Conjunction> out;
  compute::CdmReadOptions ro;
  ro.lenient_units = lenient_units;
  for (const std::string& f : files) {
    out.push_back(history_conjunction(compute::read_cdm_file(f, ro), hbr_m, need_hbr));
  }
  return out;
}

void add_gl_option(CLI::App& app, std::string& gl) {
  app.add_option("--gl", gl,
                 "GL backend: egl (Mesa's software device, headless), osmesa, or auto (EGL, else "
                 "OSMesa); default $APSIS_GL, else auto")
      ->check(CLI::IsMember({"osmesa", "egl", "auto"}));
}

void add_model_options(CLI::App& app, std::string& primary, std::string& secondary) {
  app.add_option("--model-primary", primary,
                 "the primary's model for the encounter view (glTF 2.0, OBJ, ...; default: the "
                 "bundled model of its OBJECT_TYPE)");
  app.add_option("--model-secondary", secondary, "the secondary's model, likewise");
}

}  // namespace apsis::cli
