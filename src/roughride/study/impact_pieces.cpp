// The pieces of a long road-impact run (impact_parts.hpp): where a run is
// cut so that its pieces simulate in parallel, each from a lead-in long
// enough that its start is forgotten.
#include <algorithm>
#include <cmath>

#include "impact_parts.hpp"
#include "roughride/solve/modal.hpp"

namespace roughride::detail {
namespace {

// How many decay times of the slowest motion a lead-in lasts (e^-27.6 =
// 1e-12), and the least piece length in lead-ins (a lead-in costs at most
// 10 % more simulation).
constexpr double kLeadInDecays = 27.6;
constexpr double kPieceLeadIns = 10;
// The seat weightings' slowest decay: the 0.4 Hz second-order Butterworth
// band limit of Wk, Wd and We (ISO 2631-1 Table A.2), ω/√2 (1/s).
const double kWeightingDecayRate = 2 * M_PI * 0.4 / std::sqrt(2.0);

}  // namespace

double lead_in_time(const Model& model, double speed) {
  const double decay = std::min(slowest_decay_rate(model, speed), kWeightingDecayRate);  // 1/s
  return decay > 0 ? kLeadInDecays / decay : 0.0;
}

std::vector<Piece> plan_pieces(const Model& model, const SimulationOptions& opt, const ImpactOptions& options,
                               double length, double total_time) {
  // As simulate() counts a run's samples.
  const std::size_t samples = std::size_t(std::floor(total_time * opt.rate + 1e-9)) + 1;
  const std::vector<Piece> whole = {{0, 0, samples}};
  if (!(options.piece_length > 0) || opt.longitudinal != LongitudinalMode::constant || opt.duration > 0 || opt.rig ||
      !opt.forces.empty())
    return whole;
  const double lead_time = lead_in_time(model, opt.speed);  // s
  if (!(lead_time > 0)) return whole;
  const double piece_m = std::max(options.piece_length, kPieceLeadIns * lead_time * opt.speed);
  const std::size_t count = std::size_t(std::floor(length / piece_m));
  if (count < 2) return whole;
  const std::size_t lead = std::size_t(std::ceil(lead_time * opt.rate));
  std::vector<Piece> pieces(count);
  for (std::size_t c = 1; c < count; ++c) {
    const std::size_t first = std::size_t(std::ceil(double(c) * piece_m / opt.speed * opt.rate));
    pieces[c] = {first > lead ? first - lead : 0, first, 0, lead_time};
  }
  for (std::size_t c = 0; c < count; ++c) pieces[c].end = c + 1 < count ? pieces[c + 1].first : samples;
  return pieces;
}
}  // namespace roughride::detail
