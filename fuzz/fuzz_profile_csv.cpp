// CSV and plain-text profiles: roughride::read_csv_profile. (fuzz_targets.hpp)
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::profile_csv(data, size);
  return 0;
}
