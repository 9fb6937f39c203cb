// The figures and HTML reports are drawn by the Python package (roughride.plot,
// roughride.report, matplotlib): the CLI runs its modules rather than drawing
// in C++, so that a figure looks the same from the CLI and from a notebook.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace roughride::cli {

// Thrown to end the process with a child's exit status, its message already
// printed by the child (main returns `status`).
struct ChildExitStatus {
  int status = 1;
};

// Runs `python -m <module> <args...>` with the roughride package importable
// (the build tree's, then the installed one, then the interpreter's own) and
// returns its exit status. `needs`: the other imports the module needs, as
// "module:debian-package,…". When Python, the package or one of those is
// missing, the child says what to install and exits 1. The interpreter is
// the one the package was built for, or $ROUGHRIDE_PYTHON.
inline constexpr const char* kNeedsMatplotlib = "matplotlib:python3-matplotlib";
int run_python_module(const std::string& module, const std::vector<std::string>& args, const std::string& needs);

// The command line as typed (set by main), for reports that say how to repeat a run.
void set_command_line(int argc, char** argv);
const std::vector<std::string>& command_line();
// The command line as one shell-quoted string, leaving out `--html FILE`.
std::string command_line_for_report();

// Writes an HTML report of `kind` ("impact", "sweep", "compare") from the
// verb's JSON result and the run's inputs (model, road, speed, options,
// version, command) to `html_path`, through roughride.report. Throws
// std::runtime_error (exit status 1) when the report could not be made; the
// target is written atomically by the report module.
void write_html_report(const std::string& kind, const nlohmann::json& result, const nlohmann::json& inputs,
                       const std::string& html_path);

}  // namespace roughride::cli
