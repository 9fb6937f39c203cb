// The 9-DOF truck over 1 km of class B road at 90 km/h with 1 kHz output,
// per solver. Reported: wall time per run and the real-time factor
// (simulated seconds per wall-clock second).
#include <benchmark/benchmark.h>

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/simulate.hpp"

namespace {

void BM_TruckClassB(benchmark::State& state, roughride::SolverKind solver) {
  using namespace roughride;
  static const Model model = load_model("truck-trailer-9dof");
  RoadLoadOptions road_options;
  road_options.length = 1000;
  road_options.dx = 0.05;
  road_options.seed = 1;
  static const RoadProfile road = load_road("iso8608:B", road_options);
  SimulationOptions opt;
  opt.solver = solver;
  opt.speed = 90 / 3.6;
  opt.rate = 1000;
  double seat_rms = 0;
  std::size_t steps = 0;
  for (auto _ : state) {
    const SimulationSummary s = simulate(model, &road, opt);
    seat_rms = s.channel_stats[std::size_t(model.find_channel("seat.az"))].rms;
    steps = s.steps;
    benchmark::DoNotOptimize(seat_rms);
  }
  const double simulated = road.length() / opt.speed;
  state.counters["realtime_factor"] =
      benchmark::Counter(simulated * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["seat_az_rms"] = seat_rms;
  state.counters["steps"] = double(steps);
}

BENCHMARK_CAPTURE(BM_TruckClassB, dopri5, roughride::SolverKind::dopri5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TruckClassB, rk4, roughride::SolverKind::rk4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TruckClassB, implicit, roughride::SolverKind::implicit)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TruckClassB, exact, roughride::SolverKind::exact)->Unit(benchmark::kMillisecond);

}  // namespace
