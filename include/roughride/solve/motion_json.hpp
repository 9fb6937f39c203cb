// JSON of a model's drawing geometry and of its motion (a run's, a mode's),
// as the animated pages of the Python package read them.
#pragma once

#include <nlohmann/json.hpp>
#include <span>

#include "roughride/model/model.hpp"
#include "roughride/road/profile.hpp"
#include "roughride/solve/modal.hpp"
#include "roughride/solve/motion.hpp"

namespace roughride {

// {"points": [names], "body": [index per point, −1 none], "body_names": […],
//  "rest": [[x, y, z] m per point, vehicle frame],
//  "tires": [{"name", "point" (index of its wheel point), "track", "offset_m", "radius_m"}]}
nlohmann::json sketch_json(const Model& model);

// A run's motion: {"t", "x", "frame_rate_hz", "decimation", "displacement"
// (frames × points × 3, m), "road" (frames × tyres, m), "channels" [{"name",
// "unit"}], "values" (frames × channels, SI)}.
nlohmann::json sketch_motion_json(const Model& model, const SketchMotion& motion, std::span<const int> channels);

// The road's tracks between x_from and x_to (m), at most `max_points`
// samples each: {"x": […], "tracks": {name: […] m}}.
nlohmann::json road_strip_json(const RoadProfile& road, double x_from, double x_to, std::size_t max_points);

// Each mode's displacement of the sketch points, the shape scaled so the
// largest point displacement is 1: [{"index", "undamped_hz", "damped_hz",
// "damping_ratio", "dominant", "displacement": points × 3}].
nlohmann::json mode_sketch_json(const Model& model, const ModalResult& modes);

}  // namespace roughride
