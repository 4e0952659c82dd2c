// bench/pc_bench.cpp: cost of every Pc method over 1000 encounters made from the shared CDMs
// (../shared/cdm-samples, read in place; the bundled event when absent), one at a time and
// batched; Monte Carlo throughput in samples per second on 1 and 2 threads; and, in the same
// run, the 2-D Pc as a user would script it with scipy's dblquad and as a vectorised numpy
// Gauss-Legendre rule (bench/numpy_pc.py), with the time ratios.
// Run: build/bench/apsis_bench_pc [--benchmark_filter=...] [--no-scipy]
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_flags.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/encounter.h"
#include "compute/pc/foster.h"
#include "compute/pc/pc_method.h"
#include "compute/pc/principal_plane.h"

using namespace apsis::compute;
namespace fs = std::filesystem;

namespace {

// The thread's CPU time [s]: the machine is shared, and wall time counts the other processes'
// turns on the cores (Google Benchmark's CPU column, likewise).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The events of every readable shared CDM (HBR 10 m where the file gives none), then 1000
// encounters from them with covariances scaled by K in [0.5, 2] and radii by [0.5, 2].
std::vector<PcInput> make_encounters() {
  std::vector<PcInput> base;
  const fs::path shared = std::getenv("APSIS_SHARED_DIR")
                              ? fs::path(std::getenv("APSIS_SHARED_DIR"))
                              : fs::path(APSIS_SHARED_DIR_DEFAULT);
  std::vector<fs::path> files;
  if (fs::exists(shared / "cdm-samples")) {
    for (const auto& e : fs::recursive_directory_iterator(shared / "cdm-samples")) {
      if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) files.push_back(fs::path(APSIS_SOURCE_DIR) / "data/events/default.cdm");
  for (const auto& f : files) {
    try {
      CdmReadOptions ro;
      ro.lenient_units = true;
      const Cdm cdm = read_cdm_file(f.string(), ro);
      ConjunctionOptions co;
      if (!cdm.hbr_comment_m) co.hbr_m = 10.0;
      const Conjunction c = conjunction_from_cdm(cdm, co);
      const PcInput in = pc_input(c, make_encounter(c));
      const PrincipalPlane p = principal_plane(in.plane, in.hbr);
      if (p.usable && p.sigma_x > 0) base.push_back(in);
    } catch (const std::exception&) {
      // The documented malformed samples.
    }
  }
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(std::log(0.5), std::log(2.0));
  std::vector<PcInput> out;
  for (int i = 0; i < 1000; ++i) {
    PcInput in = base[i % base.size()];
    const double k = std::exp(u(rng));
    in.plane.cov *= k * k;
    in.c1 *= k * k;
    in.c2 *= k * k;
    in.hbr *= std::exp(u(rng));
    out.push_back(in);
  }
  std::printf("encounters: 1000 from %zu shared events\n", base.size());
  return out;
}

const std::vector<PcInput>& encounters() {
  static const std::vector<PcInput> e = make_encounters();
  return e;
}

void one_at_a_time(benchmark::State& state, const PcMethod* m) {
  const auto& cases = encounters();
  PcOptions opt;
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(m->compute(cases[i++ % cases.size()], opt).pc);
  state.SetItemsProcessed(state.iterations());
}

void batched(benchmark::State& state, const PcMethod* m) {
  const auto& cases = encounters();
  PcOptions opt;
  for (auto _ : state) benchmark::DoNotOptimize(m->compute_batch(cases, opt).size());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cases.size()));
}

// Monte Carlo: samples per second on one event (the bundled-style fast encounter).
void mc_throughput(benchmark::State& state, const PcMethod* m) {
  PcOptions opt;
  opt.samples = 10'000'000;
  opt.threads = static_cast<int>(state.range(0));
  const PcInput& in = encounters().front();
  for (auto _ : state) benchmark::DoNotOptimize(m->compute(in, opt).hits);
  state.SetItemsProcessed(state.iterations() * opt.samples);
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(opt.samples), benchmark::Counter::kIsIterationInvariantRate);
}

