// network: rank a road network by what it does to a fleet, on Dask
// (docs/network.md). The arguments go to the Python module roughride.network
// as they are, so its subverbs and options are declared once, there
// (`roughride network --help` prints them); the module checks the study,
// runs the tasks on a Dask cluster and writes the results file.
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "python_module.hpp"

namespace roughride::cli {

void register_network_verb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "network",
      "Rank a road network by what it does to a fleet: one `impact` task per section × vehicle on a Dask cluster "
      "(a LocalCluster here by default), results in SQLite as they arrive, then the sections in order "
      "(docs/network.md). Subverbs run, rank and report; `roughride network --help` lists their options. Runs the "
      "Python package (roughride.network; python3-dask, python3-distributed).\n"
      "Example: roughride network run study.yaml --db out.sqlite && roughride network rank out.sqlite --by cost");
  // Every argument, --help included, is the module's.
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->allow_extras();
  cmd->callback([cmd] {
    const std::vector<std::string> args = cmd->remaining();
    const std::string verb = args.empty() ? "" : args.front();
    // What each subverb imports beyond the package: Dask and PyYAML to run, matplotlib to draw.
    const std::string needs = verb == "run"      ? "distributed:python3-distributed,yaml:python3-yaml"
                              : verb == "report" ? kNeedsMatplotlib
                                                 : "";
    const int rc = run_python_module("roughride.network", args, needs);
    if (rc != 0) throw ChildExitStatus{rc};
  });
}

}  // namespace roughride::cli
