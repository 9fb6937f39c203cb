// Size and plausibility limits applied to untrusted input (docs/robustness.md).
//
// A few bytes of input (a header that claims 1e15 samples, `--bins 2e9`,
// `leadin:length=1e9`) must not be able to make roughride allocate gigabytes
// or loop for hours. Every library function that sizes an allocation from
// input checks the count against max_samples() first and throws InputError
// (exit status 2) naming the field when it is exceeded.
//
// max_samples(): the most values one array may hold (one profile track, one
// time-series column, one spectrum, one histogram). Default 400 000 000
// (3.2 GB of doubles per array); overridden by the environment variable
// ROUGHRIDE_MAX_SAMPLES (read once, a positive integer or a number such as
// 1e9) or by set_max_samples() (tests, fuzzers, embedding programs).
//
// kMaxElevation: readers refuse elevations (after unit conversion) beyond
// ±1e4 m. No road rises or sinks 10 km relative to its datum; values beyond
// that are a damaged file (binary garbage reads as ±1e38) or a wrong unit,
// and would otherwise reach the IRI as inf/NaN.
// kMaxDistance: the same for distances along the road (|x| ≤ 1e9 m).
#pragma once

#include <cstddef>
#include <string>

namespace roughride {

constexpr double kMaxElevation = 1e4;  // m
constexpr double kMaxDistance = 1e9;   // m
// kMaxSampleInterval: a profile's sample interval (ERD header, CSV x step,
// --dx) is at most 1 km; profilers sample every 25 mm to 0.3 m, and a
// larger step describes no road surface.
constexpr double kMaxSampleInterval = 1e3;  // m

// Default of max_samples() when ROUGHRIDE_MAX_SAMPLES is unset.
constexpr std::size_t kDefaultMaxSamples = 400'000'000;

std::size_t max_samples();
// 0 restores the default (or the environment's value).
void set_max_samples(std::size_t n);

// Throws InputError(file, line, field) unless 0 ≤ count ≤ max_samples()
// (count is a double so that NaN, inf and 1e300 are caught before any
// conversion to an integer). `what` names the quantity in the message.
void check_sample_count(double count, const std::string& what, const std::string& file = "", int line = 0,
                        const std::string& field = "");

}  // namespace roughride
