// `roughride road infer`: the road from the ride (docs/inverse.md). Maps the
// flags onto RoadInferenceOptions and prints; the work is the library's.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "roughride/error.hpp"
#include "roughride/io/units.hpp"
#include "roughride/study/road_inference.hpp"

namespace roughride::cli {
namespace {

struct InferArgs {
  std::string record, model, channels, input_units = "si", speed, prior, output;
  std::vector<std::string> sets, noise;
  double segment = 100, dx = 0, highpass = 91, lag = 0;
  int draws = 64;
  std::uint64_t seed = 1;
  bool json = false;
};

void run_infer(const InferArgs& a) {
  const Model model = load_model(a.model, parse_set_options(a.sets));
  DriveRecordOptions ro;
  ro.channels = split_list(a.channels);
  ro.input_g = parse_output_units(a.input_units, "--input-units") == OutputUnits::g;
  if (!a.speed.empty()) ro.speed = parse_speed(a.speed);
  const DriveRecord record = read_drive_record(a.record, model, ro);
  RoadInferenceOptions o;
  o.noise = parse_set_options(a.noise);
  o.prior = a.prior;
  o.segment = a.segment;
  o.dx = a.dx;
  o.highpass = a.highpass;
  o.lag = a.lag;
  o.draws = a.draws;
  o.seed = a.seed;
  const RoadInferenceResult r = infer_road(model, record, o);
  if (!a.output.empty()) write_road_inference_csv(r, a.output);
  for (const auto& w : r.warnings) std::cerr << "roughride: warning: " << w << "\n";
  for (const auto& f : r.fit)
    if (f.noise_estimated)
      std::cerr << fmt::format("roughride: the noise of {} was estimated from the record's spectrum: {:.3g} (give "
                               "--noise {}=SIGMA to fix it)\n", f.name, f.noise_sd, f.name);
  if (a.json) {
    print_json(road_inference_json(r));
    return;
  }
  std::cout << fmt::format("{} on {}: {:.0f} m at {:.1f} km/h (median), grid {:.3g} m, prior Gd(n0) = {:.3g} m³{}\n",
                           r.model, a.record, r.length, r.speed * 3.6, r.profile.dx, r.prior_gd,
                           r.prior_estimated ? " (from the record)" : "");
  for (std::size_t t = 0; t < r.iri.size(); ++t)
    std::cout << fmt::format("  {:<6} IRI {:.2f} m/km (95 %: {:.2f} to {:.2f})\n", r.profile.track_names[t],
                             r.iri[t].iri, r.iri[t].lo, r.iri[t].hi);
  if (r.mri) std::cout << fmt::format("  MRI    {:.2f} m/km (95 %: {:.2f} to {:.2f})\n", r.mri->iri, r.mri->lo, r.mri->hi);
  for (const auto& f : r.fit)
    std::cout << fmt::format("  fit {}: R² {:.3f}, innovations' variance {:.2f} (1 expected), whiteness {:.2f}\n",
                             f.name, f.r2, f.innovation_variance, f.whiteness);
}

}  // namespace

void register_road_infer_verb(CLI::App* road) {
  auto a = std::make_shared<InferArgs>();
  auto* cmd = road->add_subcommand(
      "infer",
      "Estimate the road under each track from a vehicle's measured response (docs/inverse.md): the model's "
      "linearisation with the road as a delay line per track, a Kalman filter and fixed-lag smoother, posterior "
      "draws for the IRI's 95 % interval, and the fit (each channel's R² against the model re-simulated on the "
      "estimated road, the innovations' whiteness). RECORD: CSV with `t` (s), one column per channel (m/s², or g "
      "with --input-units g) and optionally `x` (m) or `v` (m/s) per row.");
  cmd->add_option("RECORD", a->record, "The measured record (CSV)")->required();
  cmd->add_option("--model", a->model, "Built-in model name or model file")->required();
  cmd->add_option("--set", a->sets, "Override a model parameter: NAME=VALUE (repeatable)");
  cmd->add_option("--channels", a->channels, "The measured channels, named as the model's: C1[,C2...]")->required();
  cmd->add_option("--speed", a->speed, "Constant speed (km/h, or 25m/s) when the record has no v or x column");
  cmd->add_option("--input-units", a->input_units, "Accelerations in the record: si (m/s²) or g")->capture_default_str();
  cmd->add_option("--noise", a->noise,
                  "A sensor's noise σ in the record's units: CHANNEL=SIGMA (repeatable, or comma-separated); "
                  "channels not named are estimated from the record's spectrum")
      ->delimiter(',');
  cmd->add_option("--prior", a->prior,
                  "The road prior: iso8608:CLASS or iso8608:Gd=VALUE (waviness 2); default: the level fitted to the "
                  "record's spectrum");
  cmd->add_option("--segment", a->segment, "IRI per segment of this length, m (0: whole record only)")
      ->capture_default_str();
  cmd->add_option("--dx", a->dx, "The estimate's grid, m (default: the distance per record sample at the median speed)");
  cmd->add_option("--highpass", a->highpass,
                  "High-pass cut-off wavelength of the reported profile, m (as road agencies' profilers report it; "
                  "0: none); also the prior's long-wave corner")
      ->capture_default_str();
  cmd->add_option("--lag", a->lag, "Road kept behind the rearmost tyre by the smoother, m (default: 3 decay times of "
                                   "the slowest mode at the speed, 10 to 60 m)");
  cmd->add_option("--draws", a->draws, "Posterior draws for the IRI intervals")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the draws")->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Write the profile: x, each track and <track>_sd (1 σ), m");
  cmd->add_flag("--json", a->json, "Print one JSON object on stdout");
  cmd->callback([a] { run_infer(*a); });
}

}  // namespace roughride::cli
