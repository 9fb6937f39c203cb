#include "roughride/io/text.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/road/psd.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "roughride/error.hpp"
#include "roughride/io/spec.hpp"

namespace roughride {
namespace {


char class_letter(const std::string& text, const std::string& field, char last) {
  if (text.size() == 1) {
    const char c = char(std::toupper(static_cast<unsigned char>(text[0])));
    if (c >= 'A' && c <= last) return c;
  }
  throw InputError("", 0, field, fmt::format("'{}' is not a class A..{}", text, last));
}

void require_positive(double v, const std::string& field, const std::string& spec) {
  if (!(v > 0)) throw InputError("", 0, field, fmt::format("must be positive in '{}'", spec));
}

RoadPsd read_table(const std::string& path, const std::string& spec) {
  // A table is a regular file: a device or FIFO (/dev/zero) would be read forever.
  TextFileRule rule;
  rule.field = "psd";
  rule.what = "PSD table";
  if (!check_input_file(path, rule))
    throw InputError(path, 0, "psd", "a PSD table must be a regular file of n,gd rows");
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open PSD table");
  RoadPsd psd;
  psd.kind = PsdKind::table;
  psd.spec = spec;
  std::string line;
  int lineno = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> cols;
    std::string cur;
    for (char c : line) {
      if (c == ',' || c == ';' || c == '\t' || c == ' ') {
        if (!cur.empty()) cols.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!cur.empty()) cols.push_back(cur);
    if (!header_seen && !cols.empty() && !(std::isdigit(static_cast<unsigned char>(cols[0][0])) ||
                                           cols[0][0] == '.' || cols[0][0] == '-' || cols[0][0] == '+')) {
      header_seen = true;  // a header row such as "n,gd"
      continue;
    }
    header_seen = true;
    if (cols.size() != 2) throw InputError(path, lineno, "", fmt::format("expected 2 columns n,gd, found {}", cols.size()));
    const double n = parse_number(cols[0], "n", path, lineno);
    const double g = parse_number(cols[1], "gd", path, lineno);
    if (!(n > 0)) throw InputError(path, lineno, "n", "spatial frequency must be positive");
    if (!(g > 0)) throw InputError(path, lineno, "gd", "PSD value must be positive (log-log interpolation)");
    if (!psd.table_n.empty() && !(n > psd.table_n.back()))
      throw InputError(path, lineno, "n", "spatial frequencies must increase");
    psd.table_n.push_back(n);
    psd.table_gd.push_back(g);
  }
  if (psd.table_n.size() < 2) throw InputError(path, 0, "", "a PSD table needs at least two rows");
  return psd;
}

}  // namespace

double iso8608_class_mean(char cls) {
  const char c = char(std::toupper(static_cast<unsigned char>(cls)));
  if (c < 'A' || c > 'H') throw InputError("", 0, "class", fmt::format("'{}' is not an ISO 8608 class A..H", cls));
  return 16e-6 * std::pow(4.0, double(c - 'A'));
}

double powerlaw_class_mean(char cls) {
  const char c = char(std::toupper(static_cast<unsigned char>(cls)));
  if (c < 'A' || c > 'G') throw InputError("", 0, "class", fmt::format("'{}' is not a power-law class A..G", cls));
  return 4e-6 * std::pow(4.0, double(c - 'A'));
}

char iso8608_class(double gd_n0) {
  // Upper bounds 32, 128, ... 131072 × 1e-6 m³ (ISO 8608); lower bound inclusive.
  double upper = 32e-6;
  for (char c = 'A'; c < 'H'; ++c, upper *= 4.0)
    if (gd_n0 < upper) return c;
  return 'H';
}

double hac_two_sided(const double mu[5], double om) {
  const double a2 = mu[1] * mu[1] + mu[2] * mu[2];
  const double o2 = om * om;
  const double t1 = (mu[3] / M_PI) * mu[0] / (mu[0] * mu[0] + o2);
  const double t2 = (mu[4] / M_PI) * mu[1] * (o2 + a2) / ((o2 - a2) * (o2 - a2) + 4.0 * mu[1] * mu[1] * o2);
  return t1 + t2;
}

HacShapingFilter hac_shaping_filter(const double mu[5]) {
  // S(Ω) = P(Ω²) / (|s + μ1|²·|s² + 2μ2 s + a²|²) at s = iΩ; factorise the
  // quadratic P(u) = c2 u² + c1 u + c0 as |β2 s² + β1 s + β0|² with all β > 0
  // (zeros in the left half-plane: minimum phase). P >= 0 on u >= 0 makes
  // c1 + 2√(c0 c2) >= 0.
  const double a2 = mu[1] * mu[1] + mu[2] * mu[2];
  const double k1 = mu[3] * mu[0] / M_PI;  // first-order term gain
  const double k2 = mu[4] * mu[1] / M_PI;  // second-order term gain
  const double c2 = k1 + k2;
  const double c1 = k1 * (4.0 * mu[1] * mu[1] - 2.0 * a2) + k2 * (a2 + mu[0] * mu[0]);
  const double c0 = k1 * a2 * a2 + k2 * a2 * mu[0] * mu[0];
  const Quadratic num = min_phase_quadratic(c2, c1, c0);
  HacShapingFilter f{};
  f.b2 = num.c2;
  f.b1 = num.c1;
  f.b0 = num.c0;
  f.a2 = mu[0] + 2.0 * mu[1];
  f.a1 = a2 + 2.0 * mu[0] * mu[1];
  f.a0 = mu[0] * a2;
  return f;
}

Quadratic min_phase_quadratic(double c2, double c1, double c0) {
  // |β2 s² + β1 s + β0|² at s = iΩ is β2²u² + (β1² − 2β0β2)u + β0²: match the
  // coefficients, taking the non-negative roots (minimum phase).
  Quadratic q{};
  q.c2 = std::sqrt(std::max(0.0, c2));
  q.c0 = std::sqrt(std::max(0.0, c0));
  q.c1 = std::sqrt(std::max(0.0, c1 + 2.0 * q.c0 * q.c2));
  return q;
}

double RoadPsd::gd(double n) const {
  if (!(n > 0)) return 0.0;
  switch (kind) {
    case PsdKind::iso8608:
    case PsdKind::powerlaw:
      return g0 * std::pow(n / n0, -(n <= n0 ? w1 : w2));
    case PsdKind::hac:
      // One-sided in cycles/m: twice the two-sided density, times dΩ/dn = 2π.
      return 4.0 * M_PI * hac_two_sided(mu, 2.0 * M_PI * n);
    case PsdKind::table: {
      if (n < table_n.front() || n > table_n.back()) return 0.0;
      const auto it = std::upper_bound(table_n.begin(), table_n.end(), n);
      const std::size_t j = std::min<std::size_t>(std::size_t(it - table_n.begin()), table_n.size() - 1);
      const std::size_t i = j - 1;
      const double t = std::log(n / table_n[i]) / std::log(table_n[j] / table_n[i]);
      return std::exp(std::log(table_gd[i]) + t * std::log(table_gd[j] / table_gd[i]));
    }
  }
  return 0.0;
}

bool is_psd_spec(const std::string& spec) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return to_lower(spec) == "hac";
  const std::string kind = to_lower(spec.substr(0, colon));
  return kind == "iso8608" || kind == "powerlaw" || kind == "hac" || kind == "table";
}

