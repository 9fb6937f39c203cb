#include "roughride/study/road_merge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "roughride/error.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/signal/align.hpp"

namespace roughride {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A uniform series at x (m), linear between samples (the profile's own
// sampling); NaN outside it.
double at(const std::vector<double>& v, double x0, double dx, double x) {
  const double u = (x - x0) / dx;
  if (u < -1e-9 || u > double(v.size() - 1) + 1e-9) return kNaN;
  return sample_series(v, dx, std::clamp(x - x0, 0.0, dx * double(v.size() - 1))).elevation;
}

}  // namespace

RoadEstimate road_estimate_from_table(const CsvTable& t) {
  RoadEstimate e;
  e.source = t.source;
  const std::vector<double>& x = t.column("x");
  if (x.size() < 16)
    throw InputError(t.source, t.header_line, "x", fmt::format("{} rows: too short an estimate", x.size()));
  e.x0 = x.front();
  e.dx = (x.back() - x.front()) / double(x.size() - 1);
  if (!(e.dx > 0)) throw InputError(t.source, t.lines.empty() ? 0 : t.lines.back(), "x", "x must increase");
  for (std::size_t i = 1; i < x.size(); ++i)
    if (std::abs(x[i] - x[i - 1] - e.dx) > 0.01 * e.dx)
      throw InputError(t.source, t.lines[i], "x",
                       fmt::format("the step {:g} m differs from the mean {:g} m: an estimate is on a uniform grid",
                                   x[i] - x[i - 1], e.dx));
  for (const std::string& name : t.names) {
    if (name == "x" || (name.size() > 3 && name.compare(name.size() - 3, 3, "_sd") == 0)) continue;
    const int sd = t.find(name + "_sd");
    if (sd < 0)
      throw InputError(
          t.source, t.header_line, name,
          fmt::format("the track '{}' has no '{}_sd' column (road infer writes one per track)", name, name));
    const std::vector<double>& s = t.columns[std::size_t(sd)];
    for (std::size_t i = 0; i < s.size(); ++i)
      if (!(s[i] > 0) || !std::isfinite(s[i]))
        throw InputError(t.source, t.lines[i], name + "_sd", fmt::format("σ = {:g}: it must be positive", s[i]));
    e.tracks.push_back(name);
    e.z.push_back(t.column(name));
    e.sd.push_back(s);
  }
  if (e.tracks.empty())
    throw InputError(t.source, t.header_line, "z", "no track: expected x, then z and z_sd (or left, right and theirs)");
  return e;
}

RoadEstimate read_road_estimate(const std::string& path) { return road_estimate_from_table(read_csv_table(path)); }

RoadEstimate road_estimate_of(const RoadInferenceResult& r) {
  RoadEstimate e;
  e.source = r.profile.source;
  e.x0 = r.profile.x0;
  e.dx = r.profile.dx;
  e.tracks = r.profile.track_names;
  e.z = r.profile.tracks;
  e.sd = r.sd;
  return e;
}

void write_road_estimate_csv(const RoadEstimate& e, const std::string& note, const std::string& path) {
  std::vector<std::string> names{"x"};
  std::vector<double> x(e.samples());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = e.x0 + double(k) * e.dx;
  std::vector<std::span<const double>> cols{x};
  for (std::size_t t = 0; t < e.tracks.size(); ++t) {
    names.push_back(e.tracks[t]);
    names.push_back(e.tracks[t] + "_sd");
    cols.push_back(e.z[t]);
    cols.push_back(e.sd[t]);
  }
  AtomicOutputFile out(path);
  if (!note.empty()) out.stream() << "# " << note << "\n";
  write_csv(out.stream(), names, cols);
  out.commit();
}

MergeAlignment parse_merge_alignment(const std::string& text, const std::string& option) {
  if (text == "position") return MergeAlignment::position;
  if (text == "correlation") return MergeAlignment::correlation;
  throw InputError("", 0, option, fmt::format("'{}': expected position or correlation", text));
}

RoadMergeResult merge_road_estimates(const std::vector<RoadEstimate>& in, const RoadMergeOptions& o) {
  if (in.size() < 2) throw InputError("", 0, "estimates", "merging needs two estimates or more");
  if (!(o.segment >= 0)) throw InputError("", 0, "--segment", "the segment length must be zero or positive");
  const RoadEstimate& first = in.front();
  const double dx = first.dx;
  RoadMergeResult r;
  for (const RoadEstimate& e : in) {
    if (e.tracks != first.tracks)
      throw InputError(e.source, 0, "tracks",
                       fmt::format("tracks {} where {} has {}: estimates of one road by vehicles of one kind of "
                                   "track are merged", fmt::join(e.tracks, ","), first.source,
                                   fmt::join(first.tracks, ",")));
    r.sources.push_back(e.source);
  }

  // The shifts: each estimate's first track on the first's grid, its lag.
  r.shifts.assign(in.size(), 0.0);
  r.correlations.assign(in.size(), 1.0);
  if (o.align == MergeAlignment::correlation) {
    if (!(o.max_shift > 0)) throw InputError("", 0, "--max-shift", "the largest shift must be positive");
    for (std::size_t i = 1; i < in.size(); ++i) {
      const RoadEstimate& e = in[i];
      std::vector<double> b;
      const double end = e.x0 + e.dx * double(e.samples() - 1) + 1e-9;
      for (double x = e.x0; x <= end; x += dx) b.push_back(at(e.z[0], e.x0, e.dx, x));
      const long max_lag = long(std::ceil(o.max_shift / dx));
      const RecordLag lag = record_lag(first.z[0], b, max_lag);
      // b[i + k] ≈ a[i]: b's x of a feature exceeds a's by x_b0 − x_a0 + k·dx.
      r.shifts[i] = first.x0 - e.x0 - lag.lag * dx;
      r.correlations[i] = lag.correlation;
      if (lag.at_limit)
        r.warnings.push_back(fmt::format("{}: the best shift lies at the search's limit ±{:g} m: the estimates may "
                                         "not be of one stretch (widen --max-shift or align by position)",
                                         e.source, o.max_shift));
      else if (lag.correlation < 0.5)
        r.warnings.push_back(fmt::format("{}: its profile correlates with {}'s only to {:.2f} at the best shift: "
                                         "the alignment is doubtful", e.source, first.source, lag.correlation));
    }
  }

  // The merged grid: the first's, over the union of the shifted spans.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < in.size(); ++i) {
    lo = std::min(lo, in[i].x0 + r.shifts[i]);
    hi = std::max(hi, in[i].x0 + r.shifts[i] + in[i].dx * double(in[i].samples() - 1));
  }
  const double k0 = std::ceil((lo - first.x0) / dx - 1e-9);
  const std::size_t n = std::size_t(std::floor((hi - first.x0) / dx + 1e-9) - k0) + 1;
  RoadEstimate& m = r.merged;
  m.source = "merged";
  m.x0 = first.x0 + k0 * dx;
  m.dx = dx;
  m.tracks = first.tracks;
  m.z.assign(first.tracks.size(), std::vector<double>(n));
  m.sd.assign(first.tracks.size(), std::vector<double>(n));
  for (std::size_t t = 0; t < first.tracks.size(); ++t)
    for (std::size_t k = 0; k < n; ++k) {
      const double x = m.x0 + double(k) * dx;
      double wz = 0, w = 0;
      for (std::size_t i = 0; i < in.size(); ++i) {
        const double z = at(in[i].z[t], in[i].x0 + r.shifts[i], in[i].dx, x);
        if (std::isnan(z)) continue;
        const double s = at(in[i].sd[t], in[i].x0 + r.shifts[i], in[i].dx, x);
        wz += z / (s * s);
        w += 1.0 / (s * s);
      }
      if (w == 0)
        throw InputError("", 0, "estimates",
                         fmt::format("no estimate covers {:.1f} m: the estimates leave a gap (merge estimates of one "
                                     "stretch, or align them)", x));
      m.z[t][k] = wz / w;
      m.sd[t][k] = 1.0 / std::sqrt(w);
    }

