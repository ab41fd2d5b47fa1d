// LFC generator step against the number of obstacles (1, 10, 100, 1000). The daemon runs it at
// 100 Hz, so a step must stay far inside 10 ms. Registered in CTest (label bench) as a short
// run that asserts nothing about timings.

#include "lfc/guidance/lfc_generator.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

void BM_LfcStep(benchmark::State& state) {
  using namespace lfc::guidance;
  LfcGenerator g(LfcConfig{}, 0.28);  // the AR.Drone's body radius
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<ObstacleState> obs(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Spread over a 6 m x 6 m room, some inside the field of the vehicle at the origin.
    obs[i].pos_W_m = {0.2 * static_cast<double>(i % 30) - 3.0, 0.2 * static_cast<double>((i / 30) % 30) - 3.0, 1.0};
    obs[i].vel_W_mps = {0.1, -0.05, 0.0};
    obs[i].radius_m = 0.2;
    obs[i].zone_radius_m = 0.6;
  }
  TrajectorySample leader;
  leader.pos_W_m = {0.05, 0.0, 1.0};
  leader.vel_W_mps = {0.05, 0.02, 0.0};
  const VehicleSample vehicle{{0.0, 0.01, 1.0}, {0.04, 0.0, 0.0}};
  g.reset(vehicle.pos_W_m);
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.step(leader, vehicle, obs, 0.01));
    benchmark::DoNotOptimize(g.output().pos_W_m.data());
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_LfcStep)->Arg(1)->Arg(10)->Arg(100)->Arg(1000);

}  // namespace

BENCHMARK_MAIN();
