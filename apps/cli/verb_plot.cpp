// plot: a figure from another verb's output, drawn by roughride.plot
// (docs/figures.md). The options are forwarded as they are; the Python module
// reads the files, checks them and writes the figure atomically.
#include <memory>

#include "cli_common.hpp"
#include "python_module.hpp"

namespace roughride::cli {

namespace {

struct PlotArgs {
  std::vector<std::string> inputs;
  std::string output, kind, channels, title, road, seed, length, exposure, bins, range, target, model, count, dpi,
      figures;
};

}  // namespace

void register_plot_verb(CLI::App& app) {
  auto a = std::make_shared<PlotArgs>();
  auto* cmd = app.add_subcommand(
      "plot",
      "A figure (SVG or PNG, by the output's suffix) from other verbs' output, drawn by the Python package "
      "(roughride.plot, matplotlib; docs/figures.md).\nKinds: time (a `simulate -o` CSV; --road adds the road "
      "under it), psd (acceleration PSDs of CSV channels), third-octave (one-third-octave r.m.s. against the ISO "
      "2631 (1978) boundaries), density (probability densities of several files/channels on shared bins against "
      "the Gaussian), frf (a `frf -o` file), speed (a `sweep --json` file: figures against speed), segments (an "
      "`impact --json` file: measures per segment), profile-psd (a road profile against the ISO 8608 classes), "
      "coherence (a two-track profile or a `road coherence -o` CSV, --target), modes (INPUT is a model: mode "
      "shapes as side views).\nExample: roughride impact truck-trailer-9dof --road iso8608:C --length 2000 "
      "--speed 80 --json > i.json && roughride plot i.json -o segments.svg");
  cmd->add_option("INPUT", a->inputs, "Input files (or, for --kind modes, a model name or file)")->required();
  cmd->add_option("-o,--output", a->output, "The figure: FILE.svg or FILE.png")->required();
  cmd->add_option("--kind", a->kind,
                  "time | psd | third-octave | density | frf | speed | segments | profile-psd | coherence | modes "
                  "(default: from the input where unambiguous)");
  cmd->add_option("--channels", a->channels, "Channels (columns) to draw, comma-separated (default: all or the first)");
  cmd->add_option("--title", a->title, "Figure title");
  cmd->add_option("--road", a->road, "time: the ROAD the run was made on (profile file or generator spec)");
  cmd->add_option("--seed", a->seed, "time: the seed of a generated --road");
  cmd->add_option("--length", a->length, "time: the length of a generated --road, m");
  cmd->add_option("--exposure", a->exposure, "third-octave: exposure times in hours, comma-separated (1,8)");
  cmd->add_option("--bins", a->bins, "density: number of shared bins");
  cmd->add_option("--range", a->range, "density: the bins' range LO:HI (in the channel's unit)");
  cmd->add_option("--target", a->target, "coherence: the target coherence model (paper-fit, parametric:class=C, …)");
  cmd->add_option("--model", a->model, "modes: the model (instead of INPUT)");
  cmd->add_option("--count", a->count, "modes: how many modes to draw");
  cmd->add_option("--figures", a->figures, "speed: the sweep figures to draw, comma-separated (aw_z,dlc,…)");
  cmd->add_option("--dpi", a->dpi, "PNG resolution (dots per inch)");
  cmd->callback([a] {
    std::vector<std::string> args = a->inputs;
    args.insert(args.end(), {"-o", a->output});
    const std::pair<const char*, const std::string*> options[] = {
        {"--kind", &a->kind},         {"--channels", &a->channels}, {"--title", &a->title},   {"--road", &a->road},
        {"--seed", &a->seed},         {"--length", &a->length},     {"--exposure", &a->exposure}, {"--bins", &a->bins},
        {"--range", &a->range},       {"--target", &a->target},     {"--model", &a->model},   {"--count", &a->count},
        {"--figures", &a->figures},   {"--dpi", &a->dpi}};
    for (const auto& [flag, value] : options)
      if (!value->empty()) args.insert(args.end(), {flag, *value});
    const int rc = run_python_module("roughride.plot", args, kNeedsMatplotlib);
    if (rc != 0) throw ChildExitStatus{rc};
  });
}

}  // namespace roughride::cli
