// Closed-loop records for the road-from-the-ride tests: a built-in vehicle
// driven by the time-domain engine over a generated road, sampled as a
// phone or a telematics unit would (white noise, a constant bias).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "roughride/model/model.hpp"
#include "roughride/road/load.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/road_inference.hpp"

namespace roughride::testing_util {

struct Drive {
  RoadProfile road;
  DriveRecord record;
};

// The vehicle over `length` m of a class-`cls` road at `kmh`, recorded at
// `rate` Hz with noise σ (channel units) and a bias on each channel; `band`
// (cycles/m, "NMIN:NMAX") limits the generated road's wavenumbers.
inline Drive drive(const Model& model, const std::string& road_spec, double length, double kmh,
            const std::vector<std::string>& channels, double rate, double noise, double bias, std::uint64_t seed,
            int tracks = 1, const std::string& band = "") {
  Drive d;
  RoadLoadOptions ro;
  ro.length = length + 40.0;
  ro.dx = 0.05;
  ro.seed = seed;
  ro.tracks = tracks;
  ro.band = band;
  if (tracks == 2) ro.coherence = "parametric:class=C";
  d.road = load_road(road_spec, ro);
  SimulationOptions so;
  so.speed = kmh / 3.6;
  so.rate = rate;
  so.distance = length;
  for (const auto& c : channels) so.channels.push_back(model.find_channel(c));
  d.record.source = "closed-loop";
  d.record.channel_names = channels;
  d.record.channels.resize(channels.size());
  std::mt19937_64 rng(seed + 7);
  std::normal_distribution<double> n01(0.0, 1.0);
  simulate(model, &d.road, so, [&](double t, double x, std::span<const double> v) {
    d.record.t.push_back(t);
    d.record.position.push_back(x);
    d.record.speed.push_back(so.speed);
    for (std::size_t c = 0; c < v.size(); ++c) d.record.channels[c].push_back(v[c] + bias + noise * n01(rng));
  });
  return d;
}

}  // namespace roughride::testing_util
