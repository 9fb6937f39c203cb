// Signal toolkit: CSV time series, amplitude density, Savitzky–Golay,
// double integration, resampling, time-to-distance, averaging of runs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/integrate.hpp"
#include "roughride/signal/resample.hpp"
#include "roughride/signal/smoothing.hpp"
#include "roughride/signal/timeseries.hpp"

using namespace roughride;

TEST(SignalCsv, ReadsHeaderCommentsAndTimeColumn) {
  const std::string text =
      "# logged by hand\n"
      "t, az ,ax\n"
      "0,1,2   # first\n"
      "\n"
      "0.01,3,4\n"
      "0.02,5,6\n";
  const CsvTable t = parse_csv_table(text, "mem.csv");
  ASSERT_EQ(t.names.size(), 3u);
  EXPECT_EQ(t.names[1], "az");
  EXPECT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.column("ax")[2], 6.0);
  EXPECT_EQ(t.column("2")[1], 3.0);  // by 1-based number
  EXPECT_EQ(t.lines[1], 5);
  const Sampling s = table_sampling(t, std::nullopt);
  EXPECT_NEAR(s.fs, 100.0, 1e-9);
  EXPECT_TRUE(s.from_time_column);
  EXPECT_NEAR(table_sampling(t, 50.0).fs, 50.0, 0);
}

TEST(SignalCsv, ErrorsNameFileLineAndField) {
  try {
    parse_csv_table("t,a\n0,1\n0.1,x\n", "bad.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.csv");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "a");
  }
  EXPECT_THROW(parse_csv_table("t,a\n0,1,2\n", "w.csv"), InputError);
  const CsvTable t = parse_csv_table("a\n1\n2\n", "nt.csv");
  EXPECT_THROW(table_sampling(t, std::nullopt), InputError);  // no t column, no rate
  EXPECT_THROW(t.column("zz"), InputError);
  const CsvTable j = parse_csv_table("t,a\n0,1\n0.1,2\n0.3,3\n", "jit.csv");
  EXPECT_THROW(table_sampling(j, std::nullopt), InputError);  // not uniform
  // Headerless numeric file: columns named 1, 2.
  const CsvTable h = parse_csv_table("0 1\n1 2\n", "h.txt");
  EXPECT_EQ(h.names[1], "2");
  std::ostringstream out;
  const std::vector<double> a = {1, 2}, b = {0.5, 0.25};
  write_csv(out, {"a", "b"}, {a, b});
  EXPECT_EQ(out.str(), "a,b\n1,0.5\n2,0.25\n");
}

TEST(SignalDensity, GaussianSampleMatchesTheFit) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(2.0, 0.5);
  std::vector<double> x(200000);
  for (auto& v : x) v = g(rng);
  const auto d = probability_density(x);
  double integral = 0;
  for (double v : d.density) integral += v * d.bin_width;
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_NEAR(d.mean, 2.0, 0.01);
  EXPECT_NEAR(d.std, 0.5, 0.01);
  EXPECT_LT(d.max_cdf_difference, 0.01);
  // Near the mode, the histogram follows the Gaussian within a few per cent.
  const std::size_t mid = d.x.size() / 2;
  EXPECT_NEAR(d.density[mid] / d.gaussian[mid], 1.0, 0.05);
  // A uniform sample is far from normal in its tails; its cdf is linear.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& v : x) v = u(rng);
  const auto du = probability_density(x, 20);
  EXPECT_EQ(du.x.size(), 20u);
  EXPECT_NEAR(du.cdf[9], du.x[9], 0.01);
}

