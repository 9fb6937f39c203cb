// Synthetic roads: PSD per band against the target, two-track coherence
// against the model, the rational PSD's variance, features, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/signal/statistics.hpp"
#include "road_test_util.hpp"

using namespace roughride;
using roughride::test::band_ratio;
using roughride::test::field_of;

namespace {

RoadProfile make(const std::string& spec, double length, double dx, int tracks = 1,
                 const std::string& coherence = "none", std::uint64_t seed = 1) {
  GenerateOptions g;
  g.length = length;
  g.dx = dx;
  g.tracks = tracks;
  g.seed = seed;
  g.coherence = parse_coherence(coherence, 1.8);
  return generate_profile(parse_psd_spec(spec), g);
}


double mean_in(const Spectrum& s, double a, double b, const CoherenceModel* model = nullptr) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 1; k < s.frequency.size(); ++k)
    if (s.frequency[k] >= a && s.frequency[k] < b) {
      sum += model ? model->gamma2(s.frequency[k]) : s.value[k];
      ++n;
    }
  return sum / n;
}

double variance(const std::vector<double>& x) {
  double m = 0, v = 0;
  for (double a : x) m += a;
  m /= double(x.size());
  for (double a : x) v += (a - m) * (a - m);
  return v / double(x.size());
}

}  // namespace

TEST(RoadGenerate, PortableRandomEngine) {
  // The C++ standard fixes this value (26.6.3.3): the basis of "same seed, same file".
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ull);
}

TEST(RoadGenerate, IsoPsdPerOctaveBandMatchesTarget) {
  const RoadProfile road = make("iso8608:C", 20000, 0.1);
  ASSERT_EQ(road.samples(), 200001u);
  EXPECT_DOUBLE_EQ(road.length(), 20000.0);
  const Spectrum s = welch_psd(road.tracks[0], 10.0, 4096);
  const RoadPsd psd = parse_psd_spec("iso8608:C");
  for (double fc = 0.0625; fc <= 2.01; fc *= 2)
    EXPECT_NEAR(band_ratio(s, psd, fc / std::sqrt(2.0), fc * std::sqrt(2.0)), 1.0, 0.1) << "band " << fc;
}

TEST(RoadGenerate, TwoSlopePowerLawPerOctaveBand) {
  const RoadProfile road = make("powerlaw:class=C", 20000, 0.1);
  const RoadPsd psd = parse_psd_spec("powerlaw:class=C");
  EXPECT_DOUBLE_EQ(psd.g0, 64e-6);
  EXPECT_NEAR(psd.gd(psd.n0 * 2), 64e-6 * std::pow(2.0, -1.5), 1e-18);
  EXPECT_NEAR(psd.gd(psd.n0 / 2), 64e-6 * 4, 1e-18);
  const Spectrum s = welch_psd(road.tracks[0], 10.0, 4096);
  for (double fc = 0.0625; fc <= 2.01; fc *= 2)
    EXPECT_NEAR(band_ratio(s, psd, fc / std::sqrt(2.0), fc * std::sqrt(2.0)), 1.0, 0.1) << "band " << fc;
}

TEST(RoadGenerate, BandLimitsTheContent) {
  GenerateOptions g;
  g.length = 5000;
  g.dx = 0.1;
  g.n_min = 0.1;
  g.n_max = 1.0;
  const RoadPsd psd = parse_psd_spec("iso8608:D");
  const RoadProfile road = generate_profile(psd, g);
  const Spectrum s = welch_psd(road.tracks[0], 10.0, 2048);
  EXPECT_NEAR(band_ratio(s, psd, 0.2, 0.8), 1.0, 0.1);
  EXPECT_LT(band_ratio(s, psd, 2.0, 4.0), 0.01);
  // The variance is the PSD's integral over the band: Gd(n0)·n0²·(1/0.1 − 1/1).
  EXPECT_NEAR(variance(road.tracks[0]), 1024e-6 * 0.01 * 9.0, 0.03 * 1024e-6 * 0.01 * 9.0);
  g.n_max = 6.0;  // above the Nyquist frequency of 0.1 m
  EXPECT_THROW(generate_profile(psd, g), InputError);
}