// How Foster's cost spreads over the 1000 encounters: the common rule (nested Gauss-Chebyshev,
// 15 or 31 nodes) takes most; the hard ones (the disk large against the minor sigma, or the
// mean tens of sigmas out) are the rest, counted apart.
void foster_distribution() {
  std::vector<double> us, hard_us;
  for (const PcInput& in : encounters()) {
    const double t0 = cpu_seconds();
    int reps = 0;
    double sink = 0;
    int terms = 0;
    do {
      for (int k = 0; k < 16; ++k) {  // the CPU clock is a system call: read it every 16
        const PcResult r = pc_foster(in.plane, in.hbr);
        sink += r.pc;
        terms = r.terms;
        ++reps;
      }
    } while (cpu_seconds() - t0 < 2e-4);
    us.push_back((cpu_seconds() - t0) * 1e6 / reps);
    if (terms != 15 && terms != 31) hard_us.push_back(us.back());
    benchmark::DoNotOptimize(sink);
  }
  std::sort(us.begin(), us.end());
  double mean = 0, hard_mean = 0;
  for (double u : us) mean += u;
  mean /= us.size();
  for (double u : hard_us) hard_mean += u;
  hard_mean /= std::max<size_t>(1, hard_us.size());
  const auto at = [&](double q) { return us[static_cast<size_t>(q * (us.size() - 1))]; };
  std::printf(
      "\nfoster per evaluation (CPU time) over the 1000 encounters: median %.2f us, p75 %.2f, p90 "
      "%.2f, "
      "p99 %.1f, mean %.2f us; %.0f %% at or under 1 us; the %zu outside the common rule: "
      "mean %.2f us\n",
      at(0.5), at(0.75), at(0.9), at(0.99), mean,
      100.0 * (std::upper_bound(us.begin(), us.end(), 1.0) - us.begin()) / us.size(),
      hard_us.size(), hard_mean);
}

// Seconds per evaluation of f() over n encounters, repeated to at least `seconds`, the best of 5
// such runs, in CPU time (the machine is shared: the best is the least disturbed).
template <class F>
double seconds_per_eval(F&& f, size_t n, double seconds = 0.2) {
  double best = 1e300;
  for (int run = 0; run < 5; ++run) {
    const double t0 = cpu_seconds();
    int reps = 0;
    double elapsed = 0;
    do {
      f();
      ++reps;
      elapsed = cpu_seconds() - t0;
    } while (elapsed < seconds);
    best = std::min(best, elapsed / (reps * static_cast<double>(n)));
  }
  return best;
}

// Foster one at a time and batched against the vectorised numpy Gauss-Legendre rule of
// bench/numpy_pc.py (256 nodes, every encounter at once), on all 1000 encounters, same run.
void compare_with_numpy() {
  const auto& cases = encounters();
  const size_t n = cases.size();
  nlohmann::json in = {{"cases", nlohmann::json::array()}};
  std::vector<EncounterPlane> planes;
  std::vector<double> hbr;
  for (const PcInput& c : cases) {
    const PrincipalPlane p = principal_plane(c.plane, c.hbr);
    in["cases"].push_back(
        {{"xm", p.xm}, {"ym", p.ym}, {"sx", p.sigma_x}, {"sy", p.sigma_y}, {"r", c.hbr}});
    planes.push_back(c.plane);
    hbr.push_back(c.hbr);
  }
  const fs::path dir = fs::temp_directory_path() / "apsis-bench";
  fs::create_directories(dir);
  std::ofstream(dir / "numpy_in.json") << in.dump();
  const std::string cmd = "/usr/bin/python3 " + std::string(APSIS_SOURCE_DIR) +
                          "/bench/numpy_pc.py " + (dir / "numpy_in.json").string() + " " +
                          (dir / "numpy_out.json").string();
  if (std::system(cmd.c_str()) != 0) {
    std::printf("numpy comparison skipped: %s failed (install python3-numpy, python3-scipy)\n",
                cmd.c_str());
    return;
  }
  const auto out = nlohmann::json::parse(std::ifstream(dir / "numpy_out.json"));
  const double numpy_s = out["seconds_per_eval"];
  std::vector<double> one(n);
  const double one_s = seconds_per_eval(
      [&] {
        for (size_t i = 0; i < n; ++i) one[i] = pc_foster(cases[i].plane, cases[i].hbr).pc;
      },
      n);
  std::vector<PcResult> batch(n);
  const double batch_s = seconds_per_eval([&] { pc_foster_batch(planes, hbr, batch); }, n);
  double worst_numpy = 0, worst_batch = 0;
  for (size_t i = 0; i < n; ++i) {
    const double np = out["pc"][i];
    if (one[i] > 1e-300) {
      worst_numpy = std::max(worst_numpy, std::fabs(np - one[i]) / one[i]);
      worst_batch = std::max(worst_batch, std::fabs(batch[i].pc - one[i]) / one[i]);
    }
  }
  std::printf(
      "\nfoster vs the vectorised numpy Gauss-Legendre rule (%d nodes), %zu encounters, "
      "same run (best of 5):\n",
      out["nodes"].get<int>(), n);
  std::printf("  numpy           %8.3f us per evaluation; worst relative difference %.2e\n",
              numpy_s * 1e6, worst_numpy);
  std::printf("  apsis one       %8.3f us per evaluation (%.1f x numpy)\n", one_s * 1e6,
              numpy_s / one_s);
  std::printf(
      "  apsis batch     %8.3f us per evaluation (%.1f x numpy; %.1f x one at a time); "
      "worst relative difference %.2e\n",
      batch_s * 1e6, numpy_s / batch_s, one_s / batch_s, worst_batch);
  // The manoeuvre trade space's form: one covariance and HBR, many misses (the first
  // encounter's covariance, the misses of all 1000 rotated onto it by their Mahalanobis length).
  const Matrix2d cov = cases.front().plane.cov;
  std::vector<Vector2d> misses;
  for (const PcInput& c : cases) misses.push_back(c.plane.miss);
  std::vector<double> pcs(n);
  const double many_s =
      seconds_per_eval([&] { pc_foster_many_misses(cov, cases.front().hbr, misses, pcs); }, n);
  std::printf(
      "  many misses     %8.3f us per evaluation (one covariance, the 1000 misses): "
      "40,000 x 310 would take %.2f s\n",
      many_s * 1e6, many_s * 40000 * 310);
}