  // IRI: the merged profile's, and each input's over the segments it covers whole.
  for (std::size_t t = 0; t < m.tracks.size(); ++t) {
    RoadMergeTrack tr;
    tr.name = m.tracks[t];
    tr.iri = iri(m.z[t], dx);
    if (o.segment > 0) tr.segments = iri_segments(m.z[t], dx, o.segment, m.x0);
    for (std::size_t i = 0; i < in.size(); ++i) {
      std::vector<double> values(tr.segments.size(), kNaN);
      const double a = in[i].x0 + r.shifts[i], b = a + in[i].dx * double(in[i].samples() - 1);
      // From the first segment boundary inside the input's span: its own
      // estimate on the merged grid, segment by segment as the merged one.
      std::size_t s0 = 0;
      while (s0 < tr.segments.size() && tr.segments[s0].start_m < a - 1e-9) ++s0;
      if (s0 < tr.segments.size()) {
        std::vector<double> z;
        for (double x = tr.segments[s0].start_m; x <= b + 1e-9; x += dx) z.push_back(at(in[i].z[t], a, in[i].dx, x));
        while (!z.empty() && std::isnan(z.back())) z.pop_back();
        if (z.size() > 16) {
          const auto segs = iri_segments(z, dx, o.segment, tr.segments[s0].start_m);
          for (std::size_t j = 0; j < segs.size() && s0 + j < tr.segments.size(); ++j)
            if (segs[j].end_m <= b + 1e-6 && std::abs(segs[j].end_m - tr.segments[s0 + j].end_m) < 0.5 * dx)
              values[s0 + j] = segs[j].iri;
        }
      }
      tr.inputs.push_back(std::move(values));
    }
    int count = 0;
    for (std::size_t j = 0; j < tr.segments.size(); ++j)
      for (const auto& v : tr.inputs) {
        if (std::isnan(v[j]) || !(tr.segments[j].iri > 0)) continue;
        const double d = std::abs(v[j] - tr.segments[j].iri) / tr.segments[j].iri;
        tr.spread = std::max(tr.spread, d);
        tr.mean_spread += d;
        ++count;
      }
    if (count > 0) tr.mean_spread /= double(count);
    r.tracks.push_back(std::move(tr));
  }
  return r;
}

