// Profile files: round trips, the real measured examples, OpenCRG text and
// binary grids, and every malformed-input case naming line and field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "roughride/error.hpp"
#include "roughride/road/formats.hpp"
#include "roughride/road/generate.hpp"
#include "roughride/road/load.hpp"

using namespace roughride;

namespace {

std::string temp_path(const std::string& name) {
  static int counter = 0;
  return testing::TempDir() + "roughride_road_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" + name;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = temp_path(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

struct Caught {
  bool thrown = false;
  int line = -1;
  std::string field, message;
};

template <class F>
Caught catch_input(F fn) {
  Caught c;
  try {
    fn();
  } catch (const InputError& e) {
    c.thrown = true;
    c.line = e.line();
    c.field = e.field();
    c.message = e.what();
  }
  return c;
}

RoadProfile two_track() {
  GenerateOptions g;
  g.length = 50;
  g.dx = 0.05;
  g.tracks = 2;
  g.coherence = parse_coherence("piecewise:n1=0.1", 1.8);
  RoadProfile r = generate_profile(parse_psd_spec("iso8608:D"), g);
  r.x0 = 12.5;
  return r;
}

const std::string kData = ROUGHRIDE_DATA_DIR;

}  // namespace

TEST(RoadFormats, CsvRoundTrip) {
  const RoadProfile r = two_track();
  const std::string p = temp_path("two.csv");
  write_csv_profile(r, p);
  const RoadProfile back = read_csv_profile(p);
  EXPECT_EQ(back.track_names, r.track_names);
  EXPECT_EQ(back.tracks, r.tracks);  // shortest round-trip form: exact
  EXPECT_NEAR(back.dx, 0.05, 1e-12);
  EXPECT_NEAR(back.x0, 12.5, 1e-12);
  // In mm, the header carries the unit and the reader scales back.
  const std::string pmm = temp_path("two_mm.csv");
  write_csv_profile(r, pmm, "mm");
  const RoadProfile mm = read_csv_profile(pmm);
  for (std::size_t i = 0; i < r.samples(); ++i) EXPECT_NEAR(mm.tracks[1][i], r.tracks[1][i], 1e-15);
  // One track keeps its column name.
  RoadProfile one = r;
  one.tracks.resize(1);
  one.track_names = {"z"};
  const std::string p1 = temp_path("one.csv");
  write_csv_profile(one, p1);
  EXPECT_EQ(read_csv_profile(p1).track_names, std::vector<std::string>{"z"});
  // A file in mm without a unit in the header: --units mm.
  const std::string raw = write_file("raw.csv", "# measured\nx,z\n0,1.5\n0.25,2.5\n0.5,-1\n");
  ProfileReadOptions o;
  o.units = "mm";
  EXPECT_NEAR(read_csv_profile(raw, o).tracks[0][1], 2.5e-3, 1e-18);
  // right,left columns are stored as left, right.
  const std::string swapped = write_file("swap.csv", "x,right,left\n0,1,2\n1,3,4\n");
  EXPECT_EQ(read_csv_profile(swapped).tracks[0], (std::vector<double>{2, 4}));
}

TEST(RoadFormats, ErdRoundTrip) {
  const RoadProfile r = two_track();
  const std::string p = temp_path("two.erd");
  write_erd_profile(r, p, "mm");
  const RoadProfile back = read_erd_profile(p);
  EXPECT_EQ(back.track_names, r.track_names);
  ASSERT_EQ(back.samples(), r.samples());
  EXPECT_NEAR(back.dx, 0.05, 1e-15);
  EXPECT_NEAR(back.x0, 12.5, 1e-12);
  for (std::size_t i = 0; i < r.samples(); ++i) {
    EXPECT_NEAR(back.tracks[0][i], r.tracks[0][i], 1e-15);
    EXPECT_NEAR(back.tracks[1][i], r.tracks[1][i], 1e-15);
  }
  // Through the generic writer/reader (by extension), in m: exact.
  const std::string pm = temp_path("m.erd");
  write_profile(r, pm);
  RoadLoadOptions lo;
  EXPECT_EQ(load_road(pm, lo).tracks, r.tracks);
}

TEST(RoadFormats, ErdLtppLayout) {
  // Three channels in fixed 8-character fields, units mm, the left and right
  // channels found by label.
  const std::string p = write_file("ltpp.erd",
                                   "ERDFILEV2.00\n"
                                   "      3,      4,     -1,      1,      5,       0.0250,     -1,\n"
                                   "TITLE   LTPP SPS Section: Run 1\n"
                                   "UNITSNAMmm      mm      mm\n"
                                   "LABELS  Center  Left    Right\n"
                                   "XUNITS  m\n"
                                   "DATE    11/Apr/1997\n"
                                   "\n"
                                   "END\n"
                                   " 0.0 1.0 2.0\n"
                                   " 0.1 1.1 2.1\n"
                                   " 0.2 1.2 2.2\n"
                                   " 0.3 1.3 2.3\n");
  const RoadProfile r = read_erd_profile(p);
  EXPECT_NEAR(r.dx, 0.025, 1e-15);
  ASSERT_EQ(r.samples(), 4u);
  EXPECT_NEAR(r.tracks[0][2], 1.2e-3, 1e-15);  // left
  EXPECT_NEAR(r.tracks[1][3], 2.3e-3, 1e-15);  // right
}

TEST(RoadFormats, MeasuredPlainTextFiles) {
  RoadLoadOptions o;
  const RoadProfile reg = load_road(kData + "/profiles/geodetic_0.25m.txt", o);
  EXPECT_EQ(reg.samples(), 2177u);
  EXPECT_NEAR(reg.dx, 0.25, 1e-12);
  EXPECT_NEAR(reg.x0, 478.0, 1e-12);
  EXPECT_EQ(reg.track_names, std::vector<std::string>{"z"});
  EXPECT_DOUBLE_EQ(reg.tracks[0][0], 583.1370);  // absolute elevations kept
  // The irregular file is resampled onto its mean spacing, with a warning.
  testing::internal::CaptureStderr();
  const RoadProfile irr = load_road(kData + "/profiles/geodetic_irregular.txt", o);
  const std::string warn = testing::internal::GetCapturedStderr();
  EXPECT_NE(warn.find("roughride: warning:"), std::string::npos);
  EXPECT_NEAR(irr.dx, 0.25, 1e-9);
  EXPECT_NEAR(irr.x0, 478.0, 1e-12);
  EXPECT_NEAR(irr.x0 + irr.length(), 1022.0, 1e-6);
  EXPECT_DOUBLE_EQ(irr.tracks[0][0], 583.1370);
  // Linear interpolation: the same road within the levelling's scatter.
  double maxdiff = 0;
  for (std::size_t i = 0; i < std::min(reg.samples(), irr.samples()); ++i)
    maxdiff = std::max(maxdiff, std::abs(reg.tracks[0][i] - irr.tracks[0][i]));
  EXPECT_LT(maxdiff, 0.02);
  o.strict = true;
  const Caught c = catch_input([&] { load_road(kData + "/profiles/geodetic_irregular.txt", o); });
  EXPECT_TRUE(c.thrown);
  EXPECT_GE(c.line, 3);
  EXPECT_EQ(c.field, "x");
  // An explicit resampling interval.
  o.strict = false;
  o.resample_dx = 0.1;
  testing::internal::CaptureStderr();
  EXPECT_NEAR(load_road(kData + "/profiles/geodetic_irregular.txt", o).dx, 0.1, 1e-12);
  testing::internal::GetCapturedStderr();
}

namespace {
const char* kCrgHeader =
    "* a 3-section test grid\n"
    "$CT\n"
    "test grid for roughride\n"
    "$\n"
    "$ROAD_CRG                 ! road parameters\n"
    "REFERENCE_LINE_START_U   = 10.0\n"
    "REFERENCE_LINE_END_U     = 12.0\n"
    "REFERENCE_LINE_INCREMENT = 0.5\n"
    "$\n"
    "$KD_Definition\n"
    "#:%s\n"
    "D:long section at v = -1.000,m\n"
    "D:long section at v = 0.000,m\n"
    "D:long section at v = 1.000,m\n"
    "$\n"
    "$$$$\n";

double grid_z(int i, double v) { return 0.01 * i + 0.002 * v; }

std::string crg_header(const char* fmt) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, kCrgHeader, fmt);
  return buf;
}
}  // namespace

