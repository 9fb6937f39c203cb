#include "roughride/road/iri_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>

#include "delimited.hpp"
#include "roughride/error.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/io/text.hpp"
#include "roughride/limits.hpp"
#include "roughride/parallel.hpp"
#include "roughride/road/load.hpp"

namespace roughride {
namespace {

using detail::DelimitedLayout;

// Blocks of the file, each ending at a line end: large enough that a
// thread's start-up is nothing beside its parse, small enough that the
// three batches in flight (one block per thread each) stay a few tens of MB.
constexpr std::size_t kBlockBytes = std::size_t(2) << 20;
// A longer line is not a profile's (a row is tens of bytes): refused, so a
// file without line ends cannot make a block grow without bound.
constexpr std::size_t kMaxLineBytes = std::size_t(1) << 20;

// One block's rows, parsed by one thread: values row by row (x, then the
// tracks in the profile's order), each row's line within the block, and the
// first malformed line, which the in-order pass reports after the rows
// before it.
struct ParsedBlock {
  std::vector<char> text;  // the block's bytes are text[0, size)
  std::size_t size = 0;
  std::size_t first_line = 0;  // the line number before the block's first line
  std::size_t lines = 0;       // lines in the block (set by the parse)
  std::vector<double> values;
  std::vector<std::uint32_t> row_line;  // 1-based within the block
  bool failed = false;
  std::size_t error_line = 0;  // within the block
  std::string error_field, error_message;
};

void fail(ParsedBlock& b, std::size_t line, const std::string& field, std::string message) {
  b.failed = true;
  b.error_line = line;
  b.error_field = field;
  b.error_message = std::move(message);
}

void parse_block(ParsedBlock& b, const DelimitedLayout& layout) {
  b.values.clear();
  b.row_line.clear();
  b.failed = false;
  const std::size_t ncol = layout.columns;
  b.values.reserve(b.size / 8 + ncol);
  std::vector<std::string_view> fields;
  const char* p = b.text.data();
  const char* end = p + b.size;
  std::size_t line = 0;
  double row[3];
  while (p < end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
    const char* stop = nl ? nl : end;
    std::string_view text(p, std::size_t(stop - p));
    p = nl ? nl + 1 : end;
    ++line;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (detail::is_comment_or_blank(text)) continue;
    detail::split_fields(text, layout.delimiter, fields);
    if (fields.size() != ncol)
      return fail(b, line, fields.size() < ncol ? layout.names[fields.size()] : "",
                  fmt::format("expected {} columns, found {}{}", ncol, fields.size(),
                              fields.size() < ncol ? " (missing column)" : ""));
    for (std::size_t c = 0; c < ncol; ++c) {
      double v = 0;
      if (const char* problem = detail::number_problem(fields[c], v))
        return fail(b, line, layout.names[c], detail::number_message(fields[c], problem));
      if (c > 0) v *= layout.scale;
      const double bound = c == 0 ? kMaxDistance : kMaxElevation;
      if (!(std::abs(v) <= bound))
        return fail(b, line, layout.names[c], detail::implausible_message(v, bound, c == 0 ? "x" : "z"));
      row[c] = v;
    }
    b.values.push_back(row[0]);
    if (ncol == 3 && layout.swap_left_right) {
      b.values.push_back(row[2]);
      b.values.push_back(row[1]);
    } else {
      for (std::size_t c = 1; c < ncol; ++c) b.values.push_back(row[c]);
    }
    b.row_line.push_back(std::uint32_t(line));
  }
  // Every block but the file's last ends with a line end, so the lines
  // parsed are its line ends (after a malformed line nothing later is read).
  b.lines = line;
}

int reported_line(std::size_t line) { return line > std::size_t(INT32_MAX) ? 0 : int(line); }

// Reads the file in blocks that end at a line end (the rest of a line waits
// for the next block).
class BlockReader {
 public:
  explicit BlockReader(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "rb")) {
    if (!file_) throw InputError(path, 0, "", "cannot open file");
  }
  ~BlockReader() { std::fclose(file_); }
  BlockReader(const BlockReader&) = delete;
  BlockReader& operator=(const BlockReader&) = delete;

