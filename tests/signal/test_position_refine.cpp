// Peak-alignment refinement (signal/position_refine.hpp) against closed
// forms: a synthetic road response g(x), a sum of sines evaluable anywhere,
// is put on a known smooth warp; the refinement must recover the warp to a
// small fraction of the grid step, and refuse a run that shares nothing with
// the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "input_error_util.hpp"
#include "roughride/error.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/position_refine.hpp"

using namespace roughride;

namespace {

// A band-limited "acceleration" along the road: 60 sines, wavenumbers
// 0.05 .. 1.8 cycles/m, random amplitudes and phases (fixed seed).
struct Response {
  std::vector<double> k, a, phi;
  explicit Response(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uk(0.05, 1.8), ua(0.2, 1.0), up(0, 2 * M_PI);
    for (int i = 0; i < 60; ++i) {
      k.push_back(uk(rng));
      a.push_back(ua(rng));
      phi.push_back(up(rng));
    }
  }
  double operator()(double x) const {
    double s = 0;
    for (std::size_t i = 0; i < k.size(); ++i) s += a[i] * std::sin(2 * M_PI * k[i] * x + phi[i]);
    return s;
  }
};

DistanceSeries on_grid(double x0, double dx, std::size_t n, const std::function<double(double)>& f) {
  DistanceSeries s;
  s.dx = dx;
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back(x0 + double(i) * dx);
    s.value.push_back(f(s.x.back()));
  }
  return s;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / double(v.size()));
}

constexpr double L = 500.0, dx = 0.01;
// The warp: a few centimetres, quadratic along the section.
double s_true(double x) { return 0.02 + 0.04 * (x / L) - 0.05 * (x / L) * (x / L); }
// The shift the refinement should find: s with run(x + s) = g(x) for a run
// r(y) = g(y − s_true(y)), i.e. s = s_true(x + s) (fixed point).
double s_expected(double x) {
  double s = 0;
  for (int i = 0; i < 20; ++i) s = s_true(x + s);
  return s;
}

// The warped run with white noise of `noise` × the signal's r.m.s.
DistanceSeries warped_run(const Response& g, double noise, unsigned seed) {
  DistanceSeries r = on_grid(0, dx, std::size_t(L / dx) + 1, [&](double y) { return g(y - s_true(y)); });
  const double sigma = noise * rms(r.value);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, sigma);
  for (double& v : r.value) v += n(rng);
  return r;
}

}  // namespace

TEST(PositionRefine, RecoversAQuadraticWarpToASmallFractionOfTheStep) {
  const Response g(7);
  // Reference on its own, coarser grid that overhangs the run.
  const DistanceSeries ref = on_grid(-5, 0.02, std::size_t(510 / 0.02) + 1, g);
  // Noise-free: what is left is the method's own bias (parabolic peak,
  // linear interpolation, the polynomial); with 10 % white noise low-passed
  // at 2 cycles/m as in the study's pipeline: the noise's share on top.
  struct Case {
    double noise, tolerance;
    const char* name;
  };
  for (const Case c : {Case{0.0, 0.02 * dx, "max_shift_error_noise_free_m"},
                       Case{0.1, 0.1 * dx, "max_shift_error_noise_10pct_m"}}) {
    SCOPED_TRACE(c.name);
    DistanceSeries run = warped_run(g, c.noise, 42);
    if (c.noise > 0) run.value = lowpass_wavenumber(run.value, dx, 2.0);
    RefineOptions o;  // 20 m windows every 10 m, ±0.5 m, degree 5
    const PositionRefinement p = refine_position(run, ref, o);
    ASSERT_TRUE(p.refined) << p.note;
    EXPECT_GE(p.windows_used, 40u);
    EXPECT_EQ(p.windows_used, p.windows.size()) << "every window of a noisy copy correlates";
    double worst = 0;
    for (double x = p.x_lo; x <= p.x_hi; x += 0.5) worst = std::max(worst, std::abs(p.shift(x) - s_expected(x)));
    RecordProperty(c.name, std::to_string(worst));
    EXPECT_LT(worst, c.tolerance) << "shift recovered to " << worst << " m";
    // The per-window lags scatter about the truth by much less than a sample.
    for (const auto& w : p.windows) EXPECT_NEAR(w.lag, s_expected(w.centre), 2 * c.tolerance) << w.centre;
    EXPECT_LT(p.rms_residual, c.tolerance);
    EXPECT_GT(p.correlation_after, p.correlation_before);
    // The refined run lies on g, up to the noise: the misalignment part of
    // the difference is gone.
    const std::vector<double> g_on = c.noise > 0 ? lowpass_wavenumber(on_grid(0, dx, run.x.size(), g).value, dx, 2.0)
                                                 : on_grid(0, dx, run.x.size(), g).value;
    double se = 0, s0 = 0;
    for (std::size_t i = 0; i < p.series.x.size(); ++i) {
      const double x = p.series.x[i];
      if (x < 20 || x > L - 20) continue;
      const std::size_t j = std::size_t(std::lround(x / dx));
      se += (p.series.value[i] - g_on[j]) * (p.series.value[i] - g_on[j]);
      s0 += (run.value[j] - g_on[j]) * (run.value[j] - g_on[j]);
    }
    EXPECT_LT(std::sqrt(se / s0), c.noise > 0 ? 0.5 : 0.01);
  }
}