TEST(RoadFormats, OpenCrgTextGrid) {
  std::string text = crg_header("LRFI");
  for (int i = 0; i < 5; ++i) {
    for (double v : {-1.0, 0.0, 1.0}) {
      char f[16];
      if (i == 2 && v == 1.0)
        std::snprintf(f, sizeof f, "%10s", "*missing*");
      else
        std::snprintf(f, sizeof f, "%10.7f", grid_z(i, v));
      text += f;
    }
    text += "\n";
  }
  const std::string p = write_file("grid.crg", text);
  ProfileReadOptions o;
  o.lateral_offsets = {0.5, -0.9};
  const RoadProfile r = read_crg_profile(p, o);
  ASSERT_EQ(r.samples(), 5u);
  EXPECT_NEAR(r.x0, 10.0, 1e-12);
  EXPECT_NEAR(r.dx, 0.5, 1e-12);
  EXPECT_EQ(r.track_names, (std::vector<std::string>{"left", "right"}));
  for (int i = 0; i < 5; ++i) {
    // The missing cell takes its neighbour's value (OpenCRG's default).
    const double left = i == 2 ? grid_z(i, 0.0) : grid_z(i, 0.5);
    EXPECT_NEAR(r.tracks[0][std::size_t(i)], left, 1e-7) << i;
    EXPECT_NEAR(r.tracks[1][std::size_t(i)], grid_z(i, -0.9), 1e-7) << i;
  }
  // By extension through load_road, one centre profile.
  RoadLoadOptions lo;
  const RoadProfile c = load_road(p, lo);
  EXPECT_EQ(c.track_names, std::vector<std::string>{"z"});
  EXPECT_NEAR(c.tracks[0][4], grid_z(4, 0.0), 1e-7);
  // Outside the grid.
  o.lateral_offsets = {1.5};
  const Caught out = catch_input([&] { read_crg_profile(p, o); });
  EXPECT_TRUE(out.thrown);
  EXPECT_EQ(out.field, "offsets");
}

