// The fuzz targets of roughride (docs/robustness.md): each feeds bytes to a
// library entry point. InputError and NumericalError are the documented
// outcomes of bad input and are swallowed; any other exception escapes (in a
// fuzzer std::terminate aborts and libFuzzer records a crash). Sanitizers
// (ASan, UBSan without recovery) turn memory errors and undefined behaviour
// into crashes too. Used by the harnesses fuzz/fuzz_*.cpp and by the
// regression test tests/fuzz_regressions, which replays saved inputs.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <typeinfo>
#include <iostream>
#include <optional>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "roughride/assess/coastdown.hpp"
#include "roughride/error.hpp"
#include "roughride/limits.hpp"
#include "roughride/model/model.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/iri_file.hpp"
#include "roughride/road/load.hpp"
#include "roughride/road/psd.hpp"
#include "roughride/signal/timeseries.hpp"
#include "roughride/solve/forces.hpp"
#include "roughride/solve/rig.hpp"
#include "roughride/solve/simulate.hpp"
#include "roughride/study/calibrate.hpp"
#include "roughride/study/road_calibration.hpp"
#include "roughride/study/road_inference.hpp"
#include "roughride/study/road_merge.hpp"

namespace fuzz {

// A limit well below libFuzzer's -rss_limit_mb=2048: 10 M doubles = 80 MB.
constexpr std::size_t kFuzzMaxSamples = 10'000'000;

class NullBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type c) override { return traits_type::not_eof(c); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// Called from LLVMFuzzerInitialize: bounded sizes, and the readers' warnings
// (std::cerr) silenced so they do not slow the run down.
inline void init() {
  roughride::set_max_samples(kFuzzMaxSamples);
  static NullBuffer null;
  std::cerr.rdbuf(&null);
}

// Writes the input to a per-process file with the given extension and
// returns its path (the profile readers take file names).
inline std::string write_input(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string d = std::string(tmp && *tmp ? tmp : "/tmp") + "/roughride-fuzz-" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0700);
    return d;
  }();
  const std::string path = dir + "/input" + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

// ROUGHRIDE_FUZZ_SKIP_KNOWN=1 (scripts/fuzz.sh sets it unless
// FUZZ_KNOWN_BUGS=report) swallows the exception types of the known bugs
// listed in tests/fuzz_regressions (YAML::Exception from model/parse.cpp,
// std::filesystem::filesystem_error from road/psd.cpp), so that a run goes
// on to find new ones instead of stopping at the first known crash.
inline bool skip_known_bugs() {
  static const bool skip = [] {
    const char* e = std::getenv("ROUGHRIDE_FUZZ_SKIP_KNOWN");
    return e && std::string(e) == "1";
  }();
  return skip;
}

template <class Fn>
void expect_input_errors_only(Fn&& fn) {
  try {
    fn();
  } catch (const roughride::InputError&) {
  } catch (const roughride::NumericalError&) {
  } catch (const std::filesystem::filesystem_error&) {
    if (!skip_known_bugs()) throw;
  } catch (const std::exception& e) {
    // YAML::Exception (yaml-cpp is a private dependency: matched by name).
    if (!skip_known_bugs() || std::string(typeid(e).name()).find("YAML") == std::string::npos) throw;
  }
}

// ---- The targets ----

// Model files: parse_model + compile_model on arbitrary YAML.
inline void model(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expect_input_errors_only([&] { (void)roughride::compile_model(roughride::parse_model(text, "fuzz.yaml")); });
}

// The IRI of a file in one pass (road iri) against the whole-file reader
// (strict: the stream refuses what it would resample) and the in-memory
// IRI: both refuse the file or both read it; both give an IRI or both
// refuse it (too short); and where they read the same interval, the same
// IRI. A disagreement aborts: a finding.
inline void iri_file_agrees(const std::string& path, const std::string& units, int jobs) {
  roughride::ProfileReadOptions strict;
  strict.units = units;
  strict.strict = true;
  std::optional<std::vector<double>> whole;
  double whole_dx = 0;
  try {
    const roughride::RoadProfile road = roughride::read_csv_profile(path, strict);
    whole_dx = road.dx;
    std::vector<double> v;
    for (std::size_t t = 0; t < road.tracks.size(); ++t) v.push_back(roughride::iri(road, int(t)));
    whole = v;
  } catch (const roughride::InputError&) {
  } catch (const roughride::NumericalError&) {
  }
  roughride::IriFileOptions o;
  o.read.units = units;
  o.jobs = jobs;
  std::optional<roughride::IriReport> streamed;
  try {
    streamed = roughride::iri_of_file(path, o);
  } catch (const roughride::InputError&) {
  } catch (const roughride::NumericalError&) {
  }
  const auto fail = [](const char* what) {
    std::fprintf(stderr, "road iri and the whole-file reader disagree: %s\n", what);
    std::abort();
  };
  if (whole.has_value() != streamed.has_value()) fail(whole ? "only the stream refused" : "only the reader refused");
  if (!whole || streamed->dx_m != whole_dx) return;  // jitter within the grid's tolerance: another interval
  if (streamed->iri.size() != whole->size()) fail("track counts");
  for (std::size_t t = 0; t < whole->size(); ++t) {
    const double a = (*whole)[t], b = streamed->iri[t];
    if (!(std::abs(a - b) <= 1e-9 * (1 + std::abs(a)))) fail("IRI values");
  }
}

