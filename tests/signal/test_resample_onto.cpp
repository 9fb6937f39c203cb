// resample_onto: a linear signal is reproduced exactly anywhere; a finely
// sampled sine onto a coarser, offset grid within the linear-interpolation
// bound (h²/8)·max|f''|; points outside the data refused unless cropped.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/signal/resample.hpp"

using namespace roughride;

namespace {

std::string field_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

std::vector<double> grid(double start, double step, std::size_t n) {
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = start + double(i) * step;
  return g;
}

}  // namespace

TEST(ResampleOnto, LinearSignalIsExactAnywhere) {
  // Irregular source abscissa, two columns, targets between and on samples.
  const std::vector<double> t = {0.0, 0.1, 0.35, 0.4, 1.0, 1.7, 2.0};
  std::vector<double> a, b;
  for (double v : t) {
    a.push_back(3.0 * v - 1.0);
    b.push_back(-0.5 * v + 7.0);
  }
  const std::vector<double> onto = {0.0, 0.05, 0.37, 1.0, 1.33, 1.999, 2.0};
  const ResampledColumns r = resample_onto(t, {a, b}, onto);
  ASSERT_EQ(r.rows.first, 0u);
  ASSERT_EQ(r.rows.size(), onto.size());
  ASSERT_EQ(r.columns.size(), 2u);
  for (std::size_t i = 0; i < onto.size(); ++i) {
    EXPECT_NEAR(r.columns[0][i], 3.0 * onto[i] - 1.0, 1e-13);
    EXPECT_NEAR(r.columns[1][i], -0.5 * onto[i] + 7.0, 1e-13);
  }
}

TEST(ResampleOnto, SineOntoCoarserOffsetGridWithinTheInterpolationBound) {
  // f = A sin(ωt) at 1 kHz onto 37 Hz starting 3.3 ms in: |error| <= (h²/8)·Aω².
  const double amp = 2.0, w = 2 * M_PI * 5.0, h = 1e-3;
  const std::vector<double> t = grid(0.0, h, 10001);  // 0..10 s
  std::vector<double> f;
  for (double v : t) f.push_back(amp * std::sin(w * v));
  const std::vector<double> onto = grid(0.0033, 1.0 / 37, 270);  // ends at 9.93 s
  const ResampledColumns r = resample_onto(t, {f}, onto);
  const double bound = h * h / 8 * amp * w * w;
  double worst = 0;
  for (std::size_t i = 0; i < onto.size(); ++i)
    worst = std::max(worst, std::abs(r.columns[0][i] - amp * std::sin(w * onto[i])));
  EXPECT_LE(worst, bound * (1 + 1e-9));
  EXPECT_GT(worst, 0.1 * bound);  // the bound is the scale of the error, not loose by orders
}

TEST(ResampleOnto, OutsideTheDataIsRefusedUnlessCropped) {
  const std::vector<double> t = grid(1.0, 0.5, 5);  // 1..3
  const std::vector<double> v = {1, 2, 3, 4, 5};
  const std::vector<double> onto = grid(0.0, 0.5, 9);  // 0..4
  EXPECT_EQ(field_of([&] { resample_onto(t, {v}, onto); }), "range");
  const ResampledColumns r = resample_onto(t, {v}, onto, true);
  EXPECT_EQ(r.rows.first, 2u);  // 1.0
  EXPECT_EQ(r.rows.last, 7u);   // up to 3.0
  EXPECT_EQ(r.columns[0], v);
  EXPECT_EQ(field_of([&] { resample_onto(t, {v}, grid(5.0, 1.0, 3), true); }), "range");  // no overlap
  EXPECT_EQ(field_of([&] { resample_onto(std::vector<double>{1, 2, 2, 3}, {v}, onto, true); }), "axis");
  EXPECT_EQ(field_of([&] { resample_onto(t, {v}, std::vector<double>{1.5, 1.2}, true); }), "onto");
}
