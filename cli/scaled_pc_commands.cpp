// The commands of scaled Pc and covariance realism:
//   apsis dilution EVENT [--kp LO:HI:N] [--ks LO:HI:N] [--box KPLO:KPHI,KSLO:KSHI]
//                        [--box-from CDM...] [--threshold T] [--json] [--png OUT]
//   apsis realism CDM... --object 1|2 [--alpha A] [--statistic ks|cvm|ad] [--csv FILE]
//                        [--covariance own|with-reference|decorrelated] [--json] [--png OUT]
//   apsis history CDM... [--box-from-series] [--json] [--png OUT]
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "compute/core/atomic_file.h"
#include "compute/core/input_error.h"
#include "compute/history/event_history.h"
#include "compute/realism/realistic_box.h"
#include "report/brief/scaled_pc_figures.h"

namespace apsis::cli {

double parse_number(const std::string& s, const std::string& option) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError("", 0, option, "not a number: '" + s + "'");
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at - start));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return out;
}

compute::RealisticBox parse_box(const std::string& s) {
  const std::vector<std::string> halves = split(s, ',');
  if (halves.size() != 2)
    throw InputError("", 0, "--box", "expected KPLO:KPHI,KSLO:KSHI, got '" + s + "'");
  const auto kp = split(halves[0], ':'), ks = split(halves[1], ':');
  if (kp.size() != 2 || ks.size() != 2)
    throw InputError("", 0, "--box", "expected KPLO:KPHI,KSLO:KSHI, got '" + s + "'");
  compute::RealisticBox b{parse_number(kp[0], "--box"), parse_number(kp[1], "--box"),
                          parse_number(ks[0], "--box"), parse_number(ks[1], "--box")};
  if (!(b.kp_lo > 0 && b.kp_lo <= b.kp_hi && b.ks_lo > 0 && b.ks_lo <= b.ks_hi)) {
    throw InputError("", 0, "--box", "needs 0 < lo <= hi for both factors");
  }
  return b;
}

namespace {

// "LO:HI:N" (or "LO:HI" with 81 nodes, or "lin:LO:HI:N" for linear spacing).
compute::ScaleAxis parse_axis(const std::string& s, const std::string& option) {
  std::vector<std::string> p = split(s, ':');
  compute::ScaleAxis a;
  if (!p.empty() && (p[0] == "lin" || p[0] == "log")) {
    a.spacing = p[0] == "lin" ? compute::AxisSpacing::linear : compute::AxisSpacing::log;
    p.erase(p.begin());
  }
  if (p.size() < 2 || p.size() > 3)
    throw InputError("", 0, option, "expected LO:HI:N, got '" + s + "'");
  a.lo = parse_number(p[0], option);
  a.hi = parse_number(p[1], option);
  if (p.size() == 3) {
    const double n = parse_number(p[2], option);
    if (n != std::floor(n) || n < 2 || n > 512)
      throw InputError("", 0, option, "N must be an integer in 2..512");
    a.n = static_cast<int>(n);
  }
  compute::scale_axis_values(a);  // checks the range (InputError)
  return a;
}

void write_png(const std::string& path, report::Figure& fig) {
  write_file_atomically(path, fig.png());
  std::fprintf(stderr, "wrote %s\n", path.c_str());
}

struct DilutionArgs {
  EventOptions event;
  std::string kp, ks, box, png;
  std::vector<std::string> box_from;
  double threshold = 1e-4;
  bool json = false;
};

struct RealismArgs {
  std::vector<std::string> cdms;
  std::string csv, png, statistic = "ks", covariance = "decorrelated";
  int object = 2;
  double alpha = 0.05;
  bool json = false, lenient_units = false;
};

struct HistoryArgs {
  std::vector<std::string> cdms;
  std::optional<double> hbr_m;
  std::string png;
  double yellow = 1e-7, red = 1e-4, window_s = 600;
  bool json = false, box_from_series = false, lenient_units = false;
};

}  // namespace