  // Fills `text` with the next whole lines (at least one line unless at the
  // end); false at the end of the file. The vector's storage is reused from
  // block to block: it grows once and is never cleared byte by byte.
  bool next(std::vector<char>& text, std::size_t& size) {
    if (text.size() < kBlockBytes + kMaxLineBytes) text.resize(kBlockBytes + kMaxLineBytes);
    std::copy(carry_.begin(), carry_.end(), text.begin());
    size = carry_.size();
    carry_.clear();
    while (!eof_) {
      if (size == text.size()) too_long();
      const std::size_t want = std::min(text.size() - size, kBlockBytes);
      const std::size_t got = std::fread(text.data() + size, 1, want, file_);
      if (got == 0) {
        if (std::ferror(file_)) throw InputError(path_, 0, "", "read error");
        eof_ = true;
        break;
      }
      const char* begin = text.data() + size;
      size += got;
      const char* last = static_cast<const char*>(memrchr(begin, '\n', got));
      if (last) {
        const std::size_t keep = std::size_t(last - text.data()) + 1;  // through the line end
        carry_.assign(text.begin() + std::ptrdiff_t(keep), text.begin() + std::ptrdiff_t(size));
        size = keep;
        if (carry_.size() > kMaxLineBytes) too_long();
        return true;
      }
      if (size > kMaxLineBytes) too_long();  // no line end: all of it is one line
    }
    return size > 0;
  }

 private:
  [[noreturn]] void too_long() const {
    throw InputError(path_, 0, "", fmt::format("a line longer than {} bytes: not a profile (CSV or plain text)",
                                               kMaxLineBytes));
  }
  std::string path_;
  std::FILE* file_;
  std::vector<char> carry_;
  bool eof_ = false;
};

// The report from each track's IRI and segments (per: one list per track,
// then the HRI's for two tracks).
IriReport make_report(const std::string& source, double x0, double dx, std::size_t samples,
                      const std::vector<std::string>& names, std::vector<double> iri, double hri,
                      const std::vector<std::vector<IriSegment>>& per) {
  IriReport report;
  report.source = source;
  report.x0_m = x0;
  report.dx_m = dx;
  report.samples = samples;
  report.length_m = dx * double(samples - 1);
  report.track_names = names;
  report.iri = std::move(iri);
  report.has_pair = report.iri.size() == 2;
  if (report.has_pair) {
    report.mri = 0.5 * (report.iri[0] + report.iri[1]);
    report.hri = hri;
  }
  for (std::size_t k = 0; !per.empty() && k < per[0].size(); ++k) {
    IriReport::Segment seg{per[0][k].start_m, per[0][k].end_m, {}, 0};
    for (std::size_t t = 0; t < report.iri.size(); ++t) seg.iri.push_back(per[t][k].iri);
    if (report.has_pair) seg.hri = per[2][k].iri;
    report.segments.push_back(seg);
  }
  return report;
}

// The golden cars over the rows in file order: one per track and, for two
// tracks, one over their mean (the HRI). They start once the interval is
// known to the reader's precision: the rows of the first kStartRows (or of
// the whole file, if shorter) are held back, and the interval is the grid
// fitted to them, as the whole-file reader fits it to all rows. A first
// interval alone would not do: x printed to 1 mm at 1/30 m puts it 1 % off.
// Every x of a regular file lies within the grid's tolerance (2 % of an
// interval) of one line, so the fit to 65 536 rows is within 3e-7 of an
// interval of the fit to all of them; a file of fewer rows gets the reader's
// interval exactly.
class IriRun {
 public:
  IriRun(const std::string& path, const DelimitedLayout& layout, const IriFileOptions& options)
      : path_(path), layout_(layout), options_(options), tracks_(layout.columns - 1) {}

