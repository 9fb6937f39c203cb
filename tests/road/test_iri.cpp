// IRI (ASTM E1926) against the golden car's closed-form frequency response,
// the expected value for a random road of known PSD, and exact identities.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "roughride/error.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/load.hpp"
#include "iri_reference.hpp"

using namespace roughride;

namespace {

const double kV = 80.0 / 3.6;

// |(zs − zu)/y| of the golden car at angular frequency w (rad/s), solved
// directly from its two equations of motion (ASTM E1926), independent of
// the state-space matrices iri() uses.
double golden_gain(double w) {
  const double kt = 653, ks = 63.3, cs = 6, mu = 0.15;
  const std::complex<double> s(0, w);
  const auto a11 = s * s + cs * s + ks, a12 = -(cs * s + ks);
  const auto a22 = mu * s * s + cs * s + ks + kt;
  const auto det = a11 * a22 - a12 * a12;
  const auto zs = -a12 * kt / det, zu = a11 * kt / det;
  return std::abs(zs - zu);
}

double sinc(double x) { return x == 0 ? 1.0 : std::sin(x) / x; }

std::size_t base(double dx) { return std::max<std::size_t>(1, std::size_t(std::llround(0.25 / dx))); }

// Expected IRI (m/km) of a sinusoid of amplitude a, wavelength lambda: the
// rectified steady-state response averages to 2/π of its amplitude. The
// slope over the moving-average base b and the interval's constant slope
// contribute sinc(Ωb/2) and sinc(Ω·dx/2).
double expected_sine_iri(double a, double lambda, double dx) {
  const double om = 2 * M_PI / lambda, b = double(base(dx)) * dx;
  const double slope = a * om * std::abs(sinc(om * b / 2) * sinc(om * dx / 2));
  return 1000.0 * (2 / M_PI) * slope * golden_gain(kV * om);
}

std::vector<double> sampled_sine(double a, double lambda, double dx, double length) {
  std::vector<double> z;
  for (std::size_t i = 0; double(i) * dx <= length; ++i) z.push_back(a * std::sin(2 * M_PI * double(i) * dx / lambda + 0.3));
  return z;
}

}  // namespace

TEST(RoadIri, SineOf107mmAt5mIsOneMetrePerKm) {
  for (double dx : {0.25, 0.05}) EXPECT_NEAR(iri(sampled_sine(1.07e-3, 5.0, dx, 1000), dx), 1.0, 0.01) << dx;
}

TEST(RoadIri, SinusoidsMatchGoldenCarFrequencyResponse) {
  for (double dx : {0.25, 0.05}) {
    for (double lambda : {1.3, 2.3, 3.7, 5.1, 9.7, 23.3, 60.1}) {
      if (dx == 0.25 && lambda < 2) continue;  // fewer than 8 samples per wavelength
      const auto z = sampled_sine(1e-3, lambda, dx, 5000);
      // Segments after the first: the initial transient has died out.
      const auto seg = iri_segments(z, dx, 500.0);
      double sum = 0;
      for (std::size_t k = 1; k < seg.size(); ++k) sum += seg[k].iri;
      const double got = sum / double(seg.size() - 1);
      EXPECT_NEAR(got, expected_sine_iri(1e-3, lambda, dx), 0.005 * expected_sine_iri(1e-3, lambda, dx))
          << "dx " << dx << " wavelength " << lambda;
    }
  }
}

TEST(RoadIri, RandomRoadMatchesIntegralOverPsd) {
  // For a Gaussian road the rectified slope r has E|r| = σ·√(2/π) with
  // σ² = ∫ |G(2πnV)|²·(2πn)²·sinc²(πnb)·sinc²(πn·dx)·Gd(n) dn over the band.
  const RoadPsd psd = parse_psd_spec("iso8608:Gd=64e-6");
  for (double dx : {0.25, 0.05}) {
    GenerateOptions g;
    g.length = 20000;
    g.dx = dx;
    g.seed = 42;
    const RoadProfile road = generate_profile(psd, g);
    const double lo = 0.011, hi = 0.5 / dx, b = double(base(dx)) * dx;
    const int steps = 20000;
    double var = 0;
    for (int i = 0; i < steps; ++i) {
      // Midpoint rule in log n.
      const double n = lo * std::pow(hi / lo, (i + 0.5) / steps);
      const double dn = n * std::log(hi / lo) / steps;
      const double om = 2 * M_PI * n;
      const double h = golden_gain(kV * om) * om * sinc(M_PI * n * b) * sinc(M_PI * n * dx);
      var += h * h * psd.gd(n) * dn;
    }
    const double expected = 1000.0 * std::sqrt(var) * std::sqrt(2 / M_PI);
    EXPECT_NEAR(iri(road, 0), expected, 0.05 * expected) << "dx " << dx;
  }
}

TEST(RoadIri, StraightLineHasZeroIri) {
  std::vector<double> z(4001);
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = 583.0 + 0.04 * 0.25 * double(i);
  EXPECT_NEAR(iri(z, 0.25), 0.0, 1e-9);
  std::vector<double> flat(1000, 0.0);
  EXPECT_EQ(iri(flat, 0.05), 0.0);
}

