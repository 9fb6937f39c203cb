// The distributions behind the impact report's figures against the report's
// own figures, computed apart: the one-third-octave band powers sum to the
// seat's variance, the weighted PSD integrates to a_w², the tyre-load
// histograms hold every sample with mean P/P_static ≈ 1 and a spread equal
// to the DLC, the road's class is the generator's, and the worst segment's
// excerpt is the segment of highest a_w, re-run from a lead-in (its seat
// r.m.s. matches the segment's over the same seconds).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "roughride/road/generate.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/study/impact.hpp"
#include "test_util.hpp"

using namespace roughride;

namespace {
ImpactReport truck_report(double length, double piece) {
  GenerateOptions g;
  g.length = length;
  g.seed = 7;
  const RoadProfile road = generate_profile(parse_psd_spec("iso8608:C"), g);
  SimulationOptions sim;
  sim.speed = 70 / 3.6;
  ImpactOptions opt;
  opt.distributions = true;
  opt.piece_length = piece;
  opt.segment_length = 250;
  return assess_impact(load_model("truck-trailer-9dof"), road, sim, opt);
}

double trapezoid(const std::vector<double>& f, const std::vector<double>& v) {
  double s = 0;
  for (std::size_t k = 1; k < f.size(); ++k) s += 0.5 * (v[k] + v[k - 1]) * (f[k] - f[k - 1]);
  return s;
}
}  // namespace

TEST(ImpactDistributions, SpectraAgreeWithTheSeatFigures) {
  const ImpactReport r = truck_report(2000, 0);
  ASSERT_TRUE(r.distributions);
  const ImpactDistributions& d = *r.distributions;
  ASSERT_EQ(d.seat.size(), 1u);
  const auto& z = d.seat.front();
  EXPECT_EQ(z.axis, "z");
  EXPECT_EQ(z.channel, r.seat_channel);
  ASSERT_EQ(z.band_hz.size(), 23u);  // 0.5 … 80 Hz
  double bands = 0;
  for (double b : z.band_rms) bands += b * b;
  const double rms = r.total.seat_axes.front().rms;
  // The truck's seat moves between 0.5 and 80 Hz: the bands hold its variance
  // (Welch's bias and the segments' lost ends within a few per cent).
  EXPECT_NEAR(std::sqrt(bands), rms, 0.05 * rms);
  // The weighted PSD, averaged for drawing, still integrates to a_w².
  EXPECT_NEAR(std::sqrt(trapezoid(z.frequency_hz, z.weighted_psd)), r.total.aw, 0.06 * r.total.aw);
  EXPECT_GT(d.psd_segments, 10u);
}

TEST(ImpactDistributions, LoadHistogramsHoldTheDlc) {
  const ImpactReport r = truck_report(2000, 0);
  const ImpactDistributions& d = *r.distributions;
  ASSERT_EQ(d.tire_load_counts.size(), r.tire_names.size());
  const std::size_t samples = std::size_t(std::llround(r.total.duration_s * 1000.0));
  for (std::size_t t = 0; t < d.tire_load_counts.size(); ++t) {
    const std::vector<double>& c = d.tire_load_counts[t];
    ASSERT_EQ(c.size(), d.load_ratio_edges.size());  // the bins and the overflow
    const double n = std::accumulate(c.begin(), c.end(), 0.0);
    EXPECT_NEAR(n, double(samples), 2.0);
    double m = 0, m2 = 0;
    for (std::size_t b = 0; b + 1 < d.load_ratio_edges.size(); ++b) {
      const double mid = 0.5 * (d.load_ratio_edges[b] + d.load_ratio_edges[b + 1]);
      m += c[b] * mid;
      m2 += c[b] * mid * mid;
    }
    m /= n;
    const double sd = std::sqrt(m2 / n - m * m);
    EXPECT_NEAR(m, 1.0, 0.01) << r.tire_names[t];
    // Binning adds width²/12 to the variance (Sheppard): 0.02²/12.
    EXPECT_NEAR(std::sqrt(sd * sd - 0.02 * 0.02 / 12), r.tire_dlc[t], 0.03 * r.tire_dlc[t]) << r.tire_names[t];
    EXPECT_GT(d.tire_static_N[t], 0);
  }
  EXPECT_EQ(d.tire_offset_m.front(), 0.0);
}

TEST(ImpactDistributions, RoadAndWorstSegment) {
  const ImpactReport r = truck_report(12000, 5000);  // in pieces: the excerpt re-run from a lead-in
  ASSERT_GT(r.pieces, 1u);
  const ImpactDistributions& d = *r.distributions;
  ASSERT_EQ(d.road_class.size(), 1u);
  EXPECT_EQ(d.road_class.front(), "C");
  ASSERT_GE(d.worst_segment, 0);
  const ImpactFigures& w = r.segments[std::size_t(d.worst_segment)];
  for (const ImpactFigures& s : r.segments) EXPECT_LE(s.aw, w.aw);
  EXPECT_EQ(d.excerpt_tire, w.worst_tire);
  ASSERT_GT(d.excerpt_t.size(), 1000u);
  EXPECT_NEAR(d.excerpt_x.front(), w.start_m, 0.05);
  EXPECT_NEAR(d.excerpt_t.back(), std::min(10.0, w.duration_s), 0.01);
  // The road drawn is the profile under that tyre; its loads sit about the static load.
  const double mean_load = std::accumulate(d.excerpt_tire_load.begin(), d.excerpt_tire_load.end(), 0.0) /
                           double(d.excerpt_tire_load.size());
  std::size_t tire = 0;
  while (r.tire_names[tire] != d.excerpt_tire) ++tire;
  EXPECT_NEAR(mean_load, d.tire_static_N[tire], 0.05 * d.tire_static_N[tire]);
  // The excerpt's seat r.m.s. is the segment's order (the same road, the same run).
  double s2 = 0;
  for (double a : d.excerpt_seat_az) s2 += a * a;
  const double excerpt_rms = std::sqrt(s2 / double(d.excerpt_seat_az.size()));
  EXPECT_NEAR(excerpt_rms, w.seat_axes.front().rms, 0.25 * w.seat_axes.front().rms);
}
