// Road-profile benchmarks: IRI throughput (target >= 50 M
// samples/s per core) and generation of a 100 km two-track profile at 5 cm
// (target < 2 s). Peak memory of the 1000 km case: bench/road_memory.sh.
#include <benchmark/benchmark.h>

#include "roughride/road/analysis.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/iri.hpp"

using namespace roughride;

namespace {

const RoadProfile& road_100km() {
  static const RoadProfile road = [] {
    GenerateOptions g;
    g.length = 100000;
    g.dx = 0.05;
    g.tracks = 2;
    g.coherence = parse_coherence("piecewise:n1=0.1", 1.8);
    return generate_profile(parse_psd_spec("iso8608:C"), g);
  }();
  return road;
}

void BM_Iri(benchmark::State& state) {
  const RoadProfile& road = road_100km();
  for (auto _ : state) benchmark::DoNotOptimize(iri(road, 0));
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(road.samples()));
  state.counters["samples"] = double(road.samples());
}
BENCHMARK(BM_Iri)->Unit(benchmark::kMillisecond);

void BM_Hri(benchmark::State& state) {
  const RoadProfile& road = road_100km();
  for (auto _ : state) benchmark::DoNotOptimize(hri(road));
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(road.samples()));
}
BENCHMARK(BM_Hri)->Unit(benchmark::kMillisecond);

void BM_Generate100kmTwoTrack(benchmark::State& state) {
  GenerateOptions g;
  g.length = 100000;
  g.dx = 0.05;
  g.tracks = 2;
  g.coherence = parse_coherence("piecewise:n1=0.1", 1.8);
  const RoadPsd psd = parse_psd_spec("iso8608:C");
  for (auto _ : state) {
    RoadProfile r = generate_profile(psd, g);
    benchmark::DoNotOptimize(r.tracks[1].back());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * 2 * 2000001);
}
BENCHMARK(BM_Generate100kmTwoTrack)->Unit(benchmark::kMillisecond);

void BM_GenerateHacFilter100km(benchmark::State& state) {
  GenerateOptions g;
  g.length = 100000;
  g.dx = 0.05;
  g.method = "filter";
  const RoadPsd psd = parse_psd_spec("hac:mu1=0.19,mu2=2.00,mu3=0.76,mu4=0.2,mu5=0.003");
  for (auto _ : state) {
    RoadProfile r = generate_profile(psd, g);
    benchmark::DoNotOptimize(r.tracks[0].back());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * 2000001);
}
BENCHMARK(BM_GenerateHacFilter100km)->Unit(benchmark::kMillisecond);

void BM_Analyze100kmTwoTrack(benchmark::State& state) {
  const RoadProfile& road = road_100km();
  AnalyzeOptions o;
  o.segment_length = 100;
  for (auto _ : state) {
    ProfileAnalysis a = analyze_profile(road, o);
    benchmark::DoNotOptimize(a.hri);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * 2 * std::int64_t(road.samples()));
}
BENCHMARK(BM_Analyze100kmTwoTrack)->Unit(benchmark::kMillisecond);

}  // namespace
