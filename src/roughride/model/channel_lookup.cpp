#include "roughride/model/channel_lookup.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Core>
#include <algorithm>

#include "roughride/error.hpp"

namespace roughride {

int require_channel(const Model& model, const std::string& name, const std::string& field, const std::string& source,
                    int line) {
  const int i = model.find_channel(name);
  if (i >= 0) return i;
  std::vector<std::string> names;
  for (const Channel& c : model.channels) names.push_back(c.name);
  throw InputError(source, line, field,
                   fmt::format("model '{}' has no channel '{}' (channels: {})", model.name, name, fmt::join(names, ", ")));
}

std::vector<int> require_channels(const Model& model, const std::vector<std::string>& names, const std::string& field) {
  std::vector<int> out;
  out.reserve(names.size());
  for (const std::string& name : names) out.push_back(require_channel(model, name, field));
  return out;
}

std::vector<std::optional<Weighting>> acceleration_weightings(const Model& model) {
  std::vector<std::optional<Weighting>> out(model.channels.size());
  for (std::size_t i = 0; i < model.channels.size(); ++i) {
    const Channel& ch = model.channels[i];
    if (ch.quantity != ChannelQuantity::acceleration) continue;
    const Eigen::Vector3d a = ch.axis.cwiseAbs();
    if (ch.rotational) out[i] = Weighting::We;
    else out[i] = a.z() >= std::max(a.x(), a.y()) ? Weighting::Wk : Weighting::Wd;
  }
  return out;
}

int seat_channel(const Model& model, const std::vector<std::optional<Weighting>>& weightings) {
  int first = -1;
  for (std::size_t i = 0; i < model.channels.size() && i < weightings.size(); ++i) {
    if (weightings[i] != Weighting::Wk) continue;
    if (model.channels[i].name.rfind("seat", 0) == 0) return int(i);
    if (first < 0) first = int(i);
  }
  return first;
}

}  // namespace roughride
