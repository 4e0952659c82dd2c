// `apsis mav run|sobol|report|inputs`: the Mars ascent vehicle uncertainty study.
//   run    --samples N --seed S -o DIR   Latin hypercube runs: DIR/runs.csv (one row a run,
//                                        inputs and outputs) and DIR/summary.json (the analysis)
//   sobol  --n N --seed S -o DIR         pick-freeze design, N (k + 2) runs: DIR/sobol.json (S,
//                                        ST and intervals by output and input name) and
//                                        DIR/design.csv (the rows, in block order)
//   report DIR [--sobol DIR] -o OUT.pdf  the PDF report from the folders alone
//   inputs                               the 28 inputs and their distributions
// A study file (--study FILE, TOML, compute/mav/study.h) changes distributions, predicates,
// requirements and outputs; it is copied into the output folder so a report finds it there.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/core/read_file.h"
#include "compute/mav/acceptance.h"
#include "compute/mav/inputs.h"
#include "compute/mav/mav_uq.h"
#include "compute/mav/study.h"
#include "compute/uq/analysis.h"
#include "compute/uq/sample_csv.h"
#include "report/brief/json_read.h"
#include "report/mav_report/mav_report.h"

namespace apsis::cli {

namespace fs = std::filesystem;

namespace {

struct MavArgs {
  std::string study, out, run_dir, sobol_dir;
  std::optional<int64_t> samples, n;
  std::optional<uint64_t> seed;
  int threads = 0;
  bool centred = false, quiet = false;
  int fan = 60;
};

std::string read_file(const std::string& path) {
  return compute::read_input_file(path, std::size_t{1} << 30, "study output");
}

nlohmann::json read_json(const std::string& path) {
  try {
    return nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, "", std::string("is not valid JSON: ") + e.what());
  }
}

// The study of a command: the file given, else the one a folder holds, else the default;
// then the command line's overrides.
compute::MavStudy load_study(const std::string& file, const std::string& folder) {
  if (!file.empty()) return compute::read_mav_study(file);
  if (!folder.empty() && fs::exists(fs::path(folder) / "study.toml")) {
    return compute::read_mav_study((fs::path(folder) / "study.toml").string());
  }
  return compute::default_mav_study();
}

// The study's text, as written into an output folder ("" for the built-in default).
void copy_study(const compute::MavStudy& s, const std::string& dir) {
  if (!s.source.empty())
    write_file_atomically((fs::path(dir) / "study.toml").string(), read_file(s.source));
}

compute::RunOptions run_options(const MavArgs& a, const std::string& label) {
  compute::RunOptions r;
  r.threads = a.threads;
  r.progress = !a.quiet;
  r.label = label;
  return r;
}

int run_lhs(const MavArgs& a) {
  compute::MavStudy s = load_study(a.study, "");
  if (a.samples) s.samples = *a.samples;
  if (a.seed) s.seed = s.analysis.seed = *a.seed;
  if (a.centred) s.centred_lhs = true;
  if (s.samples < 10 || s.samples > 10000000)
    throw InputError("", 0, "--samples", "must be in 10..1e7");
  const compute::UqModel model = compute::mav_uq_model(s.model);
  const compute::SampleTable t =
      compute::run_lhs_sample(model, s.inputs, static_cast<int>(s.samples), s.seed, s.centred_lhs,
                              run_options(a, "MAV LHS"));
  const compute::UqAnalysis an = compute::analyse_sample(model, s.inputs, t, s.analysis);
  nlohmann::json j;
  j["study"] = {{"file", s.source.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.source)},
                {"samples", s.samples},
                {"seed", s.seed},
                {"lhs", s.centred_lhs ? "centred" : "random"}};
  j["analysis"] = compute::analysis_json(model, s.inputs, an, s.analysis);
  nlohmann::json failed = nlohmann::json::array();
  for (size_t i = 0; i < t.status.size(); ++i) {
    if (t.status[i] != 0)
      failed.push_back(
          {{"run", i}, {"status", t.status[i]}, {"reason", compute::mav_status_name(t.status[i])}});
  }
  j["failed_runs"] = failed;
  j["acceptance"] = nlohmann::json::array();
  for (const auto& c : compute::mav_acceptance(s, t, an, {})) {
    j["acceptance"].push_back({{"id", c.id},
                               {"criterion", c.text},
                               {"measured", c.measured},
                               {"result", compute::acceptance_result_name(c.result)}});
  }
  // summary.json is the folder's completion marker, written last: a run killed before it leaves
  // a folder that `apsis mav report` refuses. An earlier run's marker goes first, so that its
  // summary never stands beside this run's runs.csv.
  std::error_code ec;
  fs::remove(fs::path(a.out) / "summary.json", ec);
  write_file_atomically((fs::path(a.out) / "runs.csv").string(), compute::sample_csv(model, t));
  copy_study(s, a.out);
  write_file_atomically((fs::path(a.out) / "summary.json").string(), j.dump(2) + "\n");
  std::printf("apsis mav run: %lld runs (%d failed) -> %s/runs.csv, %s/summary.json\n",
              static_cast<long long>(s.samples), an.failures, a.out.c_str(), a.out.c_str());
  return 0;
}

