// The forestry terrain's two tracks (docs/roads.md): the paper's rational
// coherence fit factorised into stable filters, the shaping-filter and FFT
// syntheses against the target variance, PSD and coherence, the roll
// excitation against its closed-form variance, lateral interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>

#include "roughride/error.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/road/two_track.hpp"
#include "roughride/signal/spectrum.hpp"
#include "roughride/signal/statistics.hpp"
#include "road_test_util.hpp"

using namespace roughride;
using roughride::test::band_ratio;
using roughride::test::field_of;

namespace {

using cpx = std::complex<double>;
const char* kHac = "hac:mu1=0.19,mu2=2.00,mu3=0.76,mu4=0.2,mu5=0.003";
const double kU = 5.0 / 3.6;  // design speed, m/s

// The published form, typed in independently of the library.
double published_gamma2(double w) {
  const double e0 = 4.47, e1 = 0.73, e2 = -0.06, d0 = 4.47, d1 = 1.81, d2 = -0.20;
  const double w2 = w * w, w4 = w2 * w2;
  return (e2 * e2 * w4 + (e1 * e1 - 2 * e2 * e0) * w2 + e0 * e0) / (d2 * d2 * w4 + (d1 * d1 - 2 * d2 * d0) * w2 + d0 * d0);
}

cpx eval(const Quadratic& q, cpx s) { return (q.c2 * s + q.c1) * s + q.c0; }

RoadProfile two_track(const std::string& method, const std::string& coherence, double length, double dx,
                      std::uint64_t seed) {
  GenerateOptions g;
  g.length = length;
  g.dx = dx;
  g.tracks = 2;
  g.seed = seed;
  g.method = method;
  g.coherence = parse_coherence(coherence, 2.5);
  return generate_profile(parse_psd_spec(kHac), g);
}

// Population variance (about the mean).
double variance(const std::vector<double>& x) { return compute_statistics(x).variance; }

// Mean of the estimate and of the target over the bins in [a, b).
std::pair<double, double> band_means(const Spectrum& c, const CoherenceModel& m, double a, double b) {
  double got = 0, want = 0;
  int k = 0;
  for (std::size_t i = 1; i < c.frequency.size(); ++i)
    if (c.frequency[i] >= a && c.frequency[i] < b) {
      got += c.value[i];
      want += m.gamma2(c.frequency[i]);
      ++k;
    }
  return {got / k, want / k};
}


// ∫_{-∞}^{∞} S(Ω)·weight(Ω) dΩ for an even integrand, by Ω = tan θ.
template <class F>
double integrate_two_sided(const double mu[5], F weight) {
  double sum = 0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {
    const double th = 0.5 * M_PI * (i + 0.5) / steps;
    const double om = std::tan(th);
    sum += hac_two_sided(mu, om) * weight(om) * (1 + om * om) * 0.5 * M_PI / steps;
  }
  return 2 * sum;
}

}  // namespace