TEST(RoadFormats, OpenCrgBinaryGrid) {
  std::string data = crg_header("KRBI");
  for (int i = 0; i < 5; ++i)
    for (double v : {-1.0, 0.0, 1.0}) {
      const float f = float(grid_z(i, v));
      std::uint32_t b;
      std::memcpy(&b, &f, 4);
      for (int k = 3; k >= 0; --k) data += char((b >> (8 * k)) & 0xff);  // big-endian
    }
  // The payload is a sequence of 80-byte cards: the last one padded.
  while ((data.size() - crg_header("KRBI").size()) % 80) data += '\0';
  const std::string p = write_file("grid_bin.crg", data);
  ProfileReadOptions o;
  o.tracks = 2;
  o.track_width = 1.0;  // v = +0.5 (left) and -0.5 (right)
  testing::internal::CaptureStderr();
  const RoadProfile r = read_crg_profile(p, o);
  // An intact, padded file draws no "not a whole number of records" warning.
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  ASSERT_EQ(r.samples(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(r.tracks[0][std::size_t(i)], grid_z(i, 0.5), 1e-7);
    EXPECT_NEAR(r.tracks[1][std::size_t(i)], grid_z(i, -0.5), 1e-7);
  }
}

TEST(RoadFormats, MalformedCsv) {
  struct Case {
    const char* name;
    const char* text;
    int line;
    const char* field;
  };
  const Case cases[] = {
      {"nonincreasing", "x,z\n0,0\n0.1,0\n0.1,0\n", 4, "x"},
      {"decreasing", "0 0\n0.1 0\n0.05 0\n", 3, "x"},
      {"nan", "x,z\n0,0\n0.1,nan\n", 3, "z"},
      {"inf", "x,z\n0,0\n0.1,inf\n", 3, "z"},
      {"blank", "x,left,right\n0,0,0\n0.1,,0\n", 3, "left"},
      {"missing_column", "x,left,right\n0,0,0\n0.1,0\n", 3, "right"},
      {"missing_column_text", "0 0 0\n0.25 1\n", 2, "right"},
      {"extra_column", "x,z\n0,0\n0.1,0,5\n", 3, ""},
      {"not_a_number", "x,z\n0,0\n0.1,abc\n", 3, "z"},
      {"bad_x", "x,z\n0,0\nten,1\n", 3, "x"},
      {"header_only", "x,z\n# nothing\n", 0, ""},
      {"one_sample", "x,z\n0,1\n", 0, ""},
      {"too_many_columns", "x,a,b,c\n0,1,2,3\n", 1, ""},
      {"unknown_unit", "x,z [furlong]\n0,1\n1,2\n", 1, "z [furlong]"},
  };
  for (const Case& c : cases) {
    const std::string p = write_file(std::string(c.name) + ".csv", c.text);
    const Caught e = catch_input([&] { read_csv_profile(p); });
    EXPECT_TRUE(e.thrown) << c.name;
    EXPECT_EQ(e.line, c.line) << c.name << ": " << e.message;
    EXPECT_EQ(e.field, c.field) << c.name << ": " << e.message;
    EXPECT_NE(e.message.find(p), std::string::npos) << c.name << ": message names the file";
  }
  // Irregular spacing refused with strict, resampled otherwise.
  const std::string irr = write_file("irregular.csv", "x,z\n0,0\n0.1,1\n0.2,2\n0.35,3\n0.4,4\n");
  ProfileReadOptions strict;
  strict.strict = true;
  const Caught e = catch_input([&] { read_csv_profile(irr, strict); });
  EXPECT_TRUE(e.thrown);
  EXPECT_EQ(e.line, 5);
  testing::internal::CaptureStderr();
  const RoadProfile r = read_csv_profile(irr);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("irregular"), std::string::npos);
  EXPECT_NEAR(r.dx, 0.1, 1e-12);
  EXPECT_NEAR(r.tracks[0][3], 2.0 + 1.0 * (0.3 - 0.2) / 0.15, 1e-12);
  // Missing file.
  EXPECT_TRUE(catch_input([] { read_csv_profile("/nonexistent/road.csv"); }).thrown);
}

