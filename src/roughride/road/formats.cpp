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
#include "roughride/warnings.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/limits.hpp"

namespace roughride {
namespace {


std::string_view trim(std::string_view s) { return text::trim_view(s); }

// Read buffer: 1 MB, or less for a smaller file (a short file needs no
// megabyte to be allocated and cleared).
std::size_t buffer_size(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  return ec ? std::size_t(1 << 20) : std::clamp<std::size_t>(std::size_t(size) + 1, 4096, 1 << 20);
}

// Buffered line reader over a FILE*: hands out string_views into its buffer
// (valid until the next call), so parsing allocates nothing per line.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw InputError(path, 0, "", "cannot open file");
    buf_.resize(buffer_size(path));
  }
  ~LineReader() {
    if (file_) std::fclose(file_);
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool next(std::string_view& line) {
    for (;;) {
      const char* start = buf_.data() + pos_;
      const void* nl = std::memchr(start, '\n', end_ - pos_);
      if (nl) {
        const std::size_t len = std::size_t(static_cast<const char*>(nl) - start);
        line = std::string_view(start, len);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos_ += len + 1;
        ++line_;
        return true;
      }
      if (eof_) {
        if (pos_ == end_) return false;
        line = std::string_view(start, end_ - pos_);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos_ = end_;
        ++line_;
        return true;
      }
      // Move the partial line to the front and refill (grow for huge lines).
      const std::size_t rest = end_ - pos_;
      std::memmove(buf_.data(), start, rest);
      pos_ = 0;
      end_ = rest;
      if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);
      const std::size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - end_, file_);
      end_ += got;
      if (got == 0) eof_ = true;
    }
  }
  int line_number() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0;
  bool eof_ = false;
  int line_ = 0;
};

// Upper bound of the number of data rows: lines in the file. A fast first
// pass so the track vectors can be reserved exactly once (growth by doubling
// would transiently hold up to three times the samples).
std::size_t count_lines(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, "", "cannot open file");
  std::vector<char> buf(buffer_size(path));
  std::size_t lines = 0, got = 0;
  char last = '\n';
  while ((got = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
    lines += std::size_t(std::count(buf.data(), buf.data() + got, '\n'));
    last = buf[got - 1];
  }
  std::fclose(f);
  return lines + (last != '\n' ? 1 : 0);
}

using text::parse_double;
using text::split_fields;

double number_or_throw(std::string_view field, const LineReader& in, const std::string& name) {
  double v = 0;
  if (trim(field).empty()) throw InputError(in.path(), in.line_number(), name, "empty value");
  if (!parse_double(field, v))
    throw InputError(in.path(), in.line_number(), name, fmt::format("'{}' is not a number", std::string(trim(field))));
  if (!std::isfinite(v))
    throw InputError(in.path(), in.line_number(), name,
                     fmt::format("'{}' is not a finite number (NaN/inf are not allowed)", std::string(trim(field))));
  return v;
}

// Refuses values beyond the plausibility bounds of limits.hpp (an elevation
// after unit conversion, or a distance): a damaged file or a wrong unit.
double plausible_or_throw(double v, double bound, const LineReader& in, const std::string& name, const char* what) {
  if (!(std::abs(v) <= bound))
    throw InputError(in.path(), in.line_number(), name,
                     fmt::format("{} {:g} m is implausible (|{}| must not exceed {:g} m; see docs/robustness.md)",
                                 what, v, what, bound));
  return v;
}

