// Running the roughride binary from tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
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

}  // namespace roughride::test