TEST(RoadFormats, MalformedErd) {
  struct Case {
    const char* name;
    const char* text;
    int line;
    const char* field;
  };
  const Case cases[] = {
      {"first_line", "ERD\n2, 2, -1, 1, 5, 0.25, -1\nEND\n0 0\n", 1, ""},
      {"short_line2", "ERDFILEV2.00\n2, 2, -1\nEND\n", 2, ""},
      {"bad_interval", "ERDFILEV2.00\n1, 2, -1, 1, 5, 0, -1\nEND\n0\n1\n", 2, "interval"},
      {"no_end", "ERDFILEV2.00\n1, 2, -1, 1, 5, 0.25, -1\nUNITSNAMmm\n", 3, "END"},
      {"bad_unit", "ERDFILEV2.00\n1, 2, -1, 1, 5, 0.25, -1\nUNITSNAMparsec\nEND\n1\n2\n", 3, "UNITSNAM"},
      {"mismatched", "ERDFILEV2.00\n2, 3, -1, 1, 5, 0.25, -1\nUNITSNAMmm      mm\nEND\n1 2\n3 4\n5\n", 7, ""},
      {"count", "ERDFILEV2.00\n2, 3, -1, 1, 5, 0.25, -1\nUNITSNAMmm      mm\nEND\n1 2\n3 4\n", 2, "samples"},
      {"nan", "ERDFILEV2.00\n2, 2, -1, 1, 5, 0.25, -1\nUNITSNAMmm      mm\nLABELS  Left    Right\nEND\n1 2\nnan 4\n", 7, "Left"},
  };
  for (const Case& c : cases) {
    const std::string p = write_file(std::string(c.name) + ".erd", c.text);
    testing::internal::CaptureStderr();
    const Caught e = catch_input([&] { read_erd_profile(p); });
    testing::internal::GetCapturedStderr();
    EXPECT_TRUE(e.thrown) << c.name;
    EXPECT_EQ(e.line, c.line) << c.name << ": " << e.message;
    EXPECT_EQ(e.field, c.field) << c.name << ": " << e.message;
  }
}