bool is_comment_or_blank(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

// "z_mm", "z [mm]", "z (mm)", "z mm" -> ("z", "mm"); unit empty when none.
std::pair<std::string, std::string> split_unit(std::string name) {
  name = std::string(trim(name));
  for (const char* open : {"[", "("}) {
    const auto p = name.find(open);
    if (p != std::string::npos) {
      const auto close = name.find_first_of("])", p);
      const std::string unit = name.substr(p + 1, close == std::string::npos ? std::string::npos : close - p - 1);
      return {std::string(trim(name.substr(0, p))), std::string(trim(unit))};
    }
  }
  const auto us = name.find_last_of("_ ");
  if (us != std::string::npos && length_unit_scale(name.substr(us + 1)) > 0)
    return {name.substr(0, us), name.substr(us + 1)};
  return {name, ""};
}

// Feasible-interval test for a uniform grid: x_i lies within tol of
// x0 + i·d for some d iff the intersection of the intervals
// [(x_i − x0 − tol)/i, (x_i − x0 + tol)/i] is non-empty. O(1) memory, so
// regular files are checked without keeping their x column.
struct GridCheck {
  double x0 = 0, d_lo = -std::numeric_limits<double>::infinity(), d_hi = std::numeric_limits<double>::infinity();
  double tol = 0, last = 0, min_inc = std::numeric_limits<double>::infinity(), max_inc = 0;
  std::size_t n = 0;
  bool regular = true;
  void add(double x) {
    if (n == 0) {
      x0 = last = x;
    } else {
      const double inc = x - last;
      min_inc = std::min(min_inc, inc);
      max_inc = std::max(max_inc, inc);
      // Tolerance: 2 % of the first interval, enough for values printed with
      // few decimals, far below anything that would move the IRI.
      if (n == 1) tol = 0.02 * inc;
      const double i = double(n);
      d_lo = std::max(d_lo, (x - x0 - tol) / i);
      d_hi = std::min(d_hi, (x - x0 + tol) / i);
      if (d_lo > d_hi) regular = false;
      last = x;
    }
    ++n;
  }
  double interval() const {
    const double mean = (last - x0) / double(n - 1);
    return (mean >= d_lo && mean <= d_hi) ? mean : 0.5 * (d_lo + d_hi);
  }
};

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
  std::string header_unit;
  RoadProfile road;
  road.source = path;
  int swap_lr = 0;
  GridCheck grid;
  double prev_x = 0;
  while (in.next(line)) {
    if (is_comment_or_blank(line)) continue;
    if (!have_layout) {
      delim = text::detect_delimiter(line, ",;");
      split_fields(line, delim, fields);
      double probe = 0;
      const bool header = !parse_double(fields[0], probe);
      ncol = fields.size();
      if (header) {
        for (auto f : fields) names.emplace_back(trim(f));
      }
      if (ncol < 2 || ncol > 3)
        throw InputError(path, in.line_number(), "",
                         fmt::format("expected 2 or 3 columns (x and one or two tracks), found {}", ncol));
      if (header) {
        std::vector<std::string> base;
        for (std::size_t c = 1; c < ncol; ++c) {
          auto [name, unit] = split_unit(names[c]);
          base.push_back(name);
          if (!unit.empty()) {
            if (length_unit_scale(unit) == 0)
              throw InputError(path, in.line_number(), names[c], fmt::format("unknown unit '{}'", unit));
            if (!header_unit.empty() && header_unit != to_lower(unit))
              throw InputError(path, in.line_number(), names[c], "columns in different units");
            header_unit = to_lower(unit);
          }
        }
        if (ncol == 2) {
          road.track_names = {base[0].empty() ? std::string("z") : base[0]};
        } else {
          road.track_names = {"left", "right"};
          if (to_lower(base[0]) == "right" && to_lower(base[1]) == "left") swap_lr = 1;
        }
      } else {
        names = ncol == 2 ? std::vector<std::string>{"x", "z"} : std::vector<std::string>{"x", "left", "right"};
        road.track_names = ncol == 2 ? std::vector<std::string>{"z"} : std::vector<std::string>{"left", "right"};
      }
      const std::string unit = !options.units.empty() ? to_lower(options.units) : (header_unit.empty() ? "m" : header_unit);
      scale = length_unit_scale(unit);
      if (scale == 0) throw InputError(path, 0, "units", fmt::format("unknown unit '{}' (m, mm, cm, in, ft)", unit));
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
  // A negative or fractional count means "unknown"; a huge one is refused
  // before it is converted to an integer or reserved.
  if (nsamp_d > 0) check_sample_count(nsamp_d * double(nchan), "the declared sample count", path, 2, "samples");
  const long nsamp = nsamp_d > 0 && nsamp_d == std::floor(nsamp_d) ? long(nsamp_d) : -1;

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
  if (!(dx > 0) || !std::isfinite(dx) || !(std::abs(x0) <= kMaxDistance))
    throw InputError(path, 2, "interval",
                     fmt::format("interval {:g} m from {:g} m is implausible (|x| must not exceed {:g} m)", dx, x0,
                                 kMaxDistance));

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
