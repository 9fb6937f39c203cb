// Helpers shared by the signal-toolkit verbs (verb_signal_common.hpp).
#include "verb_signal_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "roughride/error.hpp"
#include "roughride/signal/compare_json.hpp"
#include "roughride/io/atomic_file.hpp"
#include "roughride/signal/align.hpp"

namespace roughride::cli {

using nlohmann::json;

json stats_json(const Statistics& s) { return statistics_json(s); }

void print_stats_table(const Statistics& s) {
  const auto row = [](const char* name, double v, const char* note) {
    std::cout << fmt::format("  {:<10} {:>14.6g}  {}\n", name, v, note);
  };
  row("mean", s.mean, "");
  row("Ra", s.ra, "mean |x - mean|");
  row("Rq (std)", s.rq, "r.m.s. deviation");
  row("variance", s.variance, "");
  row("RMS", s.rms, "of the raw values");
  row("skewness", s.skewness, "Rsk");
  row("kurtosis", s.kurtosis, "Rku, 3 for a Gaussian");
  row("min", s.min, "");
  row("max", s.max, "");
  row("range", s.range, "");
}

std::vector<double> SignalChannel::axis() const {
  if (abscissa == "x") return table.column("x");
  std::vector<double> t(values.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = sampling.t0 + double(i) / sampling.fs;
  return t;
}

SignalChannel load_channel(const std::string& file, const std::string& column, std::optional<double> rate) {
  SignalChannel c;
  c.table = read_csv_table(file);
  const Abscissa a = table_abscissa(c.table, rate);
  c.sampling = a.sampling;
  c.abscissa = a.name;
  c.column = column;
  c.values = c.table.column(column);
  return c;
}

void write_columns(const std::string& path, const std::vector<std::string>& names,
                   const std::vector<std::span<const double>>& cols, const std::string& comments) {
  AtomicOutputFile f(path);
  f.stream() << comments;
  write_csv(f.stream(), names, cols);
  f.commit();
  std::cerr << fmt::format("roughride: wrote {} ({} rows)\n", path, cols.empty() ? 0 : cols.front().size());
}

std::string fmt_duration(double s) {
  if (s >= 3600 && std::fmod(s, 3600) == 0) return fmt::format("{:g} h", s / 3600);
  if (s >= 60 && std::fmod(s, 60) == 0) return fmt::format("{:g} min", s / 60);
  return fmt::format("{:g} s", s);
}

}  // namespace roughride::cli
