// `apsis manoeuvre EVENT ...`: the collision-avoidance trade space of one event (burn lead time x
// delta-v), judged on the post-burn Pc and its maximum over the realistic box, with the
// recommended burn, the decision deadline and the re-screen of that burn
// (compute/manoeuvre/trade_space.h; spec 5.4).
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/core/number_format.h"
#include "compute/manoeuvre/trade_space.h"
#include "compute/propagate/two_body.h"
#include "compute/realism/realistic_box.h"
#include "report/brief/manoeuvre_figures.h"

namespace apsis::cli {

namespace {

struct ManoeuvreArgs {
  EventOptions event;
  std::string lead, lead_unit = "orbits", dv, direction = "T", model = "j2", box;
  std::vector<std::string> history, also;
  double max_dv = 1.0;
  std::string execution_error;
  bool json = false, no_rescreen = false;
  std::string png;
};

// "A:B:N" (N values from A to B inclusive) or a comma-separated list.
std::vector<double> parse_values(const std::string& s, const std::string& option, bool log_spaced,
                                 bool both_signs) {
  std::vector<double> out;
  const std::vector<std::string> range = split(s, ':');
  if (range.size() == 3) {
    const double a = parse_number(range[0], option), b = parse_number(range[1], option);
    const double n = parse_number(range[2], option);
    if (n != std::floor(n) || n < 1 || n > 2000) {
      throw InputError("", 0, option, "N must be an integer in 1..2000, got '" + range[2] + "'");
    }
    if (!(a > 0 && b >= a)) throw InputError("", 0, option, "needs 0 < A <= B in A:B:N");
    const int count = static_cast<int>(n);
    for (int i = 0; i < count; ++i) {
      const double f = count == 1 ? 0 : double(i) / (count - 1);
      out.push_back(log_spaced ? a * std::pow(b / a, f) : a + (b - a) * f);
    }
    if (both_signs) {
      std::vector<double> neg;
      for (auto it = out.rbegin(); it != out.rend(); ++it) neg.push_back(-*it);
      out.insert(out.begin(), neg.begin(), neg.end());
    }
    return out;
  }
  if (range.size() != 1)
    throw InputError("", 0, option, "expected A:B:N or V1,V2,..., got '" + s + "'");
  for (const std::string& v : split(s, ',')) out.push_back(parse_number(v, option));
  if (out.size() > 2000) {
    throw InputError("", 0, option,
                     std::to_string(out.size()) + " values; at most 2000, as for A:B:N");
  }
  return out;
}

}  // namespace

std::function<int()> add_manoeuvre_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "manoeuvre",
      "collision-avoidance trade space: post-burn Pc and box Pc over lead time x delta-v, the "
      "recommended burn, the deadline, the re-screen");
  auto a = std::make_shared<ManoeuvreArgs>();
  a->event.add_to(*sub, true);
  sub->add_option("--lead", a->lead,
                  "burn lead times before TCA: A:B:N (linear) or L1,L2,... in --lead-unit "
                  "(default 0.25 to 5 orbits, never before the CDM's creation)");
  sub->add_option("--lead-unit", a->lead_unit, "orbits | hours")
      ->check(CLI::IsMember({"orbits", "hours"}))
      ->capture_default_str();
  sub->add_option("--dv", a->dv,
                  "delta-v [m/s]: A:B:N, N log-spaced magnitudes from A to B on both signs, or "
                  "a signed list V1,V2,... (default 1e-4:MAX-DV:32)");
  sub->add_option("--direction", a->direction, "T | R | N | best | x,y,z (RTN at the burn)")
      ->capture_default_str();
  sub->add_option("--model", a->model, "cw | two-body | j2 (the STM's dynamics)")
      ->check(CLI::IsMember({"cw", "two-body", "j2"}))
      ->capture_default_str();
  sub->add_option("--box", a->box, "realistic box KPLO:KPHI,KSLO:KSHI of sigma factors [-]");
  sub->add_option("--history", a->history,
                  "the event's CDM history (files or a folder): the box from each object's KS "
                  "interval");
  sub->add_option("--max-dv", a->max_dv, "largest |dv| a recommendation may use [m/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--execution-error", a->execution_error,
                  "Gates execution error PCT,DEG: 1-sigma magnitude in % of |dv|, 1-sigma "
                  "pointing in degrees");
  sub->add_option("--also", a->also,
                  "other events (CDMs) of the same primary: every burn's combined risk");
  sub->add_flag("--no-rescreen", a->no_rescreen, "skip the re-screen of the recommended burn");
  sub->add_flag("--json", a->json, "print the trade space as JSON");
  sub->add_option("--png", a->png, "draw the trade-space maps to this PNG");
  sub->footer(
      "Example: apsis manoeuvre data/events/default.cdm --png out/manoeuvre.png\n"
      "         apsis manoeuvre data/events/default.cdm --direction best --lead 0.5:3:26 --json");
  return [a]() {
    const compute::Conjunction c = a->event.load();
    const compute::Thresholds th = a->event.thresholds();
    compute::TradeSpaceOptions o;
    o.t_post = th.post;
    o.max_dv_mps = a->max_dv;
    o.direction = compute::parse_burn_direction(a->direction);
    o.propagation.model = compute::parse_dynamics_model(a->model);
    const double period = compute::orbital_period({c.primary.r_eci, c.primary.v_eci});
    if (a->lead.empty()) {
      o.lead_s = compute::default_lead_grid(c);
    } else {
      const double unit = a->lead_unit == "hours" ? 3600.0 : period;
      for (double l : parse_values(a->lead, "--lead", false, false)) o.lead_s.push_back(l * unit);
    }
    o.dv_mps = a->dv.empty() ? compute::default_dv_grid(a->max_dv)
                             : parse_values(a->dv, "--dv", true, true);
    if (!a->box.empty() && !a->history.empty()) {
      throw InputError("", 0, "--box", "give --box or --history, not both");
    }
    if (!a->box.empty()) {
      o.box = parse_box(a->box);
      o.box_source = "--box";
    } else {
      const std::vector<compute::Conjunction> history =
          a->history.empty() ? std::vector<compute::Conjunction>{}
                             : load_cdms(a->history, a->event.hbr_m, a->event.lenient_units, false);
      compute::EventBox eb = compute::event_box(c, history);
      o.box = eb.box;
      o.box_source = eb.source;
      for (const auto& n : eb.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
    }
    if (!a->execution_error.empty()) {
      const std::vector<std::string> p = split(a->execution_error, ',');
      if (p.size() != 2) {
        throw InputError("", 0, "--execution-error",
                         "expected PCT,DEG, got '" + a->execution_error + "'");
      }
      compute::ExecutionError e;
      e.magnitude_fraction = parse_number(p[0], "--execution-error") / 100;
      e.pointing_rad = parse_number(p[1], "--execution-error") * M_PI / 180;
      if (!(e.magnitude_fraction >= 0 && e.pointing_rad >= 0)) {
        throw InputError("", 0, "--execution-error", "both sigmas must be >= 0");
      }
      o.execution_error = e;
    }
    if (!a->also.empty()) o.also = load_cdms(a->also, a->event.hbr_m, a->event.lenient_units, true);
    o.rescreen = !a->no_rescreen;

    const compute::TradeSpace t = compute::manoeuvre_trade_space(c, o);
    nlohmann::json j = compute::to_json(t);
    j["event"] = {{"source", c.source},
                  {"primary", c.primary.name},
                  {"secondary", c.secondary.name},
                  {"tca", c.tca.iso(3)}};
    j["thresholds"]["screen"] = th.screen;
    if (!a->png.empty()) {
      write_file_atomically(a->png, report::manoeuvre_figure(j, th.yellow, th.red)->png());
      std::fprintf(stderr, "wrote %s\n", a->png.c_str());
    }
    if (a->json) {
      std::printf("%s\n", j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
      return 0;
    }
    std::printf("%s vs %s, TCA %s UTC (model %s, direction %s)\n", c.primary.name.c_str(),
                c.secondary.name.c_str(), c.tca.iso(3).c_str(), t.model.c_str(),
                t.direction.c_str());
    std::printf("  before any burn: Pc %s, Pc_box %s\n",
                compute::format_probability(t.nominal_pc).c_str(),
                compute::format_probability(t.nominal_pc_box).c_str());
    std::printf("  %s\n", t.summary.c_str());
    if (t.recommended && t.recommended->rescreened) {
      std::printf("  re-screen of the recommended burn (approaches under %.0f m):\n",
                  o.rescreen_miss_m);
      if (t.recommended->rescreen.empty()) std::printf("    none\n");
      for (const auto& ca : t.recommended->rescreen) {
        std::printf("    %s  %-24s miss %8.1f m  Pc %s%s%s\n", ca.tca.iso(0).c_str(),
                    ca.secondary.c_str(), ca.miss_m, compute::format_probability(ca.pc).c_str(),
                    ca.is_event ? "  (this event)" : "",
                    ca.pc > th.screen ? "  ABOVE THE SCREENING THRESHOLD" : "");
      }
    }
    for (const auto& w : t.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    return 0;
  };
}

}  // namespace apsis::cli
