// CSV / plain-text and ERD profile readers and writers.
#include "roughride/io/text.hpp"
#include "roughride/road/formats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string_view>

#include "roughride/error.hpp"
#include "roughride/road/delimited.hpp"
#include "roughride/warnings.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/limits.hpp"

namespace roughride {
namespace {

using detail::count_lines;
using detail::DelimitedLayout;
using detail::delimited_layout;
using detail::GridCheck;
using detail::is_comment_or_blank;
using detail::LineReader;
using detail::number_or_throw;
using detail::plausible_or_throw;
using text::parse_double;
using text::split_fields;

std::string_view trim(std::string_view s) { return text::trim_view(s); }


// Linear resampling of an irregular profile onto a uniform grid.
RoadProfile resample(const std::vector<double>& x, RoadProfile road, double dx_new) {
  const double x0 = x.front(), x1 = x.back();
  const double count = std::floor((x1 - x0) / dx_new + 1e-9) + 1;
  check_sample_count(count, fmt::format("resampling {:.6g}..{:.6g} m at {:g} m", x0, x1, dx_new), road.source, 0, "x");
  const std::size_t m = std::size_t(count);
  for (auto& z : road.tracks) {
    std::vector<double> out(m);
    std::size_t j = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const double xi = std::min(x1, x0 + double(i) * dx_new);
      while (j + 2 < x.size() && x[j + 1] < xi) ++j;
      const double t = (xi - x[j]) / (x[j + 1] - x[j]);
      out[i] = z[j] + std::clamp(t, 0.0, 1.0) * (z[j + 1] - z[j]);
    }
    z.swap(out);
  }
  road.x0 = x0;
  road.dx = dx_new;
  return road;
}

RoadProfile parse_delimited(const std::string& path, const ProfileReadOptions& options, bool keep_x,
                            std::vector<double>* x_out, bool* irregular) {
  const std::size_t reserve = count_lines(path);
  check_sample_count(double(reserve), "a profile of " + std::to_string(reserve) + " lines", path);
  LineReader in(path);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::vector<std::string> names;
  char delim = 0;
  bool have_layout = false;
  std::size_t ncol = 0;
  double scale = 0;
  RoadProfile road;
  road.source = path;
  int swap_lr = 0;
  GridCheck grid;
  double prev_x = 0;
  while (in.next(line)) {
    if (is_comment_or_blank(line)) continue;
    if (!have_layout) {
      const DelimitedLayout layout = delimited_layout(line, path, in.line_number(), options);
      delim = layout.delimiter;
      ncol = layout.columns;
      names = layout.names;
      road.track_names = layout.track_names;
      scale = layout.scale;
      swap_lr = layout.swap_left_right;
      const bool header = layout.header;
      road.tracks.assign(ncol - 1, std::vector<double>());
      for (auto& t : road.tracks) t.reserve(reserve);
      if (keep_x && x_out) x_out->reserve(reserve);
      have_layout = true;
      if (header) continue;
    }
    split_fields(line, delim, fields);
    if (fields.size() != ncol) {
      const std::string field = fields.size() < ncol ? names[fields.size()] : "";
      throw InputError(path, in.line_number(), field,
                       fmt::format("expected {} columns, found {}{}", ncol, fields.size(),
                                   fields.size() < ncol ? " (missing column)" : ""));
    }
    const double x = plausible_or_throw(number_or_throw(fields[0], in, names[0]), kMaxDistance, in, names[0], "x");
    if (grid.n > 0 && !(x > prev_x))
      throw InputError(path, in.line_number(), names[0],
                       fmt::format("distance {} is not greater than the previous {} (x must increase)", x, prev_x));
    for (std::size_t c = 1; c < ncol; ++c) {
      const double z = plausible_or_throw(number_or_throw(fields[c], in, names[c]) * scale, kMaxElevation, in, names[c], "z");
      road.tracks[(c - 1) ^ std::size_t(swap_lr)].push_back(z);
    }
    grid.add(x);
    if (!grid.regular && !keep_x) {
      if (options.strict)
        throw InputError(path, in.line_number(), names[0],
                         fmt::format("irregular spacing at x = {} (intervals {}–{:.6g} m); without --strict it is resampled",
                                     x, grid.min_inc, grid.max_inc));
      *irregular = true;
      return road;  // caller re-reads keeping x
    }
    if (keep_x && x_out) x_out->push_back(x);
    prev_x = x;
  }
  if (grid.n < 2) throw InputError(path, 0, "", fmt::format("a profile needs at least 2 samples, found {}", grid.n));
  road.x0 = grid.x0;
  road.dx = grid.interval();
  if (x_out && keep_x) *irregular = !grid.regular;
  return road;
}

std::vector<std::string> split_erd_values(std::string_view rest) {
  std::vector<std::string> out;
  if (rest.find(',') != std::string_view::npos) {
    std::vector<std::string_view> f;
    split_fields(rest, ',', f);
    for (auto v : f) out.emplace_back(trim(v));
    return out;
  }
  // Fixed 8-character fields (ERD's column layout): names may contain blanks.
  for (std::size_t p = 0; p < rest.size(); p += 8) out.emplace_back(trim(rest.substr(p, 8)));
  while (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

// Writes through a memory buffer flushed in large chunks: fmt is far faster
// than iostream formatting for tens of millions of numbers.
class ChunkWriter {
 public:
  explicit ChunkWriter(std::ostream& os) : os_(os) {}
  ~ChunkWriter() { flush(); }
  fmt::memory_buffer& buf() { return buf_; }
  void maybe_flush() {
    if (buf_.size() > (1 << 20)) flush();
  }
  void flush() {
    os_.write(buf_.data(), std::streamsize(buf_.size()));
    buf_.clear();
  }

 private:
  std::ostream& os_;
  fmt::memory_buffer buf_;
};

double output_scale(const std::string& units) {
  const double s = length_unit_scale(units);
  if (s == 0) throw InputError("", 0, "units", fmt::format("unknown output unit '{}' (m or mm)", units));
  return 1.0 / s;
}

void check_writable(const RoadProfile& road) {
  if (road.tracks.empty() || road.samples() < 1) throw InputError(road.source, 0, "", "empty profile");
  for (const auto& t : road.tracks)
    if (t.size() != road.samples()) throw InputError(road.source, 0, "tracks", "tracks of different lengths");
}

void write_rows(const RoadProfile& road, std::ostream& os, double scale, char sep) {
  ChunkWriter w(os);
  const std::size_t n = road.samples();
  for (std::size_t i = 0; i < n; ++i) {
    fmt::format_to(std::back_inserter(w.buf()), "{:.6f}", road.x0 + double(i) * road.dx);
    for (const auto& t : road.tracks) {
      w.buf().push_back(sep);
      // Shortest round-trip form: exact when read back, identical on every machine.
      fmt::format_to(std::back_inserter(w.buf()), "{}", scale == 1.0 ? t[i] : t[i] * scale);
    }
    w.buf().push_back('\n');
    w.maybe_flush();
  }
}

std::string ends_lower(const std::string& path) {
  const auto dot = path.find_last_of('.');
  return dot == std::string::npos ? "" : to_lower(path.substr(dot));
}

}  // namespace

double length_unit_scale(const std::string& unit) {
  const std::string u = to_lower(std::string(trim(unit)));
  if (u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres") return 1.0;
  if (u == "mm" || u == "millimeter" || u == "millimeters" || u == "millimetre" || u == "millimetres") return 1e-3;
  if (u == "cm") return 1e-2;
  if (u == "um" || u == "µm" || u == "micron" || u == "microns") return 1e-6;
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  if (u == "ft" || u == "feet" || u == "foot") return 0.3048;
  if (u == "mils" || u == "mil") return 2.54e-5;
  return 0.0;
}

RoadProfile read_csv_profile(const std::string& path, const ProfileReadOptions& options) {
  bool irregular = false;
  RoadProfile road = parse_delimited(path, options, false, nullptr, &irregular);
  if (!irregular) return road;
  // Second pass keeping x: only irregular files pay for it.
  road = RoadProfile();
  std::vector<double> x;
  road = parse_delimited(path, options, true, &x, &irregular);
  double mn = std::numeric_limits<double>::infinity(), mx = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    mn = std::min(mn, x[i] - x[i - 1]);
    mx = std::max(mx, x[i] - x[i - 1]);
  }
  const double dx_new = options.resample_dx > 0 ? options.resample_dx : (x.back() - x.front()) / double(x.size() - 1);
  warn(fmt::format(
      "{}: irregular spacing (intervals {:.4g}–{:.4g} m); resampled to a uniform {:.6g} m by "
      "linear interpolation (--strict refuses such files)",
      path, mn, mx, dx_new));
  return resample(x, std::move(road), dx_new);
}

RoadProfile read_erd_profile(const std::string& path, const ProfileReadOptions& options) {
  LineReader in(path);
  std::string_view line;
  if (!in.next(line) || trim(line).substr(0, 9) != "ERDFILEV2")
    throw InputError(path, 1, "", "not an ERD file: line 1 must be ERDFILEV2.00");
  if (!in.next(line)) throw InputError(path, 2, "", "missing ERD line 2 (channels, samples, …, interval)");
  std::vector<std::string_view> f;
  std::string l2(line);
  for (char& c : l2)
    if (c == '\t') c = ' ';
  split_fields(l2, l2.find(',') != std::string::npos ? ',' : 0, f);
  while (!f.empty() && trim(f.back()).empty()) f.pop_back();
  if (f.size() < 6)
    throw InputError(path, 2, "", fmt::format("ERD line 2 needs at least 6 fields (channels, samples, …, interval), found {}", f.size()));
  const double nchan_d = number_or_throw(f[0], in, "channels");
  const double nsamp_d = number_or_throw(f[1], in, "samples");
  double dx = number_or_throw(f[5], in, "interval");
  if (nchan_d < 1 || nchan_d != std::floor(nchan_d) || nchan_d > 1000)
    throw InputError(path, 2, "channels", fmt::format("'{}' is not a channel count", nchan_d));
  if (!(dx > 0)) throw InputError(path, 2, "interval", "sample interval (field 6) must be positive");
  const std::size_t nchan = std::size_t(nchan_d);
  // 0 means "not stated"; a negative or fractional count is a damaged
  // header, and a huge one is refused before it is converted or reserved.
  if (!(nsamp_d >= 0) || nsamp_d != std::floor(nsamp_d))
    throw InputError(path, 2, "samples",
                     fmt::format("'{}' is not a sample count (a whole number; 0 when not stated)", trim(f[1])));
  if (nsamp_d > 0) check_sample_count(nsamp_d * double(nchan), "the declared sample count", path, 2, "samples");
  const long nsamp = nsamp_d > 0 ? long(nsamp_d) : -1;

  std::vector<std::string> units, labels;
  int units_line = 0;
  double x0 = 0, xscale = 1.0;
  std::string title;
  bool end_seen = false;
  while (in.next(line)) {
    const std::string key = to_lower(std::string(trim(line.substr(0, std::min<std::size_t>(8, line.size())))));
    const std::string_view rest = line.size() > 8 ? line.substr(8) : std::string_view();
    if (key == "end") {
      end_seen = true;
      break;
    }
    if (key == "unitsnam") {
      units = split_erd_values(rest);
      units_line = in.line_number();
    } else if (key == "labels" || (key == "names" && labels.empty()) || (key == "shortnam" && labels.empty())) {
      labels = split_erd_values(rest);
    } else if (key == "title") {
      title = std::string(trim(rest));
    } else if (key == "xunits") {
      const std::string xu(trim(rest));
      xscale = length_unit_scale(xu);
      if (xscale == 0) throw InputError(path, in.line_number(), "XUNITS", fmt::format("unknown distance unit '{}'", xu));
    } else if (key == "xstart") {
      x0 = number_or_throw(rest, in, "XSTART");
    }
  }
  if (!end_seen) throw InputError(path, in.line_number(), "END", "ERD header has no END line");
  dx *= xscale;
  x0 *= xscale;
  if (!(dx > 0) || !(dx <= kMaxSampleInterval) || !(std::abs(x0) <= kMaxDistance))
    throw InputError(path, 2, "interval",
                     fmt::format("interval {:g} m from {:g} m is implausible (an interval is at most {:g} m, and "
                                 "|x| must not exceed {:g} m)", dx, x0, kMaxSampleInterval, kMaxDistance));
  // The road the header declares must fit the same bound as its start.
  if (nsamp > 0 && !(std::abs(x0 + dx * double(nsamp - 1)) <= kMaxDistance))
    throw InputError(path, 2, "samples",
                     fmt::format("{} samples at {:g} m from {:g} m end beyond {:g} m", nsamp, dx, x0, kMaxDistance));

  // Which channels become tracks.
  std::vector<std::size_t> keep;
  std::vector<std::string> names;
  if (nchan == 1) {
    keep = {0};
    names = {"z"};
  } else {
    int li = -1, ri = -1;
    for (std::size_t c = 0; c < labels.size() && c < nchan; ++c) {
      const std::string lab = to_lower(labels[c]);
      if (li < 0 && lab.find("left") != std::string::npos) li = int(c);
      else if (ri < 0 && lab.find("right") != std::string::npos) ri = int(c);
    }
    if (li < 0 || ri < 0) {
      li = 0;
      ri = 1;
    }
    keep = {std::size_t(li), std::size_t(ri)};
    names = {"left", "right"};
    if (nchan > 2)
      warn(fmt::format("{}: {} channels; using channel {} as left and {} as right", path,
                               nchan, li + 1, ri + 1));
  }
  std::vector<double> scale(nchan, 1.0);
  for (std::size_t c = 0; c < nchan; ++c) {
    std::string u = c < units.size() ? units[c] : (units.empty() ? "" : units.back());
    if (u.empty()) {
      u = options.units.empty() ? "m" : options.units;
      if (units.empty() && options.units.empty() && c == 0)
        warn(fmt::format("{}: no UNITSNAM line; elevations taken as m", path));
    }
    scale[c] = length_unit_scale(u);
    if (scale[c] == 0) throw InputError(path, units_line, "UNITSNAM", fmt::format("unknown unit '{}'", u));
  }

  RoadProfile road;
  road.source = path;
  road.x0 = x0;
  road.dx = dx;
  road.track_names = names;
  road.tracks.assign(keep.size(), std::vector<double>());
  if (nsamp > 0) {
    // Reserve what the header declares, but no more than the file can hold
    // (every value takes at least two bytes), so a lying header costs nothing.
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    const std::size_t fits = ec ? 0 : std::size_t(bytes / (2 * nchan)) + 1;
    for (auto& t : road.tracks) t.reserve(std::min(std::size_t(nsamp), fits));
  }
  std::vector<std::string> channel_names(nchan);
  for (std::size_t c = 0; c < nchan; ++c)
    channel_names[c] = c < labels.size() && !labels[c].empty() ? labels[c] : fmt::format("channel {}", c + 1);
  std::size_t value_index = 0;
  std::vector<std::string_view> vals;
  while (in.next(line)) {
    if (trim(line).empty()) continue;
    split_fields(line, line.find(',') != std::string_view::npos ? ',' : 0, vals);
    if (!vals.empty() && trim(vals.back()).empty() && line.find(',') != std::string_view::npos) vals.pop_back();
    for (auto v : vals) {
      const std::size_t c = value_index % nchan;
      const double z =
          plausible_or_throw(number_or_throw(v, in, channel_names[c]) * scale[c], kMaxElevation, in, channel_names[c], "z");
      for (std::size_t k = 0; k < keep.size(); ++k)
        if (keep[k] == c) road.tracks[k].push_back(z);
      ++value_index;
    }
  }
  if (value_index % nchan != 0)
    throw InputError(path, in.line_number(), "",
                     fmt::format("mismatched track lengths: {} values do not fill whole records of {} channels", value_index, nchan));
  const std::size_t samples = value_index / nchan;
  if (nsamp > 0 && samples != std::size_t(nsamp))
    throw InputError(path, 2, "samples",
                     fmt::format("header declares {} samples per channel, the data holds {}", nsamp, samples));
  if (samples < 2) throw InputError(path, 0, "", fmt::format("a profile needs at least 2 samples, found {}", samples));
  if (!(std::abs(x0 + dx * double(samples - 1)) <= kMaxDistance))
    throw InputError(path, 2, "interval",
                     fmt::format("{} samples at {:g} m from {:g} m end beyond {:g} m", samples, dx, x0, kMaxDistance));
  return road;
}

void write_csv_profile(const RoadProfile& road, const std::string& path, const std::string& units) {
  check_writable(road);
  const double scale = output_scale(units);
  AtomicOutputFile out(path);
  std::string suffix;  // the unit after each column name, when not m
  if (scale != 1.0) suffix.append(1, '_').append(to_lower(units));
  out.stream() << "x";
  for (const auto& name : road.track_names) out.stream() << "," << name << suffix;
  out.stream() << "\n";
  write_rows(road, out.stream(), scale, ',');
  out.commit();
}

void write_text_profile(const RoadProfile& road, const std::string& path, const std::string& units) {
  check_writable(road);
  const double scale = output_scale(units);
  // Plain text has no header to carry the unit: say how to read it back.
  if (scale != 1.0)
    warn(fmt::format("{} holds elevations in {} without a header; read it back with --units {}", path, units, units));
  AtomicOutputFile out(path);
  write_rows(road, out.stream(), scale, ' ');
  out.commit();
}

void write_erd_profile(const RoadProfile& road, const std::string& path, const std::string& units,
                       const std::string& title) {
  check_writable(road);
  const double scale = output_scale(units);
  AtomicOutputFile out(path);
  auto& os = out.stream();
  const std::size_t nchan = road.tracks.size();
  // Line 2 mirrors the layout of LTPP's ERD files: channels, samples, -1, 1, 5,
  // interval, -1 (fields 3–5 and 7 are format flags readers ignore).
  os << "ERDFILEV2.00\n";
  os << fmt::format("{}, {}, -1, 1, 5, {}, -1,\n", nchan, road.samples(), road.dx);
  os << fmt::format("{:<8}{}\n", "TITLE", title.empty() ? road.source : title);
  os << fmt::format("{:<8}", "UNITSNAM");
  for (std::size_t c = 0; c < nchan; ++c) os << fmt::format("{:<8}", to_lower(units));
  os << "\n" << fmt::format("{:<8}", "LABELS");
  for (const auto& name : road.track_names) {
    std::string lab = name;
    if (!lab.empty()) lab[0] = char(std::toupper(static_cast<unsigned char>(lab[0])));
    os << fmt::format("{:<8}", lab.substr(0, 8));
  }
  os << "\n" << fmt::format("{:<8}m\n", "XUNITS");
  if (road.x0 != 0.0) os << fmt::format("{:<8}{}\n", "XSTART", road.x0);
  os << "END\n";
  {
    ChunkWriter w(os);
    for (std::size_t i = 0; i < road.samples(); ++i) {
      for (std::size_t c = 0; c < nchan; ++c) {
        if (c) w.buf().push_back(' ');
        const double v = road.tracks[c][i];
        fmt::format_to(std::back_inserter(w.buf()), "{}", scale == 1.0 ? v : v * scale);
      }
      w.buf().push_back('\n');
      w.maybe_flush();
    }
  }
  out.commit();
}

void write_profile(const RoadProfile& road, const std::string& path, const std::string& units) {
  const std::string ext = ends_lower(path);
  if (ext == ".erd") return write_erd_profile(road, path, units);
  if (ext == ".txt" || ext == ".dat") return write_text_profile(road, path, units);
  if (ext == ".crg") throw InputError(path, 0, "", "writing OpenCRG is not supported (use .csv, .erd or .txt)");
  write_csv_profile(road, path, units);
}

}  // namespace roughride
