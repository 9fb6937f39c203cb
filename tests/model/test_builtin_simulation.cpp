// The built-in vehicles in motion: every one is simulated over a road, its
// response stays bounded, its energy balance closes, and where it is linear
// (tyres never leave the road) the time-domain σ agrees with the
// frequency-domain analysis of the same road spectrum.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "roughride/model/builtin.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "roughride/road/two_track.hpp"
#include "roughride/solve/spectral.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {

RoadProfile two_tracks(const char* psd, double length, std::uint64_t seed, bool identical = false, double dx = 0.05,
                       double n_max = 0) {
  GenerateOptions g;
  g.length = length;
  g.dx = dx;
  g.n_max = n_max;
  g.seed = seed;
  g.tracks = 2;
  g.coherence.kind = identical ? CoherenceModel::Kind::full : CoherenceModel::Kind::parametric;
  return generate_profile(parse_psd_spec(psd), g);
}

}  // namespace

TEST(BuiltinSimulation, EveryBuiltinRunsAndClosesItsEnergyBalance) {
  for (const BuiltinModelFile& file : builtin_model_files()) {
    const std::string& name = file.name;
    const Model m = load_model(name);
    // The footprint tyre's idealised contact chord is exactly conservative
    // only where the terrain is straight across the contact patch (on a
    // curved road its springs' energy is not a potential of the forces it
    // applies: tests/solve/test_tire_kinds.cpp measures by how much), so
    // footprint models close their balance on a road of straight grades.
    const bool footprint = std::any_of(m.tires.begin(), m.tires.end(),
                                       [](const Tire& t) { return t.kind == TireKind::footprint; });
    RoadProfile road = footprint ? test::make_road(100, 0.05, [](double x) {
      return x < 20 ? 0.0 : x < 50 ? 0.04 * (x - 20) : x < 70 ? 1.2 - 0.03 * (x - 50) : 0.6;
    }) : two_tracks("iso8608:B", 100, 4);
    assume_track_offsets(road, model_track_width(m));  // `surface` tyres: the tracks in the model's wheel paths
    SimulationOptions opt;
    opt.speed = 40 / 3.6;
    // The account is summed over output samples; with tyre damping the tyre
    // force jumps at every road knot, which biases a sampled sum by about
    // ¼·dt·c·Δṙ² per knot (0.56 % of the heat at 8 kHz on the 9-DOF truck,
    // 2.2 % at 2 kHz): sample finely.
    opt.rate = 16000;
    opt.rtol = 1e-6;
    opt.atol = 1e-9;
    const test::EnergyAccount a = test::energy_account(m, &road, opt);
    EXPECT_TRUE(std::isfinite(a.end)) << name;
    EXPECT_GT(a.road_work + (a.start - a.end), 0.0) << name;  // the road did work, and it became heat
    EXPECT_LT(std::abs(a.residual()), 0.01 * a.scale()) << name << ": balance " << a.residual() << " J of "
                                                              << a.scale() << " J";
  }
}

TEST(BuiltinSimulation, TatraStaysOnTheRoadOnClassCWithTyreDamping) {
  // Without tyre damping the bogie pitch mode is undamped and
  // its tyres leave a class C road at 60 km/h 12–15 % of the time.
  const Model m = load_model("tatra-815");
  const RoadProfile road = two_tracks("iso8608:C", 400, 7);
  SimulationOptions opt;
  opt.speed = 60 / 3.6;
  opt.rate = 1000;
  std::vector<int> channels = {m.find_channel("cg.az")};
  opt.channels = channels;
  const SimulationSummary s = simulate(m, &road, opt);
  for (std::size_t i = 0; i < m.tires.size(); ++i)
    EXPECT_LT(s.tires[i].lift_off_share, 0.01) << m.tire_names[i];
  EXPECT_LT(s.channel_stats[0].rms, 3.0);  // a heavy truck's CG on class C: well under 3 m/s²
  EXPECT_GT(s.channel_stats[0].rms, 0.05);
}

TEST(BuiltinSimulation, TatraFrictionDissipatesAndChangesTheRide) {
  // Raising the suspension friction must cost energy (the old deflection
  // law made it a spring that dissipated nothing).
  const RoadProfile road = two_tracks("iso8608:B", 300, 2);
  SimulationOptions opt;
  opt.speed = 40 / 3.6;
  opt.rate = 1000;
  double heat[2];
  for (int k = 0; k < 2; ++k) {
    const Model m = load_model("tatra-815", {{"f_friction", k == 0 ? 0.0 : 8000.0}});
    heat[k] = test::energy_account(m, &road, opt).dissipated;
  }
  EXPECT_NE(heat[0], heat[1]);
  EXPECT_GT(std::abs(heat[1] - heat[0]), 0.02 * heat[0]);
}

TEST(BuiltinSimulation, MiniBajaTimeDomainSigmaMatchesTheSpectralAnalysis) {
  // Identical tracks (full coherence) on class A at 30 km/h: the tyres never
  // leave the road, so the model is linear and both methods must agree to
  // the statistical spread of one record (see Spectral.QuarterCarSigma...).
  // The road is band-limited to 2 cycles/m (17 Hz) on a 20 mm grid: wheel
  // accelerations grow with frequency, and near the grid's Nyquist the
  // piecewise-linear profile loses up to 60 % of the spectrum (sinc²).
  const Model m = load_model("mini-baja");
  const double v = 30 / 3.6, n_max = 2.0;
  const RoadProfile road = two_tracks("iso8608:A", 3000, 5, true, 0.02, n_max);
  const std::vector<std::string> names = {"cg.az", "front_wheel.az", "rear_wheel.az"};
  SimulationOptions opt;
  opt.speed = v;
  opt.rate = 400;
  for (const auto& n : names) opt.channels.push_back(m.find_channel(n));
  std::vector<RunningStatistics> record(names.size());
  const SimulationSummary s = simulate(m, &road, opt, [&](double t, double, std::span<const double> y) {
    if (t < 5.0) return;  // past the start transient
    for (std::size_t k = 0; k < names.size(); ++k) record[k].add(y[k]);
  });
  for (const auto& tire : s.tires) ASSERT_EQ(tire.lift_off_share, 0.0);
  SpectralOptions o;
  o.speed = v;
  o.f_min = 0.011 * v;
  o.f_max = n_max * v;
  RoadInput input{parse_psd_spec("iso8608:A"), {}};
  input.coherence.kind = CoherenceModel::Kind::full;
  const SpectralResult r = spectral_analysis(m, input, o);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double sim = record[k].result().std;
    double spec = -1;
    for (const auto& ch : r.channels)
      if (ch.name == names[k]) spec = ch.rms;
    EXPECT_NEAR(sim, spec, 0.03 * spec) << names[k];
  }
}