int run_sobol(const MavArgs& a) {
  compute::MavStudy s = load_study(a.study, "");
  if (a.n) s.sobol_n = *a.n;
  if (a.seed) s.seed = s.analysis.seed = *a.seed;
  if (s.sobol_n < 8 || s.sobol_n > 1000000) throw InputError("", 0, "--n", "must be in 8..1e6");
  const compute::UqModel model = compute::mav_uq_model(s.model);
  const compute::SobolSample ss = compute::run_sobol_sample(
      model, s.inputs, static_cast<int>(s.sobol_n), s.seed, run_options(a, "MAV Sobol"));
  // A design in which (nearly) every base row has a failed run has no indices: the study's
  // vehicle does not fly (its target or inputs), which is the study file's to fix. Said before
  // anything is written, so the folder is not left with a design and no sobol.json.
  const std::vector<int> failed_rows = compute::sobol_failed_base_rows(ss);
  if (ss.n - static_cast<int>(failed_rows.size()) < 2) {
    throw InputError(s.source, 0, "",
                     std::to_string(failed_rows.size()) + " of the " + std::to_string(ss.n) +
                         " Sobol base rows have a failed run: fewer than 2 left for the indices "
                         "(`apsis mav run` shows why the runs fail)");
  }
  const std::vector<compute::SobolIndices> idx =
      compute::sobol_study_indices(ss, s.analysis.bootstrap, s.seed);
  nlohmann::json j = compute::sobol_json(model, ss, idx);
  j["study"] = {{"file", s.source.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.source)},
                {"n", s.sobol_n},
                {"seed", s.seed},
                {"bootstrap", s.analysis.bootstrap}};
  // sobol.json is the folder's completion marker, written last (as summary.json of a run).
  std::error_code ec;
  fs::remove(fs::path(a.out) / "sobol.json", ec);
  write_file_atomically((fs::path(a.out) / "design.csv").string(),
                        compute::sample_csv(model, ss.table));
  copy_study(s, a.out);
  write_file_atomically((fs::path(a.out) / "sobol.json").string(), j.dump(2) + "\n");
  int failures = 0;
  for (int st : ss.table.status) failures += st != 0;
  std::printf("apsis mav sobol: N = %lld, %lld runs (%d failed) -> %s/sobol.json, %s/design.csv\n",
              static_cast<long long>(s.sobol_n), static_cast<long long>(ss.table.x.rows()),
              failures, a.out.c_str(), a.out.c_str());
  return 0;
}

// A run or Sobol folder is complete when its marker, written last, is there.
void require_complete(const std::string& dir, const char* marker, const char* command) {
  if (!fs::is_directory(dir)) throw InputError(dir, 0, "", "no such folder");
  if (!fs::exists(fs::path(dir) / marker)) {
    throw InputError(dir, 0, "",
                     std::string("incomplete folder: ") + marker +
                         ", written last, is missing (the run was interrupted?); run `" + command +
                         "` again");
  }
}

