#include "roughride/assess/coastdown.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>
#include <utility>

#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/io/tokenizer.hpp"

namespace roughride {
namespace {

void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) throw InputError("", 0, field, fmt::format("{} is not a finite number", v));
}

// The speed error a timing error of ±res/2 at both cones of a pair allows.
double speed_tolerance(double v, double pair_length, double res) { return v * v * res / pair_length; }

void check_time_resolution(double time_resolution) {
  if (!(time_resolution >= 0) || !std::isfinite(time_resolution))
    throw InputError("", 0, "--time-resolution", "the timing resolution must be a number of seconds >= 0");
}

}  // namespace

const char* to_string(CoastDirection d) { return d == CoastDirection::Going ? "going" : "returning"; }

CoastdownRunResult coastdown_run(const CoastdownTiming& c, double time_resolution) {
  check_time_resolution(time_resolution);
  require_finite(c.t1, "t1");
  require_finite(c.t2, "t2");
  require_finite(c.t3, "t3");
  require_finite(c.t4, "t4");
  // Cone pairs are metres apart (10 m by default): beyond 1 km the number
  // is a typing error, and 1e308 would overflow the speeds.
  if (!(c.pair_length > 0) || !(c.pair_length <= 1000))
    throw InputError("", 0, "pair_length_m",
                     fmt::format("the cone-pair length must be positive and at most 1000 m (got {:g})",
                                 c.pair_length));
  if (c.section_length && (!(*c.section_length > 0) || !(*c.section_length <= kMaxDistance)))
    throw InputError("", 0, "section_length_m",
                     fmt::format("the section length must be positive and at most {:g} m (got {:g})", kMaxDistance,
                                 *c.section_length));
  if (!(c.t2 > c.t1))
    throw InputError("", 0, "t2",
                     fmt::format("the first pair's interval t2 - t1 = {:.6g} s is not positive", c.t2 - c.t1));
  if (!(c.t3 > c.t2))
    throw InputError("", 0, "t3",
                     fmt::format("times do not increase: t3 = {:.6g} s is not after t2 = {:.6g} s", c.t3, c.t2));
  if (!(c.t4 > c.t3))
    throw InputError("", 0, "t4",
                     fmt::format("the last pair's interval t4 - t3 = {:.6g} s is not positive", c.t4 - c.t3));

  CoastdownRunResult r;
  r.v_i = c.pair_length / (c.t2 - c.t1);
  r.v_f = c.pair_length / (c.t4 - c.t3);
  r.e_kg = 0.5 * (r.v_i * r.v_i - r.v_f * r.v_f);
  r.dt_mid = 0.5 * (c.t3 + c.t4) - 0.5 * (c.t1 + c.t2);
  r.deceleration = (r.v_i - r.v_f) / r.dt_mid;
  r.e_kg_resolution_bound = (std::pow(r.v_i, 3) + std::pow(r.v_f, 3)) * time_resolution / c.pair_length;
  if (!std::isfinite(r.e_kg) || !std::isfinite(r.deceleration))
    throw InputError("", 0, "t1", "the times give no finite speeds (intervals too short or too long)");
  if (!c.section_length) return r;

  const double d = *c.section_length + c.pair_length;
  const double vs = d / r.dt_mid;
  r.midpoint_distance = d;
  r.section_mean_speed = vs;
  r.resistance_per_kg = r.e_kg / d;
  const double lo = std::min(r.v_i, r.v_f), hi = std::max(r.v_i, r.v_f);
  const double tol_lo = speed_tolerance(lo, c.pair_length, time_resolution);
  const double tol_hi = speed_tolerance(hi, c.pair_length, time_resolution);
  const double eps = 1e-9 * hi;  // rounding of the arithmetic itself
  if (vs < lo - tol_lo - eps || vs > hi + tol_hi + eps)
    throw InputError("", 0, "section_length_m",
                     fmt::format("inconsistent table: the section's mean speed {:.4f} m/s ({:.6g} m between the pair "
                                 "midpoints in {:.6g} s) is not between v_f = {:.4f} and v_i = {:.4f} m/s; a vehicle "
                                 "coasting over the section cannot give these times (check the section length and "
                                 "the order of the times)",
                                 vs, d, r.dt_mid, r.v_f, r.v_i));
  return r;
}

