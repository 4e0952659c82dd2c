// bench/pc_bench.cpp: cost of every Pc method over 1000 encounters made from the shared CDMs
// (../shared/cdm-samples, read in place; the bundled event when absent), one at a time and
// batched; Monte Carlo throughput in samples per second on 1 and 2 threads; and, in the same
// run, the 2-D Pc as a user would script it with scipy's dblquad and as a vectorised numpy
// Gauss-Legendre rule (bench/numpy_pc.py), with the time ratios.
// Run: build/bench/apsis_bench_pc [--benchmark_filter=...] [--no-scipy]; --mc-legacy-only runs
// only the comparison of "mc" with its legacy kernel.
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
#include "compute/pc/monte_carlo.h"
#include "compute/pc/monte_carlo_shared.h"
#include "compute/pc/pc_method.h"
#include "compute/pc/principal_plane.h"
#include "compute/stats/random.h"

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

// The linear Monte Carlo ("mc") as it was before its batches (compute/pc/monte_carlo_linear.cpp
// up to this branch: one generator a block of 65536 trials, three standard_normal_pair calls and
// the hit test a trial), kept here as the baseline of the same run, one thread.
int64_t legacy_linear_hits(const Vector6d& m, const Matrix6d& l, double hbr2, Xoshiro256pp& g,
                           const ZigguratTables& t, int64_t n) {
  const double m0 = m(0), m1 = m(1), m2 = m(2), m3 = m(3), m4 = m(4), m5 = m(5);
  const double l00 = l(0, 0);
  const double l10 = l(1, 0), l11 = l(1, 1);
  const double l20 = l(2, 0), l21 = l(2, 1), l22 = l(2, 2);
  const double l30 = l(3, 0), l31 = l(3, 1), l32 = l(3, 2), l33 = l(3, 3);
  const double l40 = l(4, 0), l41 = l(4, 1), l42 = l(4, 2), l43 = l(4, 3), l44 = l(4, 4);
  const double l50 = l(5, 0), l51 = l(5, 1), l52 = l(5, 2), l53 = l(5, 3), l54 = l(5, 4),
               l55 = l(5, 5);
  int64_t hits = 0;
  for (int64_t i = 0; i < n; ++i) {
    double z0, z1, z2, z3, z4, z5;
    standard_normal_pair(g, t, z0, z1);
    standard_normal_pair(g, t, z2, z3);
    standard_normal_pair(g, t, z4, z5);
    const double x = m0 + l00 * z0;
    const double y = m1 + l10 * z0 + l11 * z1;
    const double z = m2 + l20 * z0 + l21 * z1 + l22 * z2;
    const double vx = m3 + l30 * z0 + l31 * z1 + l32 * z2 + l33 * z3;
    const double vy = m4 + l40 * z0 + l41 * z1 + l42 * z2 + l43 * z3 + l44 * z4;
    const double vz = m5 + l50 * z0 + l51 * z1 + l52 * z2 + l53 * z3 + l54 * z4 + l55 * z5;
    const double cx = y * vz - z * vy, cy = z * vx - x * vz, cz = x * vy - y * vx;
    hits += (cx * cx + cy * cy + cz * cz < hbr2 * (vx * vx + vy * vy + vz * vz)) ? 1 : 0;
  }
  return hits;
}

int64_t legacy_mc_hits(const PcInput& in, int64_t n, uint64_t seed) {
  using namespace mc_detail;
  constexpr int64_t kBlock = 1 << 16;
  const RelativeGaussian rg = relative_gaussian(in);
  const Matrix6d l = psd_factor<6>(rg.cov, nullptr);
  const ZigguratTables& t = ziggurat_tables();
  int64_t hits = 0;
  for (int64_t b = 0; b * kBlock < n; ++b) {
    Xoshiro256pp g(seed, stream_id(kTagMc, b));
    hits += legacy_linear_hits(rg.mean, l, in.hbr * in.hbr, g, t, std::min(kBlock, n - b * kBlock));
  }
  return hits;
}

// "mc" on one thread against its legacy kernel, same run, same event (the first encounter),
// CPU time, best of 5: samples per second and the ratio; both estimates with their intervals.
void compare_mc_with_legacy() {
  const PcInput& in = encounters().front();
  constexpr int64_t kN = 4'000'000;
  PcOptions opt;
  opt.samples = kN;
  opt.threads = 1;
  int64_t legacy_hits = 0, hits = 0;
  const double legacy_s =
      seconds_per_eval([&] { legacy_hits = legacy_mc_hits(in, kN, opt.seed); }, kN, 0.3);
  const double new_s = seconds_per_eval([&] { hits = pc_mc(in, opt).hits; }, kN, 0.3);
  const PcInterval a = mc_detail::clopper_pearson(legacy_hits, kN);
  const PcInterval b = mc_detail::clopper_pearson(hits, kN);
  std::printf(
      "\nmc (linear motion), one thread, %lld trials, same run (CPU time, best of 5):\n"
      "  legacy kernel %7.1f M samples/s; Pc %.5e [%.5e, %.5e]\n"
      "  batches       %7.1f M samples/s; Pc %.5e [%.5e, %.5e]\n"
      "  ratio         %7.2f x\n",
      static_cast<long long>(kN), 1e-6 / legacy_s, double(legacy_hits) / kN, a.lo, a.hi,
      1e-6 / new_s, double(hits) / kN, b.lo, b.hi, legacy_s / new_s);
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
  bool no_scipy = false, mc_legacy_only = false;
  std::vector<char*> args0 = apsis::bench::take_flag(argc, argv, "--no-scipy", &no_scipy);
  std::vector<char*> args = apsis::bench::take_flag(static_cast<int>(args0.size()), args0.data(),
                                                    "--mc-legacy-only", &mc_legacy_only);
  if (mc_legacy_only) {
    compare_mc_with_legacy();
    return 0;
  }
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
  compare_mc_with_legacy();
  foster_distribution();
  compare_with_numpy();
  if (scipy) compare_with_scipy();
  return 0;
}
