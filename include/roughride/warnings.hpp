// The library's word to the user that is not an error: a file read under an
// assumption, a method at the edge of its range. Said once, here, and heard
// by whichever front end asked: a WarningCollector on the calling thread
// takes the warnings (the Python bindings turn them into Python warnings,
// the command line's verbs may print them where they choose); without one
// they go to stderr as "roughride: warning: …", the command line's form.
#pragma once

#include <string>
#include <vector>

namespace roughride {

void warn(const std::string& text);

// Collects the warnings of the calling thread while it lives (the innermost
// of nested collectors takes them).
class WarningCollector {
 public:
  WarningCollector();
  ~WarningCollector();
  WarningCollector(const WarningCollector&) = delete;
  WarningCollector& operator=(const WarningCollector&) = delete;
  // The warnings so far, in order; the collector is emptied.
  std::vector<std::string> take();

 private:
  friend void warn(const std::string& text);
  std::vector<std::string> warnings_;
  WarningCollector* outer_;
};

}  // namespace roughride
