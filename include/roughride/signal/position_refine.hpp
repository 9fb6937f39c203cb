// Peak-alignment refinement of a run's position along a road section.
//
// After the timing-mark polynomial (resample.hpp: fit_distance_polynomial,
// time_to_distance) a run's distance is right at the cones but may drift by a
// few centimetres between them. The refinement lines the run's acceleration
// peaks up with a reference on the same section (another run, or a simulated
// response on the measured road):
//
//   1. windowed cross-correlation: at windows of `window` metres along the
//      section (centres every `step` m), the normalised correlation of the
//      reference with the run shifted by every whole-sample lag within
//      ±max_lag; the peak is refined to a fraction of a sample by a parabola
//      through it and its two neighbours;
//   2. windows whose peak correlation is below `min_correlation`, whose peak
//      sits on the ±max_lag limit (no true maximum inside the search) or that
//      carry no variation are dropped; one pass then drops outliers of the
//      first fit (|residual| > outlier_sigma · 1.4826 · median |residual|,
//      never below dx/10);
//   3. the shift s(x) is a least-squares polynomial of `degree` through the
//      kept (centre, lag) pairs, in u = (x − x_mid)/x_scale ∈ [−1, 1] for
//      conditioning; it is evaluated up to half a window beyond the outermost
//      kept centres and held constant further out;
//   4. the run is resampled (linear interpolation) at x + s(x) on its own
//      grid; samples whose x + s(x) leaves the run are dropped.
//
// Sign: s(x) is the lag that makes run(x + s(x)) ≈ reference(x); a run whose
// features appear 3 cm late (at larger x) has s = +0.03 m.
//
// Pure: arrays in, numbers out. Distances in m, wavenumbers in cycles/m.
// Implementation: src/roughride/signal/position_refine.cpp.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "roughride/signal/resample.hpp"

namespace roughride {

struct RefineOptions {
  double window = 20.0;          // m, length of each correlation window
  double step = 0.0;             // m, spacing of window centres (0: window/2)
  double max_lag = 0.5;          // m, largest shift searched either way
  double min_correlation = 0.5;  // windows whose peak normalised correlation is lower are dropped
  int degree = 5;                // of the shift polynomial s(x)
  double outlier_sigma = 3.0;    // robust-sigma gate of the second pass (0: no outlier pass)
  // false: when too few windows correlate, return the run unchanged with
  // refined = false and the reason in `note` instead of throwing.
  bool require = true;
};

enum class WindowStatus { used, weak, at_limit, flat, outlier };
const char* window_status_name(WindowStatus s);  // "used", "weak", "at_limit", "flat", "outlier"

struct WindowLag {
  double centre = 0;       // m
  double lag = 0;          // m, sub-sample peak of the correlation
  double correlation = 0;  // normalised (Pearson) correlation at the whole-sample peak, −1..1
  double residual = 0;     // m, lag − s(centre) (0 for windows not fitted)
  WindowStatus status = WindowStatus::weak;
};

struct PositionRefinement {
  DistanceSeries series;            // the refined run: series.value[i] = run(series.x[i] + s(series.x[i]))
  std::vector<WindowLag> windows;   // every window tried, in order along the section
  std::size_t windows_used = 0;
  int degree = 0;
  std::vector<double> coefficients; // of s in u = (x − x_mid)/x_scale, ascending powers, m
  double x_mid = 0, x_scale = 1;    // m
  double x_lo = 0, x_hi = 0;        // m, where s is the polynomial (held constant outside)
  double rms_residual = 0;          // m, of the kept lags about s
  double max_residual = 0;          // m
  double correlation_before = 0;    // whole-signal correlation with the reference, before …
  double correlation_after = 0;     // … and after the refinement (common span)
  bool refined = false;             // false only with require = false and too few windows
  std::string note;                 // why not refined, or empty
  double shift(double x) const;     // m, s(x)
};

// run on a uniform distance grid; reference on any increasing distances
// (e.g. a simulation's x column at varying speed), overlapping the run. The
// correlation is taken on the run's grid, the reference interpolated
// (linearly) onto it. Throws InputError for bad options (window shorter than
// 8 samples or longer than the common span, max_lag under one sample, degree
// outside 0..12), a run grid that is not uniform, a reference distance that
// does not increase, and — unless require = false —
// when fewer than degree + 2 windows are kept ("the run does not correlate
// with the reference"), so an unrelated run is never silently aligned.
PositionRefinement refine_position(const DistanceSeries& run, const DistanceSeries& reference,
                                   const RefineOptions& options = {});

// Normalised correlation of a[i] with b[i + lag] over the overlap (lag in
// samples, may be negative); 0 when either side does not vary. Exposed for
// tests and diagnostics.
double normalised_correlation(std::span<const double> a, std::span<const double> b, long lag = 0);

}  // namespace roughride
