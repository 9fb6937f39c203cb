// A compiled model's tyres grouped into axles: the tyres at one position
// along the vehicle (their offsets behind the front-most tyre within
// 5 cm), with the static load they carry and their static deflection. The
// summary `model check` prints first, readable for a 22-tyre vehicle.
#pragma once

#include <string>
#include <vector>

#include "roughride/model/model.hpp"

namespace roughride {

struct AxleGroup {
  std::string name;            // the tyres' common name prefix ("a2" of a2lo … a2ro), else "axle K"
  double offset_m = 0;         // m behind the front-most tyre
  std::vector<int> tires;      // indices into Model::tires, model order
  double load_N = 0;           // static load of the group, N
  double load_kg = 0;          // the same as a mass, kg (load / g)
  double load_share = 0;       // of the vehicle's weight on its tyres
  double deflection_m = 0;     // mean static tyre compression, m (positive = compressed)
};

std::vector<AxleGroup> axle_groups(const Model& model);

}  // namespace roughride