  void add(const ParsedBlock& b) {
    const std::size_t ncol = layout_.columns;
    for (std::size_t r = 0; r < b.row_line.size(); ++r) {
      const double* row = b.values.data() + r * ncol;
      const double x = row[0];
      if (grid_.n > 0 && !(x > grid_.last))
        error(b, r, fmt::format("distance {} is not greater than the previous {} (x must increase)", x, grid_.last));
      grid_.add(x);
      if (!grid_.regular)
        error(b, r, fmt::format("irregular spacing at x = {} (intervals {}–{:.6g} m): the IRI of one pass needs a "
                                "uniform interval; `road analyze` resamples such a file", x, grid_.min_inc,
                                grid_.max_inc));
      if (streams_.empty()) {
        held_.insert(held_.end(), row + 1, row + ncol);
        if (grid_.n == kStartRows) start();
      } else {
        push(row + 1);
      }
    }
    if (b.failed)
      throw InputError(path_, reported_line(b.first_line + b.error_line), b.error_field, b.error_message);
  }

  IriReport finish() {
    if (grid_.n < 2) throw InputError(path_, 0, "", fmt::format("a profile needs at least 2 samples, found {}", grid_.n));
    if (streams_.empty()) start();
    std::vector<std::vector<IriSegment>> per;
    for (IriStream& s : streams_) per.push_back(s.finish());
    std::vector<double> iri;
    for (std::size_t t = 0; t < tracks_; ++t) iri.push_back(streams_[t].total());
    return make_report(path_, grid_.x0, dx_, grid_.n, layout_.track_names, std::move(iri),
                       tracks_ == 2 ? streams_[2].total() : 0.0, per);
  }

 private:
  static constexpr std::size_t kStartRows = 1 << 16;

  [[noreturn]] void error(const ParsedBlock& b, std::size_t row, const std::string& message) const {
    throw InputError(path_, reported_line(b.first_line + b.row_line[row]), layout_.names[0], message);
  }
  void start() {
    dx_ = grid_.interval();
    try {
      for (std::size_t t = 0; t < tracks_ + (tracks_ == 2 ? 1 : 0); ++t)
        streams_.emplace_back(dx_, options_.segment_length, grid_.x0, options_.iri);
    } catch (const InputError& e) {  // an interval too short for the golden car's start: the file's
      throw InputError(path_, 0, e.field(), e.detail());
    }
    for (std::size_t i = 0; i < held_.size(); i += tracks_) push(held_.data() + i);
    held_ = {};
  }
  void push(const double* z) {
    for (std::size_t t = 0; t < tracks_; ++t) streams_[t].push(z[t]);
    if (tracks_ == 2) streams_[2].push(0.5 * (z[0] + z[1]));
  }

  std::string path_;
  DelimitedLayout layout_;
  IriFileOptions options_;
  std::size_t tracks_;
  detail::GridCheck grid_;
  double dx_ = 0;
  std::vector<double> held_;  // the elevations of the rows before the start, row by row
  std::vector<IriStream> streams_;
};

bool whole_file_format(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : to_lower(path.substr(dot));
  return ext == ".erd" || ext == ".crg";
}

}  // namespace

IriReport iri_of_profile(const RoadProfile& road, double segment_length, const IriOptions& options) {
  std::vector<double> iri;
  for (std::size_t t = 0; t < road.tracks.size(); ++t) iri.push_back(roughride::iri(road, int(t), options));
  const bool pair = road.tracks.size() == 2;
  std::vector<std::vector<IriSegment>> per;
  if (segment_length > 0) {
    for (std::size_t t = 0; t < road.tracks.size(); ++t) per.push_back(iri_segments(road, int(t), segment_length, options));
    if (pair) per.push_back(hri_segments(road, segment_length, options));
  }
  return make_report(road.source, road.x0, road.dx, road.samples(), road.track_names, std::move(iri),
                     pair ? hri(road, options) : 0.0, per);
}

