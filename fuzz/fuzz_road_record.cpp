// Ride records, road estimates and calibration ranges (fuzz_targets.hpp).
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::road_record(data, size);
  return 0;
}
