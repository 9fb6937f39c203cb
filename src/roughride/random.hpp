// Random numbers that are the same on every machine: mt19937_64's sequence is
// fixed by the C++ standard, but std::uniform_real_distribution and
// std::normal_distribution are implementation-defined, so the transforms are
// written out here. Private to src/roughride/ (the road generator, the road
// estimator's posterior draws).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace roughride::detail {

class PortableRandom {
 public:
  explicit PortableRandom(std::uint64_t seed) : engine_(seed) {}
  // Uniform on [0, 1) with 53 random bits.
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  // Standard normal by Box–Muller (both outputs used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (double(engine_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]: log stays finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace roughride::detail