IriReport iri_of_file(const std::string& path, const IriFileOptions& options) {
  if (!(options.segment_length >= 0) || !std::isfinite(options.segment_length))
    throw InputError("", 0, "segment", fmt::format("segment length {} m must be positive (0: none)", options.segment_length));
  if (whole_file_format(path)) {
    RoadLoadOptions load;
    load.units = options.read.units;
    return iri_of_profile(read_profile_file(path, load), options.segment_length, options.iri);
  }
  // Streaming needs no sample limit (nothing is kept) and no size limit: a
  // regular file or a stream, as every reader.
  TextFileRule rule;
  rule.max_bytes = std::size_t(-1);
  rule.what = "profile";
  check_input_file(path, rule);
  BlockReader reader(path);
  ParsedBlock first;
  std::optional<DelimitedLayout> layout;
  std::size_t line = 0;
  // The layout from the first line that is not a comment (it may need more
  // than one block only when the comments do).
  while (!layout && reader.next(first.text, first.size)) {
    const char* p = first.text.data();
    const char* end = p + first.size;
    while (p < end && !layout) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
      const char* next = nl ? nl + 1 : end;
      std::string_view text(p, std::size_t((nl ? nl : end) - p));
      if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
      ++line;
      if (!detail::is_comment_or_blank(text)) {
        layout = detail::delimited_layout(text, path, int(line), options.read);
        if (!layout->header) --line, next = p;  // the line is data: parse it with the rest
      }
      p = next;
    }
    const std::size_t used = std::size_t(p - first.text.data());
    std::copy(first.text.begin() + std::ptrdiff_t(used), first.text.begin() + std::ptrdiff_t(first.size),
              first.text.begin());
    first.size -= used;
  }
  if (!layout) throw InputError(path, 0, "", "a profile needs at least 2 samples, found 0");
  IriRun run(path, *layout, options);
  // A pipeline of three batches of one block per thread: while one batch
  // is read and the next parsed, the golden cars run through the one parsed
  // before (the one part that must go in order).
  const std::size_t workers = std::max<std::size_t>(1, detail::worker_count(64, options.jobs));
  struct Batch {
    std::vector<ParsedBlock> blocks;
    std::size_t count = 0;
  };
  Batch reading{std::vector<ParsedBlock>(workers)}, parsing{std::vector<ParsedBlock>(workers)},
      done{std::vector<ParsedBlock>(workers)};
  bool more = true;
  const auto read_batch = [&](Batch& batch) {
    batch.count = 0;
    if (first.size > 0) {
      batch.blocks[0].text.swap(first.text);
      batch.blocks[0].size = first.size;
      first.size = 0;
      batch.count = 1;
    }
    while (more && batch.count < workers) {
      more = reader.next(batch.blocks[batch.count].text, batch.blocks[batch.count].size);
      if (more) ++batch.count;
    }
  };
  read_batch(parsing);
  while (parsing.count > 0 || done.count > 0) {
    // Item 0 runs the cars through the parsed batch, item 1 reads the next,
    // items 2… parse the one read before.
    const auto errors = detail::parallel_for(parsing.count + 2, std::min(parsing.count, workers) + 1,
                                             [&](std::size_t k) {
                                               if (k == 0) {
                                                 for (std::size_t d = 0; d < done.count; ++d) run.add(done.blocks[d]);
                                               } else if (k == 1) {
                                                 read_batch(reading);
                                               } else {
                                                 parse_block(parsing.blocks[k - 2], *layout);
                                               }
                                             });
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);  // the cars' error first: it is earlier in the file
    for (std::size_t k = 0; k < parsing.count; ++k) {
      parsing.blocks[k].first_line = line;
      line += parsing.blocks[k].lines;
    }
    std::swap(done, parsing);   // parsed: the cars' next
    std::swap(parsing, reading);  // read: the parser's next
  }
  return run.finish();
}

}  // namespace roughride