// CSV and plain-text profiles (one reader). The input's length picks the
// options (units, --strict, resampling), so seed files are used as they are.
inline void profile_csv(const std::uint8_t* data, std::size_t size) {
  roughride::ProfileReadOptions o;
  const std::size_t flags = size % 16;
  static const char* const units[] = {"", "mm", "m", "in"};
  o.units = units[flags & 3];
  o.strict = flags & 4;
  if (flags & 8) o.resample_dx = 0.01;
  const std::string path = write_input(data, size, ".csv");
  expect_input_errors_only([&] { (void)roughride::read_csv_profile(path, o); });
  iri_file_agrees(path, o.units, flags & 1 ? 1 : 3);
}

inline void profile_erd(const std::uint8_t* data, std::size_t size) {
  const std::string path = write_input(data, size, ".erd");
  expect_input_errors_only([&] { (void)roughride::read_erd_profile(path); });
}

// OpenCRG, text and binary payloads; the length picks the profiles taken.
inline void profile_crg(const std::uint8_t* data, std::size_t size) {
  roughride::ProfileReadOptions o;
  const std::size_t flags = size % 16;
  if (flags & 1) o.tracks = 2;
  if (flags & 2) o.lateral_offsets = {-0.4, 0.7};
  const std::string path = write_input(data, size, ".crg");
  expect_input_errors_only([&] { (void)roughride::read_crg_profile(path, o); });
}

inline void timeseries(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expect_input_errors_only([&] {
    const roughride::CsvTable t = roughride::parse_csv_table(text, "fuzz.csv");
    (void)roughride::table_sampling(t, std::nullopt);
    (void)roughride::table_sampling(t, 100.0);
  });
}

// Coastdown timing tables: parse + analyze, with the 1 ms default and a zero
// timing resolution (the consistency check without tolerance).
inline void coastdown(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (double res : {1e-3, 0.0})
    expect_input_errors_only([&] {
      const roughride::CoastdownTable t = roughride::parse_coastdown_table(text, "fuzz.csv", res);
      (void)roughride::analyze_coastdown(t, res);
    });
}

// Drive histories (simulate --drive): parse, then the checks a binding's
// arrays also get.
inline void drive(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expect_input_errors_only([&] {
    const roughride::DriveHistory d = roughride::parse_drive_history(text, "fuzz.csv");
    roughride::validate_drive_history(d);
  });
  // The same kind of file as a force input's history (simulate --force AT:AXIS=FILE).
  expect_input_errors_only([&] {
    roughride::ForceInput f;
    roughride::parse_force_history(text, "fuzz.csv", f);
  });
}

// Road and PSD spec strings. Line 1: the road (or PSD) spec; line 2: a
// coherence spec ('2' first: two tracks); further lines: --add features.
inline void specs(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l) && lines.size() < 8;) lines.push_back(l);
  if (lines.empty()) return;
  expect_input_errors_only([&] { (void)roughride::parse_psd_spec(lines[0]); });
  for (std::size_t i = 1; i < lines.size(); ++i) {
    expect_input_errors_only([&] { (void)roughride::parse_feature(lines[i]); });
    expect_input_errors_only([&] { (void)roughride::parse_coherence(lines[i], 1.8); });
    // A force input's harmonic form only: the file form would open what the line names.
    if (const auto eq = lines[i].find('='); eq != std::string::npos && lines[i].find('@', eq) != std::string::npos)
      expect_input_errors_only([&] { (void)roughride::parse_force_input(lines[i]); });
    // A rig's generated input, on a model with a body post (tyres= and
    // posts= name things); at 10 Hz, so a long duration stays small. The
    // file form is left out, as above.
    for (const char* kind : {"sine:", "sweep:", "step:", "ramp:"})
      if (lines[i].rfind(kind, 0) == 0) {
        static const roughride::Model rig_model = roughride::compile_model(roughride::parse_model(R"(
name: fuzz-post
bodies: {body: {mass: 10, position: [0, 0, 0.5], dofs: [z]}}
points:
  hub:  {body: body, position: [0, 0, 0.5]}
  post: {body: ground, position: [0, 0, 1]}
elements: {act: {type: spring, from: hub, to: post, axis: z, stiffness: 1000}}
tires: {tire: {point: hub, stiffness: 10000}}
)", "fuzz-post.yaml"));
        expect_input_errors_only([&] {
          const roughride::RoadProfile histories = roughride::load_rig_inputs(lines[i], rig_model, 10.0);
          (void)roughride::make_rig_contact(rig_model, histories);
        });
      }
  }
  roughride::RoadLoadOptions o;
  o.length = 50;
  o.dx = 0.1;
  if (lines.size() > 1 && !lines[1].empty() && lines[1][0] == '2') {
    o.tracks = 2;
    o.coherence = lines[1].substr(1);
  }
  for (std::size_t i = 2; i < lines.size(); ++i) o.add_features.push_back(lines[i]);
  expect_input_errors_only([&] { (void)roughride::load_road(lines[0], o); });
}