namespace {

constexpr std::array<const char*, 7> kRequired = {"section", "direction", "run", "t1", "t2", "t3", "t4"};

struct Columns {
  std::map<std::string, std::size_t> index;
  bool has(const std::string& n) const { return index.count(n) != 0; }
  std::size_t at(const std::string& n) const { return index.at(n); }
};

double number_field(std::string_view f, const std::string& source, int line, const std::string& name) {
  double v;
  const std::string_view t = text::trim_view(f);
  if (!text::parse_double(t, v))
    throw InputError(source, line, name, fmt::format("{} is not a number", excerpt(t)));
  if (!std::isfinite(v)) throw InputError(source, line, name, fmt::format("'{}' is not a finite number", std::string(t)));
  return v;
}

}  // namespace

CoastdownTable parse_coastdown_table(std::string_view text, const std::string& source, double time_resolution) {
  check_time_resolution(time_resolution);
  CoastdownTable table;
  table.source = source;
  Columns cols;
  std::size_t ncols = 0;
  char sep = ',';
  int header_line = 0;
  std::vector<std::string_view> fields;
  // section -> (first line, pair length, section length) to check that a section's geometry is one.
  std::map<std::string, std::tuple<int, double, std::optional<double>>> geometry;
  std::map<std::tuple<std::string, CoastDirection, int>, int> seen;

  int lineno = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++lineno;
    const std::size_t hash = raw.find('#');
    const std::string_view line = text::trim_view(hash == std::string_view::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    if (!header_line) {
      header_line = lineno;
      sep = text::detect_delimiter(line, ",;\t");
      text::split_fields(line, sep, fields);
      ncols = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name(text::trim_view(fields[i]));
        if (!name.empty() && !cols.index.emplace(name, i).second)
          throw InputError(source, lineno, name, "the column appears twice in the header");
      }
      for (const char* n : kRequired)
        if (!cols.has(n))
          throw InputError(source, lineno, n,
                           fmt::format("missing column '{}' (a timing table needs section, direction, run, t1, t2, "
                                       "t3, t4; optional pair_length_m, section_length_m)",
                                       n));
      continue;
    }
    text::split_fields(line, sep, fields);
    if (fields.size() != ncols)
      throw InputError(source, lineno, "", fmt::format("row has {} fields, the header has {}", fields.size(), ncols));
    const auto field = [&](const std::string& n) { return text::trim_view(fields[cols.at(n)]); };

    CoastdownRow row;
    row.line = lineno;
    row.section = std::string(field("section"));
    if (row.section.empty()) throw InputError(source, lineno, "section", "empty section name");
    const std::string dir(field("direction"));
    if (dir == "going")
      row.direction = CoastDirection::Going;
    else if (dir == "returning")
      row.direction = CoastDirection::Returning;
    else
      throw InputError(source, lineno, "direction", fmt::format("'{}' is not going or returning", dir));
    const double run = number_field(field("run"), source, lineno, "run");
    if (!(run >= 1) || run != std::floor(run) || run > 1e9)
      throw InputError(source, lineno, "run", fmt::format("'{}' is not a positive integer", std::string(field("run"))));
    row.run = int(run);
    row.timing.t1 = number_field(field("t1"), source, lineno, "t1");
    row.timing.t2 = number_field(field("t2"), source, lineno, "t2");
    row.timing.t3 = number_field(field("t3"), source, lineno, "t3");
    row.timing.t4 = number_field(field("t4"), source, lineno, "t4");
    if (cols.has("pair_length_m")) row.timing.pair_length = number_field(field("pair_length_m"), source, lineno, "pair_length_m");
    if (cols.has("section_length_m"))
      row.timing.section_length = number_field(field("section_length_m"), source, lineno, "section_length_m");
    try {
      (void)coastdown_run(row.timing, time_resolution);
    } catch (const InputError& e) {
      throw InputError(source, lineno, e.field(), e.detail());
    }

    const auto key = std::make_tuple(row.section, row.direction, row.run);
    if (const auto it = seen.find(key); it != seen.end())
      throw InputError(source, lineno, "run",
                       fmt::format("run {} of section {} {} is already on line {}", row.run, row.section,
                                   to_string(row.direction), it->second));
    seen.emplace(key, lineno);
    const auto g = geometry.emplace(row.section, std::make_tuple(lineno, row.timing.pair_length, row.timing.section_length));
    if (!g.second) {
      const auto& [first, pair, sect] = g.first->second;
      if (pair != row.timing.pair_length)
        throw InputError(source, lineno, "pair_length_m",
                         fmt::format("section {} has pair_length_m {} here and {} on line {}", row.section,
                                     row.timing.pair_length, pair, first));
      if (sect != row.timing.section_length)
        throw InputError(source, lineno, "section_length_m",
                         fmt::format("section {} has section_length_m {} here and {} on line {}", row.section,
                                     *row.timing.section_length, *sect, first));
    }
    table.rows.push_back(std::move(row));
  }
  if (!header_line) throw InputError(source, 0, "", "no header and no data");
  if (table.rows.empty()) throw InputError(source, 0, "", "no runs (a header and no data rows)");
  return table;
}

