// signal crop | table | pdf on shared bins: the operations of the
// measured-data workbench that take whole files, several files (--with) or
// several channels (--column C1,C2). The numbers come from
// roughride/signal/{statistics,density,resample}.hpp.
#include "verb_signal_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "roughride/signal/align.hpp"
#include "roughride/signal/density.hpp"
#include "roughride/signal/resample.hpp"

namespace roughride::cli {

using nlohmann::json;

namespace {

// One channel of one file, pre-processed as `signal` does.
struct Series {
  std::string file, column, label;
  std::vector<double> values;
};

// FILE then --with F2,F3 ..., every --column of each; labels are the column
// alone for one file, else "stem:column".
std::vector<Series> load_series(const SignalOptions& o, std::vector<std::string>& steps) {
  std::vector<std::string> files = {o.file};
  for (const auto& f : split_list(o.runs)) files.push_back(f);
  const auto columns = split_list(o.column);
  if (columns.empty()) throw InputError("", 0, "--column", fmt::format("{} needs --column C1[,C2...]", o.operation));
  std::vector<Series> out;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const CsvTable table = read_csv_table(files[k]);
    const Abscissa a = table_abscissa(table, o.rate);
    for (const auto& c : columns) {
      Series s;
      s.file = files[k];
      s.column = c;
      s.label = files.size() == 1 ? c : std::filesystem::path(files[k]).stem().string() + ":" + c;
      std::vector<std::string> st;
      s.values = preprocess_signal(o, table.column(c), a.sampling.fs, a.name, st);
      if (k == 0 && &c == &columns.front()) steps = st;
      out.push_back(std::move(s));
    }
  }
  return out;
}

}  // namespace

void signal_table(const SignalOptions& o) {
  std::vector<std::string> steps;
  const std::vector<Series> series = load_series(o, steps);
  const std::size_t ncol = split_list(o.column).size();
  std::vector<Statistics> stats, diffs;
  for (std::size_t i = 0; i < series.size(); ++i) {
    stats.push_back(compute_statistics(series[i].values));
    // Differences in % from the first file's same column.
    diffs.push_back(percent_difference(stats[i % ncol], stats[i]));
  }
  const auto fields = statistics_fields();
  if (!o.json) {
    std::cout << fmt::format("roughride signal table: {} series; differences in % from {}\n", series.size(), o.file);
    for (const auto& s : steps) std::cout << "  preprocessing: " << s << "\n";
    std::size_t w = 14;
    for (const auto& s : series) w = std::max(w, s.label.size());
    std::string head = fmt::format("  {:<10}", "");
    for (std::size_t i = 0; i < series.size(); ++i) {
      head += fmt::format(" {:>{}}", series[i].label, w);
      if (i >= ncol) head += fmt::format(" {:>8}", "diff %");
    }
    std::cout << head << "\n";
    for (const auto& f : fields) {
      std::string row = fmt::format("  {:<10}", f.label);
      for (std::size_t i = 0; i < series.size(); ++i) {
        row += fmt::format(" {:>{}.6g}", stats[i].*f.member, w);
        if (i >= ncol) {
          const double d = diffs[i].*f.member;  // NaN: the reference is near zero
          row += std::isfinite(d) ? fmt::format(" {:>8.2f}", d) : fmt::format(" {:>8}", "–");
        }
      }
      std::cout << row << "\n";
    }
    std::cout << fmt::format("  {:<10}", "samples");
    for (std::size_t i = 0; i < series.size(); ++i)
      std::cout << fmt::format(" {:>{}}{}", stats[i].count, w, i >= ncol ? "         " : "");
    std::cout << "\n";
  }
  if (!o.output.empty()) {
    // One row per series, numbered as the '#' lines above the header say:
    // statistics, then their differences in % (0 for the reference rows).
    std::vector<std::string> names = {"series", "samples"};
    std::vector<std::vector<double>> cols(2 + 2 * fields.size());
    for (const auto& f : fields) names.push_back(std::string(f.key));
    for (const auto& f : fields) names.push_back(std::string(f.key) + "_diff_pct");
    std::string comments;
    for (std::size_t i = 0; i < series.size(); ++i) {
      comments += fmt::format("# series {}: {} column {}{}\n", i + 1, series[i].file, series[i].column,
                              i < ncol ? " (reference)" : "");
      cols[0].push_back(double(i + 1));
      cols[1].push_back(double(stats[i].count));
      for (std::size_t k = 0; k < fields.size(); ++k) {
        cols[2 + k].push_back(stats[i].*fields[k].member);
        // The file keeps the raw percentages (NaN only for a zero reference): other tools read it back.
        const Statistics raw = percent_difference(stats[i % ncol], stats[i], false);
        cols[2 + fields.size() + k].push_back(i < ncol ? 0.0 : raw.*fields[k].member);
      }
    }
    std::vector<std::span<const double>> spans(cols.begin(), cols.end());
    write_columns(o.output, names, spans, comments);
  }
  if (o.json) {
    json rows = json::array();
    for (std::size_t i = 0; i < series.size(); ++i) {
      json row = {{"file", series[i].file}, {"column", series[i].column}, {"label", series[i].label},
                  {"stats", stats_json(stats[i])}};
      if (i >= ncol) {
        json d;
        for (const auto& f : fields) {
          const double v = diffs[i].*f.member;
          d[std::string(f.key)] = std::isfinite(v) ? json(v) : json(nullptr);
        }
        row["difference_pct"] = d;
      }
      rows.push_back(row);
    }
    print_json({{"operation", "table"}, {"reference", o.file}, {"preprocessing", steps}, {"series", rows}});
  }
}