TEST(PositionRefine, AConstantSubSampleShiftHasTheDocumentedSign) {
  // Features 3.7 samples late: run(y) = g(y − 0.037), so s = +0.037 m.
  const Response g(11);
  const DistanceSeries run = on_grid(0, dx, 20001, [&](double y) { return g(y - 0.037); });
  const DistanceSeries ref = on_grid(0, dx, 20001, g);
  RefineOptions o;
  o.degree = 0;
  const PositionRefinement p = refine_position(run, ref, o);
  ASSERT_TRUE(p.refined);
  EXPECT_NEAR(p.shift(100.0), 0.037, 0.02 * dx);
  EXPECT_NEAR(p.coefficients.at(0), 0.037, 0.02 * dx);
  // Samples whose x + s leaves the run are dropped: the last 4 here.
  EXPECT_EQ(p.series.x.size(), run.x.size() - 4);
  EXPECT_NEAR(p.series.value[1000], g(p.series.x[1000]), 2e-3 * rms(ref.value));
}

TEST(PositionRefine, AnUnrelatedRunIsRefusedNotAligned) {
  const Response g(7), other(8);
  const DistanceSeries ref = on_grid(0, dx, std::size_t(L / dx) + 1, g);
  const DistanceSeries run = on_grid(0, dx, std::size_t(L / dx) + 1, other);
  const InputError e = test::expect_input_error([&] { refine_position(run, ref); });
  EXPECT_EQ(e.field(), "reference");
  EXPECT_NE(e.detail().find("does not correlate"), std::string::npos) << e.what();
  // Asked not to throw: the run comes back unchanged and says why.
  RefineOptions o;
  o.require = false;
  const PositionRefinement p = refine_position(run, ref, o);
  EXPECT_FALSE(p.refined);
  EXPECT_NE(p.note.find("does not correlate"), std::string::npos);
  EXPECT_EQ(p.series.value, run.value);
  EXPECT_LT(p.windows_used, std::size_t(o.degree + 2));
  for (const auto& w : p.windows) EXPECT_LT(w.correlation, 0.5);
}

TEST(PositionRefine, WeakWindowsAreDroppedAndTheRestStillFit) {
  // The middle fifth of the run is replaced by unrelated noise: those
  // windows must be dropped (weak), and the shift still recovered.
  const Response g(3);
  DistanceSeries run = warped_run(g, 0.1, 5);
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0, rms(run.value));
  for (std::size_t i = 0; i < run.x.size(); ++i)
    if (run.x[i] > 200 && run.x[i] < 300) run.value[i] = n(rng);
  const DistanceSeries ref = on_grid(0, dx, run.x.size(), g);
  const PositionRefinement p = refine_position(run, ref);
  ASSERT_TRUE(p.refined);
  std::size_t weak = 0;
  for (const auto& w : p.windows) {
    if (w.centre > 212 && w.centre < 288) {
      EXPECT_NE(w.status, WindowStatus::used) << w.centre;
    }
    weak += w.status == WindowStatus::weak;
  }
  EXPECT_GE(weak, 7u);
  double worst = 0;
  for (double x = p.x_lo; x <= p.x_hi; x += 0.5) worst = std::max(worst, std::abs(p.shift(x) - s_expected(x)));
  EXPECT_LT(worst, 0.2 * dx);
}

TEST(PositionRefine, BadOptionsNameTheOption) {
  const Response g(1);
  const DistanceSeries s = on_grid(0, dx, 5001, g);
  RefineOptions o;
  o.window = 60;  // longer than the 50 m span
  EXPECT_EQ(test::expect_input_error([&] { refine_position(s, s, o); }).field(), "window");
  o = {};
  o.max_lag = 0.001;
  EXPECT_EQ(test::expect_input_error([&] { refine_position(s, s, o); }).field(), "max_lag");
  o = {};
  DistanceSeries far = s;
  for (double& x : far.x) x += 1000;
  EXPECT_EQ(test::expect_input_error([&] { refine_position(s, far, o); }).field(), "reference");
  DistanceSeries bent = s;
  bent.x[100] += 0.5 * dx;
  EXPECT_EQ(test::expect_input_error([&] { refine_position(bent, s, o); }).field(), "run");
}

TEST(PositionRefine, NormalisedCorrelationOfShiftedCopies) {
  std::vector<double> a(200), b(200);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = std::sin(0.3 * double(i)) + 0.2 * std::cos(0.05 * double(i) * double(i) / 10);
    b[i] = i >= 5 ? a[i - 5] : 0.0;
  }
  EXPECT_NEAR(normalised_correlation(a, b, 5), 1.0, 1e-12);
  EXPECT_LT(normalised_correlation(a, b, 0), 0.9);
  const std::vector<double> flat(200, 3.0);
  EXPECT_EQ(normalised_correlation(a, flat, 0), 0.0);
}

TEST(PositionRefine, AReferenceOnNonUniformDistancesIsInterpolated) {
  // As a simulation at falling speed writes it: steps from 2.1 to 1.4 cm.
  const Response g(13);
  const DistanceSeries run = on_grid(0, dx, 20001, [&](double y) { return g(y - 0.025); });
  DistanceSeries ref;
  for (double x = -1; x < 201; x += 0.021 - 0.007 * (x + 1) / 202) {
    ref.x.push_back(x);
    ref.value.push_back(g(x));
  }
  RefineOptions o;
  o.degree = 1;
  const PositionRefinement p = refine_position(run, ref, o);
  ASSERT_TRUE(p.refined);
  for (double x = p.x_lo; x <= p.x_hi; x += 5) EXPECT_NEAR(p.shift(x), 0.025, 0.05 * dx) << x;
  std::swap(ref.x[10], ref.x[11]);
  EXPECT_EQ(test::expect_input_error([&] { refine_position(run, ref, o); }).field(), "reference");
}
