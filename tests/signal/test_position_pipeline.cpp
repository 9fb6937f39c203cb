// The whole measured-to-position pipeline (signal/position_pipeline.hpp) on a
// coastdown with a known timing-mark latency: t -> x, 2 cycles/m low-pass,
// refinement against a reference, average of runs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "input_error_util.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/position_pipeline.hpp"

using namespace roughride;

namespace {

// A coastdown: v0 = 21 m/s, deceleration 0.3 m/s², x(t) = v0 t − a t²/2;
// the response along the road is g(x) (sines up to 1.8 cycles/m), sampled
// at 1 kHz; cones every 50 m over 500 m.
constexpr double v0 = 21.0, decel = 0.3;
double x_of_t(double t) { return v0 * t - 0.5 * decel * t * t; }
double t_of_x(double x) { return (v0 - std::sqrt(v0 * v0 - 2 * decel * x)) / decel; }
double v_of_x(double x) { return std::sqrt(v0 * v0 - 2 * decel * x); }

double g(double x) {
  static const std::vector<double> k = {0.07, 0.13, 0.31, 0.52, 0.77, 0.95, 1.21, 1.44, 1.63, 1.79};
  double s = 0;
  for (std::size_t i = 0; i < k.size(); ++i) s += std::sin(2 * M_PI * k[i] * x + 0.7 * double(i)) / (1 + 0.3 * i);
  return s;
}

// One run with white noise (seed) whose marks are read `latency` s late.
void coastdown(double latency, unsigned seed, TimeRun& run, TimingMarks& marks) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.1);
  const double T = t_of_x(500.0);
  for (double t = -0.5; t <= T + 0.5; t += 1e-3) {
    run.t.push_back(t);
    run.value.push_back(g(x_of_t(t)) + noise(rng));
  }
  for (double x = 0; x <= 500.0 + 1e-9; x += 50.0) {
    marks.t.push_back(t_of_x(x) + latency);
    marks.x.push_back(x);
  }
}

DistanceSeries reference_grid() {
  DistanceSeries r;
  r.dx = 0.01;
  for (std::size_t i = 0; i <= 50000; ++i) {
    r.x.push_back(double(i) * r.dx);
    r.value.push_back(g(r.x.back()));
  }
  r.value = lowpass_wavenumber(r.value, r.dx, 2.0);
  return r;
}

}  // namespace

TEST(PositionPipeline, MarkLatencyIsRemovedByTheRefinement) {
  // Marks 2 ms late: the polynomial places every feature v·2 ms early, so
  // the refinement must find s(x) = −v(x)·0.002 (4.2 cm at the start, 3.4 cm
  // at the end of the section).
  TimeRun run;
  TimingMarks marks;
  coastdown(0.002, 1, run, marks);
  const DistanceSeries ref = reference_grid();
  PositionOptions o;  // degree 2, dx 1 cm, 2 cycles/m, refinement degree 5
  const PositionSeries p = measured_to_position(run, marks, o, &ref);
  EXPECT_LT(p.fit.rms_residual, 1e-6);  // the motion is a quadratic: exact through the marks
  EXPECT_DOUBLE_EQ(p.lowpass_wavenumber, 2.0);
  ASSERT_TRUE(p.refinement.has_value());
  const PositionRefinement& r = *p.refinement;
  ASSERT_TRUE(r.refined);
  EXPECT_TRUE(r.series.x.empty());
  double worst = 0;
  for (double x = std::max(r.x_lo, 0.0); x <= std::min(r.x_hi, 500.0); x += 1.0)
    worst = std::max(worst, std::abs(r.shift(x) + v_of_x(x) * 0.002));
  RecordProperty("max_shift_error_m", std::to_string(worst));
  EXPECT_LT(worst, 0.1 * o.dx) << worst;
  // The refined, low-passed run lies on the low-passed reference.
  double se = 0, sr = 0;
  for (std::size_t i = 0; i < p.series.x.size(); ++i) {
    const double x = p.series.x[i];
    if (x < 30 || x > 470) continue;
    const double e = p.series.value[i] - ref.value[std::size_t(std::lround(x / ref.dx))];
    se += e * e;
    sr += ref.value[std::size_t(std::lround(x / ref.dx))] * ref.value[std::size_t(std::lround(x / ref.dx))];
  }
  EXPECT_LT(std::sqrt(se / sr), 0.05);
}

TEST(PositionPipeline, RunsRefinedOntoOneReferenceAverageOntoIt) {
  const DistanceSeries ref = reference_grid();
  std::vector<PositionSeries> refined, raw;
  const double latencies[] = {0.003, -0.002, 0.001};
  for (unsigned k = 0; k < 3; ++k) {
    TimeRun run;
    TimingMarks marks;
    coastdown(latencies[k], 10 + k, run, marks);
    refined.push_back(measured_to_position(run, marks, {}, &ref));
    raw.push_back(measured_to_position(run, marks, {}));
    EXPECT_FALSE(raw.back().refinement.has_value());
  }
  const RunAverage a = average_runs(refined), b = average_runs(raw);
  EXPECT_EQ(a.runs, 3u);
  EXPECT_NEAR(a.axis[1] - a.axis[0], 0.01, 1e-12);
  // Spread between refined runs: the noise after the low-pass; between the
  // unrefined ones, also the ±6 cm misalignment of 1.8 cycles/m content.
  auto mean_std = [](const RunAverage& r) {
    double s = 0;
    for (double v : r.std) s += v;
    return s / double(r.std.size());
  };
  EXPECT_LT(mean_std(a), 0.5 * mean_std(b)) << mean_std(a) << " vs " << mean_std(b);
  double se = 0;
  std::size_t m = 0;
  for (std::size_t i = 0; i < a.axis.size(); ++i) {
    if (a.axis[i] < 30 || a.axis[i] > 470) continue;
    const double e = a.mean[i] - ref.value[std::size_t(std::lround(a.axis[i] / 0.01))];
    se += e * e;
    ++m;
  }
  EXPECT_LT(std::sqrt(se / double(m)), 0.03);
}

TEST(PositionPipeline, TooFewMarksAndAnEmptyAverageAreInputErrors) {
  TimeRun run;
  TimingMarks marks;
  coastdown(0, 1, run, marks);
  marks.t.resize(2);
  marks.x.resize(2);
  EXPECT_EQ(test::expect_input_error([&] { measured_to_position(run, marks); }).field(), "marks");
  EXPECT_EQ(test::expect_input_error([] { average_runs(std::vector<PositionSeries>{}); }).field(), "runs");
}