std::function<int()> add_dilution_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "dilution", "scaled Pc over the covariance scale factors Kp, Ks: the dilution map");
  auto a = std::make_shared<DilutionArgs>();
  a->event.add_to(*sub, true);
  sub->add_option("--kp", a->kp, "Kp axis LO:HI:N (log spaced; lin:LO:HI:N for linear) [-]");
  sub->add_option("--ks", a->ks, "Ks axis LO:HI:N [-]");
  sub->add_option("--box", a->box, "realistic box KPLO:KPHI,KSLO:KSHI of sigma factors [-]");
  sub->add_option("--box-from", a->box_from,
                  "CDMs (or a folder) of the event's history: the box from each object's KS "
                  "interval");
  sub->add_option("--threshold", a->threshold, "action threshold for D4 (default: --red) [-]");
  sub->add_flag("--json", a->json, "print the map as JSON");
  sub->add_option("--png", a->png, "draw the map to this PNG");
  sub->footer(
      "Example: apsis dilution data/events/default.cdm --box 0.8:1.5,0.7:2 --png out/map.png");
  return [a, sub]() {
    const compute::Conjunction c = a->event.load();
    const compute::Thresholds t = a->event.thresholds();
    compute::KpKsMapOptions o;
    if (!a->kp.empty()) o.kp = parse_axis(a->kp, "--kp");
    if (!a->ks.empty()) o.ks = parse_axis(a->ks, "--ks");
    o.threshold = sub->count("--threshold") ? a->threshold : t.red;
    std::string box_source;
    std::vector<std::string> notes;
    if (!a->box.empty()) {
      o.box = parse_box(a->box);
      box_source = "--box";
    } else if (!a->box_from.empty()) {
      const auto series = load_cdms(a->box_from, a->event.hbr_m, a->event.lenient_units, false);
      const compute::RealisticBoxResult r = compute::realistic_box_from_series(series);
      o.box = r.box;
      box_source = r.source;
      notes = r.notes;
    } else if (const auto b = compute::realistic_box_from_cdm(c)) {
      o.box = b;
      box_source = "CSCALE_FACTOR_MIN/MAX of " + c.source;
    }
    const compute::KpKsMap m = compute::kp_ks_map(compute::make_scaled_encounter(c), o);
    for (const auto& n : notes) std::fprintf(stderr, "note: %s\n", n.c_str());
    if (!a->png.empty()) write_png(a->png, *report::kp_ks_map_figure(m, t.yellow, t.red, 300));
    if (a->json) {
      nlohmann::json j = compute::to_json(m);
      j["box_source"] = box_source.empty() ? nlohmann::json() : nlohmann::json(box_source);
      j["notes"] = notes;
      std::printf("%s\n", j.dump(1).c_str());
      return 0;
    }
    std::printf("%s vs %s, TCA %s UTC\n", c.primary.name.c_str(), c.secondary.name.c_str(),
                c.tca.iso(3).c_str());
    std::printf("  Pc nominal (1, 1)     %.4e   D1p %d  D1s %d  D2 %d\n", m.nominal.pc,
                m.nominal.d1p, m.nominal.d1s, m.nominal.d2);
    std::printf("  combined  K* %-8.4g Pc max %.4e\n", m.combined.k_star, m.combined.pc_max);
    std::printf("  primary   K* %-8.4g Pc max %.4e\n", m.primary.k_star, m.primary.pc_max);
    std::printf("  secondary K* %-8.4g Pc max %.4e\n", m.secondary.k_star, m.secondary.pc_max);
    std::printf("  CARA D3 code %d, Pc max %.4e at Sf %.4g\n", m.d3.code, m.d3.pc_max, m.d3.sf_max);
    if (m.box) {
      std::printf(
          "  box Kp [%.3g, %.3g] x Ks [%.3g, %.3g] (%s): Pc max %.4e at (%.3g, %.3g), min %.4e\n",
          m.box->box.kp_lo, m.box->box.kp_hi, m.box->box.ks_lo, m.box->box.ks_hi,
          box_source.c_str(), m.box->max.pc, m.box->max.kp, m.box->max.ks, m.box->min.pc);
    }
    std::printf("  D4 (threshold %.2g, %s): %s, sup %.4e\n", m.d4.threshold, m.d4.basis.c_str(),
                m.d4.diluted ? "DILUTED" : "no", m.d4.sup);
    return 0;
  };
}

