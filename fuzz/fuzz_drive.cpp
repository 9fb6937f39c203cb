// Drive histories: roughride::parse_drive_history + validate_drive_history. (fuzz_targets.hpp)
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::drive(data, size);
  return 0;
}
