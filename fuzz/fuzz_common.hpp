// The shared initialisation of the libFuzzer harnesses: each fuzz_*.cpp
// includes this header once and defines LLVMFuzzerTestOneInput.
#pragma once

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::init();
  return 0;
}
