// Frequency-domain analysis cost: σ of all channels of the
// 9-DOF truck over 2 000 frequencies (target < 20 ms).
#include <benchmark/benchmark.h>

#include "roughride/model/model.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/linearize.hpp"
#include "roughride/solve/spectral.hpp"

using namespace roughride;

namespace {

RoadInput truck_road() {
  RoadInput r;
  r.psd = parse_psd_spec("powerlaw:class=B");
  return r;
}

// Everything from the compiled model: linearisation, Hessenberg reduction,
// 2 000 frequencies, σ, bands, aw, the 1978 comparison and tyre estimates.
void BM_SpectralTruck2000(benchmark::State& state) {
  const Model m = load_model("truck-trailer-9dof");
  const RoadInput road = truck_road();
  SpectralOptions o;
  o.speed = 90 / 3.6;
  o.points = 2000;
  o.keep_psd = false;
  for (auto _ : state) benchmark::DoNotOptimize(spectral_analysis(m, road, o));
}
BENCHMARK(BM_SpectralTruck2000)->Unit(benchmark::kMillisecond);

// A speed sweep's inner step: linearisation and engine reused.
void BM_SpectralTruck2000Reused(benchmark::State& state) {
  const Model m = load_model("truck-trailer-9dof");
  const LinearModel lin = linearize(m);
  const FrequencyResponseEngine engine(lin, m);
  const RoadInput road = truck_road();
  SpectralOptions o;
  o.speed = 90 / 3.6;
  o.points = 2000;
  o.keep_psd = false;
  for (auto _ : state) benchmark::DoNotOptimize(spectral_analysis(m, lin, engine, road, o));
}
BENCHMARK(BM_SpectralTruck2000Reused)->Unit(benchmark::kMillisecond);

// The reference: frequency_response() (dense LU of jωI − A) at 2 000 frequencies.
void BM_LuFrequencyResponseTruck2000(benchmark::State& state) {
  const Model m = load_model("truck-trailer-9dof");
  const LinearModel lin = linearize(m);
  const std::vector<double> f = log_frequency_grid(0.1, 80, 2000);
  for (auto _ : state)
    for (double fi : f) benchmark::DoNotOptimize(frequency_response(lin, 2 * M_PI * fi));
}
BENCHMARK(BM_LuFrequencyResponseTruck2000)->Unit(benchmark::kMillisecond);

}  // namespace
