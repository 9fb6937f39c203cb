// Profile analysis: detrended statistics against closed forms, ISO 8608
// classification of an exact power-law PSD and of generated roads.
#include <gtest/gtest.h>

#include <cmath>

#include "roughride/error.hpp"
#include "roughride/road/analysis.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/psd.hpp"
#include "iri_reference.hpp"

using namespace roughride;

TEST(RoadAnalysis, DetrendedStatisticsOfGradePlusSine) {
  // A 4 % grade on a 2 mm sine: detrended Rq = A/√2, Ra = 2A/π, kurtosis 1.5.
  const double a = 0.002, dx = 0.05;
  std::vector<double> z;
  for (std::size_t i = 0; i <= 200000; ++i) {
    const double x = double(i) * dx;
    z.push_back(583.0 + 0.04 * x + a * std::sin(2 * M_PI * x / 2.03));  // incommensurate with dx
  }
  const Statistics s = profile_statistics(z, true);
  EXPECT_NEAR(s.mean, 0.0, 1e-9);
  EXPECT_NEAR(s.rq, a / std::sqrt(2.0), 1e-3 * a);
  EXPECT_NEAR(s.ra, 2 * a / M_PI, 1e-3 * a);
  EXPECT_NEAR(s.kurtosis, 1.5, 1e-3);
  EXPECT_NEAR(s.max, a, 1e-3 * a);
  EXPECT_NEAR(s.range, 2 * a, 2e-3 * a);
  const Statistics raw = profile_statistics(z, false);
  EXPECT_NEAR(raw.mean, 583.0 + 0.04 * 5000, 1e-6);
}

TEST(RoadAnalysis, ClassifyExactPowerLaw) {
  // A PSD that is exactly Gd(n0)·(n/n0)^-w: the fits return both numbers.
  for (double w : {2.0, 2.5, 1.6}) {
    Spectrum s;
    for (int k = 0; k <= 2048; ++k) {
      const double n = k * 0.5 / 1024;
      s.frequency.push_back(n);
      s.value.push_back(n > 0 ? 300e-6 * std::pow(n / 0.1, -w) : 0.0);
    }
    const Iso8608Fit f = classify_iso8608(s);
    EXPECT_NEAR(f.w_fitted, w, 0.02) << w;
    EXPECT_NEAR(f.gd_n0_fitted, 300e-6, 0.03 * 300e-6) << w;
    if (w == 2.0) {
      EXPECT_NEAR(f.gd_n0, 300e-6, 0.01 * 300e-6);
      EXPECT_EQ(f.cls, 'C');
    }
    EXPECT_GE(f.points, 10u);
  }
}

TEST(RoadAnalysis, GeneratedRoadsGetTheirClass) {
  for (char c : {'A', 'C', 'E', 'G'}) {
    RoadLoadOptions o;
    o.length = 2000;
    o.dx = 0.1;
    o.seed = 3;
    const RoadProfile road = load_road(std::string("iso8608:") + c, o);
    const ProfileAnalysis a = analyze_profile(road);
    ASSERT_TRUE(a.tracks[0].iso8608_valid);
    EXPECT_EQ(a.tracks[0].iso8608.cls, c);
    EXPECT_NEAR(a.tracks[0].iso8608.gd_n0, iso8608_class_mean(c), 0.15 * iso8608_class_mean(c));
    EXPECT_NEAR(a.tracks[0].iso8608.w_fitted, 2.0, 0.15);
  }
}

TEST(RoadAnalysis, TwoTrackAnalysisAndSegments) {
  RoadLoadOptions o;
  o.length = 1000;
  o.dx = 0.05;
  o.tracks = 2;
  o.coherence = "piecewise:n1=0.1";
  const RoadProfile road = load_road("iso8608:B", o);
  AnalyzeOptions ao;
  ao.segment_length = 100;
  const ProfileAnalysis a = analyze_profile(road, ao);
  ASSERT_EQ(a.tracks.size(), 2u);
  EXPECT_TRUE(a.has_pair);
  // Per-track IRI, MRI and HRI against the independent ASTM E1926
  // implementation (iri_reference.hpp): equal up to rounding.
  const double left = test::reference_iri(road.tracks[0], road.dx);
  const double right = test::reference_iri(road.tracks[1], road.dx);
  std::vector<double> mean(road.samples());
  for (std::size_t i = 0; i < mean.size(); ++i) mean[i] = 0.5 * (road.tracks[0][i] + road.tracks[1][i]);
  const double half = test::reference_iri(mean, road.dx);
  EXPECT_NEAR(a.tracks[0].iri, left, 1e-9 * left);
  EXPECT_NEAR(a.tracks[1].iri, right, 1e-9 * right);
  EXPECT_NEAR(a.mri, 0.5 * (left + right), 1e-9 * (left + right));
  EXPECT_NEAR(a.hri, half, 1e-9 * half);
  EXPECT_LT(a.hri, a.mri);  // averaging two partly coherent tracks smooths
  ASSERT_EQ(a.segments.size(), 10u);
  EXPECT_EQ(a.segments[3].iri.size(), 2u);
  EXPECT_NEAR(a.segments[3].start_m, 300.0, 1e-9);
}