// Foster against scipy's dblquad on the same 200 encounters, timed in this process.
void compare_with_scipy() {
  const auto& cases = encounters();
  const size_t n = 200;
  nlohmann::json in = {{"cases", nlohmann::json::array()}};
  std::vector<PrincipalPlane> planes;
  for (size_t i = 0; i < n; ++i) {
    const PrincipalPlane p = principal_plane(cases[i].plane, cases[i].hbr);
    planes.push_back(p);
    in["cases"].push_back(
        {{"xm", p.xm}, {"ym", p.ym}, {"sx", p.sigma_x}, {"sy", p.sigma_y}, {"r", cases[i].hbr}});
  }
  const fs::path dir = fs::temp_directory_path() / "apsis-bench";
  fs::create_directories(dir);
  std::ofstream(dir / "in.json") << in.dump();
  const std::string cmd = "/usr/bin/python3 " + std::string(APSIS_SOURCE_DIR) +
                          "/bench/scipy_pc.py " + (dir / "in.json").string() + " " +
                          (dir / "out.json").string();
  if (std::system(cmd.c_str()) != 0) {
    std::printf("scipy comparison skipped: %s failed (install python3-scipy)\n", cmd.c_str());
    return;
  }
  const auto out = nlohmann::json::parse(std::ifstream(dir / "out.json"));
  const double scipy_s = out["seconds_per_eval"];
  // apsis on the same cases, repeated to a measurable time.
  std::vector<double> ours(n);
  const auto t0 = std::chrono::steady_clock::now();
  int reps = 0;
  do {
    for (size_t i = 0; i < n; ++i) {
      ours[i] = pc_foster_principal(planes[i].xm, planes[i].ym, planes[i].sigma_x,
                                    planes[i].sigma_y, cases[i].hbr)
                    .pc;
    }
    ++reps;
  } while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 0.5);
  const double ours_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / (reps * n);
  double worst = 0;
  for (size_t i = 0; i < n; ++i) {
    const double s = out["pc"][i];
    if (s > 1e-300) worst = std::max(worst, std::fabs(ours[i] - s) / s);
  }
  std::printf("\nfoster vs scipy dblquad (epsrel 1e-10), %zu encounters, same run:\n", n);
  std::printf("  scipy  %12.1f us per evaluation\n", scipy_s * 1e6);
  std::printf("  apsis  %12.3f us per evaluation\n", ours_s * 1e6);
  std::printf("  ratio  %12.0f x faster; worst relative difference %.2e\n", scipy_s / ours_s,
              worst);
}

}  // namespace

int main(int argc, char** argv) {
  bool no_scipy = false;
  std::vector<char*> args = apsis::bench::take_flag(argc, argv, "--no-scipy", &no_scipy);
  const bool scipy = !no_scipy;
  int n = static_cast<int>(args.size());
  for (const PcMethod* m : pc_methods()) {
    const std::string name = m->name();
    if (name.rfind("mc", 0) == 0) {
      benchmark::RegisterBenchmark(("mc_throughput/" + name).c_str(), mc_throughput, m)
          ->Arg(1)
          ->Arg(2)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
      continue;
    }
    benchmark::RegisterBenchmark(("one/" + name).c_str(), one_at_a_time, m);
    if (!m->needs_states()) {
      benchmark::RegisterBenchmark(("batch1000/" + name).c_str(), batched, m)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  foster_distribution();
  compare_with_numpy();
  if (scipy) compare_with_scipy();
  return 0;
}
