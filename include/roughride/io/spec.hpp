// The one parser of "kind:key=value,key=value" specs: road PSDs,
// coherence, features, rig inputs, force inputs.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace roughride {

struct KeyValueSpec {
  std::string spec;   // the whole text, for messages
  std::string kind;   // before the first ':' (lower-case)
  std::vector<std::pair<std::string, std::string>> items;  // key (lower-case) -> value; a bare
                                                           // word has an empty key
  // Number for `key`, or `fallback` when absent. Throws InputError(field=key)
  // when present but not a finite number.
  double number(const std::string& key, double fallback) const;
  // Number for `key`; InputError(field) naming the key when it is absent.
  double required(const std::string& key, const std::string& field) const;
  // Whether `key` is present.
  bool has(const std::string& key) const;
  // Text for `key`, or fallback.
  std::string text(const std::string& key, const std::string& fallback = "") const;
  // Throws InputError for any key not in `allowed` (a typo must not pass silently).
  void allow_only(const std::vector<std::string>& allowed) const;
};

KeyValueSpec parse_key_values(const std::string& spec);

// Finite number from the whole of `text`, or throws InputError(field).
double parse_number(const std::string& text, const std::string& field, const std::string& file = "",
                    int line = 0);

}  // namespace roughride