TEST(SignalSavitzkyGolay, ClassicWeightsAndPolynomialExactness) {
  // Window 5, quadratic: (-3, 12, 17, 12, -3)/35 (Savitzky & Golay 1964).
  const auto w = savitzky_golay_weights(5, 2);
  const double ref[5] = {-3, 12, 17, 12, -3};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w[std::size_t(i)], ref[i] / 35.0, 1e-12);
  // First derivative, window 5, quadratic: (-2, -1, 0, 1, 2)/10.
  const auto d = savitzky_golay_weights(5, 2, 1);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(d[std::size_t(i)], (i - 2) / 10.0, 1e-12);
  // A cubic passes through order-3 smoothing unchanged, ends included, and
  // its derivative comes out exactly.
  const double dt = 0.01;
  std::vector<double> x(200);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = double(i) * dt;
    x[i] = 1 - 2 * t + 0.5 * t * t * t;
  }
  const auto y = savitzky_golay(x, 11, 3);
  const auto yd = savitzky_golay(x, 11, 3, 1, dt);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = double(i) * dt;
    ASSERT_NEAR(y[i], x[i], 1e-9) << i;
    ASSERT_NEAR(yd[i], -2 + 1.5 * t * t, 1e-7) << i;
  }
  // Smoothing reduces white noise by about √(sum of weights²).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> n(100000);
  for (auto& v : n) v = g(rng);
  const auto ns = savitzky_golay(n, 21, 2);
  const auto wc = savitzky_golay_weights(21, 2);
  double s2 = 0, e = 0;
  for (double v : wc) s2 += v * v;
  for (std::size_t i = 100; i < n.size() - 100; ++i) e += ns[i] * ns[i];
  EXPECT_NEAR(std::sqrt(e / double(n.size() - 200)), std::sqrt(s2), 0.02);
  EXPECT_THROW(savitzky_golay_weights(4, 2), InputError);
  EXPECT_THROW(savitzky_golay_weights(5, 5), InputError);
}

TEST(SignalIntegrate, SineAccelerationGivesItsDisplacementDespiteOffsetAndDrift) {
  // a = −ω²A sin ωt + offset + slow drift; displacement A sin ωt expected.
  const double fs = 500, f = 2.0, A = 0.01, w = 2 * M_PI * f, T = 60;
  std::vector<double> a(std::size_t(T * fs));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t = double(i) / fs;
    a[i] = -w * w * A * std::sin(w * t) + 0.05 + 0.002 * t;
  }
  DriftControl dc;
  dc.highpass_hz = 0.2;
  const auto m = integrate_acceleration(a, fs, dc);
  // The high-pass stages ring for about 2/fc at each end; judge the interior.
  double err = 0, ref = 0, verr = 0, vref = 0;
  for (std::size_t i = std::size_t(10 * fs); i < a.size() - std::size_t(10 * fs); ++i) {
    const double t = double(i) / fs;
    err += std::pow(m.displacement[i] - A * std::sin(w * t), 2);
    ref += std::pow(A * std::sin(w * t), 2);
    verr += std::pow(m.velocity[i] - w * A * std::cos(w * t), 2);
    vref += std::pow(w * A * std::cos(w * t), 2);
  }
  EXPECT_LT(std::sqrt(err / ref), 0.01);
  EXPECT_LT(std::sqrt(verr / vref), 0.01);
  // Without drift control the offset alone makes a parabola of ½·0.05·T² = 90 m.
  DriftControl none;
  none.highpass_hz = 0;
  none.detrend = false;
  const auto raw = integrate_acceleration(a, fs, none);
  EXPECT_GT(std::abs(raw.displacement.back()), 10.0);
  // The trapezoid rule integrates a line exactly.
  const std::vector<double> line = {0, 1, 2, 3};
  const auto c = cumulative_trapezoid(line, 1.0);
  EXPECT_DOUBLE_EQ(c[3], 4.5);
}