std::function<int()> add_realism_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "realism", "the realistic covariance scale-factor interval from a CDM history (KS test)");
  auto a = std::make_shared<RealismArgs>();
  sub->add_option("CDM", a->cdms, "CDMs of one event (or a folder of them)");
  sub->add_option("--csv", a->csv,
                  "predicted vs definitive positions instead (mode B; columns in "
                  "compute/realism/mahalanobis_samples.h)");
  sub->add_option("--object", a->object, "1 primary, 2 secondary")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  sub->add_option("--alpha", a->alpha, "test level: a (1 - alpha) interval")
      ->check(CLI::Range(1e-6, 0.5))
      ->capture_default_str();
  sub->add_option("--statistic", a->statistic, "ks | cvm | ad")
      ->check(CLI::IsMember({"ks", "cvm", "ad"}))
      ->capture_default_str();
  sub->add_option("--covariance", a->covariance,
                  "own (C_i) | with-reference (C_i + C_ref) | decorrelated (C_i + C_ref, the "
                  "shared reference error whitened)")
      ->check(CLI::IsMember({"own", "with-reference", "decorrelated"}))
      ->capture_default_str();
  sub->add_flag("--lenient-units", a->lenient_units, "as for apsis pc");
  sub->add_flag("--json", a->json, "print the result as JSON");
  sub->add_option("--png", a->png, "draw the KS plot to this PNG");
  sub->footer(
      "Example: apsis realism data/events/casi/series-leo/leo000000 --object 2 --png out/ks.png");
  return [a]() {
    compute::MahalanobisSeries s;
    if (!a->csv.empty()) {
      s = compute::mahalanobis_samples_from_residuals(compute::read_residual_csv(a->csv), a->csv);
    } else {
      if (a->cdms.empty()) throw InputError("realism: give CDMs of one event (or --csv FILE)");
      const auto series = load_cdms(a->cdms, std::nullopt, a->lenient_units, false);
      compute::SeriesSamplesOptions so;
      so.object =
          a->object == 1 ? compute::RealismObject::primary : compute::RealismObject::secondary;
      so.add_reference_covariance = a->covariance != "own";
      so.decorrelate = a->covariance == "decorrelated";
      s = compute::mahalanobis_samples_from_series(series, so);
    }
    compute::ScaleIntervalOptions io;
    io.alpha = a->alpha;
    io.nu = s.nu;
    io.statistic = *compute::parse_edf_statistic(a->statistic);
    const compute::ScaleInterval r = compute::scale_interval(s.m2(), io);
    if (!a->png.empty()) write_png(a->png, *report::ks_figure(r, 300));
    if (a->json) {
      nlohmann::json j = compute::to_json(r);
      j["series"] = compute::to_json(s);
      std::printf("%s\n", j.dump(1).c_str());
      return 0;
    }
    std::printf("%s %s: %d samples of M^2 (%s), %s test at alpha %.3g\n",
                s.object.empty() ? "residuals" : s.object.c_str(), s.designator.c_str(), r.n,
                s.covariance_used.c_str(), compute::edf_statistic_name(r.statistic), r.alpha);
    if (r.consistent) {
      std::printf("  %.0f %% interval of the sigma scale factor: [%.4g, %.4g]\n",
                  100 * (1 - r.alpha), r.k_min, r.k_max);
    } else {
      std::printf(
          "  no single scale factor is consistent with these samples (k_min %.4g > k_max %.4g)\n",
          r.k_min, r.k_max);
    }
    std::printf("  k_hat (least statistic) %.4g, k_hat (moments) %.4g\n", r.k_hat, r.k_hat_mom);
    std::printf("  at k = 1: statistic %.4g, p %.4g, critical %.4g\n", r.d_at_1, r.p_at_1,
                r.d_crit);
    for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
    return 0;
  };
}

std::function<int()> add_history_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "history", "group CDMs into events and follow Pc, miss and covariance towards TCA");
  auto a = std::make_shared<HistoryArgs>();
  sub->add_option("CDM", a->cdms, "CDMs (or folders of them)")->required();
  sub->add_option("--hbr", a->hbr_m, "hard-body radius for CDMs without one [m]");
  sub->add_option("--window", a->window_s, "TCAs of one event differ by less than this [s]")
      ->capture_default_str();
  sub->add_flag("--box-from-series", a->box_from_series,
                "each event's realistic box from its own CDMs (KS); the box maximum is tracked");
  sub->add_option("--yellow", a->yellow, "yellow threshold [-]")->capture_default_str();
  sub->add_option("--red", a->red, "red threshold [-]")->capture_default_str();
  sub->add_flag("--lenient-units", a->lenient_units, "as for apsis pc");
  sub->add_flag("--json", a->json, "print the events as JSON");
  sub->add_option("--png", a->png, "draw the (first) event's history to this PNG");
  return [a]() {
    const auto all = load_cdms(a->cdms, a->hbr_m, a->lenient_units, true);
    compute::HistoryOptions ho;
    ho.tca_window_s = a->window_s;
    ho.box_from_series = a->box_from_series;
    const std::vector<compute::EventHistory> events = compute::group_into_events(all, ho);
    if (!a->png.empty() && !events.empty()) {
      write_png(a->png, *report::history_figure(events.front(), a->yellow, a->red, 300));
    }
    if (a->json) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& h : events) j.push_back(compute::to_json(h));
      std::printf("%s\n", j.dump(1).c_str());
      return 0;
    }
    for (const auto& h : events) {
      std::printf("%s vs %s, TCA %s UTC: %zu CDMs, Pc %s\n", h.primary_name.c_str(),
                  h.secondary_name.c_str(), h.tca.iso(3).c_str(), h.entries.size(),
                  h.pc_trend.c_str());
      for (const auto& e : h.entries) {
        std::printf("  %6.2f d  Pc %.3e", e.days_to_tca, e.pc);
        if (e.pc_box_max) std::printf("  box max %.3e", *e.pc_box_max);
        std::printf("  miss %9.1f m  sigma %9.1f m  %s\n", e.miss_m, e.sigma_major_m,
                    e.source.c_str());
      }
    }
    return 0;
  };
}

}  // namespace apsis::cli