TEST(RoadCoherenceFit, FactorsMatchThePublishedForm) {
  const CoherenceModel m = parse_coherence("paper-fit", 2.5);
  ASSERT_EQ(m.kind, CoherenceModel::Kind::rational);
  EXPECT_NEAR(m.design_speed, kU, 1e-15);
  const RationalCoherenceFilter f = rational_coherence_filter(m);
  // The fit never exceeds 1 (it is 1 at zero frequency): no clamping.
  EXPECT_FALSE(f.scaled);
  EXPECT_NEAR(f.max_gamma2, 1.0, 1e-15);
  // The published denominator −0.2 s² + 1.81 s + 4.47 has a root in the
  // right half-plane (the reason for reflecting it)...
  const double disc = 1.81 * 1.81 + 4 * 0.2 * 4.47;
  EXPECT_GT((-1.81 - std::sqrt(disc)) / (2 * -0.2), 0.0);
  // ...ours are stable and minimum phase: positive coefficients of a quadratic.
  for (const Quadratic* q : {&f.den, &f.h1}) {
    EXPECT_GT(q->c0, 0);
    EXPECT_GT(q->c1, 0);
    EXPECT_GT(q->c2, 0);
  }
  EXPECT_NEAR(f.h2.c0, 0.0, 1e-12);  // γ² = 1 at zero frequency: H2 has a zero there
  for (double w : {0.0, 0.1, 0.5, 1.0, 2.02, 2 * M_PI, 11.07, 16.6, 40.0, 300.0}) {
    const cpx s(0, w / kU);  // spatial: Ω = ω/U
    const double g1 = std::norm(eval(f.h1, s) / eval(f.den, s));
    const double g2 = std::norm(eval(f.h2, s) / eval(f.den, s));
    EXPECT_NEAR(g1, published_gamma2(w), 1e-12) << w;
    EXPECT_NEAR(g2, 1 - published_gamma2(w), 1e-12) << w;
    EXPECT_NEAR(m.gamma2(w / kU / (2 * M_PI)), published_gamma2(w), 1e-14) << w;
  }
  // 1 − |H1|² >= 0 everywhere (the condition for H2 to exist).
  for (double w = 0; w < 1e4; w = w * 1.05 + 1e-3) EXPECT_LE(published_gamma2(w), 1.0 + 1e-15) << w;
  // The explicit spelling with another speed moves the curve in distance only.
  const CoherenceModel r =
      parse_coherence("rational:e0=4.47,e1=0.73,e2=-0.06,d0=4.47,d1=1.81,d2=-0.20,speed=10kmh", 2.5);
  EXPECT_NEAR(r.gamma2(0.3), m.gamma2(0.6), 1e-14);
  EXPECT_NEAR(parse_coherence("paper-fit:speed=1.25m/s", 2.5).design_speed, 1.25, 1e-15);
  // Read in Hz the same curve sits 2π times lower in distance.
  const CoherenceModel hz = parse_coherence("paper-fit:units=hz", 2.5);
  EXPECT_NEAR(hz.gamma2(0.1), m.gamma2(0.1 / (2 * M_PI)), 1e-14);
  const RationalCoherenceFilter fh = rational_coherence_filter(hz);
  const cpx s(0, 0.7);
  EXPECT_NEAR(std::norm(eval(fh.h1, s) / eval(fh.den, s)), hz.gamma2(0.7 / (2 * M_PI)), 1e-12);
}

TEST(RoadCoherenceFit, AFitAboveOneIsScaledForTheFilter) {
  const CoherenceModel m = parse_coherence("rational:e0=1,e1=3,e2=0.1,d0=1,d1=1,d2=0.1,speed=3.6kmh", 2.5);
  const RationalCoherenceFilter f = rational_coherence_filter(m);
  EXPECT_TRUE(f.scaled);
  EXPECT_GT(f.max_gamma2, 1.5);
  double top = 0;
  for (double om = 1e-3; om < 1e3; om *= 1.01) {
    const cpx s(0, om);
    const double g1 = std::norm(eval(f.h1, s) / eval(f.den, s));
    const double g2 = std::norm(eval(f.h2, s) / eval(f.den, s));
    EXPECT_NEAR(g1 + g2, 1.0, 1e-12) << om;
    EXPECT_NEAR(g1 * f.max_gamma2, std::norm((0.1 * s * s + 3.0 * s + 1.0) / (0.1 * s * s + s + 1.0)), 1e-9);
    top = std::max(top, g1);
  }
  EXPECT_NEAR(top, 1.0, 1e-4);
  EXPECT_LE(m.gamma2(0.2), 1.0);  // the FFT way clamps instead
}

TEST(RoadCoherenceFit, FilterTracksHaveTheTargetVarianceAndPsd) {
  // 50 km at 0.1 m. The variance's relative standard error is about
  // √(2/(μ1·L)) = 1.5 % (the first-order term's correlation length 1/μ1
  // dominates): ±6 % is 4 standard errors.
  const RoadProfile road = two_track("filter", "paper-fit", 50000, 0.1, 11);
  const RoadPsd psd = parse_psd_spec(kHac);
  for (const auto& z : road.tracks) {
    EXPECT_NEAR(variance(z), 0.203, 0.06 * 0.203);
    const Spectrum s = welch_psd(z, 10.0, 8192);
    // Bands where aliasing of the sampled process is negligible; 8 to 600
    // bins each over ~12 averages: ±15 %.
    for (auto [a, b] : {std::pair{0.01, 0.04}, {0.04, 0.2}, {0.2, 0.6}, {0.6, 2.0}})
      EXPECT_NEAR(band_ratio(s, psd, a, b), 1.0, 0.15) << a << ".." << b;
  }
  EXPECT_NE(road.tracks[0], road.tracks[1]);
}

