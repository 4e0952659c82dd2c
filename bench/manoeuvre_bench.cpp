// bench/manoeuvre_bench.cpp: the manoeuvre trade space of the bundled default event (issue 12's
// goal: a 200 x 200 grid of lead time x delta-v with its Pc'_box over a 10 x 31 box in under a
// second on one core), each dynamics model; then, in the same run, the same nodes computed by a
// plain numpy + scipy script (Clohessy-Wiltshire displacement, dblquad 2-D Pc at every box node,
// bench/scipy_manoeuvre.py) on a subset of the grid, as a time ratio with the worst relative
// difference of the values.
// Run: build/bench/apsis_bench_manoeuvre [--benchmark_filter=...] [--no-scipy]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench/bench_flags.h"
#include "compute/ccsds/cdm_reader.h"
#include "compute/conjunction/conjunction.h"
#include "compute/frames/rtn.h"
#include "compute/manoeuvre/trade_space.h"
#include "compute/scaling/scaled_encounter.h"

namespace fs = std::filesystem;
using namespace apsis::compute;

namespace {

const Conjunction& event() {
  static const Conjunction c = conjunction_from_cdm(
      read_cdm_file(std::string(APSIS_SOURCE_DIR) + "/data/events/default.cdm"));
  return c;
}

TradeSpaceOptions grid_options(DynamicsModel model, int leads, int dv_per_sign) {
  TradeSpaceOptions o;
  o.lead_s = default_lead_grid(event(), leads);
  o.dv_mps = default_dv_grid(1.0, dv_per_sign);
  o.propagation.model = model;
  o.box = RealisticBox{0.7, 1.4, 0.8, 1.9};
  o.box_source = "bench";
  o.box_nodes_kp = 10;
  o.box_nodes_ks = 31;
  o.rescreen = false;
  return o;
}

void grid_200x200(benchmark::State& state) {
  const auto model = static_cast<DynamicsModel>(state.range(0));
  const TradeSpaceOptions o = grid_options(model, 200, 100);
  size_t nodes = 0;
  for (auto _ : state) {
    const TradeSpace t = manoeuvre_trade_space(event(), o);
    nodes = t.pc_box.size();
    benchmark::DoNotOptimize(t.pc_box.data());
  }
  state.SetLabel(std::string(dynamics_model_name(model)) + ", " + std::to_string(nodes) +
                 " nodes, box 10 x 31");
  state.counters["us_per_node"] =
      benchmark::Counter(double(nodes) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void rescreen(benchmark::State& state) {
  TradeSpaceOptions o = grid_options(DynamicsModel::j2, 40, 24);
  o.rescreen = true;
  for (auto _ : state) {
    const TradeSpace t = manoeuvre_trade_space(event(), o);
    benchmark::DoNotOptimize(t.recommended);
  }
}

// The same nodes by numpy + scipy: a subset of the cw grid (every 20th lead, every 10th dv).
void compare_with_scipy() {
  const Conjunction& c = event();
  TradeSpaceOptions full = grid_options(DynamicsModel::cw, 200, 100);
  TradeSpaceOptions sub = full;
  sub.lead_s.clear();
  sub.dv_mps.clear();
  for (size_t i = 0; i < full.lead_s.size(); i += 40) sub.lead_s.push_back(full.lead_s[i]);
  for (size_t i = 0; i < full.dv_mps.size(); i += 20) sub.dv_mps.push_back(full.dv_mps[i]);
  const TradeSpace ours = manoeuvre_trade_space(c, sub);

  const ScaledEncounter enc = make_scaled_encounter(c);
  const double r0 = c.primary.r_eci.norm();
  const Eigen::Matrix<double, 2, 3> plane_rtn =
      enc.axes * rtn_to_inertial(c.primary.r_eci, c.primary.v_eci);
  nlohmann::json in;
  in["n"] = std::sqrt(kMuEarth / (r0 * r0 * r0));
  in["miss"] = {enc.miss(0), enc.miss(1)};
  in["ap"] = {{enc.cov_primary(0, 0), enc.cov_primary(0, 1)},
              {enc.cov_primary(1, 0), enc.cov_primary(1, 1)}};
  in["as"] = {{enc.cov_secondary(0, 0), enc.cov_secondary(0, 1)},
              {enc.cov_secondary(1, 0), enc.cov_secondary(1, 1)}};
  in["r"] = enc.hbr;
  in["plane_rtn"] = {{plane_rtn(0, 0), plane_rtn(0, 1), plane_rtn(0, 2)},
                     {plane_rtn(1, 0), plane_rtn(1, 1), plane_rtn(1, 2)}};
  in["direction"] = {0, 1, 0};
  for (double l : sub.lead_s) {
    for (double v : sub.dv_mps) in["nodes"].push_back({l, v});
  }
  for (int a = 0; a < 10; ++a) {
    for (int b = 0; b < 31; ++b) {
      in["box"].push_back(
          {0.7 * std::pow(1.4 / 0.7, a / 9.0), 0.8 * std::pow(1.9 / 0.8, b / 30.0)});
    }
  }
  const fs::path dir = fs::temp_directory_path() / "apsis-bench";
  fs::create_directories(dir);
  std::ofstream(dir / "manoeuvre_in.json") << in.dump();
  const std::string cmd = "/usr/bin/python3 " + std::string(APSIS_SOURCE_DIR) +
                          "/bench/scipy_manoeuvre.py " + (dir / "manoeuvre_in.json").string() +
                          " " + (dir / "manoeuvre_out.json").string();
  if (std::system(cmd.c_str()) != 0) {
    std::printf("scipy comparison skipped: %s failed (install python3-scipy)\n", cmd.c_str());
    return;
  }
  const auto out = nlohmann::json::parse(std::ifstream(dir / "manoeuvre_out.json"));
  const double scipy_node_s = out["seconds_per_node"];
  double worst = 0;
  for (size_t i = 0; i < ours.pc_box.size(); ++i) {
    for (const auto& [key, mine] :
         {std::pair{"pc", ours.pc[i]}, std::pair{"pc_box", ours.pc_box[i]}}) {
      const double s = out[key][i];
      if (s > 1e-250) worst = std::max(worst, std::fabs(mine - s) / s);
      if (s > 1e-250 && std::fabs(mine - s) > 1e-6 * s) {
        std::printf("  node %zu %s: apsis %.6e scipy %.6e\n", i, key, mine, s);
      }
    }
  }
  // apsis on the whole 200 x 200 grid, timed here.
  const auto t0 = std::chrono::steady_clock::now();
  const TradeSpace t = manoeuvre_trade_space(c, full);
  const double ours_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double scipy_grid_s = scipy_node_s * t.pc_box.size();
  std::printf("\ntrade space 200 x 200, box 10 x 31 (cw), same run:\n");
  std::printf("  apsis          %10.3f s for the grid (%.2f us a node, one core)\n", ours_s,
              1e6 * ours_s / t.pc_box.size());
  std::printf("  numpy + scipy  %10.3f s a node on %zu nodes: %.0f s for the grid\n", scipy_node_s,
              ours.pc_box.size(), scipy_grid_s);
  std::printf("  ratio          %10.0f x faster; worst relative difference %.2e\n",
              scipy_grid_s / ours_s, worst);
}

}  // namespace

BENCHMARK(grid_200x200)
    ->Arg(static_cast<int>(DynamicsModel::cw))
    ->Arg(static_cast<int>(DynamicsModel::two_body))
    ->Arg(static_cast<int>(DynamicsModel::j2))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(rescreen)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  bool no_scipy = false;
  std::vector<char*> args = apsis::bench::take_flag(argc, argv, "--no-scipy", &no_scipy);
  const bool scipy = !no_scipy;
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (scipy) compare_with_scipy();
  return 0;
}