TEST(RoadFormats, MalformedCrg) {
  const std::string no_end = write_file("noend.crg", "$CT\nx\n$\n$KD_Definition\n#:LRFI\nD:long section 1,m\n$\n");
  EXPECT_EQ(catch_input([&] { read_crg_profile(no_end); }).field, "$$$$");
  const std::string one = write_file("one.crg", "$KD_Definition\n#:LRFI\nD:long section 1,m\n$\n$$$$\n 0.0000000\n");
  EXPECT_EQ(catch_input([&] { read_crg_profile(one); }).field, "D:long section");
  const std::string partial = write_file("partial.crg", crg_header("LRFI") + " 0.0000000 0.0000000 0.0000000\n 0.0000000\n");
  const Caught e = catch_input([&] { read_crg_profile(partial); });
  EXPECT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("mismatched"), std::string::npos) << e.message;
}

// ---- Readers that never turn a damaged file into numbers ----

namespace {
std::string be_float(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  std::string s;
  for (int k = 3; k >= 0; --k) s += char((b >> (8 * k)) & 0xff);
  return s;
}

// A KRBI grid of 5 records × 3 sections, padded to 80-byte cards.
std::string krbi_grid(float (*z)(int, int)) {
  std::string data = crg_header("KRBI");
  const std::size_t start = data.size();
  for (int i = 0; i < 5; ++i)
    for (int v = 0; v < 3; ++v) data += be_float(z(i, v));
  while ((data.size() - start) % 80) data += '\0';
  return data;
}

// Writes a CRG file and reads it, expecting a refusal.
Caught crg_error(const std::string& name, const std::string& text) {
  const std::string p = write_file(name, text);
  const Caught c = catch_input([&] { read_crg_profile(p); });
  EXPECT_TRUE(c.thrown) << name;
  return c;
}

std::string lrfi_line(std::initializer_list<const char*> fields) {
  std::string line;
  char f[32];
  for (const char* v : fields) {
    std::snprintf(f, sizeof f, "%10s", v);
    line += f;
  }
  return line + "\n";
}
}  // namespace

TEST(RoadFormats, CrgBinaryDamagedInTransferIsRefused) {
  // A CR LF -> LF conversion of the payload drops bytes: the payload is no
  // longer a whole number of 80-byte cards and would read as ±1e38 m.
  std::string data = krbi_grid([](int i, int) { return 0.01f * float(i); });
  // A CR LF pair inside a value (record 2, section 3: a tiny number).
  const std::size_t start = crg_header("KRBI").size();
  data[start + 20] = '\r';
  data[start + 21] = '\n';
  const std::string p = write_file("lf.crg", data);
  ASSERT_FALSE(catch_input([&] { read_crg_profile(p); }).thrown);  // intact: fine
  std::string damaged = data;
  damaged.erase(start + 20, 1);  // the CR is lost
  const std::string q = write_file("lf_damaged.crg", damaged);
  const Caught c = catch_input([&] { read_crg_profile(q); });
  ASSERT_TRUE(c.thrown);
  EXPECT_NE(c.message.find(q), std::string::npos) << c.message;
  EXPECT_NE(c.message.find("80-byte"), std::string::npos) << c.message;
}

TEST(RoadFormats, CrgImplausibleBinaryValuesAreRefused) {
  const Caught c = crg_error("huge.crg", krbi_grid([](int i, int) { return i == 3 ? 3e38f : 0.0f; }));
  EXPECT_EQ(c.field, "z");
  EXPECT_NE(c.message.find("record 4"), std::string::npos) << c.message;
  crg_error("inf.crg", krbi_grid([](int i, int) { return i == 1 ? INFINITY : 0.0f; }));
}