void signal_pdf_shared(const SignalOptions& o) {
  std::vector<std::string> steps;
  const std::vector<Series> series = load_series(o, steps);
  std::optional<std::pair<double, double>> range;
  if (!o.range.empty()) range = parse_range(o.range, "--range");
  if (o.bins > 0) check_count(double(o.bins), "--bins", "bins");
  std::vector<std::span<const double>> spans;
  for (const auto& s : series) spans.emplace_back(s.values);
  const DensityBins bins = shared_bins(spans, o.bins, range);
  std::vector<DensityEstimate> d;
  for (const auto& s : series) d.push_back(probability_density(s.values, bins));
  if (!o.json) {
    std::cout << fmt::format("roughride signal pdf: {} series on {} shared bins of {:.4g} from {:.6g} to {:.6g}\n",
                             series.size(), d[0].x.size(), d[0].bin_width, bins.lo, bins.hi);
    for (const auto& s : steps) std::cout << "  preprocessing: " << s << "\n";
    std::cout << fmt::format("  {:<24} {:>12} {:>12} {:>10} {:>9}\n", "series", "mean", "std", "max|dF|", "outside");
    for (std::size_t i = 0; i < d.size(); ++i)
      std::cout << fmt::format("  {:<24} {:>12.6g} {:>12.6g} {:>10.4f} {:>9.4f}\n", series[i].label, d[i].mean,
                               d[i].std, d[i].max_cdf_difference, d[i].outside);
    if (o.output.empty()) std::cout << "  (write the densities with -o FILE, or use --json)\n";
  }
  if (!o.output.empty()) {
    std::vector<std::string> names = {"x"};
    std::vector<std::span<const double>> cols = {d[0].x};
    for (std::size_t i = 0; i < d.size(); ++i) {
      for (const char* k : {"density", "gaussian", "cdf", "gaussian_cdf"}) names.push_back(series[i].label + "." + k);
      cols.insert(cols.end(), {d[i].density, d[i].gaussian, d[i].cdf, d[i].gaussian_cdf});
    }
    write_columns(o.output, names, cols);
  }
  if (o.json) {
    json arr = json::array();
    for (std::size_t i = 0; i < d.size(); ++i)
      arr.push_back({{"file", series[i].file},
                     {"column", series[i].column},
                     {"label", series[i].label},
                     {"mean", d[i].mean},
                     {"std", d[i].std},
                     {"max_cdf_difference", d[i].max_cdf_difference},
                     {"outside", d[i].outside},
                     {"density", d[i].density},
                     {"gaussian", d[i].gaussian},
                     {"cdf", d[i].cdf},
                     {"gaussian_cdf", d[i].gaussian_cdf}});
    print_json({{"operation", "pdf"},
                {"preprocessing", steps},
                {"range", {bins.lo, bins.hi}},
                {"bins", d[0].x.size()},
                {"bin_width", d[0].bin_width},
                {"x", d[0].x},
                {"series", arr}});
  }
}

