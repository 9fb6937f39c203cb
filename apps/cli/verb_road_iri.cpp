// `roughride road iri`: the IRI alone, per track and per segment, of a
// profile file read in one pass (road/iri_file.hpp).
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "roughride/road/iri_file.hpp"
#include "roughride/road/iri_file_json.hpp"

namespace roughride::cli {
namespace {

struct IriArgs {
  std::string file, units;
  double segment = 0;
  int jobs = 0;
  bool json = false;
};

void run_iri(const IriArgs& a) {
  if (a.jobs < 0) throw InputError("", 0, "--jobs", "the number of jobs must be at least 1 (0: all hardware threads)");
  IriFileOptions o;
  o.read.units = a.units;
  o.segment_length = a.segment;
  o.jobs = a.jobs;
  const IriReport r = iri_of_file(a.file, o);
  if (a.json) {
    print_json(iri_report_json(r));
    return;
  }
  std::cout << fmt::format("profile {}: {} samples, dx {:.6g} m, length {:.2f} m\n", r.source, r.samples, r.dx_m,
                           r.length_m);
  for (std::size_t t = 0; t < r.iri.size(); ++t)
    std::cout << fmt::format("IRI {:<6} {:.3f} m/km\n", r.track_names[t], r.iri[t]);
  if (r.has_pair) std::cout << fmt::format("MRI {:.3f} m/km, HRI {:.3f} m/km\n", r.mri, r.hri);
  if (r.segments.empty()) return;
  std::cout << fmt::format("\n{:>10} {:>10}", "start m", "end m");
  for (const auto& name : r.track_names) std::cout << fmt::format(" {:>10}", "IRI " + name);
  if (r.has_pair) std::cout << fmt::format(" {:>10}", "HRI");
  std::cout << "\n";
  for (const auto& s : r.segments) {
    std::cout << fmt::format("{:>10.1f} {:>10.1f}", s.start_m, s.end_m);
    for (double v : s.iri) std::cout << fmt::format(" {:>10.3f}", v);
    if (r.has_pair) std::cout << fmt::format(" {:>10.3f}", s.hri);
    std::cout << "\n";
  }
}

}  // namespace

void register_road_iri_verb(CLI::App* road) {
  auto a = std::make_shared<IriArgs>();
  auto* v = road->add_subcommand(
      "iri",
      "The IRI alone (ASTM E1926, as `road analyze` computes it), per track and per --segment, with MRI and HRI "
      "for two tracks, of a profile file read in one pass: a CSV or plain-text file is parsed in blocks on every "
      "core and fed in order to the golden car, so memory stays a few tens of MB for any length and a pipe "
      "(/dev/stdin) works. Such a file must be uniformly spaced (an irregular one is refused, naming the line; "
      "`road analyze` resamples it). ERD and OpenCRG files are read whole.");
  v->add_option("FILE", a->file, "Profile file (.csv, plain text .txt/.dat, .erd, .crg) or /dev/stdin")->required();
  v->add_option("--segment", a->segment, "Report the IRI per segment of this length, m");
  v->add_option("--units", a->units, "Elevation units of a file without unit information: m|mm");
  v->add_option("--jobs", a->jobs, "Parsing threads (default: the machine's; the result is the same for any value)");
  v->add_flag("--json", a->json, "Print one JSON object on stdout");
  v->callback([a] { run_iri(*a); });
}

}  // namespace roughride::cli