TEST(RoadGenerate, CoherenceMatchesModel) {
  const double fs = 10.0;
  {
    // Piecewise: f1 = 2 Hz at 72 km/h -> n1 = 0.1 cycles/m.
    const RoadProfile road = make("iso8608:C", 20000, 0.1, 2, "piecewise:n1=0.1");
    const CoherenceModel model = parse_coherence("piecewise:n1=0.1", 1.8);
    const Spectrum c = welch_coherence(road.tracks[0], road.tracks[1], fs, 2048);
    for (auto [a, b] : {std::pair{0.015, 0.04}, {0.04, 0.07}, {0.07, 0.1}, {0.2, 0.5}, {1.0, 3.0}})
      EXPECT_NEAR(mean_in(c, a, b), mean_in(c, a, b, &model), 0.04) << a << ".." << b;
    // Equal auto-spectra.
    EXPECT_NEAR(variance(road.tracks[1]) / variance(road.tracks[0]), 1.0, 0.05);
  }
  {
    const RoadProfile road = make("iso8608:C", 20000, 0.1, 2, "parametric:class=C");
    CoherenceModel model = parse_coherence("parametric:class=C", 1.8);
    EXPECT_NEAR(model.omega_p, 3.0, 0);
    EXPECT_NEAR(model.p, 1.3, 0);
    const Spectrum c = welch_coherence(road.tracks[0], road.tracks[1], fs, 2048);
    for (auto [a, b] : {std::pair{0.015, 0.05}, {0.05, 0.15}, {0.15, 0.4}, {0.4, 1.0}, {1.0, 3.0}})
      EXPECT_NEAR(mean_in(c, a, b), mean_in(c, a, b, &model), 0.04) << a << ".." << b;
  }
  {
    const RoadProfile full = make("iso8608:C", 2000, 0.1, 2, "full");
    EXPECT_EQ(full.tracks[0], full.tracks[1]);
    const RoadProfile none = make("iso8608:C", 20000, 0.1, 2, "none");
    const Spectrum c = welch_coherence(none.tracks[0], none.tracks[1], fs, 2048);
    EXPECT_LT(mean_in(c, 0.02, 4.0), 0.03);
  }
}

TEST(RoadGenerate, RationalPsdIntegratesToMu4PlusMu5) {
  const RoadPsd psd = parse_psd_spec("hac:mu1=0.19,mu2=2.00,mu3=0.76,mu4=0.2,mu5=0.003");
  // Two-sided S(Ω) over -∞..∞ (substitution Ω = tan θ covers the whole line).
  double integral = 0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {
    const double th = -M_PI / 2 + M_PI * (i + 0.5) / steps;
    const double om = std::tan(th);
    integral += hac_two_sided(psd.mu, om) * (1 + om * om) * M_PI / steps;
  }
  EXPECT_NEAR(integral, 0.203, 1e-5);
  // The shaping filter's squared magnitude is the PSD.
  const HacShapingFilter f = hac_shaping_filter(psd.mu);
  for (double om : {0.0, 0.05, 0.19, 1.0, 2.14, 5.0, 40.0}) {
    const std::complex<double> s(0, om);
    const auto h = (f.b2 * s * s + f.b1 * s + f.b0) / (s * s * s + f.a2 * s * s + f.a1 * s + f.a0);
    EXPECT_NEAR(std::norm(h), hac_two_sided(psd.mu, om), 1e-12 * std::max(1.0, hac_two_sided(psd.mu, om))) << om;
  }
  // The generated profiles' variance, both ways.
  GenerateOptions g;
  g.length = 50000;
  g.dx = 0.1;
  g.seed = 5;
  const RoadProfile spectral = generate_profile(psd, g);
  EXPECT_NEAR(variance(spectral.tracks[0]), 0.203, 0.03 * 0.203);
  g.method = "filter";
  const RoadProfile filtered = generate_profile(psd, g);
  EXPECT_NEAR(variance(filtered.tracks[0]), 0.203, 0.05 * 0.203);
  // And the filter way has the target PSD where aliasing is negligible.
  const Spectrum s = welch_psd(filtered.tracks[0], 10.0, 8192);
  EXPECT_NEAR(band_ratio(s, psd, 0.01, 0.04), 1.0, 0.15);
  EXPECT_NEAR(band_ratio(s, psd, 0.2, 0.6), 1.0, 0.15);
  g.tracks = 2;
  g.coherence = parse_coherence("piecewise:n1=0.7", 1.8);
  EXPECT_THROW(generate_profile(psd, g), InputError);
}

TEST(RoadGenerate, SameSeedSameProfileOtherSeedOther) {
  const RoadProfile a = make("iso8608:C", 300, 0.05, 2, "piecewise:n1=0.1", 7);
  const RoadProfile b = make("iso8608:C", 300, 0.05, 2, "piecewise:n1=0.1", 7);
  const RoadProfile c = make("iso8608:C", 300, 0.05, 2, "piecewise:n1=0.1", 8);
  EXPECT_EQ(a.tracks, b.tracks);
  EXPECT_NE(a.tracks[0], c.tracks[0]);
  // Regression values (catch an accidental change of the realisation).
  const RoadProfile r = make("iso8608:C", 100, 0.1, 1, "none", 1);
  EXPECT_NEAR(r.tracks[0][0], -0.0043367715677331536, 1e-12);
  EXPECT_NEAR(r.tracks[0][500], 0.029515638660983827, 1e-12);
}

