// The road inference's record reader and its outputs (JSON, profile CSV).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/io/units.hpp"
#include "roughride/study/road_inference.hpp"

namespace roughride {

DriveRecord drive_record_from_table(const CsvTable& table, const Model& model, const DriveRecordOptions& o) {
  DriveRecord r;
  r.source = table.source;
  const std::size_t n = table.rows();
  auto line = [&](std::size_t i) { return i < table.lines.size() ? table.lines[i] : 0; };
  const std::string tname = time_column_name(table);
  if (tname.empty())
    throw InputError(table.source, table.header_line, "t", "the record has no time column `t` (s)");
  if (n < 8) throw InputError(table.source, table.header_line, "record", fmt::format("{} rows: too short a record", n));
  r.t = table.column(tname);
  r.lines.assign(table.lines.begin(), table.lines.end());
  std::vector<double> dt;
  for (std::size_t i = 1; i < n; ++i) {
    if (!(r.t[i] > r.t[i - 1]))
      throw InputError(table.source, line(i), tname,
                       fmt::format("time does not increase ({:g} s after {:g} s)", r.t[i], r.t[i - 1]));
    dt.push_back(r.t[i] - r.t[i - 1]);
  }
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  const double typical = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < dt.size(); ++i)
    if (dt[i] > o.gap_factor * typical)
      throw InputError(table.source, line(i + 1), tname,
                       fmt::format("a gap of {:g} s in the record ({:g} s after {:g} s; the record's step is {:g} s): "
                                   "the road under it is unknown; split the record there",
                                   dt[i], r.t[i + 1], r.t[i], typical));
  if (o.channels.empty()) throw InputError("", 0, "--channels", "name at least one channel");
  for (const auto& name : o.channels) {
    const int c = table.find(name);
    if (c < 0)
      throw InputError(table.source, table.header_line, name,
                       fmt::format("the record has no column '{}' (columns: {})", name, fmt::join(table.names, ", ")));
    const int mc = model.find_channel(name);
    if (mc < 0) {
      std::vector<std::string> names;
      for (const Channel& ch : model.channels) names.push_back(ch.name);
      throw InputError(table.source, table.header_line, name,
                       fmt::format("the model '{}' has no channel '{}' (channels: {})", model.name, name,
                                   fmt::join(names, ", ")));
    }
    std::vector<double> v = table.columns[std::size_t(c)];
    const double scale = o.input_g && converts_to_g(model.channels[std::size_t(mc)]) ? kStandardGravity : 1.0;
    for (double& x : v) x *= scale;
    r.scale.push_back(scale);
    r.channel_names.push_back(name);
    r.channels.push_back(std::move(v));
  }
  const int xc = table.find("x"), vc = table.find("v");
  if (xc >= 0) {
    r.position = table.columns[std::size_t(xc)];
    r.speed.resize(n);
    for (std::size_t i = 1; i < n; ++i)
      if (!(r.position[i] > r.position[i - 1]))
        throw InputError(table.source, line(i), "x",
                         fmt::format("the position does not advance ({:g} m after {:g} m): the speed must be > 0",
                                     r.position[i], r.position[i - 1]));
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : i;
      r.speed[i] = (r.position[b] - r.position[a]) / (r.t[b] - r.t[a]);
    }
  } else if (vc >= 0) {
    r.speed = table.columns[std::size_t(vc)];
    for (std::size_t i = 0; i < n; ++i)
      if (!(r.speed[i] > 0))
        throw InputError(table.source, line(i), "v", fmt::format("the speed is {:g} m/s: it must be > 0", r.speed[i]));
    r.position.assign(n, 0.0);
    for (std::size_t i = 1; i < n; ++i)
      r.position[i] = r.position[i - 1] + 0.5 * (r.speed[i] + r.speed[i - 1]) * (r.t[i] - r.t[i - 1]);
  } else {
    if (!o.speed)
      throw InputError(table.source, table.header_line, "--speed",
                       "the record has no `v` (m/s) or `x` (m) column: give the speed with --speed");
    if (!(*o.speed > 0) || !std::isfinite(*o.speed))
      throw InputError("", 0, "--speed", fmt::format("the speed is {:g}: it must be > 0", *o.speed));
    r.speed.assign(n, *o.speed);
    r.position.resize(n);
    for (std::size_t i = 0; i < n; ++i) r.position[i] = *o.speed * (r.t[i] - r.t[0]);
  }
  return r;
}

DriveRecord read_drive_record(const std::string& path, const Model& model, const DriveRecordOptions& options) {
  return drive_record_from_table(read_csv_table(path), model, options);
}

namespace {

nlohmann::json interval_json(const IriInterval& i) {
  return {{"iri", i.iri}, {"iri_lo", i.lo}, {"iri_hi", i.hi}, {"iri_of_profile", i.of_profile}};
}

}  // namespace

nlohmann::json road_inference_json(const RoadInferenceResult& r) {
  nlohmann::json tracks = nlohmann::json::object();
  for (std::size_t t = 0; t < r.iri.size(); ++t) {
    nlohmann::json j = interval_json(r.iri[t]);
    nlohmann::json segs = nlohmann::json::array();
    for (const IriInterval& s : r.segments[t]) {
      nlohmann::json sj = interval_json(s);
      sj["start_m"] = s.start_m;
      sj["end_m"] = s.end_m;
      segs.push_back(sj);
    }
    j["segments"] = segs;
    tracks[r.profile.track_names[t]] = j;
  }
  nlohmann::json fit = nlohmann::json::object();
  for (const ChannelFit& f : r.fit)
    fit[f.name] = {{"r2", f.r2},
                   {"whiteness", f.whiteness},
                   {"innovation_variance", f.innovation_variance},
                   {"noise_sd", f.noise_sd},
                   {"noise_estimated", f.noise_estimated}};
  nlohmann::json out = {{"model", r.model},
                        {"speed_kmh", r.speed * 3.6},
                        {"length_m", r.length},
                        {"dx_m", r.profile.dx},
                        {"highpass_m", r.highpass},
                        {"lag_m", r.lag},
                        {"prior", {{"gd_n0", r.prior_gd}, {"estimated", r.prior_estimated}}},
                        {"interval", "95 % (mean ± 1.96 σ of the posterior draws)"},
                        {"draws", r.draws},
                        {"tracks", tracks},
                        {"fit", fit},
                        {"warnings", r.warnings}};
  if (r.mri) {
    out["mri"] = r.mri->iri;
    out["mri_lo"] = r.mri->lo;
    out["mri_hi"] = r.mri->hi;
  }
  return out;
}

void write_road_inference_csv(const RoadInferenceResult& r, const std::string& path) {
  std::vector<std::string> names{"x"};
  std::vector<double> x(r.profile.samples());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = r.profile.x0 + double(k) * r.profile.dx;
  std::vector<std::span<const double>> cols{x};
  for (std::size_t t = 0; t < r.profile.tracks.size(); ++t) {
    names.push_back(r.profile.track_names[t]);
    names.push_back(r.profile.track_names[t] + "_sd");
    cols.push_back(r.profile.tracks[t]);
    cols.push_back(r.sd[t]);
  }
  AtomicOutputFile out(path);
  out.stream() << fmt::format("# road estimated from {} by {} (high-passed at {:g} m; _sd: 1 sigma, m)\n", r.profile.source,
                              r.model, r.highpass);
  write_csv(out.stream(), names, cols);
  out.commit();
}

}  // namespace roughride
