#include "roughride/io/text.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/signal/timeseries.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>

#include "roughride/error.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/limits.hpp"

namespace roughride {
namespace {


// Fields of a line, trimmed (the shared tokenizer of io/tokenizer.hpp).
std::vector<std::string> split_fields(const std::string& line, char sep) {
  std::vector<std::string_view> views;
  text::split_fields(line, sep, views);
  std::vector<std::string> out;
  out.reserve(views.size());
  for (auto v : views) out.emplace_back(text::trim_view(v));
  return out;
}

bool parse_double(const std::string& s, double& v) { return text::parse_double(s, v); }

std::string column_list(const CsvTable& t) {
  std::string s;
  for (std::size_t i = 0; i < t.names.size(); ++i) s += (i ? ", " : "") + t.names[i];
  return s;
}

}  // namespace

int CsvTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  char* end = nullptr;
  const long k = std::strtol(name.c_str(), &end, 10);
  if (!name.empty() && *end == '\0' && k >= 1 && std::size_t(k) <= names.size()) return int(k - 1);
  return -1;
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const int i = find(name);
  if (i < 0)
    throw InputError(source, 0, name, fmt::format("no column '{}' (columns: {})", name, column_list(*this)));
  return columns[std::size_t(i)];
}

CsvRowReader::CsvRowReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {
  std::string raw;
  while (std::getline(in_, raw)) {
    ++line_;
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    sep_ = text::detect_delimiter(line, ",;\t");
    auto fields = split_fields(line, sep_);
    double dummy;
    const bool numeric =
        std::all_of(fields.begin(), fields.end(), [&](const std::string& f) { return parse_double(f, dummy); });
    header_line_ = line_;
    if (!numeric) {
      for (auto& f : fields) {
        if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
        // A column is found by its name: two of the same name would let the
        // first one win silently.
        if (std::find(names_.begin(), names_.end(), f) != names_.end())
          throw InputError(source_, line_, f,
                           fmt::format("the header names column {} twice (columns {} and {})", excerpt(f),
                                       std::find(names_.begin(), names_.end(), f) - names_.begin() + 1,
                                       names_.size() + 1));
        names_.push_back(f);
      }
      return;
    }
    // No header: the names are the column numbers, and this line is a row.
    for (std::size_t i = 0; i < fields.size(); ++i) names_.push_back(std::to_string(i + 1));
    pending_ = line;
    return;
  }
}

bool CsvRowReader::next(std::vector<double>& values) {
  // Views into the line read (the shared tokenizer's), in buffers kept
  // across rows: nothing is allocated per row or field.
  std::string_view line;
  if (pending_) {
    raw_ = *pending_;
    pending_.reset();
    line = raw_;
    row_line_ = header_line_;
  } else {
    bool found = false;
    while (std::getline(in_, raw_)) {
      ++line_;
      std::string_view v = raw_;
      v = text::trim_view(v.substr(0, v.find('#')));
      if (!v.empty()) {
        line = v;
        found = true;
        break;
      }
    }
    if (!found) return false;
    row_line_ = line_;
  }
  text::split_fields(line, sep_, fields_);
  if (fields_.size() != names_.size())
    throw InputError(source_, row_line_, "",
                     fmt::format("row has {} fields, the header has {}", fields_.size(), names_.size()));
  values.resize(fields_.size());
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const std::string_view f = text::trim_view(fields_[i]);
    double v;
    if (!text::parse_double(f, v))
      throw InputError(source_, row_line_, names_[i], fmt::format("{} is not a number", excerpt(f)));
    if (!std::isfinite(v))
      throw InputError(source_, row_line_, names_[i], fmt::format("'{}' is not a finite number", f));
    values[i] = v;
  }
  return true;
}

CsvTable parse_csv_table(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return read_csv_rows(in, source);
}

CsvTable read_csv_rows(std::istream& in, const std::string& source) {
  CsvTable t;
  t.source = source;
  CsvRowReader rows(in, source);
  t.names = rows.names();
  t.header_line = rows.header_line();
  t.columns.assign(t.names.size(), {});
  std::vector<double> values;
  while (rows.next(values)) {
    for (std::size_t i = 0; i < values.size(); ++i) t.columns[i].push_back(values[i]);
    t.lines.push_back(rows.line());
  }
  if (t.names.empty()) throw InputError(source, 0, "", "no header and no data");
  if (t.rows() == 0) throw InputError(source, 0, "", "no data rows");
  return t;
}

CsvTable read_csv_table(const std::string& path) {
  return parse_csv_table(read_text_file(path), path);
}

std::string time_column_name(const CsvTable& table) {
  for (const char* n : {"t", "time"})
    for (const auto& name : table.names)
      if (name == n) return name;
  return "";
}

Sampling table_sampling(const CsvTable& table, std::optional<double> rate) {
  Sampling s;
  const std::string tname = time_column_name(table);
  if (rate) {
    if (!(*rate > 0) || !std::isfinite(*rate))
      throw InputError("", 0, "--rate", fmt::format("rate must be positive (got {})", *rate));
    s.fs = *rate;
    s.t0 = tname.empty() ? 0.0 : table.column(tname).front();
    return s;
  }
  if (tname.empty())
    throw InputError(table.source, 0, "t",
                     fmt::format("no time column 't' (columns: {}); give the sampling rate with --rate HZ",
                                 column_list(table)));
  const auto& t = table.column(tname);
  if (t.size() < 2) throw InputError(table.source, 0, tname, "need at least two samples");
  const double mean_dt = (t.back() - t.front()) / double(t.size() - 1);
  if (!(mean_dt > 0)) throw InputError(table.source, table.lines[1], tname, "time must increase");
  // t = ±1e308 spans more than a double holds: the rate would be 0 Hz.
  if (!std::isfinite(mean_dt) || !(1.0 / mean_dt > 0) || !std::isfinite(1.0 / mean_dt))
    throw InputError(table.source, table.lines.back(), tname,
                     fmt::format("times {:g}..{:g} s give no usable sampling rate", t.front(), t.back()));
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    if (!(dt > 0))
      throw InputError(table.source, table.lines[i], tname, fmt::format("time does not increase ({} after {})", t[i], t[i - 1]));
    if (std::abs(dt - mean_dt) > 0.01 * mean_dt)
      throw InputError(table.source, table.lines[i], tname,
                       fmt::format("sampling is not uniform (step {:.6g} s, mean {:.6g} s); give --rate HZ if the "
                                   "times are only rounded, or resample first with "
                                   "`roughride signal FILE --column C resample --to-rate HZ`",
                                   dt, mean_dt));
  }
  s.fs = 1.0 / mean_dt;
  s.t0 = t.front();
  s.from_time_column = true;
  return s;
}

void write_csv(std::ostream& out, const std::vector<std::string>& names,
               const std::vector<std::span<const double>>& columns) {
  if (names.size() != columns.size()) throw std::logic_error("write_csv: names and columns differ");
  const std::size_t n = columns.empty() ? 0 : columns.front().size();
  for (const auto& c : columns)
    if (c.size() != n) throw std::logic_error("write_csv: columns of different length");
  for (std::size_t i = 0; i < names.size(); ++i) out << (i ? "," : "") << names[i];
  out << '\n';
  std::string line;
  for (std::size_t r = 0; r < n; ++r) {
    line.clear();
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) line += ',';
      line += fmt::format("{:.10g}", columns[i][r]);
    }
    line += '\n';
    out << line;
  }
}

}  // namespace roughride