int run_report(const MavArgs& a) {
  require_complete(a.run_dir, "summary.json", "apsis mav run");
  if (!a.sobol_dir.empty()) require_complete(a.sobol_dir, "sobol.json", "apsis mav sobol");
  compute::MavStudy s = load_study(a.study, a.run_dir);
  const std::string summary_path = (fs::path(a.run_dir) / "summary.json").string();
  {
    const nlohmann::json j = read_json(summary_path);
    try {
      if (j.contains("study") && j["study"].contains("seed"))
        s.seed = s.analysis.seed = j["study"]["seed"].get<uint64_t>();
      if (j.contains("study") && j["study"].contains("lhs"))
        s.centred_lhs = j["study"]["lhs"] == "centred";
    } catch (const nlohmann::json::exception& e) {
      throw InputError(summary_path, 0, "study.seed",
                       std::string("must be an integer: ") + e.what());
    }
  }
  const compute::UqModel model = compute::mav_uq_model(s.model);
  report::MavReportInput in;
  in.study = s;
  in.sample = compute::read_sample_csv((fs::path(a.run_dir) / "runs.csv").string(), model);
  s.samples = in.sample.x.rows();
  in.study.samples = s.samples;
  in.analysis = compute::analyse_sample(model, s.inputs, in.sample, s.analysis);
  in.run_name = fs::path(a.run_dir).filename().string();
  if (!a.sobol_dir.empty()) {
    compute::SobolSample ss;
    ss.table = compute::read_sample_csv((fs::path(a.sobol_dir) / "design.csv").string(), model);
    const Eigen::Index rows = ss.table.x.rows(), k = ss.table.x.cols();
    if (rows % (k + 2) != 0) {
      throw InputError(
          (fs::path(a.sobol_dir) / "design.csv").string(), 0, "",
          std::to_string(rows) + " runs is not N (k + 2) for k = " + std::to_string(k) + " inputs");
    }
    ss.n = static_cast<int>(rows / (k + 2));
    if (ss.n < 2) {
      throw InputError(
          (fs::path(a.sobol_dir) / "design.csv").string(), 0, "",
          "N = " + std::to_string(ss.n) + ": the estimators need at least 2 base rows");
    }
    // The Sobol folder's own seed and bootstrap (its study may not be the run folder's), so
    // that the report's intervals are those of its sobol.json.
    uint64_t sobol_seed = s.seed;
    int sobol_bootstrap = s.analysis.bootstrap;
    const std::string sj = (fs::path(a.sobol_dir) / "sobol.json").string();
    if (fs::exists(sj)) {
      const nlohmann::json j = read_json(sj);
      try {
        // Checked before converting: a float (1e300) cast to an integer is undefined.
        if (j.contains("study") && j["study"].contains("seed")) {
          const nlohmann::json& seed = j["study"]["seed"];
          if (!seed.is_number_unsigned()) {
            throw InputError(sj, 0, "study.seed", "not an unsigned integer: " + seed.dump());
          }
          sobol_seed = seed.get<uint64_t>();
        }
        if (j.contains("study") && j["study"].contains("bootstrap")) {
          sobol_bootstrap =
              static_cast<int>(report::integer_at(j["study"], "bootstrap", 0, 100000));
        }
      } catch (const nlohmann::json::exception& e) {
        throw InputError(sj, 0, "study",
                         std::string("seed and bootstrap must be integers: ") + e.what());
      }
    }
    if (sobol_bootstrap < 0) throw InputError(sj, 0, "study.bootstrap", "must not be negative");
    const std::vector<int> failed = compute::sobol_failed_base_rows(ss);
    if (ss.n - static_cast<int>(failed.size()) < 2) {
      throw InputError((fs::path(a.sobol_dir) / "design.csv").string(), 0, "status",
                       std::to_string(failed.size()) + " of the " + std::to_string(ss.n) +
                           " base rows have a failed run: fewer than 2 left for the indices");
    }
    in.sobol_indices = compute::sobol_study_indices(ss, sobol_bootstrap, sobol_seed);
    in.sobol_bootstrap = sobol_bootstrap;
    in.sobol = std::move(ss);
  }
  report::MavReportOptions o;
  o.fan_runs = a.fan;
  const report::MavReport rep = report::make_mav_report(in, o);
  for (const auto& w : rep.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  write_file_atomically(a.out, rep.pdf);
  std::printf("apsis mav report: %s\n", a.out.c_str());
  return 0;
}

int print_inputs(const MavArgs& a) {
  const compute::MavStudy s = load_study(a.study, "");
  const auto vars = compute::mav_input_variables();
  std::printf("%-3s %-10s %-34s %s\n", "#", "input", "distribution", "meaning");
  for (size_t i = 0; i < vars.size(); ++i) {
    const std::string d = s.inputs[i].describe() + (vars[i].unit.empty() ? "" : " " + vars[i].unit);
    std::printf("%-3zu %-10s %-34s %s\n", i + 1, vars[i].name.c_str(), d.c_str(),
                vars[i].description.c_str());
  }
  return 0;
}

}  // namespace