nlohmann::json road_merge_json(const RoadMergeResult& r) {
  nlohmann::json inputs = nlohmann::json::array();
  for (std::size_t i = 0; i < r.sources.size(); ++i)
    inputs.push_back({{"source", r.sources[i]}, {"shift_m", r.shifts[i]}, {"correlation", r.correlations[i]}});
  nlohmann::json tracks = nlohmann::json::object();
  for (const RoadMergeTrack& t : r.tracks) {
    nlohmann::json segs = nlohmann::json::array();
    for (std::size_t j = 0; j < t.segments.size(); ++j) {
      nlohmann::json each = nlohmann::json::array();
      for (const auto& v : t.inputs) each.push_back(std::isnan(v[j]) ? nlohmann::json(nullptr) : nlohmann::json(v[j]));
      segs.push_back({{"start_m", t.segments[j].start_m}, {"end_m", t.segments[j].end_m}, {"iri", t.segments[j].iri},
                      {"inputs", each}});
    }
    tracks[t.name] = {{"iri", t.iri}, {"segments", segs}, {"spread", t.spread}, {"mean_spread", t.mean_spread}};
  }
  return {{"inputs", inputs},
          {"length_m", r.merged.dx * double(r.merged.samples() - 1)},
          {"x0_m", r.merged.x0},
          {"dx_m", r.merged.dx},
          {"tracks", tracks},
          {"weighting", "inverse variance (the estimates' errors taken as independent)"},
          {"warnings", r.warnings}};
}

}  // namespace roughride
