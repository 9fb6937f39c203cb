// `roughride road merge`: several estimates of one road (road infer's CSVs,
// from different vehicles, days or speeds) on one distance axis and
// combined by their variances. Maps the flags onto RoadMergeOptions and
// prints; the work is the library's.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "roughride/study/road_merge.hpp"

namespace roughride::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string align = "position", output;
  double max_shift = 50, segment = 100;
  bool json = false;
};

void run_merge(const MergeArgs& a) {
  std::vector<RoadEstimate> estimates;
  for (const auto& path : a.inputs) estimates.push_back(read_road_estimate(path));
  RoadMergeOptions o;
  o.align = parse_merge_alignment(a.align);
  o.max_shift = a.max_shift;
  o.segment = a.segment;
  const RoadMergeResult r = merge_road_estimates(estimates, o);
  if (!a.output.empty())
    write_road_estimate_csv(r.merged,
                            fmt::format("road merged from {} estimates, inverse-variance weighted (_sd: 1 sigma, m)",
                                        estimates.size()),
                            a.output);
  for (const auto& w : r.warnings) std::cerr << "roughride: warning: " << w << "\n";
  if (a.json) {
    print_json(road_merge_json(r));
    return;
  }
  std::cout << fmt::format("merged {} estimates: {:.0f} m from {:.1f} m\n", estimates.size(),
                           r.merged.dx * double(r.merged.samples() - 1), r.merged.x0);
  for (std::size_t i = 0; i < r.sources.size(); ++i)
    std::cout << fmt::format("  {}: shifted {:+.2f} m{}\n", r.sources[i], r.shifts[i],
                             o.align == MergeAlignment::correlation && i > 0
                                 ? fmt::format(" (correlation {:.2f})", r.correlations[i])
                                 : std::string());
  for (const auto& t : r.tracks)
    std::cout << fmt::format("  {:<6} IRI {:.2f} m/km; the inputs' segment IRIs within {:.1f} % of the merged "
                             "(mean {:.1f} %)\n",
                             t.name, t.iri, 100 * t.spread, 100 * t.mean_spread);
}

}  // namespace

void register_road_merge_verb(CLI::App* road) {
  auto a = std::make_shared<MergeArgs>();
  auto* cmd = road->add_subcommand(
      "merge",
      "Combine estimates of one road (road infer -o: x, each track and <track>_sd) from several records: aligned "
      "by position (the records' own x) or by the cross-correlation of the profiles, then averaged point by point "
      "weighted by 1/σ² (the vehicles' errors taken as independent). Prints the merged IRI and how far each "
      "input's segment IRIs lie from it.");
  cmd->add_option("ESTIMATES", a->inputs, "Two or more road infer profiles (CSV)")->required()->expected(2, -1);
  cmd->add_option("--align", a->align, "position (the x columns as they are) or correlation (each shifted onto "
                                       "the first by the lag of best correlation)")
      ->capture_default_str();
  cmd->add_option("--max-shift", a->max_shift, "Correlation: the largest shift searched, m")->capture_default_str();
  cmd->add_option("--segment", a->segment, "IRI per segment of this length, m (0: whole road only)")
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Write the merged profile: x, each track and <track>_sd (1 σ), m");
  cmd->add_flag("--json", a->json, "Print one JSON object on stdout");
  cmd->callback([a] { run_merge(*a); });
}

}  // namespace roughride::cli
