// The seat axes, the per-sample record and the segment accumulators of the
// road-impact run (impact_parts.hpp).
#include "impact_parts.hpp"

#include <fmt/format.h>

#include "roughride/model/channel_lookup.hpp"
#include "roughride/solve/forces.hpp"

namespace roughride::detail {

int seat_axis_channel(const Model& model, const std::string& requested, std::size_t axis) {
  if (!requested.empty()) return require_channel(model, requested, fmt::format("--seat-{}", kSeatAxisName[axis]));
  if (axis == kZ) return seat_channel(model, acceleration_weightings(model));
  const bool rotation = axis == kRoll || axis == kPitch;
  const int i = model.find_channel(fmt::format("seat.a{}", kSeatAxisName[axis]));
  if (i < 0) return -1;
  const Channel& c = model.channels[std::size_t(i)];
  return c.quantity == ChannelQuantity::acceleration && (!rotation || c.rotational) ? i : -1;
}

void ImpactRow::write(double* row, const Model& model, double x, std::span<const double> channel_values,
                      const std::array<int, kSeatAxes>& column, const Workspace& ws) const {
  row[0] = x;
  for (std::size_t a = 0; a < kSeatAxes; ++a)
    row[kSeat + a] = column[a] >= 0 ? channel_values[std::size_t(column[a])] : 0.0;
  const DissipationSplit split = dissipated_power_split(model, ws);
  row[kHeat] = split.dampers;
  row[kHeat + 1] = split.friction;
  row[kHeat + 2] = split.tires;
  row[kDrivePower] = ws.drive_power;
  double* loads = row + kLoads;
  double* forces = loads + tires_;
  for (std::size_t t = 0; t < tires_; ++t) loads[t] = ws.tire_load[Eigen::Index(t)];
  for (std::size_t e = 0; e < elements_; ++e) forces[e] = ws.element_force[Eigen::Index(e)];
}

SegmentAccumulators::SegmentAccumulators(const Eigen::VectorXd& static_loads, double dt, double exponent)
    : energy(dt) {
  RoadDamageOptions ro;
  ro.exponent = exponent;
  for (double s : static_loads) {
    loads.emplace_back(s, dt);
    damage.emplace_back(s, ro);
  }
}

void SegmentAccumulators::merge(const SegmentAccumulators& later) {
  for (std::size_t i = 0; i < loads.size(); ++i) {
    loads[i].merge(later.loads[i]);
    damage[i].merge(later.damage[i]);
  }
  energy.merge(later.energy);
  seat.merge(later.seat);
  samples += later.samples;
  drive_energy += later.drive_energy;
  heat.dampers += later.heat.dampers;
  heat.friction += later.heat.friction;
  heat.tires += later.heat.tires;
  shocks.merge(later.shocks);
}

}  // namespace roughride::detail