TEST(RoadAnalysis, MeasuredProfileRegularAndResampledAgree) {
  // The same levelled road, regular and irregular: the resampled IRI stays close.
  RoadLoadOptions o;
  const std::string dir = std::string(ROUGHRIDE_DATA_DIR) + "/profiles/";
  const ProfileAnalysis reg = analyze_profile(load_road(dir + "geodetic_0.25m.txt", o));
  testing::internal::CaptureStderr();
  const ProfileAnalysis irr = analyze_profile(load_road(dir + "geodetic_irregular.txt", o));
  testing::internal::GetCapturedStderr();
  // tests/data/profiles/geodetic_0.25m.txt is the published sample's
  // regular file (byte for byte). Its IRI from two independent
  // implementations (the publication's repository and ours in
  // iri_reference.hpp) is 3.3355 m/km.
  EXPECT_NEAR(reg.tracks[0].iri, 3.3355, 0.005 * 3.3355);
  const RoadProfile levelled = load_road(dir + "geodetic_0.25m.txt", o);
  const double reference = test::reference_iri(levelled.tracks[0], levelled.dx);
  EXPECT_NEAR(reference, 3.3355, 0.005 * 3.3355);
  EXPECT_NEAR(reg.tracks[0].iri, reference, 1e-9 * reference);
  EXPECT_NEAR(irr.tracks[0].iri, reg.tracks[0].iri, 0.15 * reg.tracks[0].iri);
  // Detrended statistics: about the least-squares line, so the mean is 0 and
  // the spread is below the raw one (which includes the grade).
  const Statistics raw = profile_statistics(load_road(dir + "geodetic_0.25m.txt", o).tracks[0], false);
  EXPECT_NEAR(reg.tracks[0].stats.mean, 0.0, 1e-9);
  EXPECT_LT(reg.tracks[0].stats.rq, raw.rq);
  EXPECT_NEAR(raw.mean, 583.0, 1.0);
}

TEST(RoadAnalysis, ShortProfileHasNoClass) {
  const RoadProfile road = flat_profile(3, 0.25, 1);
  const ProfileAnalysis a = analyze_profile(road);
  EXPECT_FALSE(a.tracks[0].iso8608_valid);
  EXPECT_EQ(a.tracks[0].iri, 0.0);
}

// The parts of an analysis run on their own threads, each alone: the result
// is the same to the last bit for any thread count.
TEST(ProfileAnalysis, ThreadCountDoesNotChangeTheResult) {
  GenerateOptions g;
  g.length = 2000;
  g.tracks = 2;
  g.seed = 3;
  g.coherence = parse_coherence("parametric:class=C", 1.8);
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  AnalyzeOptions one, three;
  one.segment_length = three.segment_length = 100;
  one.jobs = 1;
  three.jobs = 3;
  const ProfileAnalysis a = analyze_profile(road, one), b = analyze_profile(road, three);
  ASSERT_EQ(a.tracks.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(a.tracks[t].name, b.tracks[t].name);
    EXPECT_EQ(a.tracks[t].iri, b.tracks[t].iri);
    EXPECT_EQ(a.tracks[t].stats.rq, b.tracks[t].stats.rq);
    EXPECT_EQ(a.tracks[t].iso8608.gd_n0, b.tracks[t].iso8608.gd_n0);
  }
  EXPECT_EQ(a.hri, b.hri);
  EXPECT_EQ(a.mri, b.mri);
  ASSERT_EQ(a.segments.size(), 20u);
  ASSERT_EQ(b.segments.size(), 20u);
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    EXPECT_EQ(a.segments[s].iri, b.segments[s].iri);
    EXPECT_EQ(a.segments[s].hri, b.segments[s].hri);
  }
}
