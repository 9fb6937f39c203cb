// The IRI of a file in one pass (road iri) against the whole-file reader and
// the in-memory IRI: the same numbers, the same errors at the same lines,
// for any thread count, over files of several parse blocks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "roughride/error.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/iri_file.hpp"
#include "roughride/road/load.hpp"

using namespace roughride;

namespace {

std::string temp_path(const std::string& name) {
  static int counter = 0;
  return testing::TempDir() + "roughride_iri_file_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
         "_" + name;
}

// A two-track class-C road of 12 km at 5 cm: 240 001 rows, about 10 MB of
// CSV, so the file spans several of the reader's blocks.
const std::string& two_track_csv() {
  static const std::string path = [] {
    RoadLoadOptions o;
    o.length = 12000;
    o.dx = 0.05;
    o.tracks = 2;
    o.coherence = "parametric:class=C";
    const std::string p = temp_path("two.csv");
    write_csv_profile(load_road("iso8608:C", o), p, "mm");
    return p;
  }();
  return path;
}

InputError caught(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("none");
}

TEST(IriFile, EqualsTheWholeFileReadersIriForAnyThreadCount) {
  const RoadProfile road = read_csv_profile(two_track_csv());
  ASSERT_EQ(road.tracks.size(), 2u);
  const double left = iri(road, 0), right = iri(road, 1), half = hri(road);
  const auto segments = iri_segments(road, 1, 1000);
  const auto half_segments = hri_segments(road, 1000);
  for (int jobs : {1, 2, 5}) {
    IriFileOptions o;
    o.jobs = jobs;
    o.segment_length = 1000;
    const IriReport r = iri_of_file(two_track_csv(), o);
    EXPECT_EQ(r.samples, road.samples());
    EXPECT_DOUBLE_EQ(r.dx_m, road.dx);
    EXPECT_NEAR(r.iri[0], left, 1e-12 * left) << jobs;
    EXPECT_NEAR(r.iri[1], right, 1e-12 * right) << jobs;
    EXPECT_NEAR(r.mri, 0.5 * (left + right), 1e-12 * left);
    EXPECT_NEAR(r.hri, half, 1e-9 * half);  // the mean profile streamed: summed in another order
    ASSERT_EQ(r.segments.size(), segments.size());
    for (std::size_t k = 0; k < segments.size(); ++k) {
      EXPECT_DOUBLE_EQ(r.segments[k].start_m, segments[k].start_m);
      EXPECT_NEAR(r.segments[k].iri[1], segments[k].iri, 1e-12 * segments[k].iri);
      EXPECT_NEAR(r.segments[k].hri, half_segments[k].iri, 1e-9 * half_segments[k].iri);
    }
  }
}

// A malformed row far into the file (in a later block, parsed on another
// thread) is reported at the line and column the whole-file reader names.
TEST(IriFile, NamesTheLineAndColumnOfAMalformedRowAsTheReaderDoes) {
  std::ifstream in(two_track_csv());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  std::size_t at = 0;
  for (int line = 1; line < 200000; ++line) at = s.find('\n', at) + 1;
  const std::size_t comma = s.find(',', s.find(',', at) + 1);
  s.insert(comma + 1, "x");  // the right track's value of line 200 000
  const std::string bad = temp_path("bad.csv");
  std::ofstream(bad, std::ios::binary) << s;
  const InputError whole = caught([&] { read_csv_profile(bad); });
  for (int jobs : {1, 3}) {
    IriFileOptions o;
    o.jobs = jobs;
    const InputError streamed = caught([&] { iri_of_file(bad, o); });
    EXPECT_EQ(streamed.line(), 200000);
    EXPECT_EQ(streamed.line(), whole.line());
    EXPECT_EQ(streamed.field(), whole.field());
    EXPECT_EQ(streamed.detail(), whole.detail());
  }
}

TEST(IriFile, RefusesIrregularSpacingAtItsLineAndReadsCommentsUnitsAndPlainText) {
  const std::string irregular = temp_path("irregular.csv");
  {
    std::ofstream f(irregular);
    f << "# a comment\nx,z_mm\n";
    for (int i = 0; i < 400; ++i) f << (i < 300 ? 0.1 * i : 0.1 * i + 0.05) << "," << (i % 7) << "\n";
  }
  const InputError e = caught([&] { iri_of_file(irregular); });
  EXPECT_EQ(e.line(), 2 + 301);
  EXPECT_NE(e.detail().find("irregular spacing"), std::string::npos) << e.what();

  // Plain text without header, elevations in mm by option: the same as the reader.
  const std::string plain = temp_path("plain.txt");
  {
    std::ofstream f(plain);
    f << "# profiler output\n\n";
    for (int i = 0; i < 2000; ++i) f << 0.1 * i << " " << 3.0 * std::sin(0.37 * i) << "\r\n";
  }
  IriFileOptions o;
  o.read.units = "mm";
  ProfileReadOptions ro;
  ro.units = "mm";
  const RoadProfile road = read_csv_profile(plain, ro);
  const IriReport r = iri_of_file(plain, o);
  EXPECT_EQ(r.samples, 2000u);
  EXPECT_EQ(r.track_names, road.track_names);
  EXPECT_NEAR(r.iri[0], iri(road, 0), 1e-12 * iri(road, 0));
  EXPECT_GT(r.iri[0], 1.0);

  // A file without line ends is not a profile: refused before a block grows.
  const std::string endless = temp_path("endless.csv");
  std::ofstream(endless) << "x,z\n0,0\n1," << std::string(1200000, '1');
  EXPECT_NE(caught([&] { iri_of_file(endless); }).detail().find("longer than"), std::string::npos);

  // x printed to 1 mm at 1/30 m: the first interval is 1 % off the grid the
  // reader fits; the stream fits the same grid (one block, one fit).
  const std::string rounded = temp_path("rounded.csv");
  {
    std::ofstream f(rounded);
    f << std::fixed;
    f.precision(3);
    for (int i = 0; i < 3000; ++i) f << i / 30.0 << "," << 0.004 * std::sin(0.21 * i) << "\n";
  }
  const RoadProfile read = read_csv_profile(rounded);
  const IriReport streamed = iri_of_file(rounded);
  EXPECT_DOUBLE_EQ(streamed.dx_m, read.dx);
  EXPECT_NEAR(streamed.iri[0], iri(read, 0), 1e-12 * iri(read, 0));
  EXPECT_NEAR(streamed.length_m, read.length(), 1e-9);

  // An interval of 1e-300 m would need 1.1e301 samples for the 11 m start:
  // refused with the file named, before anything is allocated.
  const std::string tiny = temp_path("tiny.csv");
  std::ofstream(tiny) << "x,z\n0,0\n1e-300,0.1\n2e-300,0\n";
  const InputError t = caught([&] { iri_of_file(tiny); });
  EXPECT_EQ(t.file(), tiny);
  EXPECT_EQ(t.field(), "dx");

  const std::string one = temp_path("one.csv");
  std::ofstream(one) << "x,z\n0,0\n";
  EXPECT_NE(caught([&] { iri_of_file(one); }).detail().find("at least 2 samples"), std::string::npos);
}

}  // namespace
