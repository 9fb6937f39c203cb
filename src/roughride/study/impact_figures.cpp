// The figures of the road-impact report from a segment's accumulations
// (impact_parts.hpp): seat a_w, VDV, a_v and the EU verdict, tyre loads and
// road damage, energy and its split, fuel, ISO 2631-5.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "impact_parts.hpp"
#include "roughride/error.hpp"

namespace roughride::detail {
namespace {

void check_figures_finite(const ImpactFigures& f) {
  const std::pair<const char*, double> figures[] = {
      {"a_w", f.aw}, {"a_v", f.av}, {"A(8) from a_v", f.a8_av}, {"VDV", f.vdv}, {"A(8)", f.a8}, {"comfort a_v", f.av_comfort},
      {"DLC", f.dlc}, {"lift-off share", f.lift_off_share}, {"minimum tyre load", f.min_tire_load},
      {"road-damage factor", f.road_damage_factor}, {"energy per km", f.energy_per_km}, {"HRI", f.hri}};
  for (const auto& [what, v] : figures)
    if (!std::isfinite(v))
      throw NumericalError(fmt::format("the {} of segment {:g} to {:g} m is not finite: the response diverged or "
                                       "overflowed, so no verdict is given",
                                       what, f.start_m, f.end_m));
  for (const auto& a : f.seat_axes)
    if (!std::isfinite(a.rms) || !std::isfinite(a.aw) || !std::isfinite(a.vdv))
      throw NumericalError(fmt::format("the seat {} figures of segment {:g} to {:g} m are not finite", a.axis,
                                       f.start_m, f.end_m));
  for (double v : f.iri)
    if (!std::isfinite(v))
      throw NumericalError(fmt::format("the IRI of segment {:g} to {:g} m is not finite", f.start_m, f.end_m));
}

}  // namespace

void check_report_finite(const ImpactReport& r) {
  for (const auto& f : r.segments) check_figures_finite(f);
  check_figures_finite(r.total);
  for (const auto& f : r.fatigue)
    if (!std::isfinite(f.result.pseudo_damage) || !std::isfinite(f.result.equivalent_range))
      throw NumericalError(fmt::format("the fatigue sums of {} '{}' are not finite", f.kind, f.name));
}


double fuel_per_100km(double drive_energy_J, double metres, const SimulationOptions& opt) {
  return metres > 0 ? fuel_litres(drive_energy_J, opt) * 1e5 / metres : 0.0;
}

void fill_figures(ImpactFigures& f, const SegmentAccumulators& a, const FigureContext& c) {
  const Model& model = c.model;
  const SeatSums& seat = a.seat;
  const double dt = c.dt, rate = c.opt.rate;
  f.duration_s = double(seat.n) * dt;
  if (seat.n == 0) return;
  for (std::size_t ax = 0; ax < kSeatAxes; ++ax) {
    if (c.seat[ax] < 0) continue;
    SeatAxisFigures s;
    s.axis = kSeatAxisName[ax];
    s.channel = model.channels[std::size_t(c.seat[ax])].name;
    s.weighting = kSeatAxisWeighting[ax];
    s.rms = seat.raw[ax].rms();
    s.aw = seat.weighted[ax].rms();
    s.vdv = seat.weighted[ax].vdv(rate);
    f.seat_axes.push_back(std::move(s));
  }
  f.aw = seat.weighted[kZ].rms();
  f.vdv = seat.weighted[kZ].vdv(rate);
  const double awx = seat.weighted[kX].rms(), awy = seat.weighted[kY].rms();
  // ISO 2631-1: health k = 1.4, 1.4, 1; comfort k = 1.
  const double kh[3] = {1.4, 1.4, 1.0}, kc[3] = {1, 1, 1}, a3[3] = {awx, awy, f.aw};
  f.av = vibration_total_value(kh, a3);
  f.av_health = f.av;
  f.a8_av = daily_exposure_a8(f.av_health, c.options.exposure_s);
  f.av_comfort = vibration_total_value(kc, a3);
  const EuDirectiveCheck eu = eu_directive_check(awx, awy, f.aw, 0, 0, f.vdv, f.duration_s, c.options.exposure_s);
  f.a8 = eu.a8;
  f.eu_action_exceeded = eu.action_exceeded;
  f.eu_limit_exceeded = eu.limit_exceeded;
  f.comfort = comfort_label(f.av_comfort);
  f.min_tire_load = 1e300;
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const TireLoadResult l = a.loads[i].result();
    const RoadDamageResult d = a.damage[i].result();
    if (l.dlc >= f.dlc) f.dlc = l.dlc, f.worst_tire = model.tire_names[i];
    f.lift_off_share = std::max(f.lift_off_share, l.liftoff_share);
    f.min_tire_load = std::min(f.min_tire_load, l.min_load_N);
    f.road_damage_factor = std::max(f.road_damage_factor, d.damage_factor);
  }
  f.energy_per_km = a.energy.result(c.opt.speed).energy_per_km_J;
  // The wear indicators: energy_per_km shared out as the heat was.
  const double heat = a.heat.dampers + a.heat.friction + a.heat.tires;
  if (heat > 0) {
    f.dampers_per_km = f.energy_per_km * a.heat.dampers / heat;
    f.friction_per_km = f.energy_per_km * a.heat.friction / heat;
    f.tires_per_km = f.energy_per_km * a.heat.tires / heat;
  }
  if (c.cruising) f.fuel_l_per_100km = fuel_per_100km(a.drive_energy, f.end_m - f.start_m, c.opt);
  if (c.options.shocks)
    f.shocks = impact_shocks(a.shocks, f.duration_s, rate, c.seat[kX] >= 0, c.seat[kY] >= 0, c.shock_life);
}

}  // namespace roughride::detail
