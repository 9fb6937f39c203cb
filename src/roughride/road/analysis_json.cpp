#include "roughride/road/analysis_json.hpp"

namespace roughride {

nlohmann::json profile_analysis_json(const ProfileAnalysis& a, const std::string& source, bool detrended) {
  nlohmann::json tracks = nlohmann::json::object();
  for (const auto& t : a.tracks) {
    nlohmann::json iso = nullptr;
    if (t.iso8608_valid)
      iso = {{"class", std::string(1, t.iso8608.cls)},
             {"gd_n0", t.iso8608.gd_n0},
             {"w_fitted", t.iso8608.w_fitted},
             {"gd_n0_fitted", t.iso8608.gd_n0_fitted},
             {"band", {t.iso8608.n_min, t.iso8608.n_max}}};
    const nlohmann::json stats = {{"mean", t.stats.mean},         {"ra", t.stats.ra},
                                  {"rq", t.stats.rq},             {"variance", t.stats.variance},
                                  {"rms", t.stats.rms},           {"skewness", t.stats.skewness},
                                  {"kurtosis", t.stats.kurtosis}, {"min", t.stats.min},
                                  {"max", t.stats.max},           {"range", t.stats.range}};
    tracks[t.name] = {{"iri", t.iri}, {"stats", stats}, {"iso8608", iso}};
    // The names of `signal … pdf --json`; x and the bins are shared (below).
    if (a.has_density)
      tracks[t.name]["density"] = {{"mean", t.density.mean},
                                   {"std", t.density.std},
                                   {"max_cdf_difference", t.density.max_cdf_difference},
                                   {"outside", t.density.outside},
                                   {"density", t.density.density},
                                   {"gaussian", t.density.gaussian},
                                   {"cdf", t.density.cdf},
                                   {"gaussian_cdf", t.density.gaussian_cdf}};
  }
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : a.segments) {
    nlohmann::json iri = nlohmann::json::object();
    for (std::size_t t = 0; t < a.tracks.size(); ++t) iri[a.tracks[t].name] = s.iri[t];
    nlohmann::json js = {{"start_m", s.start_m}, {"end_m", s.end_m}, {"iri", iri}};
    if (a.has_pair) {
      js["mri"] = 0.5 * (s.iri[0] + s.iri[1]);
      js["hri"] = s.hri;
    }
    segs.push_back(js);
  }
  nlohmann::json j = {{"source", source},      {"length_m", a.length_m}, {"dx_m", a.dx_m},
                      {"x0_m", a.x0_m},        {"samples", a.samples},   {"detrended", detrended},
                      {"tracks", tracks},      {"segments", segs}};
  if (a.has_pair) {
    j["mri"] = a.mri;
    j["hri"] = a.hri;
  }
  if (a.has_density && !a.tracks.empty()) {
    const DensityEstimate& d = a.tracks.front().density;
    j["density"] = {{"range", {a.density_bins.lo, a.density_bins.hi}},
                    {"bins", d.x.size()},
                    {"bin_width", d.bin_width},
                    {"x", d.x}};
  }
  return j;
}

}  // namespace roughride