CoastdownTable read_coastdown_table(const std::string& path, double time_resolution) {
  TextFileRule rule;
  rule.what = "timing table";
  return parse_coastdown_table(read_text_file(path, rule), path, time_resolution);
}

namespace {

CoastdownStats direction_stats(const std::vector<const CoastdownRunResult*>& runs) {
  CoastdownStats s;
  s.runs = runs.size();
  const double n = double(runs.size());
  for (const auto* r : runs) {
    s.e_kg_mean += r->e_kg / n;
    s.v_i_mean += r->v_i / n;
    s.v_f_mean += r->v_f / n;
  }
  if (runs.size() > 1) {
    double ss = 0;
    for (const auto* r : runs) ss += (r->e_kg - s.e_kg_mean) * (r->e_kg - s.e_kg_mean);
    s.e_kg_std = std::sqrt(ss / (n - 1));
  }
  return s;
}

}  // namespace

CoastdownAnalysis analyze_coastdown(const CoastdownTable& table, double time_resolution) {
  check_time_resolution(time_resolution);
  CoastdownAnalysis a;
  a.runs.reserve(table.rows.size());
  for (const auto& row : table.rows) {
    try {
      a.runs.push_back(coastdown_run(row.timing, time_resolution));
    } catch (const InputError& e) {
      throw InputError(table.source, row.line, e.field(), e.detail());
    }
  }
  std::vector<std::string> order;
  std::map<std::string, std::pair<std::vector<const CoastdownRunResult*>, std::vector<const CoastdownRunResult*>>> by;
  std::map<std::string, const CoastdownRow*> first_row;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& row = table.rows[i];
    if (first_row.emplace(row.section, &row).second) order.push_back(row.section);
    auto& lists = by[row.section];
    (row.direction == CoastDirection::Going ? lists.first : lists.second).push_back(&a.runs[i]);
  }
  for (const auto& name : order) {
    CoastdownSectionSummary s;
    s.section = name;
    const CoastdownRow& r0 = *first_row.at(name);
    s.pair_length = r0.timing.pair_length;
    s.section_length = r0.timing.section_length;
    if (s.section_length) s.midpoint_distance = *s.section_length + s.pair_length;
    const auto& [go, ret] = by.at(name);
    if (!go.empty()) s.going = direction_stats(go);
    if (!ret.empty()) s.returning = direction_stats(ret);
    if (s.going && s.returning) {
      s.e_kg_average = 0.5 * (s.going->e_kg_mean + s.returning->e_kg_mean);
      s.fall_going = (s.returning->e_kg_mean - s.going->e_kg_mean) / (2 * kCoastdownGravity);
      if (s.midpoint_distance) s.grade_going = -*s.fall_going / *s.midpoint_distance;
    }
    a.sections.push_back(std::move(s));
  }
  return a;
}

}  // namespace roughride