TEST(SignalResample, LinearInterpolationAndRateChange) {
  const std::vector<double> t = {0, 1, 2, 4};
  const std::vector<double> x = {0, 2, 4, 8};  // x = 2t
  const std::vector<double> q = {-1, 0.5, 3, 2.5, 9};
  const auto y = interpolate_linear(t, x, q);
  EXPECT_DOUBLE_EQ(y[0], 0);  // held
  EXPECT_DOUBLE_EQ(y[1], 1);
  EXPECT_DOUBLE_EQ(y[2], 6);
  EXPECT_DOUBLE_EQ(y[3], 5);
  EXPECT_DOUBLE_EQ(y[4], 8);
  // A 1 Hz sine at 1000 Hz resampled to 100 Hz keeps its samples; a 70 Hz
  // component (above the new Nyquist) is removed rather than aliased.
  const double fs = 1000;
  std::vector<double> s(10000), s2(10000);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i] = std::sin(2 * M_PI * double(i) / fs);
    s2[i] = s[i] + 0.5 * std::sin(2 * M_PI * 70 * double(i) / fs);
  }
  const auto r = resample(s, fs, 100);
  ASSERT_EQ(r.size(), 1000u);
  for (std::size_t i = 100; i < 900; ++i) ASSERT_NEAR(r[i], std::sin(2 * M_PI * double(i) / 100), 1e-3);
  const auto r2 = resample(s2, fs, 100);
  for (std::size_t i = 100; i < 900; ++i) ASSERT_NEAR(r2[i], std::sin(2 * M_PI * double(i) / 100), 0.01);
  // Upsampling a ramp is exact.
  const std::vector<double> ramp = {0, 1, 2, 3};
  const auto up = resample(ramp, 1, 4);
  ASSERT_EQ(up.size(), 13u);
  EXPECT_DOUBLE_EQ(up[5], 1.25);
}

TEST(SignalDistance, PolynomialThroughMarksConvertsTimeToDistance) {
  // Accelerating run x = 5 + 10 t + 0.5 t²: marks every 2 s, exact quadratic.
  std::vector<double> tm, xm;
  for (int i = 0; i <= 10; ++i) {
    const double t = 2.0 * i;
    tm.push_back(t);
    xm.push_back(5 + 10 * t + 0.5 * t * t);
  }
  const auto fit = fit_distance_polynomial(tm, xm, 2);
  EXPECT_LT(fit.max_residual, 1e-9);
  EXPECT_NEAR(fit.distance(3.0), 5 + 30 + 4.5, 1e-9);
  EXPECT_NEAR(fit.speed(3.0), 13.0, 1e-9);
  // A signal that is a function of position, sampled in time, comes back as
  // that function of distance.
  const double fs = 100;
  std::vector<double> t, v;
  for (int i = 0; i <= 2000; ++i) {
    t.push_back(i / fs);
    const double x = fit.distance(t.back());
    v.push_back(std::sin(2 * M_PI * x / 50.0));  // 50 m wavelength on the road
  }
  const auto ds = time_to_distance(t, v, fit, 0.5);
  EXPECT_NEAR(ds.x.front(), 5.0, 1e-9);
  EXPECT_NEAR(ds.dx, 0.5, 0);
  for (std::size_t i = 0; i < ds.x.size(); ++i) ASSERT_NEAR(ds.value[i], std::sin(2 * M_PI * ds.x[i] / 50.0), 2e-3);
  EXPECT_THROW(fit_distance_polynomial(std::vector<double>{0, 1}, std::vector<double>{0, 1}, 2), InputError);
  // A "vehicle" that reverses is refused.
  const std::vector<double> tr = {0, 1, 2, 3}, xr = {0, 1, 1.5, 1.2};
  const auto back = fit_distance_polynomial(tr, xr, 2);
  EXPECT_THROW(time_to_distance(tr, xr, back), InputError);
}

TEST(SignalAverage, RunsOnACommonGrid) {
  // Three runs of the same ramp with ±1 offsets, on different grids.
  std::vector<std::vector<double>> axes(3), vals(3);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i <= 100 + 10 * r; ++i) {
      const double x = 0.1 * r + 0.5 * i;
      axes[std::size_t(r)].push_back(x);
      vals[std::size_t(r)].push_back(2 * x + (r - 1));
    }
  const auto a = average_runs(axes, vals, 1.0);
  EXPECT_EQ(a.runs, 3u);
  EXPECT_NEAR(a.axis.front(), 0.2, 1e-12);  // common range starts at the latest start
  EXPECT_NEAR(a.axis.back(), 49.2, 1e-9);   // and stays within the earliest end (50)
  for (std::size_t i = 0; i < a.axis.size(); ++i) {
    ASSERT_NEAR(a.mean[i], 2 * a.axis[i], 1e-9);
    ASSERT_NEAR(a.std[i], 1.0, 1e-9);
  }
  EXPECT_THROW(average_runs({{0, 1}, {2, 3}}, {{0, 1}, {0, 1}}, 0.1), InputError);
}
