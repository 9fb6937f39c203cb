// The road inference's record reader and its outputs (JSON, profile CSV).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/io/units.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/study/road_inference.hpp"
#include "roughride/study/road_merge.hpp"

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
  if (xc >= 0 && vc >= 0)
    r.notes.push_back("the record has both x and v: the speed is taken from x (its positions), v is not read");
  if (o.speed && (xc >= 0 || vc >= 0))
    r.notes.push_back(fmt::format("the record has a{} column: the speed given ({:g} m/s) is not used",
                                  xc >= 0 ? "n x" : " v", *o.speed));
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

DriveRecord drive_record_from_columns(const std::string& source, std::vector<std::string> names,
                                      std::vector<std::vector<double>> columns, const Model& model,
                                      const DriveRecordOptions& options) {
  if (names.size() != columns.size())
    throw InputError(source, 0, "record", fmt::format("{} names for {} columns", names.size(), columns.size()));
  if (columns.empty()) throw InputError(source, 0, "record", "the record has no columns");
  // A table's invariants, which the CSV reader establishes for a file: one
  // length for all columns, finite values; then the record's own checks.
  const std::size_t n = columns.front().size();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].size() != n)
      throw InputError(source, 0, names[c],
                       fmt::format("{} samples, but '{}' has {}: every column of a record has one per row",
                                   columns[c].size(), names.front(), n));
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(columns[c][i]))
        throw InputError(source, 0, names[c], fmt::format("the value at index {} is not a finite number", i));
  }
  CsvTable table;
  table.source = source;
  table.names = std::move(names);
  table.columns = std::move(columns);
  table.lines.assign(n, 0);
  return drive_record_from_table(table, model, options);
}

namespace {

// A reference road on the estimate's grid where it covers it (one
// stretch): its first grid index and elevations.
struct TruthOnGrid {
  std::size_t first = 0;
  std::vector<double> z;
};
TruthOnGrid truth_on_grid(const RoadInferenceResult& r, const RoadProfile& truth, std::size_t t) {
  TruthOnGrid g;
  const std::size_t n = r.profile.samples();
  const int tt = truth.tracks.size() > t ? int(t) : 0;
  g.first = n;
  for (std::size_t k = 0; k < n; ++k) {
    const double at = r.profile.x0 + double(k) * r.profile.dx;
    if (at < truth.x0 - 1e-9 || at > truth.x0 + truth.length() + 1e-9) continue;
    if (g.first == n) g.first = k;
    if (k != g.first + g.z.size()) break;
    g.z.push_back(sample_track(truth, tt, at - truth.x0).elevation);  // s from the profile's start
  }
  return g;
}

// The reference's IRI beside the estimate's: per segment it covers whole,
// and for the track where it covers the whole estimate.
void add_truth(nlohmann::json& track, const RoadInferenceResult& r, const TruthOnGrid& g) {
  if (g.z.size() <= 16) return;
  const double dx = r.profile.dx, x_first = r.profile.x0 + double(g.first) * dx;
  if (g.first == 0 && g.z.size() == r.profile.samples()) track["iri_true"] = iri(g.z, dx);
  for (auto& seg : track["segments"]) {
    const double a = seg["start_m"].get<double>(), b = seg["end_m"].get<double>();
    if (a < x_first - 1e-9 || b > x_first + double(g.z.size() - 1) * dx + 1e-9) continue;
    const auto i0 = std::size_t(std::llround((a - x_first) / dx));
    const auto i1 = std::min(g.z.size() - 1, std::size_t(std::llround((b - x_first) / dx)));
    if (i1 > i0 + 16) seg["iri_true"] = iri(std::span<const double>(g.z.data() + i0, i1 - i0 + 1), dx);
  }
}

nlohmann::json interval_json(const IriInterval& i) {
  return {{"iri", i.iri}, {"iri_lo", i.lo}, {"iri_hi", i.hi}, {"iri_of_profile", i.of_profile}};
}

}  // namespace

