// The command line under hostile arguments: work sized by an argument is
// refused with its number before anything runs (exit 2, never bad_alloc or
// exit 1); a device or FIFO is never read as a table; `-o -` keeps standard
// output for the data; a calibration study names only files in its own
// folder unless --allow-outside-paths; a file's bytes are never echoed raw.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "cli_util.hpp"

using roughride::test::run_cli;
namespace fs = std::filesystem;

namespace {
fs::path dir() { return roughride::test::cli_temp_dir("hardening-cli"); }
std::string write(const std::string& name, const std::string& text) {
  return roughride::test::write_test_file(dir(), name, text);
}
}  // namespace

TEST(HardeningCli, WorkSizedByAnArgumentIsRefusedBeforeItStarts) {
  const std::string road = (dir() / "road.csv").string();
  ASSERT_EQ(run_cli("road generate --psd iso8608:C --length 100 -o " + road).status, 0);
  const std::string series = write("series.csv", "t,a\n0,0\n0.01,1\n0.02,0\n0.03,-1\n0.04,0\n0.05,1\n0.06,0\n0.07,-1\n0.08,0\n");
  struct Case {
    std::string args, field;
  };
  for (const Case& c : std::vector<Case>{
           {"simulate quarter-car --road " + road + " --speed 20 --rate 1e9 -o /dev/null", "--rate"},
           {"simulate quarter-car --road " + road + " --speed 20 --duration 1e12 -o /dev/null", "--duration"},
           {"simulate quarter-car --road " + road + " --speed 20 --distance 1e12 --longitudinal coastdown -o /dev/null",
            "--distance"},
           {"road generate --psd iso8608:C --length 1e12 -o /dev/null", "length"},
           {"road generate --psd iso8608:C --length -100 -o /dev/null", "--length"},
           {"signal " + series + " resample --column a --to-rate 1e12 -o /dev/null", "--to-rate"},
           {"signal " + series + " average --runs " + series + " --column a --step 1e-12", "--step"},
       }) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find("field '" + c.field + "'"), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.find("bad_alloc"), std::string::npos) << r.out;
  }
}

TEST(HardeningCli, DevicesAndNamesTooLongAreNamedAsSuch) {
  for (const std::string& args : {std::string("signal /dev/zero stats --column a"),
                                  std::string("vibration /dev/zero --z a"),
                                  std::string("coastdown /dev/zero"), std::string("model check /dev/zero")}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("device"), std::string::npos) << args << "\n" << r.out;
  }
  const auto r = run_cli("road generate --psd " + std::string(300, 'a') + " -o /dev/null");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.find("filesystem error"), std::string::npos) << r.out;
}

TEST(HardeningCli, DashOutputKeepsStandardOutputForTheData) {
  const auto r = run_cli("simulate quarter-car --road iso8608:C --length 50 --speed 36 --rate 100 -o -", false);
  ASSERT_EQ(r.status, 0) << r.out;
  // Every line after the header is a row of numbers: the summary went to stderr.
  std::size_t lines = 0, pos = r.out.find('\n') + 1;
  while (pos < r.out.size()) {
    const std::size_t end = r.out.find('\n', pos);
    const std::string line = r.out.substr(pos, end - pos);
    EXPECT_EQ(line.find_first_not_of("0123456789.,-+e"), std::string::npos) << line;
    ++lines;
    pos = end + 1;
  }
  EXPECT_GT(lines, 100u);
}

TEST(HardeningCli, AStudyNamesOnlyFilesInItsFolderUnlessAllowed) {
  const fs::path study_dir = dir() / "received";
  fs::create_directories(study_dir);
  ASSERT_EQ(run_cli("road generate --psd iso8608:C --length 100 -o " + (dir() / "outside.csv").string()).status, 0);
  const std::string study = roughride::test::write_test_file(study_dir, "study.yaml",
                                                             "model: quarter-car\n"
                                                             "parameters:\n  ks: {min: 8000, max: 40000}\n"
                                                             "runs:\n  r: {road: ../outside.csv, speed_kmh: 50}\n"
                                                             "terms:\n  - {kind: acceleration_r2, run: r, channel: body.az, "
                                                             "measured: /etc/passwd}\n"
                                                             "output: ../../fitted.yaml\n");
  const auto r = run_cli("calibrate " + study + " --quiet --evaluate-only");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("leads out of the study's folder"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--allow-outside-paths"), std::string::npos) << r.out;
  // The road alone, and an absolute path alone, are refused too.
  std::string text = "model: quarter-car\nparameters:\n  ks: {min: 8000, max: 40000}\n"
                     "runs:\n  r: {road: ../outside.csv, speed_kmh: 50}\n"
                     "terms:\n  - {kind: natural_frequency, run: r, channel: body.az, measured_hz: 1.2, band: [0.5, 4]}\n";
  const auto road = run_cli("calibrate " + roughride::test::write_test_file(study_dir, "road.yaml", text) +
                            " --quiet --evaluate-only");
  EXPECT_EQ(road.status, 2) << road.out;
  EXPECT_NE(road.out.find("field 'runs.r.road'"), std::string::npos) << road.out;
  text.replace(text.find("../outside.csv"), 14, (dir() / "outside.csv").string());
  const auto absolute = run_cli("calibrate " + roughride::test::write_test_file(study_dir, "absolute.yaml", text) +
                                " --quiet --evaluate-only");
  EXPECT_EQ(absolute.status, 2) << absolute.out;
  EXPECT_NE(absolute.out.find("is an absolute path"), std::string::npos) << absolute.out;
  // Allowed, the road reads and the next refusal is about /etc/passwd's
  // content, quoted short and printable, not its lines.
  const auto a = run_cli("calibrate " + study + " --quiet --evaluate-only --allow-outside-paths");
  EXPECT_EQ(a.status, 2) << a.out;
  EXPECT_EQ(a.out.find("runs.r.road"), std::string::npos) << a.out;
  EXPECT_LT(a.out.size(), 600u) << a.out;
}
