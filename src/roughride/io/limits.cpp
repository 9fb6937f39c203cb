#include "roughride/limits.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "roughride/error.hpp"

namespace roughride {
namespace {

std::atomic<std::size_t> g_override{0};

std::size_t from_environment() {
  const char* env = std::getenv("ROUGHRIDE_MAX_SAMPLES");
  if (!env || !*env) return kDefaultMaxSamples;
  char* end = nullptr;
  const double v = std::strtod(env, &end);
  if (end == env || *end != '\0' || !(v >= 1) || !(v <= 1e15))
    throw InputError("", 0, "ROUGHRIDE_MAX_SAMPLES",
                     fmt::format("'{}' is not a positive sample count", env));
  return std::size_t(v);
}

}  // namespace

std::size_t max_samples() {
  const std::size_t o = g_override.load(std::memory_order_relaxed);
  if (o) return o;
  static const std::size_t env = from_environment();
  return env;
}

void set_max_samples(std::size_t n) { g_override.store(n, std::memory_order_relaxed); }

void check_sample_count(double count, const std::string& what, const std::string& file, int line,
                        const std::string& field) {
  const std::size_t limit = max_samples();
  if (!(count >= 0) || !(count <= double(limit)))
    throw InputError(file, line, field,
                     fmt::format("{} would need {:.4g} samples, more than the limit of {} (set "
                                 "ROUGHRIDE_MAX_SAMPLES to raise it)",
                                 what, count, limit));
}

}  // namespace roughride
