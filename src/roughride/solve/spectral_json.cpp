#include "roughride/solve/spectral_json.hpp"

#include "roughride/assess/weighting.hpp"

namespace roughride {

nlohmann::json spectral_result_json(const Model& model, const SpectralResult& r, const std::string& road_psd,
                           const std::string& coherence, double track_width, bool two_tracks) {
  nlohmann::json channels = nlohmann::json::object();
  for (const ChannelSpectrum& c : r.channels) {
    nlohmann::json bands = nlohmann::json::array();
    for (const ThirdOctaveValue& b : c.third_octave) bands.push_back({{"fc", b.nominal_hz}, {"rms", b.rms}});
    nlohmann::json j = {{"rms", c.rms}, {"unit", c.unit}, {"quantity", channel_quantity_name(c.quantity)},
                        {"third_octave", bands}};
    if (c.weighting) {
      j["weighting"] = std::string(weighting_name(*c.weighting));
      j["aw"] = c.aw;
    }
    channels[c.name] = j;
  }
  nlohmann::json j = {{"model", model.name},
                      {"speed_kmh", r.speed * 3.6},
                      {"band_hz", {r.f_min, r.f_max}},
                      {"points", r.frequency.size()},
                      {"road_psd", road_psd},
                      {"channels", channels}};
  if (two_tracks) {
    j["coherence"] = coherence;
    j["track_width_m"] = track_width;
  }
  if (r.iso2631_1978) {
    const Boundary1978Comparison& b = *r.iso2631_1978;
    nlohmann::json bands = nlohmann::json::array();
    for (const auto& x : b.bands)
      bands.push_back({{"fc", x.nominal_hz}, {"rms", x.rms}, {"limit_1h", x.limit_1h}, {"limit_8h", x.limit_8h}});
    j["iso2631_1978"] = {{"channel", b.name},
                         {"boundary", "fatigue-decreased proficiency"},
                         {"bands", bands},
                         {"ratio_1h", b.ratio_1h},
                         {"ratio_8h", b.ratio_8h},
                         {"worst_band_hz", b.worst_band_hz},
                         {"exceeded_1h", b.exceeded_1h},
                         {"exceeded_8h", b.exceeded_8h}};
  }
  nlohmann::json tyres = nlohmann::json::object();
  for (const TyreLoadEstimate& t : r.tyres)
    tyres[t.name] = {{"static_load", t.static_load},
                     {"dynamic_force_rms", t.dynamic_rms},
                     {"lift_off_probability", t.lift_off_probability}};
  j["tires"] = tyres;
  j["ignored"] = r.ignored;
  return j;
}

}  // namespace roughride