TEST(RoadGenerate, Features) {
  RoadProfile road = flat_profile(100, 0.05, 2);
  apply_feature(road, parse_feature("bump:at=50,height=0.08,length=3.7"));
  const auto at = [&](int t, double x) { return road.tracks[std::size_t(t)][std::size_t(std::llround(x / 0.05))]; };
  EXPECT_NEAR(at(0, 51.85), 0.08, 1e-4);  // crest at the middle
  EXPECT_NEAR(at(1, 50.95), 0.04 * (1 - std::cos(2 * M_PI * 0.95 / 3.7)), 1e-12);  // haversine
  EXPECT_EQ(at(0, 49.9), 0.0);
  EXPECT_EQ(at(0, 53.8), 0.0);
  apply_feature(road, parse_feature("pothole:at=10,depth=0.05,length=1,shape=trapezoid,track=left"));
  EXPECT_NEAR(at(0, 10.5), -0.05, 1e-12);
  EXPECT_NEAR(at(0, 10.1), -0.02, 1e-9);  // on the 0.25 m ramp
  EXPECT_EQ(at(1, 10.5), 0.0);
  apply_feature(road, parse_feature("bump:at=20,height=0.1,length=1,shape=circular"));
  EXPECT_NEAR(at(0, 20.5), 0.1, 1e-12);
  EXPECT_NEAR(at(0, 20.0), 0.0, 1e-12);
  apply_feature(road, parse_feature("step:at=80,height=0.02"));
  EXPECT_NEAR(at(0, 90), 0.02, 1e-12);
  apply_feature(road, parse_feature("ramp:at=90,grade=0.01,length=5"));
  EXPECT_NEAR(at(0, 92), 0.02 + 0.02, 1e-12);
  EXPECT_NEAR(at(0, 99), 0.02 + 0.05, 1e-12);

  RoadProfile m = flat_profile(60, 0.01, 1);
  apply_feature(m, parse_feature("markers:from=20,every=2,height=0.045,length=0.1,count=5"));
  int crests = 0;
  for (std::size_t i = 0; i < m.samples(); ++i)
    if (std::abs(m.tracks[0][i] - 0.045) < 1e-12) ++crests;
  EXPECT_EQ(crests, 5);
  EXPECT_NEAR(m.tracks[0][std::size_t(std::llround(28.05 / 0.01))], 0.045, 1e-12);
  EXPECT_EQ(m.tracks[0][std::size_t(std::llround(30.05 / 0.01))], 0.0);

  RoadProfile g = make("iso8608:C", 100, 0.05);
  const double z0 = g.tracks[0].front(), zl = g.tracks[0].back();
  const std::size_t n = g.samples();
  add_lead_in(g, 20, 10);
  add_lead_out(g, 20, 10);
  EXPECT_NEAR(g.x0, -30.0, 1e-9);
  EXPECT_EQ(g.samples(), n + 1200);
  EXPECT_EQ(g.tracks[0][0], 0.0);
  EXPECT_NEAR(g.tracks[0][600], z0, 1e-15);  // original first sample, still at x = 0
  EXPECT_NEAR(g.tracks[0][599], z0 * (1 - 0.05 / 10), 1e-15);
  EXPECT_NEAR(g.tracks[0][600 + n - 1], zl, 1e-15);
  EXPECT_EQ(g.tracks[0].back(), 0.0);
}

