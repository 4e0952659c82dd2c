// MAV-lite speed: one ascent (burn 1, coast, burn 2) nominal and dispersed, and the UqModel
// evaluation that the UQ studies call (inputs in spec units, outputs in reporting units).
#include <benchmark/benchmark.h>

#include "compute/mav/mav_uq.h"
#include "compute/mav/model.h"

namespace {
using namespace apsis::compute;

// A 2-3 sigma dispersed input set: every error class non-zero, a large launch-azimuth offset.
MavInputs dispersed() {
  MavInputs in;
  in.k_T = 1.02;
  in.k_Isp = 0.995;
  in.dm_p = -1.0;
  in.eps_p = 0.08;
  in.eps_y = -0.1;
  in.K = 1.9;
  in.dm_inert = 2.0;
  in.dx_cg = 0.03;
  in.y_cg = -1.5;
  in.k_CD = 1.08;
  in.k_CN = 0.85;
  in.k_Cm = 1.25;
  in.k_rho = 0.9;
  in.dT = 8.0;
  in.w_E = -12.0;
  in.w_N = 10.0;
  in.dpsi_L = 150.0;
  in.de0 = 0.7;
  in.att_roll = 0.5;
  in.att_pitch = -0.2;
  in.att_yaw = 0.15;
  in.b_gx = 0.05, in.b_gy = -0.08, in.b_gz = 0.03;
  in.b_ax = 80.0, in.b_ay = -60.0, in.b_az = 40.0;
  in.s_a = 150.0;
  return in;
}

void BM_MavNominal(benchmark::State& state) {
  const MavInputs in;
  for (auto _ : state) {
    const MavOutputs o = run_mav(in);
    benchmark::DoNotOptimize(o.periapsis_alt);
  }
}
BENCHMARK(BM_MavNominal)->Unit(benchmark::kMicrosecond);

void BM_MavDispersed(benchmark::State& state) {
  const MavInputs in = dispersed();
  for (auto _ : state) {
    const MavOutputs o = run_mav(in);
    benchmark::DoNotOptimize(o.periapsis_alt);
  }
}
BENCHMARK(BM_MavDispersed)->Unit(benchmark::kMicrosecond);

// With the trajectory recorded (the 3-D render's call): ~1,600 points.
void BM_MavNominalWithTrajectory(benchmark::State& state) {
  const MavInputs in;
  MavTrajectory tr;
  for (auto _ : state) {
    const MavOutputs o = run_mav(in, {}, &tr);
    benchmark::DoNotOptimize(o.periapsis_alt);
  }
  state.counters["points"] = static_cast<double>(tr.points.size());
}
BENCHMARK(BM_MavNominalWithTrajectory)->Unit(benchmark::kMicrosecond);

void BM_MavUqEvaluate(benchmark::State& state) {
  const UqModel m = mav_uq_model();
  double x[kMavInputCount], y[kMavOutputCount];
  mav_inputs_to(dispersed(), x);
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.evaluate(x, y));
  }
}
BENCHMARK(BM_MavUqEvaluate)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
