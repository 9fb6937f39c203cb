// signal refine: peak-alignment of a distance-domain run to a reference
// (roughride/signal/position_refine.hpp), and the distance-domain reader
// shared with `signal average`.
#include "verb_signal_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "roughride/error.hpp"
#include "roughride/signal/align.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/position_refine.hpp"
#include "roughride/signal/resample.hpp"

namespace roughride::cli {

using nlohmann::json;

DistanceChannel load_distance_channel(const std::string& file, const std::string& column, const SignalOptions& o) {
  const CsvTable table = read_csv_table(file);
  const Abscissa a = table_abscissa(table, std::nullopt);
  if (a.name != "x")
    throw InputError(file, 0, "x",
                     "needs a distance-domain file: an evenly spaced 'x' column (m) and no time column, e.g. the "
                     "output of `signal distance`");
  DistanceChannel c;
  c.x = table.column("x");
  c.value = table.column(column);
  c.dx = 1.0 / a.sampling.fs;
  if (o.lowpass_wavenumber) c.value = lowpass_wavenumber(c.value, c.dx, *o.lowpass_wavenumber, o.order);
  return c;
}

namespace {

// The reference: any CSV with an increasing 'x' column (m), a distance-domain
// file or a simulation's output (t, x, channels at varying speed). For the
// wavenumber low-pass a non-uniform x is first interpolated onto a uniform
// grid of the run's step.
DistanceSeries load_reference(const std::string& file, const std::string& column, double dx,
                              const SignalOptions& o, std::vector<std::string>& notes) {
  const CsvTable table = read_csv_table(file);
  if (table.find("x") < 0)
    throw InputError(file, 0, "x", "the reference needs a distance column 'x' (m), e.g. `signal distance` or "
                                   "`simulate` output");
  DistanceSeries s;
  s.x = table.column("x");
  s.value = table.column(column);
  if (s.x.size() < 2) throw InputError(file, 0, "x", "the reference has fewer than two rows");
  bool uniform = true;
  const double mean = (s.x.back() - s.x.front()) / double(s.x.size() - 1);
  for (std::size_t i = 1; i < s.x.size(); ++i) {
    if (!(s.x[i] > s.x[i - 1]))
      throw InputError(file, table.lines[i], "x", fmt::format("distance does not increase ({} after {})", s.x[i],
                                                              s.x[i - 1]));
    uniform = uniform && std::abs(s.x[i] - s.x[i - 1] - mean) <= 0.01 * mean;
  }
  s.dx = uniform ? mean : dx;
  if (o.lowpass_wavenumber) {
    if (!uniform) {
      std::vector<double> grid;
      for (double x = s.x.front(); x <= s.x.back() + 1e-9 * dx; x += dx) grid.push_back(x);
      s.value = interpolate_linear(s.x, s.value, grid);
      s.x = std::move(grid);
      notes.push_back(fmt::format("reference interpolated onto a uniform {:g} m grid for the low-pass", dx));
    }
    s.value = lowpass_wavenumber(s.value, s.dx, *o.lowpass_wavenumber, o.order);
  }
  return s;
}

}  // namespace

void signal_refine(SignalRun& r) {
  const SignalOptions& o = r.o;
  if (r.ch.abscissa != "x")
    throw InputError(o.file, 0, "x",
                     "refine needs a distance-domain file: an evenly spaced 'x' column (m) and no time column, e.g. "
                     "the output of `signal distance`");
  if (o.reference.empty()) throw InputError("", 0, "--reference", "refine needs --reference FILE (x and the column)");
  const std::string ref_column = o.ref_column.empty() ? o.column : o.ref_column;
  // The run was low-passed with the other pre-processing (verb_signal.cpp);
  // the reference gets the same wavenumber low-pass here.
  std::vector<std::string> notes;
  const DistanceSeries reference = load_reference(o.reference, ref_column, 1.0 / r.fs, o, notes);
  DistanceSeries run{r.t, r.x, 1.0 / r.fs};
  RefineOptions ro;
  ro.window = o.window_length;
  ro.step = o.window_step;
  ro.max_lag = o.max_lag;
  ro.min_correlation = o.min_correlation;
  ro.degree = o.degree.value_or(5);
  PositionRefinement p;
  try {
    p = refine_position(run, reference, ro);
  } catch (const InputError& e) {
    // Name the options, not the library's fields.
    const std::string f = e.field();
    const std::string opt = f == "window"            ? "--window-length"
                            : f == "step"            ? "--window-step"
                            : f == "max_lag"         ? "--max-lag"
                            : f == "min_correlation" ? "--min-correlation"
                            : f == "degree"          ? "--degree"
                            : f == "reference"       ? "--reference"
                                                     : f;
    throw InputError(f == "reference" ? o.reference : (f == "run" ? o.file : ""), 0, opt, e.detail());
  }
  json windows = json::array();
  for (const auto& w : p.windows)
    windows.push_back({{"centre_m", w.centre},
                       {"lag_m", w.lag},
                       {"correlation", w.correlation},
                       {"residual_m", w.residual},
                       {"status", window_status_name(w.status)}});
  std::vector<double> shift(p.series.x.size());
  for (std::size_t i = 0; i < shift.size(); ++i) shift[i] = p.shift(p.series.x[i]);
  const auto [smin, smax] = std::minmax_element(shift.begin(), shift.end());
  r.j["reference"] = o.reference;
  r.j["reference_column"] = ref_column;
  r.j["notes"] = notes;
  r.j["lowpass_wavenumber"] = o.lowpass_wavenumber.value_or(0.0);
  r.j["window_m"] = ro.window;
  r.j["max_lag_m"] = ro.max_lag;
  r.j["min_correlation"] = ro.min_correlation;
  r.j["degree"] = p.degree;
  r.j["coefficients"] = p.coefficients;
  r.j["x_mid"] = p.x_mid;
  r.j["x_scale"] = p.x_scale;
  r.j["fit_from_m"] = p.x_lo;
  r.j["fit_to_m"] = p.x_hi;
  r.j["windows"] = windows;
  r.j["windows_used"] = p.windows_used;
  r.j["rms_residual_m"] = p.rms_residual;
  r.j["max_residual_m"] = p.max_residual;
  r.j["shift_min_m"] = *smin;
  r.j["shift_max_m"] = *smax;
  r.j["correlation_before"] = p.correlation_before;
  r.j["correlation_after"] = p.correlation_after;
  r.j["samples_out"] = p.series.x.size();
  if (r.human) {
    std::cout << fmt::format("  reference {} '{}'{}\n", o.reference, ref_column,
                             o.lowpass_wavenumber ? fmt::format(", low-passed at {:g} cycles/m", *o.lowpass_wavenumber)
                                                  : std::string());
    for (const auto& n : notes) std::cout << "  note: " << n << "\n";
    std::cout << fmt::format("  {} of {} windows of {:g} m kept (peak correlation >= {:g}, lag within +-{:g} m)\n",
                             p.windows_used, p.windows.size(), ro.window, ro.min_correlation, ro.max_lag);
    std::cout << fmt::format("  shift polynomial of degree {} from {:.3f} to {:.3f} m: {:.4g} to {:.4g} m; "
                             "residual rms {:.3g} m, max {:.3g} m\n",
                             p.degree, p.x_lo, p.x_hi, *smin, *smax, p.rms_residual, p.max_residual);
    std::cout << fmt::format("  correlation with the reference {:.4f} before, {:.4f} after; {} samples\n",
                             p.correlation_before, p.correlation_after, p.series.x.size());
  }
  if (!o.output.empty()) write_columns(o.output, {"x", o.column, "shift"}, {p.series.x, p.series.value, shift});
}

void signal_lag(SignalRun& r) {
  const SignalOptions& o = r.o;
  if (o.reference.empty()) throw InputError("", 0, "--reference", "lag needs --reference FILE (the record to align to)");
  const std::string ref_column = o.ref_column.empty() ? o.column : o.ref_column;
  const SignalChannel ref = load_channel(o.reference, ref_column, o.rate);
  if (ref.abscissa != r.ch.abscissa || std::abs(ref.sampling.fs - r.fs) > 1e-9 * r.fs)
    throw InputError(o.reference, 0, ref_column,
                     fmt::format("the reference is sampled at {:g} per {}, the file at {:g} per {}: resample one onto "
                                 "the other first (signal FILE resample --onto REF)",
                                 ref.sampling.fs, ref.abscissa == "x" ? "m" : "s", r.fs, r.ch.abscissa == "x" ? "m" : "s"));
  // The reference with the file's pre-processing, so a filter cancels.
  std::vector<std::string> steps;
  const std::vector<double> b = preprocess_signal(o, ref.values, r.fs, ref.abscissa, steps);
  if (!(o.max_shift >= 0) || !std::isfinite(o.max_shift))
    throw InputError("", 0, "--max-shift", "the largest lag must be a number >= 0");
  const long shorter = long(std::min(r.x.size(), b.size()));
  const long max_lag = o.max_shift > 0 ? long(std::ceil(o.max_shift * r.fs)) : std::max(1L, shorter / 4);
  RecordLag lag;
  try {
    // Lag of the file against the reference: file[i + k] ≈ reference[i].
    lag = record_lag(b, r.x, max_lag);
  } catch (const InputError& e) {
    throw InputError(o.file, 0, "--max-shift", e.detail());
  }
  const double seconds = lag.lag / r.fs;
  // Where the two start on the abscissa: the lag is of the features, so the
  // file's own offset from the reference's start counts too.
  const double offset = r.t.front() - ref.axis().front();
  const double shift = seconds + offset;  // subtract from the file's abscissa to align it with REF
  const char* unit = r.ch.abscissa == "x" ? "m" : "s";
  r.j["reference"] = o.reference;
  r.j["reference_column"] = ref_column;
  r.j["lag_samples"] = lag.lag;
  r.j["lag"] = seconds;
  r.j["shift"] = shift;
  r.j["correlation"] = lag.correlation;
  r.j["at_limit"] = lag.at_limit;
  r.j["max_lag_samples"] = max_lag;
  if (r.human) {
    std::cout << fmt::format("  against {} '{}': {} lags by {:.6g} {} ({:.3f} samples), peak correlation {:.4f}{}\n",
                             o.reference, ref_column, o.column, seconds, unit, lag.lag, lag.correlation,
                             lag.at_limit ? " AT THE SEARCH LIMIT (widen --max-shift)" : "");
    std::cout << fmt::format("  aligned with the reference: {} − {} {}\n", r.ch.abscissa, shift, unit);
  }
  if (lag.at_limit)
    std::cerr << fmt::format("roughride: warning: the correlation peaks at the ±{} sample search limit: no lag "
                             "within it lines the records up\n", max_lag);
  if (!o.output.empty()) {
    std::vector<double> axis(r.t);
    for (double& v : axis) v -= shift;
    write_columns(o.output, {r.ch.abscissa, o.column}, {axis, r.x});
  }
}

}  // namespace roughride::cli