namespace {

// The index in (names, cols) of the table's own abscissa (t, or x for a
// distance-domain file), its name in `name`; a file timed by --rate alone
// gets its t column inserted first, so that what is written reads back.
int own_abscissa(const CsvTable& table, std::optional<double> rate, std::vector<std::string>& names,
                 std::vector<std::vector<double>>& cols, std::string& name) {
  const Abscissa a = table_abscissa(table, rate);
  name = a.name;
  const int index = table.find(name);
  if (index >= 0) return index;
  std::vector<double> t(table.rows());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = a.sampling.t0 + double(i) / a.sampling.fs;
  names.insert(names.begin(), name);
  cols.insert(cols.begin(), std::move(t));
  return 0;
}

}  // namespace

void signal_crop(const SignalOptions& o) {
  if (!o.from && !o.to) throw InputError("", 0, "--from", "crop needs --from and/or --to");
  if (o.output.empty() && !o.json) throw InputError("", 0, "-o", "crop writes a file: give -o FILE (or --json)");
  const CsvTable table = read_csv_table(o.file);
  std::vector<std::string> names = table.names;
  std::vector<std::vector<double>> cols = table.columns;
  // The abscissa: --by, else the file's own (t, or x for a distance-domain
  // file); a file timed by --rate alone gets its t column written.
  std::string by = o.by;
  int index = -1;
  if (by.empty()) {
    index = own_abscissa(table, o.rate, names, cols, by);
  } else {
    table.column(by);  // names the file and the columns when absent
    index = table.find(by);
  }
  const std::vector<double>& axis = cols[std::size_t(index)];
  const double from = o.from.value_or(-INFINITY), to = o.to.value_or(INFINITY);
  RowRange rows;
  try {
    rows = crop_rows(axis, from, to);
  } catch (const InputError& e) {
    if (e.field() != "axis") throw;
    // Name the file line of the offending row.
    std::size_t i = 1;
    while (i < axis.size() && axis[i] > axis[i - 1]) ++i;
    throw InputError(o.file, i < table.lines.size() ? table.lines[i] : 0, by,
                     fmt::format("'{}' must increase to crop on it ({} after {})", by, axis[i], axis[i - 1]));
  }
  if (rows.size() == 0)
    throw InputError(o.file, 0, "--from",
                     fmt::format("no row with {} in [{}, {}] (the file spans {} to {})", by, from, to,
                                 axis.empty() ? 0.0 : axis.front(), axis.empty() ? 0.0 : axis.back()));
  std::vector<std::vector<double>> out(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c)
    out[c].assign(cols[c].begin() + std::ptrdiff_t(rows.first), cols[c].begin() + std::ptrdiff_t(rows.last));
  for (double& v : out[std::size_t(index)]) v += o.shift;
  const auto& a = out[std::size_t(index)];
  if (!o.json)
    std::cout << fmt::format("roughride signal crop: {} rows {} to {} of {} ({} {:.6g} to {:.6g}{})\n", o.file,
                             rows.first + 1, rows.last, table.rows(), by, a.front() - o.shift, a.back() - o.shift,
                             o.shift != 0 ? fmt::format(", written shifted by {:g}", o.shift) : "");
  if (!o.output.empty()) {
    std::vector<std::span<const double>> spans(out.begin(), out.end());
    write_columns(o.output, names, spans);
  }
  if (o.json)
    print_json({{"operation", "crop"},
                {"file", o.file},
                {"by", by},
                {"from", a.front() - o.shift},
                {"to", a.back() - o.shift},
                {"shift", o.shift},
                {"first_row", rows.first + 1},
                {"rows", rows.size()},
                {"rows_in", table.rows()},
                {"columns", names}});
}

