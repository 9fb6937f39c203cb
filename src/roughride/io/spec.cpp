#include "roughride/io/spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "roughride/error.hpp"
#include "roughride/io/text.hpp"

namespace roughride {

double parse_number(const std::string& text, const std::string& field, const std::string& file, int line) {
  std::string t = trim(text);
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b != e && *b == '+') ++b;
  double v = 0;
  const auto r = std::from_chars(b, e, v);
  if (t.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
    throw InputError(file, line, field, fmt::format("'{}' is not a finite number", text));
  return v;
}

KeyValueSpec parse_key_values(const std::string& spec) {
  KeyValueSpec out;
  out.spec = spec;
  const auto colon = spec.find(':');
  out.kind = to_lower(trim(spec.substr(0, colon)));
  if (colon == std::string::npos) return out;
  std::string rest = spec.substr(colon + 1);
  std::size_t pos = 0;
  while (pos <= rest.size()) {
    const auto comma = rest.find(',', pos);
    const std::string part = trim(rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (!part.empty()) {
      const auto eq = part.find('=');
      if (eq == std::string::npos)
        out.items.emplace_back("", part);
      else
        out.items.emplace_back(to_lower(trim(part.substr(0, eq))), trim(part.substr(eq + 1)));
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

bool KeyValueSpec::has(const std::string& key) const {
  return std::any_of(items.begin(), items.end(), [&](const auto& kv) { return kv.first == key; });
}

std::string KeyValueSpec::text(const std::string& key, const std::string& fallback) const {
  for (const auto& kv : items)
    if (kv.first == key) return kv.second;
  return fallback;
}

double KeyValueSpec::number(const std::string& key, double fallback) const {
  for (const auto& kv : items)
    if (kv.first == key) {
      try {
        return parse_number(kv.second, key);
      } catch (const InputError&) {
        throw InputError("", 0, key, fmt::format("'{}' in '{}' is not a finite number", kv.second, spec));
      }
    }
  return fallback;
}

double KeyValueSpec::required(const std::string& key, const std::string& field) const {
  if (!has(key)) throw InputError("", 0, field, fmt::format("'{}': {}= is required", spec, key));
  return number(key, 0.0);
}

void KeyValueSpec::allow_only(const std::vector<std::string>& allowed) const {
  for (const auto& kv : items) {
    if (std::find(allowed.begin(), allowed.end(), kv.first) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed)
        if (!a.empty()) list += (list.empty() ? "" : ", ") + a;
      if (kv.first.empty())
        throw InputError("", 0, kind, fmt::format("unexpected '{}' in '{}' (keys: {})", kv.second, spec, list));
      throw InputError("", 0, kv.first, fmt::format("unknown key '{}' in '{}' (keys: {})", kv.first, spec, list));
    }
  }
}

}  // namespace roughride
