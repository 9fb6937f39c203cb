// network: rank a road network by what it does to a fleet, on Dask
// (docs/network.md). The subverbs' options are forwarded as they are to the
// Python module roughride.network, which checks the study, runs the tasks on
// a Dask cluster and writes the SQLite results file.
#include <memory>

#include "cli_common.hpp"
#include "python_module.hpp"

namespace roughride::cli {

namespace {

struct NetworkArgs {
  std::string input, db, scheduler, workers, threads, by, vehicle, weights, top, output;
  bool json = false, quiet = false;
};

// Runs `python -m roughride.network VERB INPUT [--flag value]...`.
void forward(const std::string& verb, const NetworkArgs& a,
             std::initializer_list<std::pair<const char*, const std::string*>> options,
             std::initializer_list<std::pair<const char*, bool>> flags) {
  std::vector<std::string> args = {verb, a.input};
  for (const auto& [flag, value] : options)
    if (!value->empty()) args.insert(args.end(), {flag, *value});
  for (const auto& [flag, on] : flags)
    if (on) args.emplace_back(flag);
  // What each subverb imports beyond the package: Dask and PyYAML to run, matplotlib to draw.
  const std::string needs = verb == "run"      ? "distributed:python3-distributed,yaml:python3-yaml"
                            : verb == "report" ? kNeedsMatplotlib
                                               : "";
  const int rc = run_python_module("roughride.network", args, needs);
  if (rc != 0) throw ChildExitStatus{rc};
}

// The measures' list lives in roughride/_network_study.py (MEASURES); named here by example.
constexpr const char* kMeasures =
    "cost (the weighted cost, docs/network.md) or a column of `results`: iri, seat_aw, a8, dlc, lift_share, "
    "damage, energy_kj_per_km, … (docs/network.md)";

}  // namespace

void register_network_verb(CLI::App& app) {
  auto a = std::make_shared<NetworkArgs>();
  auto* cmd = app.add_subcommand(
      "network",
      "Rank a road network by what it does to a fleet: one `impact` task per section × vehicle on a Dask cluster "
      "(a LocalCluster here by default), results in SQLite as they arrive, then the sections in order "
      "(docs/network.md). Runs the Python package (roughride.network; python3-dask, python3-distributed).\n"
      "Example: roughride network run study.yaml --db out.sqlite && roughride network rank out.sqlite --by cost");
  cmd->require_subcommand(1);

  auto* run = cmd->add_subcommand(
      "run",
      "Run a study: STUDY.yaml names the sections CSV (id, profile, lane, length_m, geometry, aadt_<vehicle>) and "
      "the fleet ({name, model, speed, share}); writes table `results` (one row per section × vehicle, status "
      "ok/failed with its error) and `section_totals` (traffic-weighted). A rerun skips finished tasks; a "
      "killed worker's tasks are retried. Bad study input: exit status 2, nothing written");
  run->add_option("STUDY", a->input, "The study file (YAML)")->required();
  run->add_option("--db", a->db, "The results file (SQLite), created or continued")->required();
  run->add_option("--scheduler", a->scheduler,
                  "A running Dask scheduler, tcp://HOST:8786 (default: a LocalCluster on 127.0.0.1)");
  run->add_option("--workers", a->workers, "LocalCluster worker processes (default: the machine's cores)");
  run->add_option("--threads", a->threads, "Threads per LocalCluster worker (default 1)");
  run->add_flag("--quiet", a->quiet, "No progress messages on stderr");
  run->callback([a] {
    forward("run", *a, {{"--db", &a->db}, {"--scheduler", &a->scheduler}, {"--workers", &a->workers},
                        {"--threads", &a->threads}},
            {{"--quiet", a->quiet}});
  });

  auto* rank = cmd->add_subcommand("rank", "Print the sections of a results file in order, worst first");
  rank->add_option("DB", a->input, "The results file of `network run`")->required();
  rank->add_option("--by", a->by, std::string("What to rank by: ") + kMeasures + " (default cost)");
  rank->add_option("--vehicle", a->vehicle, "Rank by this vehicle's measure instead of the traffic-weighted one");
  rank->add_option("--weights", a->weights, "The cost's weights, MEASURE=W,... (default: the study's cost:)");
  rank->add_option("--top", a->top, "Print the N worst only");
  rank->add_flag("--json", a->json, "Print one JSON object");
  rank->callback([a] {
    forward("rank", *a, {{"--by", &a->by}, {"--vehicle", &a->vehicle}, {"--weights", &a->weights},
                         {"--top", &a->top}},
            {{"--json", a->json}});
  });

  auto* report = cmd->add_subcommand(
      "report", "A self-contained HTML network view: the worst sections' table and chart, a map where the "
                "sections have geometry, the failed sections and the fleet");
  report->add_option("DB", a->input, "The results file of `network run`")->required();
  report->add_option("-o,--output", a->output, "The report, FILE.html")->required();
  report->add_option("--by", a->by, std::string("What to rank by: ") + kMeasures + " (default cost)");
  report->add_option("--top", a->top, "How many of the worst sections to show (default 20)");
  report->callback([a] { forward("report", *a, {{"-o", &a->output}, {"--by", &a->by}, {"--top", &a->top}}, {}); });
}

}  // namespace roughride::cli
