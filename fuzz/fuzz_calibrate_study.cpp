// Calibration studies: roughride::parse_calibration_study. (fuzz_targets.hpp)
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::calibrate_study(data, size);
  return 0;
}
