// Amplitude density in analyze_profile: a triangle wave (uniform density
// 1/(2A) on [−A, A]) on shared bins for two tracks, a Gaussian ISO 8608
// profile against the erf bin probabilities, and the same result for any
// job count.
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/road/analysis.hpp"
#include "roughride/road/analysis_json.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"

using namespace roughride;

namespace {

// Triangle wave of amplitude a and period p at x; p incommensurate with the
// sample interval, so the samples fill [−a, a] evenly.
double triangle(double x, double a, double p) {
  const double u = x / p - std::floor(x / p);  // phase in [0, 1)
  return a * (u < 0.5 ? 4 * u - 1 : 3 - 4 * u);
}

}  // namespace

TEST(RoadAnalysisDensity, TriangleWaveIsUniformOnSharedBins) {
  const double a = 0.004, p = 2 * std::sqrt(2.0), dx = 0.05;  // p/dx irrational: the phases fill [0, 1)
  RoadProfile road;
  road.source = "triangle";
  road.dx = dx;
  road.track_names = {"left", "right"};
  road.tracks.resize(2);
  for (std::size_t i = 0; i <= 200000; ++i) {
    const double x = double(i) * dx;
    road.tracks[0].push_back(triangle(x, a, p));
    road.tracks[1].push_back(triangle(x, 0.5 * a, p));  // half the amplitude: 1/a on [−a/2, a/2]
  }
  AnalyzeOptions o;
  o.detrend = false;  // exactly the triangle's samples
  o.density = true;
  o.density_bins = 20;
  const ProfileAnalysis r = analyze_profile(road, o);
  ASSERT_TRUE(r.has_density);
  // The bins pool both tracks: the left track's extremes.
  EXPECT_NEAR(r.density_bins.lo, -a, 1e-4 * a);
  EXPECT_NEAR(r.density_bins.hi, a, 1e-4 * a);
  const DensityEstimate& l = r.tracks[0].density;
  const DensityEstimate& rt = r.tracks[1].density;
  ASSERT_EQ(l.x.size(), 20u);
  ASSERT_EQ(rt.x, l.x);
  EXPECT_NEAR(l.bin_width, 2 * a / 20, 1e-5 * a);
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_NEAR(l.density[k], 1 / (2 * a), 0.01 / (2 * a)) << "bin " << k;
    // Bin edges fall on ±a/2 (multiples of a/10): the right track fills bins 5..14.
    const double want = (k >= 5 && k < 15) ? 1 / a : 0.0;
    EXPECT_NEAR(rt.density[k], want, 0.01 / a) << "bin " << k;
  }
  EXPECT_EQ(l.outside, 0.0);
  EXPECT_NEAR(l.std, a / std::sqrt(3.0), 1e-3 * a);  // σ of a uniform on [−a, a]

  // A range narrower than the data: the density integrates to 1 − outside,
  // outside = the uniform's mass beyond ±a/2 = 1/2.
  o.density_range = {{-0.5 * a, 0.5 * a}};
  const ProfileAnalysis n = analyze_profile(road, o);
  double mass = 0;
  for (double v : n.tracks[0].density.density) mass += v * n.tracks[0].density.bin_width;
  EXPECT_NEAR(n.tracks[0].density.outside, 0.5, 2e-3);
  EXPECT_NEAR(mass, 1 - n.tracks[0].density.outside, 1e-12);
  EXPECT_NEAR(n.tracks[1].density.outside, 0.0, 1e-4);
}

TEST(RoadAnalysisDensity, IsoProfileMatchesGaussianBinProbabilities) {
  // fft generation sums many sinusoids with random phases: Gaussian
  // elevations. The band starts at 0.1 cycles/m so that the record (20 km)
  // holds ~2000 correlation lengths and one realisation's histogram is
  // close to the ensemble's.
  GenerateOptions g;
  g.length = 20000;
  g.dx = 0.1;
  g.n_min = 0.1;
  g.seed = 7;
  const RoadPsd psd = parse_psd_spec("iso8608:C");
  const RoadProfile road = generate_profile(psd, g);
  AnalyzeOptions o;
  o.density = true;
  o.density_bins = 30;
  const ProfileAnalysis r = analyze_profile(road, o);
  const DensityEstimate& d = r.tracks[0].density;
  // σ² = ∫ Gd dn over the band, Gd = g0·(n/n0)^-2, n0 = 0.1, up to Nyquist 5.
  const double g0 = psd.gd(0.1);
  const double sigma = std::sqrt(g0 * 0.01 * (1 / 0.1 - 1 / 5.0));
  EXPECT_NEAR(d.std, sigma, 0.05 * sigma);
  // The density describes the samples `stats` does (detrended).
  EXPECT_NEAR(d.std, r.tracks[0].stats.rq, 1e-9 * sigma);
  // Each bin against the erf probability of N(mean, std) over the bin.
  const double h = d.bin_width;
  double worst = 0;
  for (std::size_t k = 0; k < d.x.size(); ++k) {
    auto cdf = [&](double x) { return 0.5 * std::erfc(-(x - d.mean) / (d.std * std::sqrt(2.0))); };
    const double p_gauss = cdf(d.x[k] + h / 2) - cdf(d.x[k] - h / 2);
    worst = std::max(worst, std::abs(d.density[k] * h - p_gauss));
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(d.max_cdf_difference, 0.02);
}

TEST(RoadAnalysisDensity, SameResultForAnyJobCount) {
  GenerateOptions g;
  g.length = 2000;
  g.tracks = 2;
  g.seed = 3;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:D"), g);
  AnalyzeOptions o;
  o.density = true;
  o.segment_length = 100;
  o.jobs = 1;
  const std::string one = profile_analysis_json(analyze_profile(road, o), road.source, true).dump();
  o.jobs = 2;
  const std::string two = profile_analysis_json(analyze_profile(road, o), road.source, true).dump();
  EXPECT_EQ(one, two);
  EXPECT_NE(one.find("\"gaussian_cdf\""), std::string::npos);
}
