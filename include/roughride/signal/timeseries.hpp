// Time series from CSV files: a header row of column names, numbers below,
// `#` comments (whole lines or line ends), blank lines ignored. Separator: a
// comma, or semicolons, tabs or spaces when the header has no comma. The time
// base is a `t` (or `time`) column in s, or a constant rate given by the user.
#pragma once

#include <cstddef>
#include <istream>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace roughride {

struct CsvTable {
  std::string source;                       // file name, for messages
  std::vector<std::string> names;           // header names, in file order
  std::vector<std::vector<double>> columns; // columns[i] is named names[i]
  std::vector<int> lines;                   // 1-based file line of each data row
  int header_line = 0;                      // 1-based file line the names come from: the header, or the
                                            // first row of a file without one (0: an empty file)

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  // Index of a column by name, or by 1-based number ("3"); -1 when absent.
  int find(const std::string& name) const;
  // The column, or InputError(source, 0, name, "no column ... (columns: ...)").
  const std::vector<double>& column(const std::string& name) const;
};

// Throws InputError (file, line, field) for unreadable files, non-numeric
// cells and rows of the wrong width. A file without a header row (first row
// numeric) gets names "1", "2", ...
CsvTable read_csv_table(const std::string& path);
// Same from text already in memory (source names it in messages).
CsvTable parse_csv_table(const std::string& text, const std::string& source);
// Same from a stream.
CsvTable read_csv_rows(std::istream& in, const std::string& source);

// The same format a row at a time, for files read in blocks: the header is
// read on construction, each next() parses one data row with the checks
// and messages of read_csv_table (which is built on it).
class CsvRowReader {
 public:
  CsvRowReader(std::istream& in, std::string source);
  const std::vector<std::string>& names() const { return names_; }  // empty: no line at all
  int header_line() const { return header_line_; }
  // The next row's values (false at the end); line() is its 1-based line.
  bool next(std::vector<double>& values);
  int line() const { return row_line_; }
  const std::string& source() const { return source_; }

 private:
  std::istream& in_;
  std::string source_;
  std::vector<std::string> names_;
  char sep_ = ',';
  int line_ = 0, header_line_ = 0, row_line_ = 0;
  std::optional<std::string> pending_;  // a header line that was numbers: the first row
  std::string raw_;                     // the line last read
  std::vector<std::string_view> fields_;  // its fields, views into raw_
};

// Uniform sampling of a table: from `rate` (Hz) when given, else from its `t`
// or `time` column, which must increase with every step within 1 % of the
// mean step (else InputError suggesting --rate or `signal ... resample`).
struct Sampling {
  double fs = 0;  // Hz
  double t0 = 0;  // s, time of the first row
  bool from_time_column = false;
};
Sampling table_sampling(const CsvTable& table, std::optional<double> rate);
// Name of the time column ("t" or "time"), or empty.
std::string time_column_name(const CsvTable& table);

// Writes columns as CSV with a header (full double precision, %.10g).
// All columns must have the same length.
void write_csv(std::ostream& out, const std::vector<std::string>& names,
               const std::vector<std::span<const double>>& columns);

}  // namespace roughride
