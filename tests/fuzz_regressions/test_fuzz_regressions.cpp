// Replays saved fuzz inputs through the fuzz targets (fuzz/fuzz_targets.hpp):
// every file in tests/fuzz_regressions/inputs/<harness>/ and the seed corpora
// in fuzz/corpus/. The only acceptable outcomes are a result, an InputError
// or a NumericalError; run under `make test-sanitize`, memory errors and
// undefined behaviour fail too. A finding of `make fuzz` is added here by
// copying its artifact into inputs/<harness>/ (docs/robustness.md). Inputs
// named bug_* show bugs in code this suite does not own yet: they are left
// out of the replay and each has a skipped test below saying what is wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <typeinfo>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../../fuzz/fuzz_targets.hpp"
#include "roughride/limits.hpp"
#include "roughride/solve/spectral.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string().rfind("bug_", 0) != 0) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Seed folders of a harness (as scripts/fuzz.sh gives them).
std::vector<fs::path> seed_dirs(const fs::path& src, const std::string& harness) {
  if (harness == "fuzz_model") return {src / "models", src / "fuzz" / "corpus" / "model"};
  if (harness == "fuzz_calibrate_study") return {src / "fuzz" / "corpus" / "calibrate_study"};
  std::string name = harness.substr(std::string("fuzz_").size());  // fuzz_profile_crg -> crg
  if (name.rfind("profile_", 0) == 0) name = name.substr(std::string("profile_").size());
  std::vector<fs::path> dirs{src / "fuzz" / "corpus" / name};
  if (harness == "fuzz_profile_csv") dirs.push_back(src / "tests" / "data" / "profiles");
  if (harness == "fuzz_coastdown") dirs.push_back(src / "tests" / "data" / "coastdown");
  return dirs;
}

void replay(const fuzz::Target& t, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  testing::internal::CaptureStderr();
  try {
    t.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  } catch (const std::exception& e) {
    ADD_FAILURE() << t.name << " " << file << ": uncaught " << typeid(e).name() << ": " << e.what();
  } catch (...) {
    ADD_FAILURE() << t.name << " " << file << ": uncaught non-standard exception";
  }
  testing::internal::GetCapturedStderr();
}

class FuzzRegressions : public testing::Test {
 protected:
  void SetUp() override { roughride::set_max_samples(fuzz::kFuzzMaxSamples); }
  void TearDown() override { roughride::set_max_samples(0); }
};

}  // namespace

TEST_F(FuzzRegressions, SavedInputsAndSeedsAreHandled) {
  const fs::path src(ROUGHRIDE_SOURCE_DIR);
  std::size_t replayed = 0;
  for (const fuzz::Target& t : fuzz::kTargets) {
    std::vector<fs::path> files = files_in(src / "tests" / "fuzz_regressions" / "inputs" / t.name);
    for (const auto& d : seed_dirs(src, t.name))
      for (const auto& f : files_in(d)) files.push_back(f);
    for (const auto& f : files) {
      replay(t, f);
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 20u);
}

// ---- Known bugs outside the readers (not fixed here; see the report) ----

TEST(FuzzRegressionsFixed, PsdSpecOver255CharactersThrowsFilesystemError) {
  // Was a bug: road/psd.cpp parse_psd_spec() ends with
  // std::filesystem::is_regular_file(spec) without an error_code, so a PSD
  // spec of more than 255 characters (ENAMETOOLONG) escapes as
  // std::filesystem_error (exit 1) instead of an InputError (exit 2), e.g.
  // `roughride road generate --psd xxxx…` (input:
  // inputs/fuzz_specs/bug_psd_long_spec.txt). load_road() no longer reaches
  // it for --road strings.
  EXPECT_THROW(roughride::parse_psd_spec(std::string(300, 'x')), roughride::InputError);
}

TEST(FuzzRegressionsFixed, PsdTableFromADeviceReadsForever) {
  // Was a bug: road/psd.cpp read_table() opens any path, so `--psd table:/dev/zero`
  // (or a FIFO) reads one endless line into memory until std::bad_alloc.
  // It should refuse what is not a regular file, and lines beyond a bound.
  EXPECT_THROW(roughride::parse_psd_spec("table:/dev/zero"), roughride::InputError);
}

TEST(FuzzRegressionsFixed, ModelNonScalarKeyThrowsYamlBadConversion) {
  // Was a bug (fuzz_model): model/parse.cpp Parser::check_keys() converts every
  // key with Node::as<std::string>(); a key that is not a scalar (here a
  // tagged null key in a flow map, `[0, 0, 0.6],!dofs: [z]`) throws
  // YAML::TypedBadConversion, which is neither an InputError nor a
  // NumericalError (exit 1 instead of 2, no file/line/field). Input:
  // inputs/fuzz_model/bug_parse_check_keys_bad_conversion.yaml.
  std::ifstream in(std::string(ROUGHRIDE_SOURCE_DIR) +
                   "/tests/fuzz_regressions/inputs/fuzz_model/bug_parse_check_keys_bad_conversion.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THROW(roughride::parse_model(text, "bug.yaml"), roughride::InputError);
}

TEST(FuzzRegressionsFixed, SpectralPointsAllocateWithoutLimit) {
  // Was a bug (not a fuzz finding): solve/spectral.cpp
  // log_frequency_grid() allocates `points` doubles unchecked, so
  // `roughride spectral … --points 2e9` ends in a bare std::bad_alloc (exit 1)
  // after trying 16 GB. It should call roughride::check_sample_count()
  // (include/roughride/limits.hpp) before allocating.
  EXPECT_THROW(roughride::log_frequency_grid(0.5, 50.0, 2'000'000'000), roughride::InputError);
}