RoadPsd parse_psd_spec(const std::string& spec) {
  const KeyValueSpec kv = parse_key_values(spec);
  RoadPsd psd;
  psd.spec = spec;
  if (kv.kind == "iso8608") {
    kv.allow_only({"", "class", "gd", "w", "n0"});
    psd.kind = PsdKind::iso8608;
    psd.n0 = kv.number("n0", 0.1);
    std::string cls = kv.text("class", kv.text(""));
    if (!cls.empty() && kv.has("gd"))
      throw InputError("", 0, "gd", fmt::format("give a class or gd, not both, in '{}'", spec));
    if (!cls.empty())
      psd.g0 = iso8608_class_mean(class_letter(cls, "class", 'H'));
    else if (kv.has("gd"))
      psd.g0 = kv.number("gd", 0);
    else
      throw InputError("", 0, "iso8608", fmt::format("'{}' needs a class (iso8608:C) or gd=…", spec));
    psd.w1 = psd.w2 = kv.number("w", 2.0);
  } else if (kv.kind == "powerlaw") {
    kv.allow_only({"", "class", "g0", "n0", "w1", "w2", "c", "w"});
    psd.kind = PsdKind::powerlaw;
    const std::string cls = kv.text("class", kv.text(""));
    if (kv.has("c")) {
      // Terrain form Gd(n) = C·n^-w: the same law with n0 = 1 cycle/m.
      psd.g0 = kv.number("c", 0);
      psd.n0 = 1.0;
      psd.w1 = psd.w2 = kv.number("w", 2.0);
    } else if (!cls.empty()) {
      psd.g0 = powerlaw_class_mean(class_letter(cls, "class", 'G'));
      psd.n0 = kv.number("n0", 1.0 / (2.0 * M_PI));
      psd.w1 = kv.number("w1", 2.0);
      psd.w2 = kv.number("w2", 1.5);
    } else {
      if (!kv.has("g0")) throw InputError("", 0, "g0", fmt::format("'{}' needs G0=… (or class=, or C=…,w=…)", spec));
      psd.g0 = kv.number("g0", 0);
      psd.n0 = kv.number("n0", 1.0 / (2.0 * M_PI));
      psd.w1 = kv.number("w1", 2.0);
      psd.w2 = kv.number("w2", psd.w1);
    }
  } else if (kv.kind == "hac") {
    kv.allow_only({"mu1", "mu2", "mu3", "mu4", "mu5"});
    psd.kind = PsdKind::hac;
    for (int i = 0; i < 5; ++i) {
      const std::string key = "mu" + std::to_string(i + 1);
      psd.mu[i] = kv.number(key, psd.mu[i]);
      if (i == 2 ? !(psd.mu[i] >= 0) : !(psd.mu[i] > 0))
        throw InputError("", 0, key, fmt::format("must be positive in '{}'", spec));
    }
    return psd;
  } else if (kv.kind == "table") {
    const std::string path = spec.substr(spec.find(':') + 1);
    return read_table(path, spec);
  } else if (std::error_code ec; std::filesystem::is_regular_file(spec, ec)) {
    // (error_code form: a spec longer than a file name is no file, not a filesystem_error)
    return read_table(spec, spec);
  } else {
    throw InputError("", 0, "psd",
                     fmt::format("unknown PSD spec '{}' (iso8608:C, iso8608:Gd=…, powerlaw:G0=…, hac:mu1=…, or a "
                                 "CSV file of n,gd)",
                                 spec));
  }
  require_positive(psd.g0, psd.kind == PsdKind::iso8608 ? "gd" : "g0", spec);
  require_positive(psd.n0, "n0", spec);
  return psd;
}

}  // namespace roughride
