// Cost per simulated second of each tyre kind: one wheel (a 1 t body on one
// tyre) over 200 m of the published forestry terrain (its rational PSD) at
// 5 km/h (144 s), dopri5 with 100 Hz output. Reported: wall time per run,
// simulated seconds per wall-clock second, and steps. The same wheel in every
// case; only the tyre kind changes (lateral slip adds one state).
#include <benchmark/benchmark.h>

#include <string>

#include "roughride/model/description.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/simulate.hpp"

namespace {

std::string wheel(const std::string& tire, bool lateral = true) {
  return R"(
name: bench-wheel
bodies:
  body: {mass: 2400, position: [0, 0, 0.8], dofs: )" + std::string(lateral ? "[z, y]" : "[z]") + R"(}
points:
  wheel: {body: body, position: [0, 0, 0.8]}
tires:
  tire: {point: wheel, damping: 2000, )" + std::string(lateral ? "lateral: {stiffness: 102000, relaxation_length: 0.4}, " : "") +
         tire + R"(}
channels:
  az: {quantity: acceleration, body: body, dof: z}
)";
}

void BM_TireKind(benchmark::State& state, const char* tire) {
  using namespace roughride;
  // The ring's body moves in x, z and spin only: no lateral slip on it.
  const bool ring = std::string(tire).find("rigid_ring") != std::string::npos;
  const Model model = compile_model(parse_model(wheel(tire, !ring), "bench"));
  RoadLoadOptions road_options;
  road_options.length = 200;
  road_options.dx = 0.05;
  road_options.seed = 1;
  static const RoadProfile road = load_road("hac:mu1=0.19,mu2=2.00,mu3=0.76,mu4=0.2,mu5=0.003", road_options);
  SimulationOptions opt;
  opt.speed = 5 / 3.6;
  opt.rate = 100;
  std::size_t steps = 0;
  for (auto _ : state) {
    const SimulationSummary s = simulate(model, &road, opt);
    steps = s.steps;
    benchmark::DoNotOptimize(s.channel_stats[0].rms);
  }
  const double simulated = road.length() / opt.speed;
  state.counters["realtime_factor"] =
      benchmark::Counter(simulated * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps"] = double(steps);
}

BENCHMARK_CAPTURE(BM_TireKind, point, "kind: point, stiffness: 118000")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TireKind, enveloping,
                  "kind: enveloping, stiffness: 118000, cams: {half_length: 0.8, height: 0.8, exponent: 1.8, spacing: 0.5}")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TireKind, footprint_chord, "kind: footprint, contact: chord, radius: 0.8, stiffness: 124000")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TireKind, footprint_radial_springs, "kind: footprint, radius: 0.8, stiffness: 124000")
    ->Unit(benchmark::kMillisecond);
// The rigid ring (the tractor-semitrailer study's truck set) on point contact
// and on the tandem-cam road: three more DOFs and a 61 Hz ring mode per tyre.
BENCHMARK_CAPTURE(BM_TireKind, rigid_ring,
                  "kind: rigid_ring, stiffness: 1.0e6, ring: {mass: 45, inertia: 10.8, sidewall_vertical: 5.7e6, "
                  "sidewall_longitudinal: 0.93e6, sidewall_rotational: 2.4e5, effective_radius: 0.49}")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TireKind, rigid_ring_cams,
                  "kind: rigid_ring, stiffness: 1.0e6, ring: {mass: 45, inertia: 10.8, sidewall_vertical: 5.7e6, "
                  "sidewall_longitudinal: 0.93e6, sidewall_rotational: 2.4e5, effective_radius: 0.49}, "
                  "cams: {half_length: 0.51, height: 0.51, exponent: 1.8, spacing: 0.286}")
    ->Unit(benchmark::kMillisecond);

// The whole tractor-semitrailer (91 DOF, 22 rigid rings on the tandem-cam
// road, surface tyres): 300 m of class B at 80 km/h (13.5 s simulated).
// 300 m of two-track class B at the tractor-semitrailer's track width.
const roughride::RoadProfile& tractor_road() {
  using namespace roughride;
  static const RoadProfile road = [] {
    RoadLoadOptions o;
    o.length = 300;
    o.tracks = 2;
    o.coherence = "parametric:class=B";
    o.track_width = 1.85;
    return load_road("iso8608:B", o);
  }();
  return road;
}

void BM_TractorSemitrailer(benchmark::State& state) {
  using namespace roughride;
  const Model model = load_model("tractor-semitrailer");
  const RoadProfile& road = tractor_road();
  SimulationOptions opt;
  opt.speed = 80 / 3.6;
  opt.rate = 500;
  opt.channels = {model.find_channel("seat.az")};
  std::size_t steps = 0;
  for (auto _ : state) {
    const SimulationSummary s = simulate(model, &road, opt);
    steps = s.steps;
    benchmark::DoNotOptimize(s.channel_stats[0].rms);
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(road.length() / opt.speed * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps"] = double(steps);
}
BENCHMARK(BM_TractorSemitrailer)->Unit(benchmark::kMillisecond)->Iterations(2);

// The same tractor-semitrailer coasting down from 80 km/h over 300 m of
// class B (the speed a state, the road load and the tyres' horizontal forces
// coupled to it): the coastdown calibration's unit of work.
void BM_TractorSemitrailerCoastdown(benchmark::State& state) {
  using namespace roughride;
  const Model model = load_model("tractor-semitrailer");
  const RoadProfile& road = tractor_road();
  SimulationOptions opt;
  opt.speed = 80 / 3.6;
  opt.longitudinal = LongitudinalMode::coastdown;
  opt.rate = 100;
  opt.channels = {model.find_channel("seat.az")};
  double simulated = 0;
  for (auto _ : state) {
    const SimulationSummary s = simulate(model, &road, opt);
    simulated = s.duration;
    benchmark::DoNotOptimize(s.channel_stats[0].rms);
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(simulated * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["simulated_s"] = simulated;
}
BENCHMARK(BM_TractorSemitrailerCoastdown)->Unit(benchmark::kMillisecond)->Iterations(2);

// The skidder (four footprint tyres of radius 0.8 m on the radial-spring
// contact, two tracks) over 200 m of class D at 5 km/h (144 s simulated).
void BM_SkidderFootprint(benchmark::State& state) {
  using namespace roughride;
  const Model model = load_model("skidder");
  RoadLoadOptions road_options;
  road_options.length = 200;
  road_options.tracks = 2;
  road_options.coherence = "parametric:class=D";
  static const RoadProfile road = load_road("iso8608:D", road_options);
  SimulationOptions opt;
  opt.speed = 5 / 3.6;
  opt.rate = 100;
  double simulated = 0;
  for (auto _ : state) {
    const SimulationSummary s = simulate(model, &road, opt);
    simulated = s.duration;
    benchmark::DoNotOptimize(s.steps);
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(simulated * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SkidderFootprint)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