TEST(RoadFormats, CrgMissingSlopeCellIsRefused) {
  std::string text = crg_header("LRFI");
  const std::string at = "D:long section at v = -1.000,m\n";
  text.insert(text.find(at), "D:reference line slope,m/m\n");
  for (int i = 0; i < 5; ++i)
    text += lrfi_line({i == 3 ? "*missing*" : "0.0010000", "0.0000000", "0.0000000", "0.0000000"});
  const Caught c = crg_error("slope.crg", text);
  EXPECT_EQ(c.field, "reference line slope");
  EXPECT_GT(c.line, 0);
}

TEST(RoadFormats, CrgSecondFormatLineIsRefused) {
  std::string text = crg_header("LRFI");
  text.insert(text.find("#:LRFI\n") + 7, "#:KRBI\n");
  for (int i = 0; i < 5; ++i) text += lrfi_line({"0.0", "0.0", "0.0"});
  const Caught c = crg_error("twofmt.crg", text);
  EXPECT_EQ(c.field, "#:");
  EXPECT_EQ(c.line, 12);
}

TEST(RoadFormats, CrgTextGarbageIsNotAMissingCell) {
  std::string text = crg_header("LRFI");
  for (int i = 0; i < 5; ++i) text += lrfi_line({"0.0", i == 1 ? "0.0x" : "0.0", "0.0"});
  const Caught c = crg_error("garbage.crg", text);
  EXPECT_EQ(c.line, 18);
  EXPECT_NE(c.message.find("0.0x"), std::string::npos) << c.message;
}

// The LRFI test grid: grid_z at v = -1, 0, 1 for 5 records.
std::string lrfi_grid() {
  std::string grid = crg_header("LRFI");
  for (int i = 0; i < 5; ++i) {
    char f[3][16];
    for (int v = 0; v < 3; ++v) std::snprintf(f[v], sizeof f[v], "%.7f", grid_z(i, v - 1.0));
    grid += lrfi_line({f[0], f[1], f[2]});
  }
  return grid;
}

TEST(RoadFormats, CrgIncludesAnotherFile) {
  // The standard's samples keep the grid in one file and include it:
  // $ROAD_CRG_FILE, the name relative to the including file.
  const std::string grid = lrfi_grid();
  const std::filesystem::path dir = temp_path("include_dir");
  std::filesystem::create_directories(dir / "data");
  std::ofstream(dir / "data" / "grid.crg") << grid;
  std::ofstream(dir / "main.crg") << "$CT\nincludes the grid\n$\n$ROAD_CRG_FILE\ndata/grid.crg\n$\n";
  ProfileReadOptions o;
  o.lateral_offsets = {0.5};
  const RoadProfile r = read_crg_profile((dir / "main.crg").string(), o);
  ASSERT_EQ(r.samples(), 5u);
  EXPECT_NEAR(r.x0, 10.0, 1e-12);
  EXPECT_NEAR(r.tracks[0][4], grid_z(4, 0.5), 1e-7);
  // An absent include is named.
  std::ofstream(dir / "broken.crg") << "$ROAD_CRG_FILE\ndata/absent.crg\n$\n";
  const Caught c = catch_input([&] { read_crg_profile((dir / "broken.crg").string()); });
  ASSERT_TRUE(c.thrown);
  EXPECT_EQ(c.field, "$ROAD_CRG_FILE");
  EXPECT_EQ(c.line, 2);
  EXPECT_NE(c.message.find("absent.crg"), std::string::npos) << c.message;
  // A file that includes itself stops.
  std::ofstream(dir / "self.crg") << "$ROAD_CRG_FILE\nself.crg\n$\n";
  EXPECT_TRUE(catch_input([&] { read_crg_profile((dir / "self.crg").string()); }).thrown);
}

TEST(RoadFormats, CrgOffsetsLabelledBySide) {
  const std::string p = write_file("sides.crg", lrfi_grid());
  ProfileReadOptions o;
  o.lateral_offsets = {-0.9, 0.5};  // right first: still left = +0.5
  const RoadProfile r = read_crg_profile(p, o);
  EXPECT_EQ(r.track_names, (std::vector<std::string>{"left", "right"}));
  EXPECT_NEAR(r.tracks[0][3], grid_z(3, 0.5), 1e-7);
  EXPECT_NEAR(r.tracks[1][3], grid_z(3, -0.9), 1e-7);
}