TEST(RoadGenerate, LoadRoadSpecs) {
  RoadLoadOptions o;
  o.add_features = {"bump:at=50,height=0.08,length=3.7", "leadin:length=20,ramp=5"};
  const RoadProfile flat = load_road("flat", o);
  EXPECT_NEAR(flat.x0, -25.0, 1e-9);
  EXPECT_GE(flat.x0 + flat.length(), 73.7);
  o = RoadLoadOptions();
  o.length = 200;
  o.dx = 0.1;
  o.tracks = 2;
  o.coherence = "parametric:class=B";
  const RoadProfile two = load_road("iso8608:Gd=2.56e-4", o);
  EXPECT_EQ(two.track_names, (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(two.samples(), 2001u);
  EXPECT_THROW(load_road("iso8608:Q", o), InputError);
  EXPECT_THROW(load_road("no/such/file.csv", o), InputError);
  EXPECT_THROW(load_road("gibberish", o), InputError);
  o.method = "filter";
  EXPECT_THROW(load_road("iso8608:C", o), InputError);
}

TEST(RoadGenerate, MalformedSpecs) {
  EXPECT_EQ(field_of([] { parse_psd_spec("iso8608:Z"); }), "class");
  EXPECT_EQ(field_of([] { parse_psd_spec("iso8608:Gd=-1"); }), "gd");
  EXPECT_EQ(field_of([] { parse_psd_spec("iso8608:Gd=abc"); }), "gd");
  EXPECT_EQ(field_of([] { parse_psd_spec("iso8608:C,wx=2"); }), "wx");
  EXPECT_EQ(field_of([] { parse_psd_spec("powerlaw:n0=0.1"); }), "g0");
  EXPECT_EQ(field_of([] { parse_psd_spec("hac:mu1=-0.2"); }), "mu1");
  EXPECT_EQ(field_of([] { parse_psd_spec("fractal:D=2"); }), "psd");
  EXPECT_EQ(field_of([] { parse_coherence("piecewise", 1.8); }), "n1");
  EXPECT_EQ(field_of([] { parse_coherence("parametric:class=G", 1.8); }), "class");
  EXPECT_EQ(field_of([] { parse_coherence("sometimes", 1.8); }), "coherence");
  EXPECT_EQ(field_of([] { parse_feature("bump:at=5,height=0.1"); }), "length");
  EXPECT_EQ(field_of([] { parse_feature("bump:at=5,height=0.1,length=1,shape=square"); }), "shape");
  EXPECT_EQ(field_of([] { parse_feature("crater:at=5"); }), "add");
  EXPECT_EQ(field_of([] { parse_feature("markers:from=0,every=0.1,height=0.04,length=0.2"); }), "length");
  EXPECT_EQ(iso8608_class(31.9e-6), 'A');
  EXPECT_EQ(iso8608_class(32e-6), 'B');
  EXPECT_EQ(iso8608_class(256e-6), 'C');
  EXPECT_EQ(iso8608_class(131072e-6), 'H');
  EXPECT_DOUBLE_EQ(iso8608_class_mean('H'), 262144e-6);
}

// ---- Bounded work from small arguments ----

namespace {
// The InputError of load_road("flat", o) with these features; fails the
// test when there is none.
InputError flat_road_error(RoadLoadOptions o, std::vector<std::string> features) {
  o.add_features = std::move(features);
  try {
    load_road("flat", o);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return InputError("none");
}
}  // namespace

TEST(RoadGenerate, TinyMarkerSpacingIsRefusedNotAHang) {
  RoadProfile road = flat_profile(100, 0.05, 1);
  try {
    apply_feature(road, parse_feature("markers:from=0,every=1e-9,height=0.01,length=1e-10"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "every");
  }
  // A realistic spacing still works.
  apply_feature(road, parse_feature("markers:from=10,every=2,height=0.01,length=0.1,count=3"));
}

TEST(RoadGenerate, HugeLeadInIsRefusedBeforeAllocating) {
  const InputError e = flat_road_error({}, {"leadin:length=1e9"});
  EXPECT_EQ(e.field(), "length");
  EXPECT_NE(std::string(e.what()).find("ROUGHRIDE_MAX_SAMPLES"), std::string::npos) << e.what();
  RoadProfile road = flat_profile(10, 0.05, 1);
  EXPECT_THROW(add_lead_out(road, 1e300, 0), InputError);
}

TEST(RoadGenerate, SampleLimitIsSettable) {
  set_max_samples(1000);
  EXPECT_THROW(flat_profile(100, 0.05, 1), InputError);  // 2001 samples
  EXPECT_NO_THROW(flat_profile(10, 0.05, 1));
  set_max_samples(0);  // back to the default
  EXPECT_EQ(max_samples(), kDefaultMaxSamples);
  EXPECT_NO_THROW(flat_profile(100, 0.05, 1));
  // The old 4e9-sample cap let 32 GB allocations through: now the limit.
  GenerateOptions g;
  g.length = 1e9;
  g.dx = 0.05;
  EXPECT_THROW(generate_profile(parse_psd_spec("iso8608:C"), g), InputError);
}

TEST(RoadGenerate, ImplausibleGeneratedElevationsAreRefused) {
  RoadLoadOptions o;
  o.length = 100;
  EXPECT_EQ(flat_road_error(o, {"ramp:at=10,grade=1e308"}).field(), "road");
  o.add_features = {"ramp:at=10,grade=0.05"};
  EXPECT_NO_THROW(load_road("flat", o));
}
