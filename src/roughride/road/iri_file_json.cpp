#include "roughride/road/iri_file_json.hpp"

namespace roughride {

nlohmann::json iri_report_json(const IriReport& r) {
  nlohmann::json j{{"source", r.source}, {"samples", r.samples}, {"x0_m", r.x0_m}, {"dx_m", r.dx_m},
                   {"length_m", r.length_m}};
  nlohmann::json tracks = nlohmann::json::object();
  for (std::size_t t = 0; t < r.iri.size(); ++t) tracks[r.track_names[t]] = {{"iri", r.iri[t]}};
  j["tracks"] = tracks;
  if (r.has_pair) j["mri"] = r.mri, j["hri"] = r.hri;
  if (!r.segments.empty()) {
    nlohmann::json segments = nlohmann::json::array();
    for (const auto& s : r.segments) {
      nlohmann::json iri = nlohmann::json::object();
      for (std::size_t t = 0; t < s.iri.size(); ++t) iri[r.track_names[t]] = s.iri[t];
      nlohmann::json row{{"start_m", s.start_m}, {"end_m", s.end_m}, {"iri", iri}};
      if (r.has_pair) row["hri"] = s.hri;
      segments.push_back(row);
    }
    j["segments"] = segments;
  }
  return j;
}

}  // namespace roughride