TEST(RoadFormats, CsvImplausibleValuesAreRefused) {
  for (const char* z : {"1e308", "-1e308", "10001"}) {
    const std::string p = write_file("huge.csv", std::string("x,z\n0,0\n0.1,") + z + "\n0.2,0\n");
    const Caught c = catch_input([&] { read_csv_profile(p); });
    EXPECT_TRUE(c.thrown) << z;
    EXPECT_EQ(c.line, 3) << z;
    EXPECT_EQ(c.field, "z") << z;
  }
  // The bound is after units: 10 m written in mm is fine.
  const std::string mm = write_file("mm.csv", "x,z_mm\n0,0\n0.1,10000\n0.2,0\n");
  EXPECT_NEAR(read_csv_profile(mm).tracks[0][1], 10.0, 1e-12);
}

TEST(RoadFormats, CsvXSpanningTheDoublesIsRefused) {
  // UBSan: size_t(NaN) in the resampler when x spans ±1.7e308.
  const std::string p = write_file("span.txt", "-1.7e308 0\n0 0\n1.7e308 0\n");
  const Caught c = catch_input([&] { read_csv_profile(p); });
  EXPECT_TRUE(c.thrown);
  EXPECT_EQ(c.field, "x");
  EXPECT_EQ(c.line, 1);
  // A resampling interval that would need too many samples.
  const std::string q = write_file("irregular.txt", "0 0\n0.1 0\n0.35 0\n1000 0\n");
  ProfileReadOptions o;
  o.resample_dx = 1e-9;
  testing::internal::CaptureStderr();
  const Caught e = catch_input([&] { read_csv_profile(q, o); });
  testing::internal::GetCapturedStderr();
  EXPECT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("ROUGHRIDE_MAX_SAMPLES"), std::string::npos) << e.message;
}

TEST(RoadFormats, ErdHugeSampleCountsAreRefused) {
  // UBSan: long("41e151") overflowed; 1e15 samples reached a multi-GB reserve.
  for (const char* n : {"41e151", "1e15"}) {
    const std::string p =
        write_file("huge.erd", std::string("ERDFILEV2.00\n1, ") + n + ", -1, 1, 5, 0.25, -1,\nUNITSNAM m\nEND\n0\n0\n");
    const Caught c = catch_input([&] { read_erd_profile(p); });
    EXPECT_TRUE(c.thrown) << n;
    EXPECT_EQ(c.line, 2) << n;
    EXPECT_EQ(c.field, "samples") << n;
  }
  // A count the file cannot hold is only reserved as far as the file goes,
  // then reported as a mismatch.
  const std::string p = write_file("lying.erd", "ERDFILEV2.00\n1, 100000000, -1, 1, 5, 0.25, -1,\nUNITSNAM m\nEND\n0\n0\n");
  const Caught c = catch_input([&] { read_erd_profile(p); });
  EXPECT_TRUE(c.thrown);
  EXPECT_EQ(c.field, "samples");
  // Elevations are checked after units.
  const std::string q = write_file("tall.erd", "ERDFILEV2.00\n1, 3, -1, 1, 5, 0.25, -1,\nUNITSNAM m\nEND\n0\n2e4\n0\n");
  const Caught e = catch_input([&] { read_erd_profile(q); });
  EXPECT_TRUE(e.thrown);
  EXPECT_EQ(e.line, 6);
}

TEST(RoadFormats, LongRoadStringIsAnInputError) {
  // std::filesystem_error (ENAMETOOLONG) escaped for a --road over 255 characters.
  RoadLoadOptions o;
  o.length = 100;
  EXPECT_THROW(load_road(std::string(300, 'x'), o), InputError);
  // A long spec is still a spec.
  EXPECT_NO_THROW(load_road("iso8608:C," + std::string(300, ' '), o));
  EXPECT_THROW(load_road(std::string(300, 'y') + ".csv", o), InputError);
  EXPECT_THROW(read_profile_file(std::string(300, 'z'), o), InputError);
}
