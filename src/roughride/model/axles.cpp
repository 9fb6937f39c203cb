#include "roughride/model/axles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>

namespace roughride {
namespace {

constexpr double kSameAxle = 0.05;  // m: tyres closer than this along the vehicle share an axle

// The tyres' longest common name prefix, without a trailing separator or a
// partial word ("a2lo", "a2ri" → "a2"); empty when they share none.
std::string common_prefix(const std::vector<std::string>& names) {
  if (names.empty()) return "";
  std::string p = names.front();
  for (const auto& n : names) {
    std::size_t k = 0;
    while (k < p.size() && k < n.size() && p[k] == n[k]) ++k;
    p.resize(k);
  }
  if (names.size() == 1) return p;
  // Keep only whole leading parts: letters then digits ("a2"), or up to a separator ("front_").
  while (!p.empty() && (p.back() == '_' || p.back() == '.' || p.back() == '-')) p.pop_back();
  return p;
}

}  // namespace

std::vector<AxleGroup> axle_groups(const Model& model) {
  std::vector<int> order(model.tires.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return model.tires[std::size_t(a)].offset < model.tires[std::size_t(b)].offset; });
  std::vector<AxleGroup> out;
  for (int i : order) {
    const double offset = model.tires[std::size_t(i)].offset;
    if (out.empty() || std::abs(offset - out.back().offset_m) > kSameAxle) {
      out.emplace_back();
      out.back().offset_m = offset;
    }
    out.back().tires.push_back(i);
  }
  double total = 0;
  for (Eigen::Index i = 0; i < model.static_state.tire_load.size(); ++i) total += model.static_state.tire_load[i];
  for (std::size_t k = 0; k < out.size(); ++k) {
    AxleGroup& g = out[k];
    std::sort(g.tires.begin(), g.tires.end());
    std::vector<std::string> names;
    double deflection = 0;
    for (int i : g.tires) {
      names.push_back(model.tire_names[std::size_t(i)]);
      g.load_N += model.static_state.tire_load[Eigen::Index(i)];
      deflection += -model.static_state.tire_deflection[Eigen::Index(i)];
    }
    g.name = common_prefix(names);
    if (g.name.empty() || g.tires.size() == 1) g.name = g.tires.size() == 1 ? names.front() : fmt::format("axle {}", k + 1);
    g.load_kg = model.gravity > 0 ? g.load_N / model.gravity : 0.0;
    g.load_share = total > 0 ? g.load_N / total : 0.0;
    g.deflection_m = deflection / double(g.tires.size());
  }
  return out;
}

}  // namespace roughride
