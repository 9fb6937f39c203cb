// `model show` writes the model file as it is, `--set` of an
// unused parameter is refused, and every model-file mistake is exit 2 with
// the file named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.hpp"

using roughride::test::run_cli;

namespace {

std::filesystem::path temp_dir() { return roughride::test::cli_temp_dir("show-cli"); }

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string write_file(const std::string& name, const std::string& text) {
  return roughride::test::write_test_file(temp_dir(), name, text);
}

}  // namespace

TEST(ModelShowCli, PrintsTheBuiltinFileAsItIsWritten) {
  for (const char* name : {"quarter-car", "tatra-815"}) {
    const auto r = run_cli(std::string("model show ") + name, false);
    ASSERT_EQ(r.status, 0) << r.out;
    const std::string file = read_file(std::filesystem::path(ROUGHRIDE_SOURCE_DIR) / "models" / (std::string(name) + ".yaml"));
    EXPECT_EQ(r.out, file) << name;
  }
}

TEST(ModelShowCli, SetIsWrittenIntoTheFileAndTheFileReadsBackTheSame) {
  const auto shown = run_cli("model show quarter-car --set ms=400 --set kt=200000", false);
  ASSERT_EQ(shown.status, 0) << shown.out;
  EXPECT_NE(shown.out.find("ms: 400 "), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("kt: 200000 "), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("stiffness: kt"), std::string::npos);  // expressions kept
  const std::string path = write_file("qc.yaml", shown.out);
  const auto a = run_cli("model check '" + path + "' --json", false);
  const auto b = run_cli("model check quarter-car --set ms=400 --set kt=200000 --json", false);
  ASSERT_EQ(a.status, 0) << a.out;
  ASSERT_EQ(b.status, 0) << b.out;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_DOUBLE_EQ(ja["total_mass"].get<double>(), 435.0);  // 400 + 35 kg
  EXPECT_EQ(ja["total_mass"], jb["total_mass"]);
  EXPECT_EQ(ja["static_tire_loads"], jb["static_tire_loads"]);
  // On the saved file, --set still changes the model.
  const auto c = run_cli("model check '" + path + "' --set mu=65 --json", false);
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(c.out)["total_mass"].get<double>(), 465.0);
}

TEST(ModelShowCli, JsonShowsResolvedValues) {
  const auto r = run_cli("model show quarter-car --set ms=300 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["file"]["bodies"]["body"]["mass"].get<double>(), 300.0);
  EXPECT_DOUBLE_EQ(j["file"]["tires"]["tire"]["stiffness"].get<double>(), 160000.0);
}

TEST(ModelShowCli, SetOfAnUnusedParameterIsRefusedNamingIt) {
  const std::string path = write_file("unused.yaml", R"(name: u
parameters:
  m: 10
  forgotten: 3
bodies:
  b: {mass: m, dofs: [z]}
)");
  for (const std::string verb : {"model show", "model check", "modes"}) {
    const auto r = run_cli(verb + " '" + path + "' --set forgotten=5");
    EXPECT_EQ(r.status, 2) << verb << ": " << r.out;
    EXPECT_NE(r.out.find("forgotten"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("used by no field"), std::string::npos) << r.out;
  }
}

TEST(ModelShowCli, FileMistakesAreExitTwoNamingFileAndLine) {
  const std::string body = "bodies:\n  b: {mass: 10, dofs: [z]}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"nonscalar.yaml", "name: m\n? [a, b]\n: 1\n" + body},
      {"duplicate.yaml", "name: m\n" + body + "name: again\n"},
      {"hex.yaml", "name: m\nbodies:\n  b: {mass: 0x100, dofs: [z]}\n"},
  };
  for (const auto& [name, text] : cases) {
    const std::string path = write_file(name, text);
    for (const std::string verb : {"model check", "model show"}) {
      const auto r = run_cli(verb + " '" + path + "'");
      EXPECT_EQ(r.status, 2) << name << ": " << r.out;
      EXPECT_NE(r.out.find(path + ":"), std::string::npos) << name << ": " << r.out;  // file:line
      EXPECT_EQ(r.out.find("bad conversion"), std::string::npos) << r.out;
    }
  }
}

TEST(ModelShowCli, InvalidUtf8IsAnInputErrorForJsonOutput) {
  const std::string path = write_file("latin1.yaml", "name: caf\xe9\nbodies:\n  b: {mass: 10, dofs: [z]}\n");
  for (const std::string verb : {"model show", "model check"}) {
    const auto r = run_cli(verb + " '" + path + "' --json");
    EXPECT_EQ(r.status, 2) << verb << ": " << r.out;
    EXPECT_NE(r.out.find(path), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("UTF-8"), std::string::npos) << r.out;
  }
}
