#include "roughride/signal/compare_json.hpp"

namespace roughride {

nlohmann::json statistics_json(const Statistics& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"ra", s.ra},       {"rq", s.rq},
          {"variance", s.variance}, {"std", s.std}, {"rms", s.rms}, {"skewness", s.skewness},
          {"kurtosis", s.kurtosis}, {"min", s.min}, {"max", s.max}, {"range", s.range}};
}

nlohmann::json signal_comparison_json(const SignalComparison& r) {
  const auto& sp = r.spectral;
  nlohmann::json bands = nlohmann::json::array();
  for (const auto& b : sp.bands)
    bands.push_back({{"fc", b.center_hz}, {"nominal", b.nominal_hz}, {"measured_rms", b.measured_rms},
                     {"simulated_rms", b.simulated_rms}, {"ratio", b.ratio}});
  return {{"samples", r.samples},
          {"measured", statistics_json(r.measured)},
          {"simulated", statistics_json(r.simulated)},
          {"rms_difference_pct", r.rms_difference_pct},
          {"rms_of_difference_pct", r.rms_of_difference_pct},
          {"r2", r.r2},
          {"correlation", r.correlation},
          {"psd",
           {{"band_hz", {sp.band_lo_hz, sp.band_hi_hz}},
            {"measured_rms", sp.measured_band_rms},
            {"simulated_rms", sp.simulated_band_rms},
            {"level_ratio", sp.level_ratio},
            {"measured_segment", sp.measured_segment},
            {"simulated_segment", sp.simulated_segment},
            {"bands", bands}}},
          {"peak_frequency",
           {{"measured_hz", sp.measured_peak_hz},
            {"simulated_hz", sp.simulated_peak_hz},
            {"relative_error", sp.peak_relative_error}}}};
}

}  // namespace roughride