void signal_resample_onto(const SignalOptions& o) {
  if (o.output.empty() && !o.json) throw InputError("", 0, "-o", "resample --onto writes a file: give -o FILE (or --json)");
  const CsvTable table = read_csv_table(o.file);
  std::vector<std::string> names = table.names;
  std::vector<std::vector<double>> cols = table.columns;
  std::string name;
  const std::size_t index = std::size_t(own_abscissa(table, o.rate, names, cols, name));
  // The reference's abscissa of the same kind: time onto time, distance onto
  // distance (a time series onto a distance grid would need the speed).
  const CsvTable ref = read_csv_table(o.onto);
  const std::string ref_name = table_abscissa(ref, std::nullopt).name;
  if (ref_name != name || ref.find(name) < 0)
    throw InputError(o.onto, 0, name,
                     fmt::format("resample --onto needs a '{}' column in the reference, as {} is {} (the "
                                 "reference's abscissa is '{}')",
                                 name, o.file, name == "x" ? "distance-domain" : "a time series", ref_name));
  const std::vector<double>& onto = ref.column(name);
  std::vector<std::span<const double>> data;
  std::vector<std::string> out_names = {name};
  for (std::size_t c = 0; c < cols.size(); ++c)
    if (c != index) {
      data.emplace_back(cols[c]);
      out_names.push_back(names[c]);
    }
  ResampledColumns r;
  try {
    r = resample_onto(cols[index], data, onto, o.crop);
  } catch (const InputError& e) {
    // Name the file (and line) the problem is in.
    const bool in_ref = e.field() == "onto";
    const CsvTable& bad = in_ref ? ref : table;
    if (e.field() == "range")
      throw InputError(o.onto, 0, name,
                       fmt::format("'{}' of the reference goes outside {}'s range: {} (give --crop to keep the overlap)",
                                   name, o.file, e.detail()));
    const std::vector<double>& a = in_ref ? onto : cols[index];
    std::size_t i = 1;
    while (i < a.size() && a[i] > a[i - 1]) ++i;
    throw InputError(bad.source, i < bad.lines.size() ? bad.lines[i] : 0, name,
                     fmt::format("'{}' must increase to interpolate on it: {}", name, e.detail()));
  }
  std::vector<std::span<const double>> spans = {std::span<const double>(onto).subspan(r.rows.first, r.rows.size())};
  for (const auto& c : r.columns) spans.emplace_back(c);
  if (!o.json)
    std::cout << fmt::format("roughride signal resample: {} ({} rows) onto the {} of {}: {} rows, {} {:.6g} to {:.6g}{}\n",
                             o.file, table.rows(), name, o.onto, r.rows.size(), name, spans[0].front(),
                             spans[0].back(),
                             r.rows.size() < onto.size()
                                 ? fmt::format(" (cropped to the overlap: reference rows {} to {} of {})",
                                               r.rows.first + 1, r.rows.last, onto.size())
                                 : "");
  if (!o.output.empty()) write_columns(o.output, out_names, spans);
  if (o.json)
    print_json({{"operation", "resample"},
                {"file", o.file},
                {"onto", o.onto},
                {"abscissa", name},
                {"cropped", r.rows.size() < onto.size()},
                {"first_row", r.rows.first + 1},
                {"rows", r.rows.size()},
                {"rows_in", table.rows()},
                {"columns", out_names}});
}

}  // namespace roughride::cli
