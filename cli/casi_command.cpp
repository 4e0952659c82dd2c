// `apsis casi --regime leo|meo|geo|heo [--miss M] [...] --count N --seed S -o DIR`: a family of
// simulated close approaches (or a CDM series per event), one CDM file an event, and an index
// (casi.json) of what was drawn.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "compute/casi/study.h"
#include "compute/ccsds/cdm_writer.h"
#include "compute/core/atomic_file.h"
#include "compute/core/constants.h"
#include "compute/core/input_error.h"

namespace apsis::cli {

namespace {
struct CasiArgs {
  std::string regime, study, out, format, tca;
  std::optional<int64_t> count;
  std::optional<uint64_t> seed;
  std::optional<double> miss, miss_angle, crossing_angle, relative_speed, hbr, altitude, lead_days;
  std::vector<double> primary_sigma, secondary_sigma;
  bool series = false;
  std::optional<double> first_lead, last_lead, step_hours, k_true_primary, k_true_secondary;
};

constexpr double kRad = compute::kPi / 180.0;  // [rad per degree]

nlohmann::json event_summary(const compute::CasiEventSpec& e, const compute::Cdm& cdm,
                             const std::string& file) {
  nlohmann::json j;
  j["id"] = e.id;
  j["file"] = file;
  j["regime"] = compute::regime_name(e.regime);
  j["tca"] = cdm.tca.iso(3);
  j["miss_m"] = cdm.miss_distance;
  if (cdm.relative_speed) j["relative_speed_mps"] = *cdm.relative_speed;
  j["miss_angle_deg"] = e.miss_angle_rad / kRad;
  j["hbr_m"] = e.hbr_m;
  j["primary_altitude_km"] = (e.primary.a - compute::kEarthRadius) / 1e3;
  j["primary_eccentricity"] = e.primary.e;
  j["primary_inclination_deg"] = e.primary.i / kRad;
  j["primary_sigma_rtn_m"] = {e.primary_uncertainty.sigma(0), e.primary_uncertainty.sigma(1),
                              e.primary_uncertainty.sigma(2)};
  j["secondary_sigma_rtn_m"] = {e.secondary_uncertainty.sigma(0), e.secondary_uncertainty.sigma(1),
                                e.secondary_uncertainty.sigma(2)};
  if (cdm.collision_probability) j["pc_foster"] = *cdm.collision_probability;
  return j;
}
}  // namespace

std::function<int()> add_casi_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "casi", "simulate close approaches (LEO, MEO, GEO, HEO) and write them as CDMs");
  auto a = std::make_shared<CasiArgs>();
  sub->add_option("--regime", a->regime, "leo | meo | geo | heo (gto); the study's if given")
      ->check(CLI::IsMember({"leo", "meo", "geo", "heo", "gto"}));
  sub->add_option("--study", a->study, "TOML study file: distributions of the parameters");
  sub->add_option("-n,--count", a->count, "number of events (default 1, or the study's)");
  sub->add_option("--seed", a->seed, "seed of every draw (default 20261214, or the study's)");
  sub->add_option("-o,--output", a->out, "output folder")->required();
  sub->add_option("--format", a->format, "kvn (default) | xml")
      ->check(CLI::IsMember({"kvn", "xml"}));
  sub->add_option("--miss", a->miss, "miss distance at TCA [m]");
  sub->add_option("--miss-angle", a->miss_angle,
                  "direction of the miss in the encounter plane, from its horizontal axis [deg]");
  sub->add_option("--crossing-angle", a->crossing_angle, "angle between the velocities [deg]");
  sub->add_option("--relative-speed", a->relative_speed,
                  "relative speed (instead of the angle) [m/s]");
  sub->add_option("--hbr", a->hbr, "combined hard-body radius [m]");
  sub->add_option("--altitude", a->altitude, "primary's altitude, a - Earth radius [km]");
  sub->add_option("--primary-sigma", a->primary_sigma, "primary's R,T,N sigmas at TCA [m]")
      ->delimiter(',')
      ->expected(3);
  sub->add_option("--secondary-sigma", a->secondary_sigma, "secondary's R,T,N sigmas at TCA [m]")
      ->delimiter(',')
      ->expected(3);
  sub->add_option("--tca", a->tca, "TCA of every event, ISO UTC (default: drawn in 2027)");
  sub->add_option("--lead-days", a->lead_days, "creation date before TCA [d] (default 2)");
  sub->add_flag("--series", a->series,
                "a CDM series per event (7 to 1 days before TCA every 8 h by default), in a "
                "folder per event");
  sub->add_option("--first-lead", a->first_lead, "series: first CDM's lead time [d]");
  sub->add_option("--last-lead", a->last_lead, "series: last CDM's lead time [d]");
  sub->add_option("--step-hours", a->step_hours, "series: spacing [h]");
  sub->add_option("--k-true-primary", a->k_true_primary,
                  "series: true sigma scale of the primary's errors (default 1)");
  sub->add_option("--k-true-secondary", a->k_true_secondary,
                  "series: true sigma scale of the secondary's errors (default 1)");
  sub->footer(
      "Examples: apsis casi --regime leo --count 100 --seed 7 -o out/leo\n"
      "          apsis casi --regime geo --miss 500 --hbr 20 --series --k-true-secondary 1.5 -o "
      "out/geo\n"
      "          apsis casi --study data/casi/leo-study.toml -o out/study\n"
      "Command-line values override the study's. See compute/casi/study.h for the study format.");
  return [a]() {
    using namespace compute;
    const auto t0 = std::chrono::steady_clock::now();
    CasiStudy s;
    if (!a->study.empty()) {
      s = read_casi_study(a->study);
    } else if (a->regime.empty()) {
      throw InputError("casi: give --regime or --study");
    }
    if (!a->regime.empty()) s.regime = *parse_regime(a->regime);
    if (a->count) {
      if (*a->count < 1 || *a->count > 10000000)
        throw InputError("", 0, "--count", "must be in 1..1e7");
      s.count = *a->count;
    }
    if (a->seed) s.seed = *a->seed;
    if (a->format == "xml") s.format = Cdm::Format::xml;
    if (a->format == "kvn") s.format = Cdm::Format::kvn;
    if (!a->tca.empty()) {
      const auto e = parse_epoch(a->tca);
      if (!e) throw InputError("", 0, "--tca", "not an ISO date: " + a->tca);
      s.tca = *e;
    }
    if (a->lead_days) s.lead_days = *a->lead_days;
    auto fix = [&](const char* option, const char* name, const std::optional<double>& v) {
      if (!v) return;
      if (!std::isfinite(*v)) throw InputError("", 0, option, "values must be finite numbers");
      s.parameters[name] = {compute::Distribution::fixed(*v), 0};
      validate_parameter(name, s.parameters[name], option);
    };
    fix("--miss", "miss_m", a->miss);
    fix("--miss-angle", "miss_angle_deg", a->miss_angle);
    if (a->crossing_angle) s.parameters.erase("relative_speed_mps");
    if (a->relative_speed) s.parameters.erase("crossing_angle_deg");
    fix("--crossing-angle", "crossing_angle_deg", a->crossing_angle);
    fix("--relative-speed", "relative_speed_mps", a->relative_speed);
    if (a->crossing_angle && a->relative_speed) {
      throw InputError("casi: give --crossing-angle or --relative-speed, not both");
    }
    fix("--hbr", "hbr_m", a->hbr);
    fix("--altitude", "altitude_km", a->altitude);
    const char* axes[3] = {"r", "t", "n"};
    for (int k = 0; k < 2; ++k) {
      const auto& v = k == 0 ? a->primary_sigma : a->secondary_sigma;
      for (size_t i = 0; i < v.size(); ++i) {
        const std::string name =
            std::string(k == 0 ? "primary" : "secondary") + "_sigma_" + axes[i] + "_m";
        fix(k == 0 ? "--primary-sigma" : "--secondary-sigma", name.c_str(), v[i]);
      }
    }
    if (a->series || a->first_lead || a->last_lead || a->step_hours || a->k_true_primary ||
        a->k_true_secondary) {
      SeriesSpec ss = s.series.value_or(SeriesSpec{});
      if (a->first_lead) ss.first_lead_days = *a->first_lead;
      if (a->last_lead) ss.last_lead_days = *a->last_lead;
      if (a->step_hours) ss.step_hours = *a->step_hours;
      if (a->k_true_primary) ss.k_true_primary = *a->k_true_primary;
      if (a->k_true_secondary) ss.k_true_secondary = *a->k_true_secondary;
      s.series = ss;
    }

    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec) throw InputError(a->out, 0, "-o", "cannot create the folder: " + ec.message());
    const std::string ext = s.format == Cdm::Format::xml ? ".xml" : ".cdm";
    nlohmann::json index;
    index["generator"] = "apsis casi";
    index["regime"] = regime_name(s.regime);
    index["seed"] = s.seed;
    index["count"] = s.count;
    if (!a->study.empty()) index["study"] = a->study;
    nlohmann::json events = nlohmann::json::array();
    int64_t files = 0;
    for (int64_t i = 0; i < s.count; ++i) {
      const CasiEventSpec e = draw_study_event(s, static_cast<uint64_t>(i));
      if (!s.series) {
        const Cdm cdm = make_casi_cdm(e, s.lead_days * 86400.0);
        const std::string name = e.id + ext;
        write_cdm_file((fs::path(a->out) / name).string(), cdm, s.format);
        events.push_back(event_summary(e, cdm, name));
        ++files;
        continue;
      }
      const SeriesSpec ss = study_series_spec(s, static_cast<uint64_t>(i));
      const std::vector<Cdm> cdms = make_cdm_series(e, ss);
      const fs::path dir = fs::path(a->out) / e.id;
      fs::create_directories(dir, ec);
      if (ec) throw InputError(dir.string(), 0, "-o", "cannot create the folder: " + ec.message());
      nlohmann::json names = nlohmann::json::array();
      for (const Cdm& c : cdms) {
        const std::string name = c.message_id.substr(c.message_id.rfind(e.id)) + ext;
        write_cdm_file((dir / name).string(), c, s.format);
        names.push_back(e.id + "/" + name);
        ++files;
      }
      nlohmann::json j =
          event_summary(e, make_casi_cdm(e, ss.last_lead_days * 86400.0), e.id + "/");
      j["series"] = {{"files", names},
                     {"first_lead_days", ss.first_lead_days},
                     {"last_lead_days", ss.last_lead_days},
                     {"step_hours", ss.step_hours},
                     {"k_true_primary", ss.k_true_primary},
                     {"k_true_secondary", ss.k_true_secondary},
                     {"seed", ss.seed}};
      j.erase("pc_foster");  // the truth's Pc is not what any CDM of the series states
      events.push_back(j);
    }
    index["events"] = events;
    write_file_atomically((fs::path(a->out) / "casi.json").string(), index.dump(1) + "\n");
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("casi: %lld %s event%s, %lld CDM files in %s (%.2f s); index casi.json\n",
                static_cast<long long>(s.count), regime_name(s.regime), s.count == 1 ? "" : "s",
                static_cast<long long>(files), a->out.c_str(), secs);
    return 0;
  };
}

}  // namespace apsis::cli
