#include "roughride/study/features.hpp"

#include <algorithm>

#include "roughride/road/generate.hpp"

namespace roughride {

std::vector<FeatureWindow> feature_windows(const Model& model, std::span<const std::string> specs, double speed,
                                           double settle_s) {
  double behind = 0;  // m, the last tyre behind the front one
  for (const Tire& t : model.tires) behind = std::max(behind, t.offset);
  std::vector<FeatureWindow> out;
  for (const std::string& spec : specs) {
    const RoadFeature f = parse_feature(spec);
    if (f.kind == "leadin" || f.kind == "leadout") continue;
    FeatureWindow w;
    w.spec = spec;
    w.start_m = f.at;
    w.end_m = feature_end(f);
    w.from_m = w.start_m;
    w.to_m = w.end_m + behind + std::max(0.0, settle_s * speed);
    out.push_back(std::move(w));
  }
  return out;
}

FeaturePeakAccumulator::FeaturePeakAccumulator(std::vector<FeatureWindow> windows, std::size_t signals) {
  for (auto& w : windows) {
    FeaturePeaks p;
    p.window = std::move(w);
    p.max.assign(signals, -std::numeric_limits<double>::infinity());
    p.min.assign(signals, std::numeric_limits<double>::infinity());
    peaks_.push_back(std::move(p));
  }
}

void FeaturePeakAccumulator::add(double t, double x, std::span<const double> values) {
  for (FeaturePeaks& p : peaks_) {
    if (x < p.window.from_m || x > p.window.to_m) continue;
    p.t_from = std::min(p.t_from, t);
    p.t_to = std::max(p.t_to, t);
    ++p.samples;
    for (std::size_t k = 0; k < values.size() && k < p.max.size(); ++k) {
      p.max[k] = std::max(p.max[k], values[k]);
      p.min[k] = std::min(p.min[k], values[k]);
    }
  }
}

void FeaturePeakAccumulator::merge(const FeaturePeakAccumulator& later) {
  for (std::size_t i = 0; i < peaks_.size() && i < later.peaks_.size(); ++i) {
    FeaturePeaks& p = peaks_[i];
    const FeaturePeaks& q = later.peaks_[i];
    p.t_from = std::min(p.t_from, q.t_from);
    p.t_to = std::max(p.t_to, q.t_to);
    p.samples += q.samples;
    for (std::size_t k = 0; k < p.max.size(); ++k) {
      p.max[k] = std::max(p.max[k], q.max[k]);
      p.min[k] = std::min(p.min[k], q.min[k]);
    }
  }
}

}  // namespace roughride
