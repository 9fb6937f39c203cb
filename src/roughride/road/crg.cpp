// ASAM OpenCRG reader: header sections, text or binary grid,
// longitudinal profiles at given lateral offsets.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>

#include "roughride/io/text.hpp"
#include "roughride/error.hpp"
#include "roughride/warnings.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/limits.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/io/spec.hpp"

namespace roughride {
namespace {

// Text before an inline comment ('!').
std::string strip_comment(const std::string& s) {
  const auto p = s.find('!');
  return trim(p == std::string::npos ? s : s.substr(0, p));
}

enum class Role { section, u, phi, slope, bank, x, y, other };

struct Channel {
  Role role = Role::other;
  double v = 0;       // section: lateral position (m) or index (1-based) before conversion
  bool by_index = false;
};

struct Header {
  double u_start = 0, u_end = std::numeric_limits<double>::quiet_NaN(), u_inc = 0.01;
  double v_right = std::numeric_limits<double>::quiet_NaN(), v_left = std::numeric_limits<double>::quiet_NaN();
  double v_inc = 0.01;
  double phi_start = 0, phi_end = std::numeric_limits<double>::quiet_NaN();
  double slope_start = 0, bank_start = 0, z_start = 0;
  // The include tree read so far (a budget over every file, not only the depth).
  std::size_t files_read = 0, bytes_read = 0;
  bool has_phi_end = false;
  std::string format;  // e.g. LRFI
  std::vector<Channel> channels;
};

double read_be(const unsigned char* p, bool dbl) {
  if (dbl) {
    std::uint64_t b = 0;
    for (int i = 0; i < 8; ++i) b = (b << 8) | p[i];
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  std::uint32_t b = 0;
  for (int i = 0; i < 4; ++i) b = (b << 8) | p[i];
  float v;
  std::memcpy(&v, &b, 4);
  return double(v);
}

// A text field of the CRG payload: a number, or NaN for "*missing*" and
// anything else that is not numeric ("**unused**" is 0, as the C API reads it).
double text_field(const std::string& f) {
  const std::string t = trim(f);
  if (t == "**unused**") return 0.0;
  if (t.empty() || t.find_first_not_of("0123456789+-.eEdD") != std::string::npos)
    return std::numeric_limits<double>::quiet_NaN();
  std::string s = t;
  for (char& c : s)
    if (c == 'd' || c == 'D') c = 'e';
  try {
    return parse_number(s, "z");
  } catch (const InputError&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

// More channels than any CRG grid of a road needs: bounds the record buffer.
constexpr std::size_t kMaxChannels = 100000;
// Profiles taken from one grid: one per tyre position of the largest vehicle, with room.
constexpr std::size_t kMaxCrgProfiles = 64;

// The data block of a CRG file: the bytes after the "$$$$" line of the file
// that holds it (the file itself, or one it includes).
struct Payload {
  std::string path;  // file the data come from, for messages
  std::string data;  // the whole of that file
  std::size_t pos = 0;
  int lineno = 0;  // line of the "$$$$" end of header
  bool found = false;
};

std::string read_whole_file(const std::string& path) {
  TextFileRule rule;
  rule.what = "OpenCRG file";
  return read_text_file(path, rule);
}

constexpr int kMaxIncludeDepth = 8;
constexpr std::size_t kMaxIncludedFiles = 64;

// The next line of `data` from `pos` (its CR LF or LF taken off), counting
// lines in `lineno`; false at the end.
bool next_line(const std::string& data, std::size_t& pos, int& lineno, std::string& line) {
  if (pos >= data.size()) return false;
  std::size_t nl = data.find('\n', pos);
  if (nl == std::string::npos) nl = data.size();
  line.assign(data, pos, nl - pos);
  pos = nl + 1;
  ++lineno;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

// Reads the header sections of `path` into h; $ROAD_CRG_FILE sections name
// further files (relative to the including file) whose sections and data are
// read in their place.
void read_header(const std::string& path, Header& h, Payload& payload, int depth) {
  std::string data = read_whole_file(path);
  h.bytes_read += data.size();
  if (h.bytes_read > kMaxTableFileBytes)
    throw InputError(path, 0, "$ROAD_CRG_FILE",
                     fmt::format("the file and its includes hold more than {} MiB in all", kMaxTableFileBytes >> 20));
  std::string section;
  std::size_t pos = 0;
  int lineno = 0;
  std::string line;
  while (next_line(data, pos, lineno, line)) {
    if (line.rfind("$$", 0) == 0) {
      if (payload.found)
        throw InputError(path, lineno, "$$$$",
                         fmt::format("a second data block (the first is in {})", payload.path));
      payload.path = path;
      payload.pos = std::min(pos, data.size());
      payload.lineno = lineno;
      payload.data = std::move(data);
      payload.found = true;
      return;
    }
    if (!line.empty() && line[0] == '$') {
      const std::string kw = to_lower(strip_comment(line.substr(1)));
      section = kw;  // "" closes the section
      continue;
    }
    if (section == "ct" || section.empty()) continue;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '*') continue;
    if (section == "road_crg_file") {
      std::string name = strip_comment(t);
      if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
      if (name.empty()) continue;
      std::filesystem::path inc(name);
      if (inc.is_relative()) inc = std::filesystem::path(path).parent_path() / inc;
      if (const std::string why = not_a_regular_file(inc.string()); !why.empty())
        throw InputError(path, lineno, "$ROAD_CRG_FILE",
                         fmt::format("included file {} is {} (looked for {})", excerpt(name), why, inc.string()));
      if (depth >= kMaxIncludeDepth)
        throw InputError(path, lineno, "$ROAD_CRG_FILE",
                         fmt::format("includes nested deeper than {} files (a file including itself?)", kMaxIncludeDepth));
      // A budget over the whole tree, not only its depth: nine levels of ten
      // includes each would otherwise read 10⁸ files.
      if (++h.files_read > kMaxIncludedFiles)
        throw InputError(path, lineno, "$ROAD_CRG_FILE",
                         fmt::format("more than {} included files in all: an include tree this large is damaged or "
                                     "hostile", kMaxIncludedFiles));
      read_header(inc.string(), h, payload, depth + 1);
      continue;
    }
    if (section == "road_crg") {
      const auto eq = t.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = to_lower(trim(t.substr(0, eq)));
      const std::string val = strip_comment(t.substr(eq + 1));
      auto num = [&]() { return parse_number(val, key, path, lineno); };
      if (key == "reference_line_start_u") h.u_start = num();
      else if (key == "reference_line_end_u") h.u_end = num();
      else if (key == "reference_line_increment") h.u_inc = num();
      else if (key == "long_section_v_right") h.v_right = num();
      else if (key == "long_section_v_left") h.v_left = num();
      else if (key == "long_section_v_increment") h.v_inc = num();
      else if (key == "reference_line_start_phi") h.phi_start = num();
      else if (key == "reference_line_end_phi") { h.phi_end = num(); h.has_phi_end = true; }
      else if (key == "reference_line_start_s") h.slope_start = num();
      else if (key == "reference_line_start_b") h.bank_start = num();
      else if (key == "reference_line_start_z") h.z_start = num();
    } else if (section == "kd_definition") {
      if (t.rfind("#:", 0) == 0) {
        if (!h.format.empty())
          throw InputError(path, lineno, "#:",
                           fmt::format("a second data format line ('{}' after '#:{}')", t, h.format));
        h.format = t.substr(2, 4);
      } else if (t.rfind("D:", 0) == 0 || t.rfind("d:", 0) == 0) {
        const std::string def = to_lower(strip_comment(t.substr(2)));
        const auto comma = def.find(',');
        const std::string what = trim(def.substr(0, comma));
        Channel ch;
        if (what.rfind("long section", 0) == 0) {
          ch.role = Role::section;
          std::string rest = trim(what.substr(12));
          const auto eq = rest.find('=');
          if (rest.rfind("at v", 0) == 0 && eq != std::string::npos) {
            ch.v = parse_number(trim(rest.substr(eq + 1)), "long section", path, lineno);
          } else {
            ch.by_index = true;
            ch.v = parse_number(rest, "long section", path, lineno);
          }
          const std::string unit = comma == std::string::npos ? "" : trim(def.substr(comma + 1));
          if (unit != "m") throw InputError(path, lineno, "long section", fmt::format("unit '{}' (expected m)", unit));
        } else if (what.rfind("reference line", 0) == 0) {
          const std::string r = trim(what.substr(14));
          ch.role = r == "u" ? Role::u : r == "phi" ? Role::phi : r == "slope" ? Role::slope
                  : r == "banking" ? Role::bank : r == "x" ? Role::x : r == "y" ? Role::y : Role::other;
        }
        if (h.channels.size() >= kMaxChannels)
          throw InputError(path, lineno, "D:", fmt::format("more than {} channels", kMaxChannels));
        h.channels.push_back(ch);
      }
    }
  }
}

// What each record of the payload becomes: its cross-section's elevations
// interpolated at the tracks' lateral offsets, on the reference line's
// height, slope and banking, every value checked; u along the reference
// line when the file gives it.
class CrgRecords {
 public:
  CrgRecords(const Header& h, const std::string& dpath, const std::vector<std::size_t>& cs,
             const std::vector<double>& offsets, const std::vector<std::size_t>& lo_index,
             const std::vector<double>& frac, int ch_u, int ch_slope, int ch_bank, RoadProfile& road)
      : h_(h), dpath_(dpath), cs_(cs), offsets_(offsets), lo_index_(lo_index), frac_(frac), ch_u_(ch_u),
        ch_slope_(ch_slope), ch_bank_(ch_bank), road_(road), zref_(h.z_start), rec(h.channels.size()) {}

  // The record in `rec` (one value per channel) onto the road's tracks.
  void take() {
    // Elevation cells: NaN is a missing cell; anything else must be finite
    // and plausible (binary garbage reads as ±1e38).
    for (std::size_t c : cs_)
      if (!std::isnan(rec[c]) && !(std::abs(rec[c]) <= kMaxElevation))
        refuse("z", fmt::format("elevation {:g} m is implausible (|z| must not exceed {:g} m; damaged file?)", rec[c],
                                kMaxElevation));
    if (ch_u_ >= 0) {
      const double u = reference(ch_u_, 0.0, "u", kMaxDistance);
      if (!u_values_.empty() && !(u > u_values_.back())) refuse("reference line u", "u does not increase");
      u_values_.push_back(u);
    }
    const double slope = reference(ch_slope_, h_.slope_start, "slope", 10.0);
    const double bank = reference(ch_bank_, h_.bank_start, "banking", 10.0);
    if (nrec_ > 0) zref_ += slope * h_.u_inc;
    for (std::size_t t = 0; t < offsets_.size(); ++t) {
      const double a = value_at(lo_index_[t]), b = value_at(lo_index_[t] + 1);
      const double z = a + frac_[t] * (b - a) + zref_ + bank * offsets_[t];
      if (!(std::abs(z) <= kMaxElevation))
        refuse("z", fmt::format("elevation {:g} m (with the reference line's slope and banking) is implausible", z));
      road_.tracks[t].push_back(z);
    }
    ++nrec_;
  }
  std::size_t count() const { return nrec_; }
  const std::vector<double>& u() const { return u_values_; }
  const std::string& source() const { return dpath_; }

 private:
  [[noreturn]] void refuse(const std::string& field, const std::string& what) const {
    throw InputError(dpath_, where, field, fmt::format("record {}: {}", nrec_ + 1, what));
  }
  // NaN cells take the nearest valid value in the same cross-section
  // (OpenCRG's default "keep last" extrapolation).
  double value_at(std::size_t k) const {
    const double z = rec[cs_[k]];
    if (!std::isnan(z)) return z;
    for (std::size_t d = 1; d < cs_.size(); ++d) {
      if (k >= d && !std::isnan(rec[cs_[k - d]])) return rec[cs_[k - d]];
      if (k + d < cs_.size() && !std::isnan(rec[cs_[k + d]])) return rec[cs_[k + d]];
    }
    throw InputError(dpath_, where, "z", fmt::format("cross-section {} has no valid elevation", nrec_ + 1));
  }
  // A reference-line value (u, slope, banking) has no neighbour to stand in
  // for it: missing or non-finite is an error, not a NaN verdict.
  double reference(int ch, double fallback, const char* name, double bound) const {
    if (ch < 0) return fallback;
    const double v = rec[std::size_t(ch)];
    if (!std::isfinite(v)) refuse(std::string("reference line ") + name, fmt::format("{} is missing or not finite", name));
    if (!(std::abs(v) <= bound)) refuse(std::string("reference line ") + name, fmt::format("{} {:g} is implausible", name, v));
    return v;
  }

  const Header& h_;
  const std::string& dpath_;
  const std::vector<std::size_t>& cs_;
  const std::vector<double>& offsets_;
  const std::vector<std::size_t>& lo_index_;
  const std::vector<double>& frac_;
  int ch_u_, ch_slope_, ch_bank_;
  RoadProfile& road_;
  double zref_;
  std::size_t nrec_ = 0;
  std::vector<double> u_values_;

 public:
  std::vector<double> rec;  // the record being read, one value per channel
  int where = 0;            // its line (text payloads), for messages
};

// A text payload (#:KRFI, #:LRFD, …): fixed-width fields of 10 (single) or
// 20 (double) characters; long records start on a new line.
void read_text_payload(const std::string& data, std::size_t pos, int lineno, bool is_double, bool is_long,
                       CrgRecords& records) {
  const std::string& dpath = records.source();
  const std::size_t nch = records.rec.size();
  std::vector<double>& rec = records.rec;
  const std::size_t width = is_double ? 20 : 10;
  std::size_t k = 0;  // fields of the current record
  std::string line;
  while (next_line(data, pos, lineno, line)) {
    records.where = lineno;
    if (trim(line).empty()) continue;
    for (std::size_t p = 0; p < line.size(); p += width) {
      const std::string f = line.substr(p, width);
      if (trim(f).empty() && p + width >= line.size()) break;
      rec[k] = text_field(f);
      if (std::isnan(rec[k]) && trim(f).rfind('*', 0) != 0)
        throw InputError(dpath, lineno, "", fmt::format("{} (column {}) is not a number", excerpt(trim(f)), p + 1));
      if (++k == nch) {
        records.take();
        k = 0;
        if (is_long) break;  // long records start on a new line
      }
    }
  }
  if (k != 0)
    throw InputError(dpath, lineno, "",
                     fmt::format("mismatched track lengths: the last record has {} of {} values", k, nch));
}

// A binary payload: a sequence of 80-byte card images of big-endian words;
// long (L) records are padded to whole cards, short (K) ones run on and
// only the last card is padded.
void read_binary_payload(const std::string& data, std::size_t pos, int lineno, bool is_double, bool is_long,
                         int ch_u, const Header& h, CrgRecords& records) {
  const std::string& dpath = records.source();
  const std::size_t nch = records.rec.size();
  const std::size_t word = is_double ? 8 : 4;
  std::size_t recsize = word * nch;
  if (is_long && recsize % 80) recsize = (recsize / 80 + 1) * 80;
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const std::size_t size = data.size() - std::min(pos, data.size());
  if (size % 80 != 0)
    throw InputError(dpath, lineno, "$$$$",
                     fmt::format("the binary payload of {} bytes is not a whole number of 80-byte records: the "
                                 "file is damaged (bytes lost in transfer, e.g. a CR LF to LF conversion)",
                                 size));
  std::size_t avail = size / recsize;
  if (!std::isnan(h.u_end) && ch_u < 0) {
    // The header says how many records there are: the rest is padding.
    const double declared = std::floor((h.u_end - h.u_start) / h.u_inc + 0.5) + 1;
    if (declared >= 1 && declared <= double(avail)) avail = std::size_t(declared);
  }
  if (size - avail * recsize >= std::max<std::size_t>(80, recsize))
    throw InputError(dpath, lineno, "$$$$",
                     fmt::format("the binary payload holds {} bytes after its {} records of {} bytes: more than "
                                 "the padding of one record",
                                 size - avail * recsize, avail, recsize));
  for (std::size_t r = 0; r < avail; ++r) {
    for (std::size_t c = 0; c < nch; ++c) records.rec[c] = read_be(bytes + pos + r * recsize + c * word, is_double);
    records.take();
  }
}

}  // namespace

RoadProfile read_crg_profile(const std::string& path, const ProfileReadOptions& options) {
  Header h;
  Payload payload;
  read_header(path, h, payload, 0);
  if (!payload.found) throw InputError(path, 0, "$$$$", "no end of header ($$$$) found");
  const std::string& data = payload.data;
  const std::string& dpath = payload.path;
  std::size_t pos = payload.pos;
  int lineno = payload.lineno;
  if (h.format.size() != 4) throw InputError(path, 0, "#:", "no data format (#:LRFI, #:KRBI, …) in $KD_Definition");
  if (!(h.u_inc > 0)) throw InputError(path, 0, "REFERENCE_LINE_INCREMENT", "must be positive");
  const bool is_long = h.format.find('L') != std::string::npos;
  const bool is_double = h.format.find('D') != std::string::npos;
  const bool is_text = h.format.find('F') != std::string::npos;
  const std::size_t nch = h.channels.size();

  // Lateral positions of the long sections.
  std::vector<std::size_t> sec;  // channel indices of long sections
  bool any_index = false, any_pos = false;
  for (std::size_t c = 0; c < nch; ++c)
    if (h.channels[c].role == Role::section) {
      sec.push_back(c);
      (h.channels[c].by_index ? any_index : any_pos) = true;
    }
  if (sec.size() < 2) throw InputError(path, 0, "D:long section", "at least two long sections are needed");
  if (any_index && any_pos) throw InputError(path, 0, "D:long section", "mixes 'at v =' and indexed long sections");
  std::vector<double> v(sec.size());
  if (any_index) {
    // Indexed sections: v = v_right + (N − 1)·v_increment; without
    // LONG_SECTION_V_RIGHT the grid is centred on the reference line.
    const double vr = std::isnan(h.v_right) ? -0.5 * double(sec.size() - 1) * h.v_inc : h.v_right;
    for (std::size_t k = 0; k < sec.size(); ++k) v[k] = vr + (h.channels[sec[k]].v - 1.0) * h.v_inc;
  } else {
    for (std::size_t k = 0; k < sec.size(); ++k) v[k] = h.channels[sec[k]].v;
  }
  // Sort sections by v (right = smallest v).
  std::vector<std::size_t> order(sec.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> vs;
  std::vector<std::size_t> cs;
  for (std::size_t k : order) {
    vs.push_back(v[k]);
    cs.push_back(sec[k]);
  }
  for (std::size_t k = 1; k < vs.size(); ++k)
    if (!(vs[k] > vs[k - 1])) throw InputError(path, 0, "D:long section", "two long sections at the same v");

  std::vector<double> offsets = options.lateral_offsets;
  if (offsets.empty()) {
    if (options.tracks == 2)
      offsets = {0.5 * options.track_width, -0.5 * options.track_width};
    else
      offsets = {0.0};
  }
  if (offsets.size() > kMaxCrgProfiles)
    throw InputError(path, 0, "offsets", fmt::format("at most {} lateral offsets", kMaxCrgProfiles));
  // Tracks are labelled by their side, not by the order given: v is positive
  // to the left, so the larger offset is the left track (and with more than
  // two, left to right).
  std::sort(offsets.begin(), offsets.end(), std::greater<double>());
  std::vector<std::size_t> lo_index;
  std::vector<double> frac;
  for (double off : offsets) {
    if (off < vs.front() - 1e-9 || off > vs.back() + 1e-9)
      throw InputError(path, 0, "offsets",
                       fmt::format("lateral offset {:.6g} m is outside the grid {:.6g}..{:.6g} m", off, vs.front(), vs.back()));
    std::size_t k = std::size_t(std::upper_bound(vs.begin(), vs.end(), off) - vs.begin());
    k = std::clamp<std::size_t>(k, 1, vs.size() - 1) - 1;
    lo_index.push_back(k);
    frac.push_back(std::clamp((off - vs[k]) / (vs[k + 1] - vs[k]), 0.0, 1.0));
  }

  int ch_u = -1, ch_phi = -1, ch_slope = -1, ch_bank = -1;
  for (std::size_t c = 0; c < nch; ++c) {
    if (h.channels[c].role == Role::u) ch_u = int(c);
    if (h.channels[c].role == Role::phi) ch_phi = int(c);
    if (h.channels[c].role == Role::slope) ch_slope = int(c);
    if (h.channels[c].role == Role::bank) ch_bank = int(c);
    if (h.channels[c].role == Role::x || h.channels[c].role == Role::y)
      throw InputError(path, 0, "D:reference line x", "reference lines given by x/y points are not supported");
  }
  if (ch_phi >= 0 || (h.has_phi_end && h.phi_end != h.phi_start))
    warn(fmt::format("{}: curved reference line; profiles follow its length u", path));

  RoadProfile road;
  road.source = path;
  if (offsets.size() == 1) road.track_names = {"z"};
  else if (offsets.size() == 2) road.track_names = {"left", "right"};
  else
    for (double v : offsets) road.track_names.push_back(fmt::format("v{:+.3f}", v));
  road.track_offsets = offsets;
  road.tracks.assign(offsets.size(), std::vector<double>());
  CrgRecords records(h, dpath, cs, offsets, lo_index, frac, ch_u, ch_slope, ch_bank, road);
  if (is_text)
    read_text_payload(data, pos, lineno, is_double, is_long, records);
  else
    read_binary_payload(data, pos, lineno, is_double, is_long, ch_u, h, records);
  const std::size_t nrec = records.count();
  const std::vector<double>& u_values = records.u();
  if (nrec < 2) throw InputError(path, 0, "", fmt::format("a profile needs at least 2 records, found {}", nrec));
  if (!u_values.empty()) {
    road.x0 = u_values.front();
    road.dx = (u_values.back() - u_values.front()) / double(nrec - 1);
    for (std::size_t i = 1; i < u_values.size(); ++i)
      if (std::abs((u_values[i] - u_values[i - 1]) - road.dx) > 0.03 * road.dx)
        throw InputError(path, 0, "reference line u", "non-constant u spacing (OpenCRG allows 3 %)");
  } else {
    road.x0 = h.u_start;
    road.dx = h.u_inc;
    if (!std::isnan(h.u_end) && std::abs(h.u_start + double(nrec - 1) * h.u_inc - h.u_end) > 0.5 * h.u_inc)
      throw InputError(path, 0, "REFERENCE_LINE_END_U",
                       fmt::format("{} records at {:.6g} m do not reach u = {:.6g} m", nrec, h.u_inc, h.u_end));
  }
  return road;
}

}  // namespace roughride
