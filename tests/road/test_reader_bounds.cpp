// The road readers' bounds on what a header or a name may imply: an ERD
// header's every field in its range and the road they imply within the
// distance bound; a CSV header naming a column twice; an OpenCRG include
// tree bounded in files, not only in depth; a FIFO or a device named as a
// road said to be one (not "no such file"); the IRI refused where the
// interval cannot show the wavelengths it measures.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "input_error_util.hpp"
#include "roughride/error.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/iri.hpp"
#include "roughride/road/load.hpp"
#include "roughride/signal/timeseries.hpp"

using namespace roughride;
using test::expect_input_error;
namespace fs = std::filesystem;

namespace {
fs::path dir() {
  static const fs::path d = [] {
    const fs::path p = fs::path(testing::TempDir()) / ("roughride-reader-bounds-" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string erd(const std::string& line2, const std::string& data = "0\n0.001\n0\n") {
  return "ERDFILEV2.00\n" + line2 + "\nUNITSNAM m\nEND\n" + data;
}
}  // namespace

TEST(ReaderBounds, ErdHeaderFieldsAreCheckedInTheirRanges) {
  struct Case {
    const char* line2;
    const char* field;
  };
  for (const Case& c : std::vector<Case>{{"1, -3, -1, 1, 5, 0.25, -1,", "samples"},
                                         {"1, 2.5, -1, 1, 5, 0.25, -1,", "samples"},
                                         {"1, 3, -1, 1, 5, 1e300, -1,", "interval"},
                                         {"1, 3, -1, 1, 5, 2000, -1,", "interval"},
                                         {"1, 0, -1, 1, 5, 999, -1,", "interval"}}) {
    const std::string p = write("range.erd", erd(c.line2));
    std::string data;  // the last case: 2e6 samples of 999 m run past 1e9 m
    if (std::string(c.line2).find("999") != std::string::npos) {
      for (int i = 0; i < 1100000; ++i) data += "0\n";
      write("range.erd", erd(c.line2, data));
    }
    const InputError e = expect_input_error([&] { read_erd_profile(p); });
    EXPECT_EQ(e.field(), c.field) << c.line2 << ": " << e.what();
    EXPECT_EQ(e.line(), 2) << c.line2;
  }
  // A count of 0 is "not stated" and reads.
  EXPECT_EQ(read_erd_profile(write("zero.erd", erd("1, 0, -1, 1, 5, 0.25, -1,"))).samples(), 3u);
}

TEST(ReaderBounds, AColumnNamedTwiceIsRefused) {
  const InputError t = expect_input_error([&] { parse_csv_table("t,a,a\n0,1,2\n0.1,1,2\n", "twice.csv"); });
  test::expect_location(t, "twice.csv", 1, "a", "twice");
  const InputError r = expect_input_error([&] { read_csv_profile(write("twice.csv", "x,z,z\n0,0,0\n1,0,0\n")); });
  EXPECT_EQ(r.field(), "z") << r.what();
  EXPECT_EQ(r.line(), 1);
}

TEST(ReaderBounds, AnOpenCrgIncludeTreeIsBoundedInFiles) {
  // Six levels (within the depth bound), each file including the next ten
  // times: 10⁶ reads without a budget over the whole tree; refused after 64.
  const std::string leaf = write("leaf.crg", "$CT\nleaf\n$\n");
  for (int level = 5; level >= 0; --level) {
    std::string text = "$ROAD_CRG_FILE\n";
    const std::string next = level == 5 ? "leaf.crg" : "level" + std::to_string(level + 1) + ".crg";
    for (int k = 0; k < 10; ++k) text += next + "\n";
    text += "$\n";
    write("level" + std::to_string(level) + ".crg", text);
  }
  const InputError e = expect_input_error([&] { read_crg_profile((dir() / "level0.crg").string()); });
  EXPECT_NE(e.detail().find("more than 64 included files"), std::string::npos) << e.what();
  (void)leaf;
}

TEST(ReaderBounds, AFifoOrADeviceAsARoadIsNamedAsSuch) {
  const fs::path fifo = dir() / "road.csv";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const InputError f = expect_input_error([&] { load_road(fifo.string(), {}); });
  EXPECT_NE(f.detail().find("a FIFO"), std::string::npos) << f.what();
  const InputError d = expect_input_error([&] { load_road("/dev/zero", {}); });
  EXPECT_NE(d.detail().find("a device"), std::string::npos) << d.what();
  const std::string inc = write("include_fifo.crg", "$ROAD_CRG_FILE\nroad.csv\n$\n");
  const InputError c = expect_input_error([&] { read_crg_profile(inc); });
  EXPECT_NE(c.detail().find("a FIFO"), std::string::npos) << c.what();
  fs::remove(fifo);
}

TEST(ReaderBounds, TheIriNeedsAnIntervalThatShowsItsWavelengths) {
  // Three samples 1e8 m apart have no IRI; nor has an interval so fine that
  // its 11 m start needs more samples than an array may hold (the count
  // overflowed a long before).
  const std::vector<double> z = {0, 0.001, 0};
  const InputError coarse = expect_input_error([&] { iri(z, 1e8); });
  EXPECT_EQ(coarse.field(), "dx");
  EXPECT_NE(coarse.detail().find("too coarse"), std::string::npos) << coarse.what();
  const InputError fine = expect_input_error([&] { iri(z, 1e-300); });
  EXPECT_EQ(fine.field(), "dx");
  EXPECT_EQ(fine.detail().find("9223372036854775809"), std::string::npos) << fine.what();
  // At the bound the IRI is computed.
  std::vector<double> ok(200, 0.0);
  EXPECT_EQ(iri(ok, kMaxIriInterval), 0.0);
}

TEST(ReaderBounds, AGeneratedRoadRefusesALengthThatIsNotOne) {
  for (const double length : std::vector<double>{-100.0, std::nan(""), INFINITY}) {
    RoadLoadOptions o;
    o.length = length;
    const InputError e = expect_input_error([&] { load_road("iso8608:C", o); });
    EXPECT_EQ(e.field(), "--length") << length;
  }
  RoadLoadOptions o;
  o.dx = 5000;
  EXPECT_EQ(expect_input_error([&] { load_road("iso8608:C", o); }).field(), "--dx");
  // A spec of 300 characters is an unknown spec, not a file-system error.
  EXPECT_THROW(generator_spec(std::string(300, 'a')), InputError);
}