struct Target {
  const char* name;  // harness name: fuzz/NAME.cpp, corpus folders
  void (*run)(const std::uint8_t*, std::size_t);
};
// Ride records (road infer RECORD): the whole-file reader and the block
// reader (blocks of 3 rows) must agree, both refusing the input or both
// giving the same rows and numbers; the same text as a road infer estimate
// (road merge's input) and as --calibrate ranges.
inline void road_record(const std::uint8_t* data, std::size_t size) {
  static const roughride::Model model = roughride::load_model("quarter-car");
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path = write_input(data, size, ".csv");
  roughride::DriveRecordOptions o;
  o.channels = {"body.az"};
  o.speed = 20.0;
  o.input_g = size % 2 == 1;
  std::optional<roughride::DriveRecord> whole;
  expect_input_errors_only([&] { whole = roughride::read_drive_record(path, model, o); });
  std::optional<roughride::DriveRecord> blocks;
  expect_input_errors_only([&] {
    roughride::DriveRecordReader reader(path, model, o);
    roughride::DriveRecord all, part;
    all.channels.resize(1);
    while (reader.next(part, 3)) {
      all.t.insert(all.t.end(), part.t.begin(), part.t.end());
      all.position.insert(all.position.end(), part.position.begin(), part.position.end());
      all.speed.insert(all.speed.end(), part.speed.begin(), part.speed.end());
      all.lines.insert(all.lines.end(), part.lines.begin(), part.lines.end());
      all.channels[0].insert(all.channels[0].end(), part.channels[0].begin(), part.channels[0].end());
    }
    blocks = std::move(all);
  });
  if (whole.has_value() != blocks.has_value()) std::abort();
  if (whole && (whole->t != blocks->t || whole->position != blocks->position || whole->speed != blocks->speed ||
                whole->lines != blocks->lines || whole->channels[0] != blocks->channels[0]))
    std::abort();
  expect_input_errors_only([&] { (void)roughride::road_estimate_from_table(roughride::parse_csv_table(text, "fuzz.csv")); });
  expect_input_errors_only([&] { (void)roughride::parse_calibration_ranges(text, model); });
}

// Calibration studies: parse_calibration_study on arbitrary YAML, in a
// folder that holds a road and a measured file for the studies that name
// them (the study may name only files in its own folder). Nested aliases
// (a "billion laughs") must end in an InputError, not an hour of work.
inline void calibrate_study(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    const std::string study = write_input(nullptr, 0, ".yaml");
    const std::string d = std::filesystem::path(study).parent_path().string();
    for (const char* name : {"/road.csv", "/measured.csv"}) {
      std::FILE* f = std::fopen((d + name).c_str(), "wb");
      if (!f) std::abort();
      std::fputs(name[1] == 'r' ? "x,z\n0,0\n0.05,0.001\n0.1,0\n0.15,-0.001\n0.2,0\n"
                                : "t,body.az\n0,0\n0.005,0.1\n0.01,0\n0.015,-0.1\n0.02,0\n",
                 f);
      std::fclose(f);
    }
    return d;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  expect_input_errors_only([&] { (void)roughride::parse_calibration_study(text, dir + "/study.yaml"); });
}

inline const Target kTargets[] = {
    {"fuzz_model", model},           {"fuzz_profile_csv", profile_csv}, {"fuzz_profile_erd", profile_erd},
    {"fuzz_profile_crg", profile_crg}, {"fuzz_timeseries", timeseries}, {"fuzz_specs", specs},
    {"fuzz_coastdown", coastdown},   {"fuzz_road_record", road_record}, {"fuzz_drive", drive},
    {"fuzz_calibrate_study", calibrate_study},
};

}  // namespace fuzz
