// The road inference's record reader and its outputs (JSON, profile CSV).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>

#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/model/channel_lookup.hpp"
#include "roughride/model/channel_units.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/signal/filter.hpp"
#include "roughride/study/road_inference.hpp"
#include "roughride/study/road_merge.hpp"

namespace roughride {

namespace {

// The record's rows checked and converted one at a time, shared by the
// whole-table reader and the block reader so that both apply the same
// checks to the same rows: time that increases, gaps (a step over
// gap_factor times the median of the first kTypicalSteps steps), positions
// that advance or speeds > 0, the channels in SI. Rows come in by push();
// they go out, converted, by take(), once nothing later can change them
// (the gap rule's step is fixed, and a speed from `x` has its next row).
class RecordRows {
 public:
  static constexpr std::size_t kTypicalSteps = 4096;

  RecordRows(std::string source, const std::vector<std::string>& names, int header_line, const Model& model,
             const DriveRecordOptions& o)
      : source_(std::move(source)), header_line_(header_line), o_(o) {
    auto find = [&](const std::string& n) {
      const auto it = std::find(names.begin(), names.end(), n);
      return it == names.end() ? -1 : int(it - names.begin());
    };
    tc_ = find("t");
    if (tc_ < 0) tc_ = find("time");
    if (tc_ < 0) throw InputError(source_, header_line_, "t", "the record has no time column `t` (s)");
    tname_ = names[std::size_t(tc_)];
    if (o.channels.empty()) throw InputError("", 0, "--channels", "name at least one channel");
    for (const auto& name : o.channels) {
      const int c = find(name);
      if (c < 0)
        throw InputError(source_, header_line_, name,
                         fmt::format("the record has no column '{}' (columns: {})", name, fmt::join(names, ", ")));
      const int mc = require_channel(model, name, name, source_, header_line_);
      columns_.push_back(c);
      scale_.push_back(o.input_g && converts_to_g(model.channels[std::size_t(mc)]) ? kStandardGravity : 1.0);
    }
    xc_ = find("x");
    vc_ = find("v");
    if (xc_ >= 0 && vc_ >= 0)
      notes_.push_back("the record has both x and v: the speed is taken from x (its positions), v is not read");
    if (o.speed && (xc_ >= 0 || vc_ >= 0))
      notes_.push_back(fmt::format("the record has a{} column: the speed given ({:g} m/s) is not used",
                                   xc_ >= 0 ? "n x" : " v", *o.speed));
    if (xc_ < 0 && vc_ < 0) {
      if (!o.speed)
        throw InputError(source_, header_line_, "--speed",
                         "the record has no `v` (m/s) or `x` (m) column: give the speed with --speed");
      if (!(*o.speed > 0) || !std::isfinite(*o.speed))
        throw InputError("", 0, "--speed", fmt::format("the speed is {:g}: it must be > 0", *o.speed));
    }
  }

  void push(const double* values, int line) {
    Row r;
    r.line = line;
    r.t = values[std::size_t(tc_)];
    for (std::size_t c = 0; c < columns_.size(); ++c) r.y.push_back(values[std::size_t(columns_[c])] * scale_[c]);
    if (xc_ >= 0) r.x = values[std::size_t(xc_)];
    else if (vc_ >= 0) r.v = values[std::size_t(vc_)];
    if (count_ > 0) {
      if (!(r.t > last_t_))
        throw InputError(source_, line, tname_,
                         fmt::format("time does not increase ({:g} s after {:g} s)", r.t, last_t_));
      if (xc_ >= 0 && !(r.x > last_x_))
        throw InputError(source_, line, "x",
                         fmt::format("the position does not advance ({:g} m after {:g} m): the speed must be > 0", r.x,
                                     last_x_));
      if (typical_ == 0 && steps_.size() < kTypicalSteps) steps_.push_back(r.t - last_t_);
    }
    if (vc_ >= 0 && xc_ < 0 && !(r.v > 0))
      throw InputError(source_, line, "v", fmt::format("the speed is {:g} m/s: it must be > 0", r.v));
    last_t_ = r.t;
    last_x_ = r.x;
    ++count_;
    rows_.push_back(std::move(r));
    if (typical_ == 0 && steps_.size() == kTypicalSteps) fix_typical();
  }

