// OpenCRG profiles, text and binary: roughride::read_crg_profile. (fuzz_targets.hpp)
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::profile_crg(data, size);
  return 0;
}
