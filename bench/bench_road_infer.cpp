// The road from the ride: throughput of infer_road on a car's record (the
// published target: 1 000 km of record per minute on one core). A quarter
// car at 72 km/h over 10 km of class C, its body accelerometer at 100 Hz
// with 0.03 m/s² of noise; km of record per second reported, with and
// without the posterior draws of the IRI intervals.
#include <benchmark/benchmark.h>

#include <random>

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/road_inference.hpp"

using namespace roughride;

namespace {

const DriveRecord& car_record() {
  static const DriveRecord record = [] {
    const Model model = load_model("quarter-car");
    RoadLoadOptions ro;
    ro.length = 10040;
    ro.dx = 0.05;
    ro.seed = 8;
    const RoadProfile road = load_road("iso8608:C", ro);
    SimulationOptions so;
    so.speed = 20;
    so.rate = 100;
    so.distance = 10000;
    so.channels = {model.find_channel("body.az")};
    DriveRecord r;
    r.source = "bench";
    r.channel_names = {"body.az"};
    r.channels.resize(1);
    r.scale = {1.0};
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n01(0.0, 1.0);
    simulate(model, &road, so, [&](double t, double x, std::span<const double> v) {
      r.t.push_back(t);
      r.position.push_back(x);
      r.speed.push_back(so.speed);
      r.channels[0].push_back(v[0] + 0.2 + 0.03 * n01(rng));
    });
    return r;
  }();
  return record;
}

void BM_InferRoadCar10km(benchmark::State& state) {
  const Model model = load_model("quarter-car");
  const DriveRecord& record = car_record();
  RoadInferenceOptions o;
  o.noise = {{"body.az", 0.03}};
  o.draws = int(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(infer_road(model, record, o));
  const double km = (record.position.back() - record.position.front()) / 1000.0;
  // km of record per second of CPU (×60: per minute; the target is 16.7/s).
  state.counters["record_km"] = benchmark::Counter(km * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["draws"] = double(o.draws);
}
BENCHMARK(BM_InferRoadCar10km)->Arg(0)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
