// The IRI alone, of a profile file, in one pass: for road agencies whose
// profiler data run to terabytes and who want only the IRI per segment.
// CSV and plain-text profiles stream through a parallel parse (blocks of the
// file parsed on every core, then fed in order to the golden car): memory
// stays bounded by the blocks whatever the file's length, and a FIFO
// (/dev/stdin) is read as it comes. ERD and OpenCRG files are read whole.
// Implementation: src/roughride/road/iri_file.cpp.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "roughride/road/formats.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/profile.hpp"

namespace roughride {

struct IriFileOptions {
  ProfileReadOptions read;    // units (strict and resampling do not apply: see iri_of_file)
  double segment_length = 0;  // m; 0: the whole profile only
  IriOptions iri;
  int jobs = 0;               // parsing threads (0: the machine's); the result is the same for any count
};

struct IriReport {
  std::string source;
  double x0_m = 0, dx_m = 0, length_m = 0;
  std::size_t samples = 0;
  std::vector<std::string> track_names;
  std::vector<double> iri;  // per track, m/km
  bool has_pair = false;    // two tracks: mri and hri hold
  double mri = 0, hri = 0;  // m/km
  struct Segment {
    double start_m = 0, end_m = 0;
    std::vector<double> iri;  // per track, m/km
    double hri = 0;           // m/km (two tracks)
  };
  std::vector<Segment> segments;
};

// The IRI (ASTM E1926, as iri() and iri_segments()) of every track of a
// profile file, with MRI and HRI for two tracks. A CSV or plain-text file is
// parsed by the rules of read_csv_profile, in one pass: its interval is the
// grid fitted to its first 65 536 rows (within 3e-7 of an interval of the
// reader's fit to all rows; the same for a shorter file), and a file whose
// spacing is irregular is refused (naming the
// line) rather than resampled, which would need the whole file; read such a
// file with read_profile_file. Throws InputError (file, line, field).
IriReport iri_of_file(const std::string& path, const IriFileOptions& options = {});

// The same report of a profile in memory (any reader's or generator's).
IriReport iri_of_profile(const RoadProfile& road, double segment_length = 0, const IriOptions& options = {});

}  // namespace roughride