std::function<int()> add_mav_command(CLI::App& app) {
  CLI::App* mav = app.add_subcommand(
      "mav", "Mars ascent vehicle uncertainty study: LHS runs, Sobol design, PDF report");
  mav->require_subcommand(1);
  auto a = std::make_shared<MavArgs>();
  CLI::App* run = mav->add_subcommand("run", "Latin hypercube runs of MAV-lite and their analysis");
  run->add_option("--study", a->study, "TOML study file (distributions, predicates, requirements)");
  run->add_option("--samples", a->samples, "number of runs (default 10000, or the study's)");
  run->add_option("--seed", a->seed,
                  "seed of the design and the bootstraps (default 2027, or the study's)");
  run->add_flag("--centred", a->centred, "centred (midpoint) Latin hypercube instead of random");
  run->add_option("--threads", a->threads, "worker threads (default: all cores)");
  run->add_flag("-q,--quiet", a->quiet, "no progress bar");
  run->add_option("-o,--output", a->out, "output folder")->required();
  CLI::App* sobol =
      mav->add_subcommand("sobol", "pick-freeze Sobol design, N (k + 2) runs, and its indices");
  sobol->add_option("--study", a->study, "TOML study file");
  sobol->add_option("-n,--n", a->n, "base sample size N (default 315, or the study's)");
  sobol->add_option("--seed", a->seed, "seed (default 2027, or the study's)");
  sobol->add_option("--threads", a->threads, "worker threads (default: all cores)");
  sobol->add_flag("-q,--quiet", a->quiet, "no progress bar");
  sobol->add_option("-o,--output", a->out, "output folder")->required();
  CLI::App* report =
      mav->add_subcommand("report", "the PDF report of a run folder (and a Sobol folder)");
  report->add_option("run_dir", a->run_dir, "folder written by `apsis mav run`")->required();
  report->add_option("--sobol", a->sobol_dir, "folder written by `apsis mav sobol`");
  report->add_option("--study", a->study,
                     "study file (default: the run folder's study.toml, else built in)");
  report->add_option("--fan", a->fan, "dispersed ascents drawn in the 3-D view (default 60)")
      ->check(CLI::Range(0, 2000));
  report->add_option("-o,--output", a->out, "output PDF")->required();
  CLI::App* inputs = mav->add_subcommand("inputs", "list the 28 inputs and their distributions");
  inputs->add_option("--study", a->study, "study file");
  return [a, run, sobol, report, inputs]() {
    if (run->parsed()) return run_lhs(*a);
    if (sobol->parsed()) return run_sobol(*a);
    if (report->parsed()) return run_report(*a);
    if (inputs->parsed()) return print_inputs(*a);
    return 1;
  };
}

}  // namespace apsis::cli
