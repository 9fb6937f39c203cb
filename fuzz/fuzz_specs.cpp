// Road and PSD spec strings, features, coherence, load_road. (fuzz_targets.hpp)
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::specs(data, size);
  return 0;
}
