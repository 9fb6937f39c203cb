// signal smooth | integrate | resample | distance | average | fatigue.
#include "verb_signal_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "roughride/assess/fatigue.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/signal/integrate.hpp"
#include "roughride/signal/position_pipeline.hpp"
#include "roughride/signal/resample.hpp"
#include "roughride/signal/smoothing.hpp"

namespace roughride::cli {

using nlohmann::json;

void signal_smooth(SignalRun& r) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = r;
  const auto y = savitzky_golay(x, o.window, o.poly, o.deriv, 1.0 / fs);
  j["window"] = o.window;
  j["poly"] = o.poly;
  j["derivative"] = o.deriv;
  j["stats"] = stats_json(compute_statistics(y));
  if (human) {
    std::cout << fmt::format("  Savitzky-Golay: window {} samples, polynomial order {}, derivative {}\n", o.window,
                             o.poly, o.deriv);
    print_stats_table(compute_statistics(y));
  }
  if (!o.output.empty()) write_columns(o.output, {r.ch.abscissa, o.column + (o.deriv ? "_d" + std::to_string(o.deriv) : "_sg")}, {t, y});
}

void signal_integrate(SignalRun& r) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = r;
  DriftControl d;
  d.highpass_hz = o.drift_hz;
  d.order = o.drift_order;
  const auto m = integrate_acceleration(x, fs, d);
  const Statistics sv = compute_statistics(m.velocity), sd = compute_statistics(m.displacement);
  j["drift_highpass_hz"] = d.highpass_hz;
  j["drift_order"] = d.order;
  j["velocity"] = stats_json(sv);
  j["displacement"] = stats_json(sd);
  if (human) {
    std::cout << fmt::format("  drift control: linear detrend + zero-phase high-pass {:.6g} Hz (order {}) before and "
                             "after each integration\n",
                             d.highpass_hz, d.order);
    std::cout << fmt::format("  velocity:     rms {:.6g}, min {:.6g}, max {:.6g}\n", sv.rms, sv.min, sv.max);
    std::cout << fmt::format("  displacement: rms {:.6g}, min {:.6g}, max {:.6g}\n", sd.rms, sd.min, sd.max);
  }
  if (!o.output.empty())
    write_columns(o.output, {r.ch.abscissa, "acceleration", "velocity", "displacement"}, {t, x, m.velocity, m.displacement});
}

void signal_resample(SignalRun& r) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = r;
  if (!o.to_rate) throw InputError("", 0, "--to-rate", "resample needs --to-rate HZ");
  const auto y = resample(x, fs, *o.to_rate);
  std::vector<double> tn(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) tn[i] = ch.sampling.t0 + double(i) / *o.to_rate;
  j["to_rate_hz"] = *o.to_rate;
  j["samples_out"] = y.size();
  j["stats"] = stats_json(compute_statistics(y));
  if (human)
    std::cout << fmt::format("  resampled to {:g} Hz: {} samples{}\n", *o.to_rate, y.size(),
                             *o.to_rate < fs ? " (anti-alias low-pass at 0.45 x new rate)" : "");
  if (!o.output.empty()) write_columns(o.output, {ch.abscissa, o.column}, {tn, y});
}

void signal_distance(SignalRun& r) {
  auto& [o, ch, x, t, fs, n, human, any_filter, j] = r;
  if (o.marks.empty()) throw InputError("", 0, "--marks", "distance needs --marks FILE (columns t and x)");
  if (ch.abscissa != "t") throw InputError(o.file, 0, "t", "distance needs a time series (a 't' column or --rate)");
  const CsvTable mk = read_csv_table(o.marks);
  const std::string xname = mk.find("x") >= 0 ? "x" : "distance";
  // The library pipeline (position_pipeline.hpp) without a reference:
  // t -> x polynomial, then the optional distance-domain low-pass.
  PositionOptions po;
  po.degree = o.degree.value_or(2);
  po.dx = o.dx;
  po.lowpass_wavenumber = o.lowpass_wavenumber.value_or(0.0);
  po.lowpass_order = o.order;
  const PositionSeries p = measured_to_position(TimeRun{t, x}, TimingMarks{mk.column("t"), mk.column(xname)}, po);
  const DistanceFit& fit = p.fit;
  const DistanceSeries& ds = p.series;
  j["degree"] = fit.degree;
  j["coefficients"] = fit.coefficients;
  j["t_mid"] = fit.t_mid;
  j["t_scale"] = fit.t_scale;
  j["marks"] = mk.rows();
  j["rms_residual_m"] = fit.rms_residual;
  j["max_residual_m"] = fit.max_residual;
  j["dx_m"] = ds.dx;
  j["samples_out"] = ds.x.size();
  j["start_m"] = ds.x.front();
  j["end_m"] = ds.x.back();
  j["lowpass_wavenumber"] = p.lowpass_wavenumber;
  if (human) {
    std::cout << fmt::format("  distance polynomial of degree {} through {} marks: residual rms {:.4g} m, max {:.4g} m\n",
                             fit.degree, mk.rows(), fit.rms_residual, fit.max_residual);
    std::cout << fmt::format("  {} samples from {:.3f} m to {:.3f} m, step {:.5g} m; speed {:.3f} to {:.3f} m/s\n",
                             ds.x.size(), ds.x.front(), ds.x.back(), ds.dx, fit.speed(t.front()), fit.speed(t.back()));
    if (p.lowpass_wavenumber > 0)
      std::cout << fmt::format("  low-pass {:g} cycles/m (Butterworth order {} per pass, zero-phase)\n",
                               p.lowpass_wavenumber, p.lowpass_order);
  }
  if (!o.output.empty()) write_columns(o.output, {"x", o.column}, {ds.x, ds.value});
}