TEST(RoadCoherenceFit, FilterCoherenceFollowsTheTarget) {
  const RoadProfile road = two_track("filter", "paper-fit", 50000, 0.1, 12);
  const CoherenceModel m = parse_coherence("paper-fit", 2.5);
  // 2048-sample (204.8 m) segments: ~487 half-overlapping averages; the
  // estimate's standard deviation per bin is about √2·γ(1 − γ²)/√(K/2) < 0.04,
  // and each band averages 8 bins or more: ±0.03.
  const Spectrum c = welch_coherence(road.tracks[0], road.tracks[1], 10.0, 2048);
  for (auto [a, b] : {std::pair{0.02, 0.05}, {0.05, 0.1}, {0.1, 0.2}, {0.2, 0.5}, {0.5, 1.0}, {1.0, 2.0}, {2.0, 4.0}}) {
    const auto [got, want] = band_means(c, m, a, b);
    EXPECT_NEAR(got, want, 0.03) << a << ".." << b;
  }
  // The target does fall over this range (a test of something).
  EXPECT_GT(m.gamma2(0.03), 0.95);
  EXPECT_LT(m.gamma2(1.0), 0.3);
}

TEST(RoadCoherenceFit, FftMethodWithRationalAndPiecewiseCoherence) {
  // Piecewise at f1 = 1 Hz, 5 km/h: n1 = f1/v = 0.72 cycles/m.
  const CoherenceModel pw = parse_coherence("piecewise:f1=1,speed=5kmh", 2.5);
  EXPECT_NEAR(pw.n1, 0.72, 1e-12);
  for (const std::string spec : {"piecewise:n1=0.72", "paper-fit"}) {
    const RoadProfile road = two_track("fft", spec, 50000, 0.1, 13);
    const CoherenceModel m = parse_coherence(spec, 2.5);
    const Spectrum c = welch_coherence(road.tracks[0], road.tracks[1], 10.0, 2048);
    for (auto [a, b] : {std::pair{0.02, 0.1}, {0.1, 0.3}, {0.3, 0.6}, {0.6, 0.8}, {1.0, 2.0}, {2.0, 4.0}}) {
      const auto [got, want] = band_means(c, m, a, b);
      EXPECT_NEAR(got, want, 0.03) << spec << " " << a << ".." << b;
    }
    EXPECT_NEAR(variance(road.tracks[1]) / variance(road.tracks[0]), 1.0, 0.06) << spec;
  }
}

