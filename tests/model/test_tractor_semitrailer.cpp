// The built-in tractor-semitrailer: its static loads against
// the published weighings, its names, its ring modes against their closed
// form, and its ride in the time domain against the frequency domain (two
// independent methods: the nonlinear run with rigid rings on the tandem-cam
// road and surface tyres, and the linearised model's spectral integral).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "roughride/model/builtin.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/solve/modal.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/solve/spectral.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
constexpr double kG = 9.81;

// Static load (kg) of the tyres whose name starts with `prefix`.
double load_kg(const Model& m, const std::string& prefix) {
  double n = 0;
  for (std::size_t i = 0; i < m.tires.size(); ++i)
    if (m.tire_names[i].rfind(prefix, 0) == 0) n += m.static_state.tire_load[Eigen::Index(i)];
  return n / kG;
}
}  // namespace

TEST(TractorSemitrailer, StaticLoadsAreThePublishedWeighings) {
  const Model m = load_model("tractor-semitrailer");
  EXPECT_NEAR(m.total_mass, 43050, 1e-6);
  // Axle groups (the scale at the start of the day): within 1 %.
  EXPECT_NEAR(load_kg(m, "a1"), 5250, 0.01 * 5250);
  EXPECT_NEAR(load_kg(m, "a2") + load_kg(m, "a3"), 15720, 0.01 * 15720);
  EXPECT_NEAR(load_kg(m, "a4") + load_kg(m, "a5") + load_kg(m, "a6"), 22080, 0.01 * 22080);
  // Wheels (weighed later, rounded down to 50 kg: 250 kg less in all, and
  // the 6th axle's sides the other way round from the rest): within 8 %.
  const std::map<std::string, double> wheel = {{"a1l", 2450}, {"a1r", 2600}, {"a2l", 3800}, {"a2r", 4050},
                                               {"a3l", 3750}, {"a3r", 4100}, {"a4l", 3550}, {"a4r", 3900},
                                               {"a5l", 3500}, {"a5r", 3850}, {"a6l", 3650}, {"a6r", 3600}};
  for (const auto& [side, kg] : wheel) EXPECT_NEAR(load_kg(m, side), kg, 0.08 * kg) << side;
  // The 32 mm lateral CG offset: 1 400 kg more on the right.
  double right = 0, left = 0;
  for (int a = 1; a <= 6; ++a) {
    left += load_kg(m, "a" + std::to_string(a) + "l");
    right += load_kg(m, "a" + std::to_string(a) + "r");
  }
  EXPECT_NEAR(right - left, 1400, 140);
}

TEST(TractorSemitrailer, NamesAreTheSpecsAndEveryTyreReadsItsOwnLine) {
  const Model m = load_model("tractor-semitrailer");
  std::vector<std::string> expected = {"a1l", "a1r"};
  for (int a = 2; a <= 6; ++a)
    for (const char* s : {"lo", "li", "ri", "ro"}) expected.push_back("a" + std::to_string(a) + s);
  EXPECT_EQ(m.tire_names, expected);
  for (const char* c : {"seat.az", "floor.az", "front_axle.az", "rear_axle.az"}) EXPECT_GE(m.find_channel(c), 0) << c;
  for (const Tire& t : m.tires) EXPECT_EQ(t.track, TireTrack::surface);
  // A dual's two tyres 0.34 m apart, the steer tyres on their own track.
  EXPECT_NEAR(m.tires[2].position.y() - m.tires[3].position.y(), 0.34, 1e-12);
  EXPECT_NEAR(m.tires[0].position.y(), 1.025, 1e-12);
}

TEST(TractorSemitrailer, RingModesAreWhereTheTruckSetPutsThem) {
  // With its axle held, a ring bounces at √((k_sidewall + k_residual)/m_belt):
  // the rings of the axles that barely move at that frequency sit there.
  const Model m = load_model("tractor-semitrailer");
  const ModalResult r = modal_analysis(m);
  const double ring_hz = std::sqrt((5.7e6 + 1.0e6) / 45.0) / (2 * M_PI);
  int near = 0;
  for (const Mode& mode : r.modes)
    if (mode.dominant.find(".ring.z") != std::string::npos && std::abs(mode.undamped_hz / ring_hz - 1) < 0.005) ++near;
  EXPECT_GE(near, 10) << "ring bounce at " << ring_hz << " Hz";
  for (const Mode& mode : r.modes) EXPECT_LT(mode.damping_ratio, 0.99) << mode.index << " " << mode.dominant;
}

TEST(TractorSemitrailer, RideInTimeMatchesTheSpectralIntegral) {
  const Model m = load_model("tractor-semitrailer");
  const double width = model_track_width(m), speed = 80 / 3.6;
  RoadLoadOptions lo;
  lo.length = 600;
  lo.tracks = 2;
  lo.coherence = "parametric:class=B";
  lo.track_width = width;
  lo.seed = 3;
  const RoadProfile road = load_road("iso8608:B", lo);
  const std::vector<std::string> names = {"seat.az", "floor.az", "trailer.az", "front_axle.az", "rear_axle.az"};
  SimulationOptions opt;
  opt.speed = speed;
  opt.rate = 400;
  for (const auto& n : names) opt.channels.push_back(m.find_channel(n));
  const SimulationSummary s = simulate(m, &road, opt);

  RoadInput in;
  in.psd = parse_psd_spec("iso8608:B");
  in.coherence = parse_coherence("parametric:class=B", width);
  in.track_width = width;
  SpectralOptions so;
  so.speed = speed;
  so.f_min = 0.3;
  so.f_max = 40;
  so.points = 1500;
  for (const auto& n : names) so.channels.push_back(m.find_channel(n));
  const SpectralResult f = spectral_analysis(m, in, so);
  // 600 m of random road: its r.m.s. scatters by a few % between seeds.
  for (std::size_t c = 0; c < names.size(); ++c)
    EXPECT_NEAR(s.channel_stats[c].rms, f.channels[c].rms, 0.08 * f.channels[c].rms) << names[c];
  for (const auto& t : s.tires) EXPECT_EQ(t.lift_off_share, 0.0);
}
