// The sweep's case list: parsing the change syntax of `--vary` and `--case`,
// and the one-at-a-time design around the nominal case.
#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "roughride/error.hpp"
#include "roughride/io/option_values.hpp"
#include "roughride/study/sweep.hpp"

namespace roughride {
namespace {

// The whole of `text` as a finite decimal number (no trailing characters).
bool parse_full_number(const std::string& text, double& value) { return parse_number(text, value); }

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool valid_name(const std::string& n) {
  if (n.empty() || !(std::isalpha((unsigned char)n[0]) || n[0] == '_')) return false;
  for (char c : n)
    if (!(std::isalnum((unsigned char)c) || c == '_')) return false;
  return true;
}

// The level as it appears in a case name: "-50%", "+50%", "*1.5", "=2000".
std::string level_suffix(const ParameterChange& c, const std::string& level) {
  if (c.kind == ParameterChange::Kind::value) return "=" + level;
  if (level.front() == '*') return level;
  return level.front() == '+' || level.front() == '-' ? level : "+" + level;
}

}  // namespace

ParameterChange parse_change_level(const std::string& name, const std::string& level, const std::string& option) {
  ParameterChange c;
  c.name = name;
  double v = 0;
  const auto bad = [&](const std::string& why) {
    return InputError("", 0, option, fmt::format("'{}' for '{}' {}", level, name, why));
  };
  if (level.empty()) throw bad("is empty: give a change such as -50%, +50%, *1.5 or a value");
  if (level.back() == '%') {
    std::string number = level.substr(0, level.size() - 1);
    if (!number.empty() && number.front() == '+') number.erase(0, 1);
    if (!parse_full_number(number, v) || number.front() == '+' )
      throw bad("is not a percentage (use -50% or +50%)");
    c.kind = ParameterChange::Kind::factor;
    c.amount = 1.0 + v / 100.0;
  } else if (level.front() == '*') {
    if (!parse_full_number(level.substr(1), v)) throw bad("is not a factor (use *1.5)");
    c.kind = ParameterChange::Kind::factor;
    c.amount = v;
  } else {
    if (!parse_full_number(level, v)) throw bad("is not a number, a percentage (-50%, +50%) or a factor (*1.5)");
    c.kind = ParameterChange::Kind::value;
    c.amount = v;
  }
  return c;
}

SweepVary parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("", 0, "--vary", fmt::format("'{}' is not P[,P2…]=LEVEL[,LEVEL…] (e.g. k_z,c_z=-50%,+50%)", text));
  SweepVary v;
  v.parameters = split(text.substr(0, eq), ',');
  v.levels = split(text.substr(eq + 1), ',');
  for (const auto& p : v.parameters)
    if (!valid_name(p))
      throw InputError("", 0, "--vary", fmt::format("'{}' in '{}' is not a parameter name", p, text));
  for (const auto& l : v.levels) parse_change_level(v.parameters.front(), l, "--vary");  // checked here, once
  return v;
}

SweepNamedCase parse_named_case(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw InputError("", 0, "--case",
                     fmt::format("'{}' is not NAME:P=LEVEL[,P2=LEVEL…] (e.g. loaded:m_sprung=*1.5)", text));
  SweepNamedCase c;
  c.name = text.substr(0, colon);
  for (char ch : c.name)
    if (std::isspace((unsigned char)ch) || ch == ',' || ch == '"')
      throw InputError("", 0, "--case", fmt::format("case name '{}' may not hold spaces, commas or quotes", c.name));
  for (const auto& part : split(text.substr(colon + 1), ',')) {
    const auto eq = part.find('=');
    if (eq == std::string::npos || !valid_name(part.substr(0, eq)))
      throw InputError("", 0, "--case", fmt::format("'{}' in '{}' is not P=LEVEL", part, text));
    c.changes.push_back(parse_change_level(part.substr(0, eq), part.substr(eq + 1), "--case"));
  }
  return c;
}

std::vector<SweepCase> build_sweep_cases(const SweepPlan& plan) {
  std::vector<SweepCase> cases;
  SweepCase nominal;
  nominal.name = "nominal";
  nominal.speed = plan.speed;
  nominal.road = plan.road;
  nominal.seed = plan.seed;
  nominal.origin = "--speed";
  cases.push_back(nominal);
  for (double v : plan.speeds) {
    if (std::abs(v - plan.speed) <= 1e-12 * plan.speed) continue;
    SweepCase c = nominal;
    c.name = fmt::format("speed={:g}kmh", v * 3.6);
    c.speed = v;
    c.origin = "--speeds";
    cases.push_back(c);
  }
  for (const auto& vary : plan.vary)
    for (const auto& p : vary.parameters)
      for (const auto& level : vary.levels) {
        SweepCase c = nominal;
        const ParameterChange change = parse_change_level(p, level, "--vary");
        c.changes = {change};
        c.name = p + level_suffix(change, level);
        c.origin = "--vary";
        cases.push_back(c);
      }
  for (const auto& named : plan.cases) {
    SweepCase c = nominal;
    c.name = named.name;
    c.changes = named.changes;
    c.origin = "--case";
    cases.push_back(c);
  }
  for (const auto& cls : plan.road_classes) {
    if (cls.size() != 1 || cls[0] < 'A' || cls[0] > 'H')
      throw InputError("", 0, "--road-classes", fmt::format("'{}' is not an ISO 8608 class A to H", cls));
    const std::string road = "iso8608:" + cls;
    if (road == plan.road) continue;
    SweepCase c = nominal;
    c.name = "road=" + road;
    c.road = road;
    c.origin = "--road-classes";
    cases.push_back(c);
  }
  for (std::uint64_t s : plan.seeds) {
    if (s == plan.seed) continue;
    SweepCase c = nominal;
    c.name = fmt::format("seed={}", s);
    c.seed = s;
    c.origin = "--seeds";
    cases.push_back(c);
  }
  return cases;
}

}  // namespace roughride