TEST(RoadCoherenceFit, RollExcitationMatchesItsClosedFormVariance) {
  const RoadPsd psd = parse_psd_spec(kHac);
  const CoherenceModel m = parse_coherence("paper-fit", 2.5);
  const RationalCoherenceFilter f = rational_coherence_filter(m);
  // left − right = G·((1 − H1)·w1 − H2·w2): variance ∫S·(|1 − H1|² + |H2|²) dΩ
  // = ∫S·(2 − 2 Re H1) for the filter's minimum-phase H1; the FFT way's H1 is
  // the real γ, so ∫S·(2 − 2γ).
  const double var_filter = integrate_two_sided(psd.mu, [&](double om) {
    const cpx s(0, om);
    return 2.0 - 2.0 * std::real(eval(f.h1, s) / eval(f.den, s));
  });
  const double var_fft =
      integrate_two_sided(psd.mu, [&](double om) { return 2.0 - 2.0 * std::sqrt(m.gamma2(om / (2 * M_PI))); });
  for (auto [method, want] : {std::pair{"filter", var_filter}, {"fft", var_fft}}) {
    const RoadProfile road = two_track(method, "paper-fit", 50000, 0.1, 14);
    const RollExcitation r = roll_excitation(road, 2.5);
    std::vector<double> diff(road.samples());
    for (std::size_t i = 0; i < diff.size(); ++i) diff[i] = road.tracks[0][i] - road.tracks[1][i];
    // The difference decorrelates faster than a track (its spectrum is
    // flatter): 8 % is several standard errors on 50 km.
    EXPECT_NEAR(variance(diff) / want, 1.0, 0.08) << method;
    EXPECT_NEAR(r.std, std::atan(std::sqrt(want) / 2.5), 0.05 * std::atan(std::sqrt(want) / 2.5)) << method;
    std::cout << method << ": roll sigma (theory) " << std::atan(std::sqrt(want) / 2.5) * 180 / M_PI
              << " deg, 50 km peak " << r.peak * 180 / M_PI << " deg\n";
  }
  // Records like the paper's (a few hundred metres): report the peak (not
  // asserted: a peak of 300 m is a noisy statistic). Read with ω in rad/s the
  // fit gives about 14°, with the variable read as Hz about 6°, the paper's
  // figure (docs/roads.md).
  for (const char* coherence : {"paper-fit", "paper-fit:units=hz"})
    for (const char* method : {"filter", "fft"}) {
      double sum = 0, lo = 1e9, hi = 0;
      const int seeds = 20;
      for (int k = 1; k <= seeds; ++k) {
        const double p = roll_excitation(two_track(method, coherence, 300, 0.05, std::uint64_t(k)), 2.5).peak;
        sum += p;
        lo = std::min(lo, p);
        hi = std::max(hi, p);
      }
      std::cout << coherence << " " << method << ": 300 m records at 5 cm, roll peak mean " << sum / seeds * 180 / M_PI
                << " deg (range " << lo * 180 / M_PI << " to " << hi * 180 / M_PI << ")\n";
    }
}

TEST(RoadCoherenceFit, LateralInterpolationAndOneTrackErrors) {
  const RoadProfile road = two_track("filter", "paper-fit", 100, 0.1, 3);
  EXPECT_EQ(lateral_track(road, 1.25, 2.5), road.tracks[0]);
  EXPECT_EQ(lateral_track(road, -1.25, 2.5), road.tracks[1]);
  const std::vector<double> mid = lateral_track(road, 0.0, 2.5), q = lateral_track(road, 0.625, 2.5);
  for (std::size_t i = 0; i < mid.size(); i += 97) {
    EXPECT_NEAR(mid[i], 0.5 * (road.tracks[0][i] + road.tracks[1][i]), 1e-15);
    EXPECT_NEAR(q[i], 0.75 * road.tracks[0][i] + 0.25 * road.tracks[1][i], 1e-15);
  }
  EXPECT_EQ(field_of([&] { lateral_track(road, 1.3, 2.5); }), "offset");
  GenerateOptions g;
  g.length = 100;
  g.dx = 0.1;
  const RoadProfile one = generate_profile(parse_psd_spec(kHac), g);
  EXPECT_EQ(field_of([&] { track_coherence(one); }), "tracks");
  EXPECT_EQ(field_of([&] { roll_excitation(one, 2.5); }), "tracks");
  EXPECT_EQ(field_of([&] { roll_excitation(road, 0.0); }), "track-width");
  EXPECT_EQ(field_of([] { parse_coherence("rational:e0=1,e1=1,e2=0,d0=1,d1=1", 2.5); }), "d2");
  EXPECT_EQ(field_of([] { parse_coherence("rational:e0=1,e1=1,e2=1,d0=1,d1=1,d2=0", 2.5); }), "e2");
  EXPECT_EQ(field_of([] { parse_coherence("paper-fit:speed=fast", 2.5); }), "speed");
  EXPECT_EQ(field_of([] { parse_coherence("paper-fit:e0=3", 2.5); }), "e0");
  EXPECT_EQ(field_of([] { parse_coherence("piecewise:f1=1", 2.5); }), "speed");
  EXPECT_EQ(field_of([] { parse_coherence("paper-fit:units=rpm", 2.5); }), "units");
  // The filter way still refuses a coherence it cannot realise exactly.
  EXPECT_EQ(field_of([] { two_track("filter", "piecewise:n1=0.72", 100, 0.1, 1); }), "coherence");
}