void signal_average(SignalRun& r) {
  const SignalOptions& o = r.o;
  // The common abscissa: --align, else the file's own (t, or x for a
  // distance-domain file such as the output of `signal distance`).
  const std::string align = o.align.empty() ? r.ch.abscissa : o.align;
  std::vector<std::vector<double>> axes, vals;
  std::vector<std::string> files = {o.file};
  for (const auto& f : split_list(o.runs)) files.push_back(f);
  if (files.size() < 2) throw InputError("", 0, "--runs", "average needs the other runs: --runs FILE2,FILE3");
  if (o.lowpass_wavenumber) {
    if (r.any_filter) throw InputError("", 0, "--lowpass-wavenumber", "give one of --lowpass, --lowpass-wavenumber");
    if (align != "x" || r.ch.abscissa != "x")
      throw InputError(o.file, 0, "--lowpass-wavenumber",
                       "averaging with a wavenumber low-pass needs distance-domain runs aligned on x");
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (k > 0 && r.any_filter) throw InputError("", 0, "--lowpass", "filters are not applied to averaged runs");
    if (o.lowpass_wavenumber) {
      // Every run low-passed on its own grid (load_distance_channel).
      DistanceChannel c = k == 0 ? DistanceChannel{r.t, r.x, 1.0 / r.fs} : load_distance_channel(files[k], o.column, o);
      if (k == 0) c.value = lowpass_wavenumber(c.value, c.dx, *o.lowpass_wavenumber, o.order);
      axes.push_back(std::move(c.x));
      vals.push_back(std::move(c.value));
      continue;
    }
    if (k == 0) {
      vals.push_back(r.x);
      axes.push_back(align == r.ch.abscissa ? r.t : r.ch.table.column(align));
      continue;
    }
    const CsvTable table = read_csv_table(files[k]);
    vals.push_back(table.column(o.column));
    if (align == "t") {
      const Sampling smp = table_sampling(table, o.rate);
      std::vector<double> t(table.rows());
      for (std::size_t i = 0; i < t.size(); ++i) t[i] = smp.t0 + double(i) / smp.fs;
      axes.push_back(std::move(t));
    } else {
      axes.push_back(table.column(align));
    }
  }
  const double step = o.step > 0 ? o.step
                                 : (align == "t" ? 1.0 / r.fs
                                                 : (axes[0].back() - axes[0].front()) / double(axes[0].size() - 1));
  const auto avg = average_runs(axes, vals, step);
  double spread = 0;
  for (double s : avg.std) spread = std::max(spread, s);
  r.j["runs"] = avg.runs;
  r.j["files"] = files;
  r.j["align"] = align;
  r.j["step"] = step;
  r.j["lowpass_wavenumber"] = o.lowpass_wavenumber.value_or(0.0);
  r.j["samples_out"] = avg.axis.size();
  r.j["mean_stats"] = stats_json(compute_statistics(avg.mean));
  r.j["max_std_between_runs"] = spread;
  if (r.human) {
    std::cout << fmt::format("  average of {} runs on '{}' from {:.6g} to {:.6g} (step {:.6g}), {} samples\n", avg.runs,
                             align, avg.axis.front(), avg.axis.back(), step, avg.axis.size());
    if (o.lowpass_wavenumber)
      std::cout << fmt::format("  each run low-passed at {:g} cycles/m (order {} per pass, zero-phase)\n",
                               *o.lowpass_wavenumber, o.order);
    std::cout << fmt::format("  largest standard deviation between runs: {:.6g}\n", spread);
    print_stats_table(compute_statistics(avg.mean));
  }
  if (!o.output.empty())
    write_columns(o.output, {align, o.column + "_mean", o.column + "_std"}, {avg.axis, avg.mean, avg.std});
}

void signal_fatigue(SignalRun& r) {
  const SignalOptions& o = r.o;
  FatigueOptions fo;
  fo.curve.m = o.sn_exponent;
  fo.hysteresis = o.hysteresis;
  fo.n_equivalent = o.n_equivalent;
  const FatigueResult f = assess_fatigue(r.x, fo);
  r.j["fatigue"] = {{"sn_exponent", fo.curve.m},         {"hysteresis", fo.hysteresis},
                    {"cycles", f.cycles},                {"max_range", f.max_range},
                    {"pseudo_damage", f.pseudo_damage},  {"damage", f.damage},
                    {"n_equivalent", f.n_equivalent},    {"equivalent_range", f.equivalent_range}};
  if (r.human) {
    std::cout << fmt::format("  rainflow (ASTM E1049-85), Miner sum with S-N exponent m = {:g}{}\n", fo.curve.m,
                             fo.hysteresis > 0 ? fmt::format(", hysteresis {:g}", fo.hysteresis) : "");
    std::cout << fmt::format("  cycles {:g}, largest range {:.6g}\n", f.cycles, f.max_range);
    std::cout << fmt::format("  pseudo-damage sum n*S^m {:.6g}\n", f.pseudo_damage);
    std::cout << fmt::format("  damage-equivalent range {:.6g} at {:g} cycles\n", f.equivalent_range, f.n_equivalent);
  }
  if (!o.output.empty()) {
    const auto cycles = rainflow_count(r.x, fo.hysteresis);
    std::vector<double> range, mean, count;
    for (const auto& c : cycles) {
      range.push_back(c.range);
      mean.push_back(c.mean);
      count.push_back(c.count);
    }
    write_columns(o.output, {"range", "mean", "count"}, {range, mean, count});
  }
}

}  // namespace roughride::cli
