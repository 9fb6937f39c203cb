// Time series: roughride::parse_csv_table + table_sampling. (fuzz_targets.hpp)
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::timeseries(data, size);
  return 0;
}
