// Running the roughride binary from tests.
#pragma once

#include <sys/wait.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace roughride::test {

struct CliRun {
  int status = -1;   // exit status; −1 if the process did not exit normally
  std::string out;   // stdout, plus stderr when requested
};

// Runs `roughride ARGS` (ARGS already shell-quoted where needed).
inline CliRun run_cli(const std::string& args, bool with_stderr = true) {
  const std::string cmd = std::string(ROUGHRIDE_BIN) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int raw = ::pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

// A folder of this test process for files a CLI test writes and reads:
// <gtest temp>/roughride-<tag>-<pid>, created on first use.
inline std::filesystem::path cli_temp_dir(const std::string& tag) {
  const auto dir = std::filesystem::path(testing::TempDir()) / ("roughride-" + tag + "-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes `text` (bytes as they are) to dir/name; returns the path.
inline std::string write_test_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

}  // namespace roughride::test
