// plot: a figure from another verb's output, drawn by roughride.plot
// (docs/figures.md). The arguments go to the Python module as they are, so
// its options are declared once, there (`roughride plot --help` prints
// them); the module reads the files, checks them and writes the figure
// atomically.
#include <cstdlib>
#include <memory>

#include "cli_common.hpp"
#include "python_module.hpp"

namespace roughride::cli {

void register_plot_verb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plot",
      "A figure (SVG or PNG, by the output's suffix) from other verbs' output, drawn by the Python package "
      "(roughride.plot, matplotlib; docs/figures.md): time histories, PSDs, one-third octaves against ISO 2631 "
      "(1978), densities and distribution functions (several runs overlaid), FRFs, sweeps against what was swept, "
      "r.m.s. against speed with measured points, an impact report's segments, seat spectra, tyre loads, worst "
      "segment and road, profile PSDs against ISO 8608, coherence, mode shapes in three views. "
      "`roughride plot --help` lists the kinds and options.\nExample: roughride impact truck-trailer-9dof --road "
      "iso8608:C --length 2000 --speed 80 --json > i.json && roughride plot i.json -o segments.svg");
  // Every argument, --help included, is the module's.
  cmd->prefix_command();
  cmd->set_help_flag();
  cmd->allow_extras();
  cmd->callback([cmd] {
    const std::vector<std::string> args = cmd->remaining();
    setenv("ROUGHRIDE_PLOT_PROG", "roughride plot", 1);  // the module's --help names the verb
    const int rc = run_python_module("roughride.plot", args, kNeedsMatplotlib);
    if (rc != 0) throw ChildExitStatus{rc};
  });
}

}  // namespace roughride::cli