TEST(RoadIri, DiscreteModelMatchesFineTimeIntegration) {
  // exp(A·dt) and the hold-input vector against RK4 with 2000 sub-steps.
  const double dx = 0.25, dt = dx / kV;
  const GoldenCarDiscrete m = golden_car_discrete(dx);
  const double kt = 653, ks = 63.3, cs = 6, mu = 0.15;
  auto f = [&](const std::array<double, 4>& x, double u) {
    return std::array<double, 4>{x[1], -ks * (x[0] - x[2]) - cs * (x[1] - x[3]), x[3],
                                 (ks * (x[0] - x[2]) + cs * (x[1] - x[3]) - kt * (x[2] - u)) / mu};
  };
  for (int col = 0; col <= 4; ++col) {
    std::array<double, 4> x{0, 0, 0, 0};
    double u = 0;
    if (col < 4) x[std::size_t(col)] = 1.0; else u = 1.0;
    const int sub = 2000;
    const double h = dt / sub;
    for (int s = 0; s < sub; ++s) {
      auto k1 = f(x, u);
      std::array<double, 4> t;
      for (int i = 0; i < 4; ++i) t[i] = x[i] + 0.5 * h * k1[i];
      auto k2 = f(t, u);
      for (int i = 0; i < 4; ++i) t[i] = x[i] + 0.5 * h * k2[i];
      auto k3 = f(t, u);
      for (int i = 0; i < 4; ++i) t[i] = x[i] + h * k3[i];
      auto k4 = f(t, u);
      for (int i = 0; i < 4; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(col < 4 ? m.st[i][col] : m.pr[i], x[i], 1e-10) << i << "," << col;
  }
}

TEST(RoadIri, SegmentsAverageToTheWhole) {
  GenerateOptions g;
  g.length = 1000;
  g.dx = 0.05;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  const auto seg = iri_segments(road, 0, 100.0);
  ASSERT_EQ(seg.size(), 10u);
  EXPECT_DOUBLE_EQ(seg[0].start_m, 0.0);
  EXPECT_NEAR(seg[9].end_m, 1000.0, 1e-9);
  // 20001 samples, base 5: 19996 slopes, 2000 per segment, 1996 in the last.
  double weighted = 0;
  for (std::size_t s = 0; s < seg.size(); ++s) weighted += seg[s].iri * (s < 9 ? 2000.0 : 1996.0);
  EXPECT_NEAR(weighted / 19996.0, iri(road, 0), 1e-9);
}

// MRI against the independent ASTM E1926 implementation of iri_reference.hpp
// on two different two-track roads: a generated coherent pair at 0.05 m
// (moving average over 5 samples) and the levelled road of tests/data at
// 0.25 m (no smoothing) with, as its right track, the same road reversed.
// The two implementations differ only by rounding: 1e-9 relative.
TEST(RoadIri, MriAndHriMatchAnIndependentAstmImplementation) {
  RoadLoadOptions o;
  o.length = 600;
  o.dx = 0.05;
  o.tracks = 2;
  o.seed = 11;
  o.coherence = "piecewise:n1=0.2";
  const RoadProfile generated = load_road("iso8608:C", o);
  RoadProfile levelled = load_road(std::string(ROUGHRIDE_DATA_DIR) + "/profiles/geodetic_0.25m.txt", RoadLoadOptions{});
  ASSERT_EQ(levelled.tracks.size(), 1u);
  ASSERT_NEAR(levelled.dx, 0.25, 1e-12);
  levelled.tracks.push_back(std::vector<double>(levelled.tracks[0].rbegin(), levelled.tracks[0].rend()));
  levelled.track_names = {"left", "right"};
  for (const RoadProfile* road : std::vector<const RoadProfile*>{&generated, &levelled}) {
    SCOPED_TRACE(road->source);
    const double left = test::reference_iri(road->tracks[0], road->dx);
    const double right = test::reference_iri(road->tracks[1], road->dx);
    ASSERT_GT(std::abs(left - right), 1e-3 * left);  // two different tracks, far beyond the tolerance below
    EXPECT_NEAR(mri(*road), 0.5 * (left + right), 1e-9 * (left + right));
    // HRI: the IRI of the point-by-point mean, by the reference.
    std::vector<double> mean(road->samples());
    for (std::size_t i = 0; i < mean.size(); ++i) mean[i] = 0.5 * (road->tracks[0][i] + road->tracks[1][i]);
    const double half = test::reference_iri(mean, road->dx);
    EXPECT_NEAR(hri(*road), half, 1e-9 * half);
    EXPECT_LT(hri(*road), mri(*road));  // averaging two partly coherent tracks smooths
    // Identical tracks: the half car sees the track itself, HRI = MRI = IRI.
    RoadProfile same = *road;
    same.tracks[1] = same.tracks[0];
    EXPECT_NEAR(hri(same), left, 1e-9 * left);
    EXPECT_NEAR(mri(same), left, 1e-9 * left);
    // Mirrored tracks (right = −left, pure roll): the mean is flat, HRI 0.
    RoadProfile mirrored = *road;
    for (std::size_t i = 0; i < mirrored.samples(); ++i) mirrored.tracks[1][i] = -mirrored.tracks[0][i];
    EXPECT_NEAR(hri(mirrored), 0.0, 1e-9 * left);
    EXPECT_NEAR(mri(mirrored), left, 1e-9 * left);  // IRI is the same for z and −z
  }
}

TEST(RoadIri, RejectsTooShortProfiles) {
  EXPECT_THROW(iri(std::vector<double>{1.0, 2.0}, 0.05), InputError);
  EXPECT_THROW(iri(std::vector<double>{1.0}, 0.25), InputError);
  EXPECT_NO_THROW(iri(std::vector<double>{1.0, 2.0}, 0.25));
  EXPECT_THROW(iri(std::vector<double>{1.0, 2.0, 3.0}, 0.0), InputError);
}
