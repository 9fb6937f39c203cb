#include "impact_distributions.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "roughride/assess/third_octave.hpp"
#include "roughride/assess/weighting.hpp"
#include "roughride/error.hpp"
#include "roughride/road/analysis.hpp"

namespace roughride::detail {
namespace {

constexpr std::size_t kLoadBins = 150;    // P/P_static from 0 to 3
constexpr double kLoadBinWidth = 0.02;
constexpr int kPerDecade = 24;            // points per decade of a drawn spectrum
constexpr double kPsdSegmentS = 16;       // s, the longest Welch segment of the seat (0.06 Hz bins)
constexpr double kExcerptS = 10;          // s, the longest excerpt drawn
constexpr std::size_t kExcerptPoints = 2500;

}  // namespace

std::size_t seat_psd_segment(std::size_t samples, double rate_hz) {
  const double want = std::min(double(samples), kPsdSegmentS * rate_hz);
  if (want < 64) return 0;
  std::size_t n = 64;
  while (double(2 * n) <= want) n *= 2;
  return n;
}

std::vector<double> load_ratio_edges() {
  std::vector<double> e(kLoadBins + 1);
  for (std::size_t i = 0; i <= kLoadBins; ++i) e[i] = double(i) * kLoadBinWidth;
  return e;
}

DistributionAccumulators::DistributionAccumulators(std::size_t axes, double rate_hz, std::size_t segment,
                                                   std::span<const double> loads)
    : static_loads(loads.begin(), loads.end()), counts(loads.size(), std::vector<double>(kLoadBins + 1, 0.0)) {
  if (segment >= 2)
    for (std::size_t a = 0; a < axes; ++a) seat.emplace_back(rate_hz, segment);
}

void DistributionAccumulators::add(std::span<const double> accelerations, std::span<const double> loads) {
  for (std::size_t a = 0; a < seat.size(); ++a) seat[a].add(accelerations[a]);
  for (std::size_t t = 0; t < counts.size(); ++t) {
    const double ratio = static_loads[t] > 0 ? loads[t] / static_loads[t] : 0.0;
    const double bin = std::floor(std::max(0.0, ratio) / kLoadBinWidth);
    counts[t][bin < double(kLoadBins) ? std::size_t(bin) : kLoadBins] += 1;
  }
}

void DistributionAccumulators::merge(const DistributionAccumulators& later) {
  for (std::size_t a = 0; a < seat.size(); ++a) seat[a].merge(later.seat[a]);
  for (std::size_t t = 0; t < counts.size(); ++t)
    for (std::size_t b = 0; b < counts[t].size(); ++b) counts[t][b] += later.counts[t][b];
}

void finish_distributions(ImpactDistributions& out, const DistributionAccumulators& acc,
                          std::span<const SeatAxisInfo> axes, const Model& model, const RoadProfile& road) {
  for (std::size_t a = 0; a < acc.seat.size() && a < axes.size(); ++a) {
    const Spectrum psd = acc.seat[a].result();
    if (psd.frequency.size() < 2) continue;
    ImpactDistributions::SeatSpectrum s;
    s.axis = axes[a].axis;
    s.channel = axes[a].channel;
    s.weighting = axes[a].weighting;
    const double nyquist = psd.frequency.back();
    const std::vector<ThirdOctaveBand> bands = third_octave_bands(0.5, std::min(80.0, nyquist / std::pow(10.0, 0.05)));
    const std::vector<double> rms = third_octave_rms(psd.frequency, psd.value, bands);
    for (std::size_t b = 0; b < bands.size(); ++b) {
      s.band_hz.push_back(bands[b].nominal_hz);
      s.band_rms.push_back(rms[b]);
    }
    Spectrum weighted = psd;
    for (std::size_t k = 0; k < weighted.value.size(); ++k) {
      const double w = weighting_magnitude(s.weighting, weighted.frequency[k]);
      weighted.value[k] *= w * w;
    }
    const Spectrum drawn = log_averaged(psd, kPerDecade), drawn_w = log_averaged(weighted, kPerDecade);
    s.frequency_hz = drawn.frequency;
    s.psd = drawn.value;
    s.weighted_psd = drawn_w.value;
    out.psd_segment_s = 1.0 / psd.frequency[1];  // s: the segment length, 1/Δf
    out.psd_segments = acc.seat[a].segments();
    out.seat.push_back(std::move(s));
  }
  out.load_ratio_edges = load_ratio_edges();
  out.tire_load_counts = acc.counts;
  out.tire_static_N = acc.static_loads;
  for (const Tire& t : model.tires) out.tire_offset_m.push_back(t.offset);
  for (std::size_t tr = 0; tr < road.tracks.size(); ++tr) {
    const Spectrum p = profile_psd(road.tracks[tr], road.dx);
    const Spectrum drawn = log_averaged(p, kPerDecade);
    out.road_n.push_back(drawn.frequency);
    out.road_gd.push_back(drawn.value);
    try {
      const Iso8608Fit fit = classify_iso8608(p);
      out.road_class.push_back(std::string(1, fit.cls));
      out.road_gd_n0.push_back(fit.gd_n0);
    } catch (const InputError&) {  // a road too short for the ISO band: drawn, not classed
      out.road_class.push_back("");
      out.road_gd_n0.push_back(0);
    }
  }
}

void worst_segment_excerpt(ImpactDistributions& out, const Model& model, const RoadContact& contact,
                           const RoadProfile& road, const SimulationOptions& opt, double segment_start_m,
                           double segment_end_m, double lead_in_s, int seat_z, std::size_t tire) {
  if (opt.rig) return;
  const bool constant = opt.longitudinal == LongitudinalMode::constant && opt.duration == 0 && opt.forces.empty() &&
                        opt.speed > 0;
  SimulationOptions po = opt;
  po.channels = {seat_z};
  const double from = segment_start_m - road.x0;  // m along the run
  const double until = std::min(segment_end_m - road.x0, from + kExcerptS * std::max(opt.speed, 1e-9));
  if (constant) {
    po.start_distance = std::max(0.0, from - lead_in_s * opt.speed);
    po.duration = std::max(0.0, (until - po.start_distance) / opt.speed);
  } else if (opt.duration == 0) {
    po.distance = until;  // from the run's start, at the speed the run had
  }
  const Tire& t = model.tires[tire];
  const int ti = std::max(0, road.track_index(tire_track_name(t.track)));
  const std::vector<double>& z = road.tracks[std::size_t(std::min<int>(ti, int(road.tracks.size()) - 1))];
  std::vector<double> tt, xx, az, load, zr;
  double t_first = -1;
  simulate_detailed(model, contact, po, [&](double time, double x, std::span<const double> v, const Workspace& ws) {
    if (x < segment_start_m - 1e-9 || x > road.x0 + until + 1e-9) return;
    if (t_first < 0) t_first = time;
    if (time - t_first > kExcerptS + 1e-9) return;
    tt.push_back(time - t_first);
    xx.push_back(x);
    az.push_back(v[0]);
    load.push_back(ws.tire_load[Eigen::Index(tire)]);
    zr.push_back(sample_series(z, road.dx, x - road.x0 - t.offset).elevation);
  });
  const std::size_t step = std::max<std::size_t>(1, (tt.size() + kExcerptPoints - 1) / kExcerptPoints);
  out.excerpt_decimation = step;
  out.excerpt_rate_hz = opt.rate / double(step);
  out.excerpt_tire = model.tire_names[tire];
  for (std::size_t i = 0; i < tt.size(); i += step) {
    out.excerpt_t.push_back(tt[i]);
    out.excerpt_x.push_back(xx[i]);
    out.excerpt_seat_az.push_back(az[i]);
    out.excerpt_tire_load.push_back(load[i]);
    out.excerpt_road_z.push_back(zr[i]);
  }
}

}  // namespace roughride::detail