  // Rows now final, appended to `out`; with `end`, all of them.
  void take(DriveRecord& out, bool end) {
    if (end && typical_ == 0) {
      if (count_ < 8) throw InputError(source_, header_line_, "record", fmt::format("{} rows: too short a record", count_));
      fix_typical();
    }
    if (typical_ == 0) return;
    // A speed from x needs the next row's position: the last row waits.
    const std::size_t n = rows_.size(), ready = (end || xc_ < 0) ? n : (n > 0 ? n - 1 : 0);
    for (std::size_t i = checked_; i < n; ++i) {
      if (i == 0 && !have_prev_) continue;
      const double t0 = i == 0 ? prev_.t : rows_[i - 1].t;
      const double dt = rows_[i].t - t0;
      if (dt > o_.gap_factor * typical_)
        throw InputError(source_, rows_[i].line, tname_,
                         fmt::format("a gap of {:g} s in the record ({:g} s after {:g} s; the record's step is {:g} "
                                     "s): the road under it is unknown; split the record there",
                                     dt, rows_[i].t, t0, typical_));
    }
    checked_ = n;
    for (std::size_t i = 0; i < ready; ++i) {
      const Row& r = rows_[i];
      out.t.push_back(r.t);
      out.lines.push_back(r.line);
      for (std::size_t c = 0; c < r.y.size(); ++c) out.channels[c].push_back(r.y[c]);
      double speed = 0, position = 0;
      if (xc_ >= 0) {
        const Row& a = (i == 0 ? (have_prev_ ? prev_ : r) : rows_[i - 1]);
        const Row& b = (i + 1 < n ? rows_[i + 1] : r);
        speed = (b.x - a.x) / (b.t - a.t);
        position = r.x;
      } else if (vc_ >= 0) {
        speed = r.v;
        position = emitted_ == 0 ? 0.0 : position_ + 0.5 * (r.v + last_v_) * (r.t - last_emitted_t_);
      } else {
        speed = *o_.speed;
        if (emitted_ == 0) t_first_ = r.t;
        position = *o_.speed * (r.t - t_first_);
      }
      out.speed.push_back(speed);
      out.position.push_back(position);
      position_ = position;
      last_v_ = r.v;
      last_emitted_t_ = r.t;
      ++emitted_;
    }
    if (ready > 0) {
      prev_ = rows_[ready - 1];
      have_prev_ = true;
      rows_.erase(rows_.begin(), rows_.begin() + std::ptrdiff_t(ready));
      checked_ = rows_.size();
    }
  }

  DriveRecord header() const {
    DriveRecord r;
    r.source = source_;
    r.channel_names = o_.channels;
    r.channels.assign(columns_.size(), {});
    r.scale = scale_;
    r.notes = notes_;
    return r;
  }
  std::size_t count() const { return count_; }

 private:
  struct Row {
    int line = 0;
    double t = 0, x = 0, v = 0;
    std::vector<double> y;
  };
  void fix_typical() {
    std::vector<double> sorted = steps_;
    if (sorted.empty()) {
      typical_ = std::numeric_limits<double>::infinity();
      return;
    }
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    typical_ = sorted[sorted.size() / 2];
  }

  std::string source_, tname_;
  int header_line_ = 0;
  const DriveRecordOptions& o_;
  int tc_ = -1, xc_ = -1, vc_ = -1;
  std::vector<int> columns_;
  std::vector<double> scale_;
  std::vector<std::string> notes_;
  std::vector<Row> rows_;          // pushed, not yet taken
  std::vector<double> steps_;      // the first kTypicalSteps steps, for the gap rule
  double typical_ = 0;             // s, once fixed
  double last_t_ = 0, last_x_ = 0;
  std::size_t count_ = 0, checked_ = 0, emitted_ = 0;
  Row prev_;                       // the last row taken (a speed from x reads it)
  bool have_prev_ = false;
  double position_ = 0, last_v_ = 0, last_emitted_t_ = 0, t_first_ = 0;
};

}  // namespace

DriveRecord drive_record_from_table(const CsvTable& table, const Model& model, const DriveRecordOptions& o) {
  RecordRows rows(table.source, table.names, table.header_line, model, o);
  DriveRecord r = rows.header();
  std::vector<double> values(table.names.size());
  for (std::size_t i = 0; i < table.rows(); ++i) {
    for (std::size_t c = 0; c < values.size(); ++c) values[c] = table.columns[c][i];
    rows.push(values.data(), i < table.lines.size() ? table.lines[i] : 0);
  }
  rows.take(r, true);
  return r;
}

struct DriveRecordReader::State {
  std::ifstream file;
  CsvRowReader csv;
  RecordRows rows;
  std::vector<double> values;
  bool done = false;
  State(const std::string& path, const Model& model, const DriveRecordOptions& o)
      : file(path, std::ios::binary), csv(opened(file, path), path),
        rows(path, csv.names(), csv.header_line(), model, o) {}
  static std::istream& opened(std::ifstream& f, const std::string& path) {
    if (!f) throw InputError(path, 0, "", "cannot open file");
    return f;
  }
};

DriveRecordReader::DriveRecordReader(const std::string& path, const Model& model, const DriveRecordOptions& options)
    : options_(options) {
  TextFileRule rule;
  rule.max_bytes = std::size_t(-1);  // streamed: a record of any length
  rule.what = "drive record";
  check_input_file(path, rule);
  state_ = std::make_unique<State>(path, model, options_);
}

DriveRecordReader::~DriveRecordReader() = default;

bool DriveRecordReader::next(DriveRecord& block, std::size_t max_rows) {
  block = state_->rows.header();
  if (state_->done) return false;
  max_rows = std::max<std::size_t>(max_rows, 1);
  while (block.t.size() < max_rows) {
    // Read until some rows are final or the file ends.
    std::size_t pushed = 0;
    while (pushed < max_rows && state_->csv.next(state_->values)) {
      state_->rows.push(state_->values.data(), state_->csv.line());
      ++pushed;
    }
    const bool end = pushed < max_rows;
    if (end && state_->rows.count() == 0) throw InputError(state_->csv.source(), 0, "", "no data rows");
    state_->rows.take(block, end);
    if (end) {
      state_->done = true;
      break;
    }
  }
  return !block.t.empty() || !state_->done;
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
