#include "roughride/road/analysis.hpp"

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <functional>

#include "roughride/error.hpp"
#include "roughride/parallel.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/signal/filter.hpp"

namespace roughride {

Statistics profile_statistics(std::span<const double> z, bool detrend) {
  if (!detrend || z.size() < 2) return compute_statistics(z);
  // Residual about the least-squares line, formed on the fly in each pass so
  // the samples are never copied (a 1000 km profile is 160 MB per track).
  const std::size_t n = z.size();
  const LineFit fit = fit_line(z);
  auto residual = [&](std::size_t i) { return z[i] - fit.at(i); };
  RunningStatistics acc;
  for (std::size_t i = 0; i < n; ++i) acc.add(residual(i));
  Statistics s = acc.result();
  double sum_abs = 0;
  for (std::size_t i = 0; i < n; ++i) sum_abs += std::abs(residual(i) - s.mean);
  s.ra = sum_abs / double(n);
  return s;
}

Spectrum profile_psd(std::span<const double> z, double dx, std::size_t segment_samples, bool detrend) {
  if (!(dx > 0)) throw InputError("", 0, "dx", "sample interval must be positive");
  if (segment_samples == 0) {
    const double target = 256.0 / dx;
    segment_samples = std::size_t(1) << std::max(3, int(std::lround(std::log2(std::max(8.0, target)))));
  }
  segment_samples = std::min(segment_samples, z.size());
  return welch_psd(z, 1.0 / dx, segment_samples, detrend ? Detrend::linear : Detrend::mean);
}

Iso8608Fit classify_iso8608(const Spectrum& psd, double n_min, double n_max) {
  if (psd.frequency.size() < 4) throw InputError("", 0, "psd", "PSD too short to classify");
  const double df = psd.frequency[1] - psd.frequency[0];
  const double nyquist = psd.frequency.back();
  // Bins within a Hann main lobe of DC carry the removed mean/trend's leakage.
  const double lo = std::max(n_min, 3.0 * df);
  const double hi = std::min(n_max, 0.9 * nyquist);
  const double n0 = 0.1;
  std::vector<double> t, y;
  Iso8608Fit fit;
  fit.n_min = 0;
  fit.n_max = 0;
  for (int k = -40; k <= 40; ++k) {
    const double fc = std::pow(2.0, double(k) / 3.0);
    const double a = fc * std::pow(2.0, -1.0 / 6.0), b = fc * std::pow(2.0, 1.0 / 6.0);
    if (a < lo || b > hi) continue;
    double sum = 0;
    std::size_t cnt = 0;
    for (std::size_t i = 0; i < psd.frequency.size(); ++i)
      if (psd.frequency[i] >= a && psd.frequency[i] < b) {
        sum += psd.value[i];
        ++cnt;
      }
    if (cnt == 0 || !(sum > 0)) continue;
    // The band mean of a w = 2 law equals its value at the geometric centre.
    t.push_back(std::log(fc / n0));
    y.push_back(std::log(sum / double(cnt)));
    if (fit.n_min == 0) fit.n_min = a;
    fit.n_max = b;
  }
  if (t.size() < 2)
    throw InputError("", 0, "psd",
                     fmt::format("profile too short to fit an ISO 8608 class (needs two third-octave bands within {:.6g}..{} "
                                 "cycles/m)",
                                 lo, hi));
  const double m = double(t.size());
  double tm = 0, ym = 0, fixed = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    tm += t[i];
    ym += y[i];
    fixed += y[i] + 2.0 * t[i];
  }
  tm /= m;
  ym /= m;
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    stt += (t[i] - tm) * (t[i] - tm);
    sty += (t[i] - tm) * (y[i] - ym);
  }
  const double slope = sty / stt;
  fit.gd_n0 = std::exp(fixed / m);
  fit.cls = iso8608_class(fit.gd_n0);
  fit.w_fitted = -slope;
  fit.gd_n0_fitted = std::exp(ym - slope * tm);
  fit.points = t.size();
  return fit;
}

ProfileAnalysis analyze_profile(const RoadProfile& road, const AnalyzeOptions& options) {
  ProfileAnalysis a;
  a.samples = road.samples();
  a.dx_m = road.dx;
  a.x0_m = road.x0;
  a.length_m = road.length();
  const std::size_t nt = road.tracks.size();
  a.tracks.resize(nt);
  a.has_pair = nt == 2;
  const bool segments = options.segment_length > 0;
  std::vector<std::vector<IriSegment>> per(segments ? nt : 0);
  std::vector<IriSegment> h;

  // The independent parts, each writing its own slot.
  std::vector<std::function<void()>> parts;
  for (std::size_t t = 0; t < nt; ++t) {
    a.tracks[t].name = t < road.track_names.size() ? road.track_names[t] : fmt::format("track{}", t + 1);
    parts.emplace_back([&, t] { a.tracks[t].iri = iri(road, int(t), options.iri); });
    parts.emplace_back([&, t] { a.tracks[t].stats = profile_statistics(road.tracks[t], options.detrend); });
    parts.emplace_back([&, t] {
      TrackAnalysis& x = a.tracks[t];
      try {
        x.iso8608 = classify_iso8608(profile_psd(road.tracks[t], road.dx, 0, options.detrend));
        x.iso8608_valid = true;
      } catch (const InputError&) {
        x.iso8608_valid = false;  // too short: reported as null
      }
    });
    if (segments)
      parts.emplace_back([&, t] { per[t] = iri_segments(road, int(t), options.segment_length, options.iri); });
  }
  if (options.density && nt > 0) {
    // One part for all tracks: the bins pool every track's samples.
    parts.emplace_back([&] {
      std::vector<std::vector<double>> residual(options.detrend ? nt : 0);
      std::vector<std::span<const double>> spans;
      for (std::size_t t = 0; t < nt; ++t) {
        const std::vector<double>& z = road.tracks[t];
        if (options.detrend && z.size() >= 2) {
          // The samples profile_statistics describes, so mean and σ agree.
          const LineFit fit = fit_line(z);
          residual[t].resize(z.size());
          for (std::size_t i = 0; i < z.size(); ++i) residual[t][i] = z[i] - fit.at(i);
          spans.emplace_back(residual[t]);
        } else {
          spans.emplace_back(z);
        }
      }
      a.density_bins = shared_bins(spans, options.density_bins, options.density_range);
      for (std::size_t t = 0; t < nt; ++t) a.tracks[t].density = probability_density(spans[t], a.density_bins);
      a.has_density = true;
    });
  }
  if (a.has_pair) {
    parts.emplace_back([&] { a.hri = hri(road, options.iri); });
    if (segments) parts.emplace_back([&] { h = hri_segments(road, options.segment_length, options.iri); });
  }
  for (const auto& e : detail::parallel_for(parts.size(), detail::worker_count(parts.size(), options.jobs),
                                            [&](std::size_t i) { parts[i](); }))
    if (e) std::rethrow_exception(e);

  if (a.has_pair) a.mri = 0.5 * (a.tracks[0].iri + a.tracks[1].iri);
  if (segments) {
    for (std::size_t s = 0; s < per[0].size(); ++s) {
      ProfileAnalysis::Segment seg;
      seg.start_m = per[0][s].start_m;
      seg.end_m = per[0][s].end_m;
      for (const auto& p : per) seg.iri.push_back(p[s].iri);
      if (a.has_pair) seg.hri = h[s].iri;
      a.segments.push_back(seg);
    }
  }
  return a;
}

}  // namespace roughride
