#include "roughride/solve/motion_json.hpp"

#include <algorithm>
#include <cmath>

namespace roughride {

nlohmann::json sketch_json(const Model& model) {
  nlohmann::json names = nlohmann::json::array(), body = nlohmann::json::array(), rest = nlohmann::json::array();
  for (const auto& p : model.sketch_points) {
    names.push_back(p.name);
    body.push_back(p.body);
    rest.push_back({p.position.x(), p.position.y(), p.position.z()});
  }
  nlohmann::json tires = nlohmann::json::array();
  for (std::size_t i = 0; i < model.tires.size(); ++i) {
    const std::string point = "tire:" + model.tire_names[i];
    int index = -1;
    for (std::size_t k = 0; k < model.sketch_points.size(); ++k)
      if (model.sketch_points[k].name == point) index = int(k);
    const Tire& t = model.tires[i];
    tires.push_back({{"name", model.tire_names[i]}, {"point", index}, {"track", t.track}, {"offset_m", t.offset},
                     {"radius_m", t.radius}});
  }
  return {{"points", names}, {"body", body}, {"body_names", model.body_names}, {"rest", rest}, {"tires", tires}};
}

nlohmann::json sketch_motion_json(const Model& model, const SketchMotion& m, std::span<const int> channels) {
  nlohmann::json ch = nlohmann::json::array();
  for (int i : channels)
    ch.push_back({{"name", model.channels[std::size_t(i)].name}, {"unit", model.channels[std::size_t(i)].unit}});
  return {{"t", m.t},
          {"x", m.x},
          {"frame_rate_hz", m.frame_rate_hz},
          {"decimation", m.decimation},
          {"points", m.points},
          {"tires", m.tires},
          {"displacement", m.displacement},
          {"road", m.road},
          {"channels", ch},
          {"values", m.values}};
}

nlohmann::json road_strip_json(const RoadProfile& road, double x_from, double x_to, std::size_t max_points) {
  nlohmann::json tracks = nlohmann::json::object();
  std::vector<double> x;
  if (road.samples() >= 2 && x_to > x_from && max_points >= 2) {
    const double step = std::max(road.dx, (x_to - x_from) / double(max_points - 1));
    for (double s = x_from; s <= x_to + 1e-9 && x.size() < max_points; s += step) x.push_back(s);
    for (std::size_t tr = 0; tr < road.tracks.size(); ++tr) {
      std::vector<double> z;
      z.reserve(x.size());
      for (double s : x) z.push_back(sample_series(road.tracks[tr], road.dx, s - road.x0).elevation);
      tracks[road.track_names[tr]] = z;
    }
  }
  return {{"x", x}, {"tracks", tracks}};
}

nlohmann::json mode_sketch_json(const Model& model, const ModalResult& modes) {
  nlohmann::json out = nlohmann::json::array();
  for (const Mode& mode : modes.modes) {
    const Eigen::VectorXd d = model.sketch_rows * mode.shape;
    double peak = 0;
    for (Eigen::Index k = 0; k + 2 < d.size(); k += 3)
      peak = std::max(peak, std::sqrt(d[k] * d[k] + d[k + 1] * d[k + 1] + d[k + 2] * d[k + 2]));
    std::vector<double> v(d.data(), d.data() + d.size());
    if (peak > 0)
      for (double& e : v) e /= peak;
    out.push_back({{"index", mode.index}, {"undamped_hz", mode.undamped_hz}, {"damped_hz", mode.damped_hz},
                   {"damping_ratio", mode.damping_ratio}, {"dominant", mode.dominant}, {"displacement", v}});
  }
  return out;
}

}  // namespace roughride
