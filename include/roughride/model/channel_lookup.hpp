// A model's channels by name, and the seat channel chosen for ISO 2631-1:
// the look-ups every front end and study makes, written once.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "roughride/assess/weighting.hpp"
#include "roughride/model/model.hpp"

namespace roughride {

// The index (into Model::channels) of the channel `name`; an InputError at
// (source, line, field) that lists the model's channels when it has none of
// that name.
int require_channel(const Model& model, const std::string& name, const std::string& field,
                    const std::string& source = "", int line = 0);
// require_channel for each name, in order.
std::vector<int> require_channels(const Model& model, const std::vector<std::string>& names, const std::string& field);

// ISO 2631-1 weighting per channel: acceleration channels only; Wk for
// vertical (z) translation, Wd for x/y, We for rotations, from the direction
// the compiled channel measures (Channel::axis, Channel::rotational).
std::vector<std::optional<Weighting>> acceleration_weightings(const Model& model);
// The automatic seat channel: the first Wk-weighted channel whose name starts
// with "seat", else the first Wk-weighted channel; -1 if none.
int seat_channel(const Model& model, const std::vector<std::optional<Weighting>>& weightings);

}  // namespace roughride
