// Model files: roughride::parse_model + compile_model. (fuzz_targets.hpp)
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::model(data, size);
  return 0;
}