nlohmann::json road_inference_json(const RoadInferenceResult& r, const RoadProfile* truth) {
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
    if (truth != nullptr) add_truth(j, r, truth_on_grid(r, *truth, t));
    tracks[r.profile.track_names[t]] = j;
  }
  nlohmann::json fit = nlohmann::json::object();
  for (const ChannelFit& f : r.fit)
    fit[f.name] = {{"r2", f.r2},
                   {"whiteness", f.whiteness},
                   {"innovation_variance", f.innovation_variance},
                   {"noise_sd", f.noise_sd},
                   {"effective_noise_sd", f.effective_noise_sd},
                   {"noise_estimated", f.noise_estimated}};
  nlohmann::json out = {
      {"model", r.model},
      {"speed_kmh", r.speed * 3.6},
      {"length_m", r.length},
      {"dx_m", r.profile.dx},
      {"highpass_m", r.highpass},
      {"lag_m", r.lag},
      {"prior",
       {{"gd_n0", r.prior_gd},
        {"estimated", r.prior_estimated},
        {"gd_n0_spectral", r.prior_gd_spectral},
        {"sd_ln_gd", std::isfinite(r.prior_sd_log) ? nlohmann::json(r.prior_sd_log) : nlohmann::json(nullptr)}}},
      {"interval", "95 % (mean ± 1.96 σ of the posterior draws, the prior level's uncertainty added)"},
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

nlohmann::json road_inference_report_json(const RoadInferenceResult& r, const Model& model, const RoadProfile* truth,
                                          std::size_t max_points) {
  nlohmann::json out = road_inference_json(r, truth);
  const std::size_t n = r.profile.samples();
  const std::size_t every = std::max<std::size_t>(1, (n + max_points - 1) / std::max<std::size_t>(1, max_points));
  nlohmann::json x = nlohmann::json::array(), tracks = nlohmann::json::object();
  for (std::size_t k = 0; k < n; k += every) x.push_back(r.profile.x0 + double(k) * r.profile.dx);
  for (std::size_t t = 0; t < r.profile.tracks.size(); ++t) {
    const std::string& name = r.profile.track_names[t];
    nlohmann::json z = nlohmann::json::array(), sd = nlohmann::json::array();
    for (std::size_t k = 0; k < n; k += every) {
      z.push_back(r.profile.tracks[t][k]);
      sd.push_back(r.sd[t][k]);
    }
    nlohmann::json tj = {{"z_m", z}, {"sd_m", sd}};
    if (truth != nullptr) {
      // The truth where it covers the estimate, high-passed as the estimate is.
      const TruthOnGrid g = truth_on_grid(r, *truth, t);
      if (g.z.size() > 16) {
        std::vector<double> zf = g.z;
        if (r.highpass > 0 && double(g.z.size()) * r.profile.dx > 2.0 * r.highpass)
          zf = sos_filtfilt(butterworth(2, FilterBand::highpass, 1.0 / r.highpass, 0, 1.0 / r.profile.dx), g.z);
        nlohmann::json tz = nlohmann::json::array();
        for (std::size_t k = 0; k < n; k += every)
          tz.push_back(k >= g.first && k < g.first + zf.size() ? nlohmann::json(zf[k - g.first])
                                                                : nlohmann::json(nullptr));
        tj["true_m"] = tz;
      }
    }
    tracks[name] = tj;
  }
  nlohmann::json channels = nlohmann::json::object();
  const RoadInferenceSeries& s = r.series;
  for (std::size_t c = 0; c < r.fit.size() && c < s.measured.size(); ++c) {
    const int ch = model.find_channel(r.fit[c].name);
    const std::string unit = ch >= 0 ? model.channels[std::size_t(ch)].unit : "";
    channels[r.fit[c].name] = {{"unit", unit},
                               {"t_s", s.t},
                               {"measured", s.measured[c]},
                               {"resimulated", s.resimulated[c]},
                               {"psd",
                                {{"f_hz", s.psd_f},
                                 {"measured", s.psd_measured[c]},
                                 {"resimulated", s.psd_resimulated[c]},
                                 {"unit", unit.empty() ? std::string("unit²/Hz") : "(" + unit + ")²/Hz"}}}};
  }
  out["series"] = {{"x_m", x}, {"tracks", tracks}, {"channels", channels}};
  return out;
}

void write_road_inference_csv(const RoadInferenceResult& r, const std::string& path) {
  write_road_estimate_csv(road_estimate_of(r),
                          fmt::format("road estimated from {} by {} (high-passed at {:g} m; _sd: 1 sigma, m)",
                                      r.profile.source, r.model, r.highpass),
                          path);
}

}  // namespace roughride
