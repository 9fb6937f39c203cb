#include "roughride/solve/excitation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "roughride/error.hpp"
#include "roughride/io/read_file.hpp"
#include "roughride/io/tokenizer.hpp"
#include "roughride/signal/timeseries.hpp"

namespace roughride {

namespace {

const char* axis_name(const ForceInput& f) {
  static const char* names[2][3] = {{"x", "y", "z"}, {"rx", "ry", "rz"}};
  return names[f.moment ? 1 : 0][std::clamp(f.axis, 0, 2)];
}

double number_in(std::string_view text, const std::string& option, const std::string& spec, const char* what) {
  double v = 0;
  if (!text::parse_double(text, v) || !std::isfinite(v))
    throw InputError("", 0, option, fmt::format("'{}': the {} '{}' is not a finite number", spec, what, text));
  return v;
}

}  // namespace

void parse_force_history(const std::string& text, const std::string& source, ForceInput& input) {
  const CsvTable table = parse_csv_table(text, source);
  const char* quantity = input.moment ? "moment" : "force";
  const char* unit = input.moment ? "N·m" : "N";
  int t = -1, v = -1;
  for (std::size_t i = 0; i < table.names.size(); ++i) {
    const std::string& name = table.names[i];
    if (name == "t") t = int(i);
    else if (name == quantity) v = int(i);
    else
      throw InputError(source, table.header_line, name,
                       fmt::format("unknown column '{}': a {} history has the columns t (s) and {} ({})", name,
                                   quantity, quantity, unit));
  }
  if (t < 0) throw InputError(source, table.header_line, "t", "a force history needs a column t (s)");
  if (v < 0)
    throw InputError(source, table.header_line, quantity,
                     fmt::format("a {} input's history needs a column {} ({})", axis_name(input), quantity, unit));
  if (table.rows() == 0) throw InputError(source, table.header_line, "t", "no samples below the header");
  input.t = table.columns[std::size_t(t)];
  input.value = table.columns[std::size_t(v)];
  for (std::size_t r = 1; r < input.t.size(); ++r)
    if (!(input.t[r] > input.t[r - 1]))
      throw InputError(source, table.lines[r], "t",
                       fmt::format("{:g} does not follow {:g} (line {}): t must increase", input.t[r], input.t[r - 1],
                                   table.lines[r - 1]));
  input.source = source;
}

ForceInput parse_force_input(const std::string& spec, const std::string& option) {
  ForceInput f;
  f.source = option + " " + spec;
  const auto eq = spec.find('=');
  const auto colon = spec.rfind(':', eq);
  if (eq == std::string::npos || colon == std::string::npos || colon == 0)
    throw InputError("", 0, option,
                     fmt::format("'{}': expected AT:AXIS=AMPLITUDE@FREQUENCY[,PHASE] or AT:AXIS=FILE, e.g. "
                                 "engine:z=450@60",
                                 spec));
  f.at = spec.substr(0, colon);
  const std::string axis = spec.substr(colon + 1, eq - colon - 1);
  const std::string law = spec.substr(eq + 1);
  static const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  const auto it = std::find(std::begin(names), std::end(names), axis);
  if (it == std::end(names))
    throw InputError("", 0, option,
                     fmt::format("'{}': unknown axis '{}' (x, y, z: a force; rx, ry, rz: a moment about the axis)", spec,
                                 axis));
  const int k = int(it - std::begin(names));
  f.moment = k >= 3;
  f.axis = k % 3;
  const auto at = law.find('@');
  if (at != std::string::npos) {
    const auto comma = law.find(',', at);
    f.amplitude = number_in(std::string_view(law).substr(0, at), option, spec, "amplitude");
    const std::string_view freq = std::string_view(law).substr(at + 1, comma == std::string::npos ? law.npos : comma - at - 1);
    f.frequency = number_in(freq, option, spec, "frequency");
    if (comma != std::string::npos)
      f.phase = number_in(std::string_view(law).substr(comma + 1), option, spec, "phase") * std::numbers::pi / 180.0;
    if (!(f.frequency >= 0))
      throw InputError("", 0, option, fmt::format("'{}': the frequency must be >= 0 Hz", spec));
    return f;
  }
  if (law.empty()) throw InputError("", 0, option, fmt::format("'{}': no amplitude@frequency and no file", spec));
  TextFileRule rule;
  rule.field = option;
  rule.what = "force history";
  parse_force_history(read_text_file(law, rule), law, f);
  return f;
}

Excitation::Excitation(const Model& model, const std::vector<ForceInput>& inputs) : inputs_(inputs) {
  const Eigen::Index n = model.dof();
  rows_ = Eigen::MatrixXd::Zero(n, Eigen::Index(inputs.size()));
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const ForceInput& f = inputs[i];
    const std::string& where = f.source.empty() ? std::string("force input") : f.source;
    if (f.axis < 0 || f.axis > 2) throw InputError("", 0, where, "the axis must be 0, 1 or 2 (x, y, z)");
    if (!f.t.empty()) {
      if (f.t.size() != f.value.size())
        throw InputError("", 0, where, fmt::format("{} times and {} values", f.t.size(), f.value.size()));
      for (std::size_t r = 0; r < f.t.size(); ++r)
        if (!std::isfinite(f.t[r]) || !std::isfinite(f.value[r]) || (r > 0 && !(f.t[r] > f.t[r - 1])))
          throw InputError("", 0, where, fmt::format("sample {}: the times must increase and every value be finite", r));
    } else if (!std::isfinite(f.amplitude) || !std::isfinite(f.phase) || !(f.frequency >= 0) ||
               !std::isfinite(f.frequency)) {
      throw InputError("", 0, where, "a harmonic needs a finite amplitude and phase and a frequency >= 0 Hz");
    }
    // The point (or centre of gravity) among the model's drawn points.
    const std::string cg = f.at.size() > 3 && f.at.ends_with(".cg") ? f.at : f.at + ".cg";
    int found = -1;
    for (std::size_t p = 0; p < model.sketch_points.size() && found < 0; ++p)
      if (model.sketch_points[p].name == f.at && f.at.rfind("tire:", 0) != 0) found = int(p);
    for (std::size_t p = 0; p < model.sketch_points.size() && found < 0; ++p)
      if (model.sketch_points[p].name == cg) found = int(p);
    if (found < 0)
      throw InputError(model.source, 0, where,
                       fmt::format("no point or body '{}' in model '{}' to apply the input to", f.at, model.name));
    const Model::SketchPoint& point = model.sketch_points[std::size_t(found)];
    Eigen::RowVectorXd row;
    if (f.moment)
      row = model.body_rotation_rows.row(Eigen::Index(3 * point.body + f.axis));
    else
      row = model.sketch_rows.row(Eigen::Index(3 * found + f.axis)) * model.coordinate_map;
    if (row.norm() == 0)
      throw InputError(model.source, 0, where,
                       fmt::format("'{}' cannot move along {} (its body has no such degree of freedom): the input "
                                   "would do nothing",
                                   f.at, axis_name(f)));
    rows_.col(Eigen::Index(i)) = row.transpose();
  }
}

double Excitation::value(std::size_t i, double t) const {
  const ForceInput& f = inputs_[i];
  if (f.t.empty()) return f.amplitude * std::sin(2 * std::numbers::pi * f.frequency * t + f.phase);
  if (t <= f.t.front()) return f.value.front();
  if (t >= f.t.back()) return f.value.back();
  const std::size_t k = std::size_t(std::upper_bound(f.t.begin(), f.t.end(), t) - f.t.begin());
  const double u = (t - f.t[k - 1]) / (f.t[k] - f.t[k - 1]);
  return f.value[k - 1] + u * (f.value[k] - f.value[k - 1]);
}

void Excitation::generalized_force(double t, Eigen::VectorXd& q) const {
  q.setZero();
  for (std::size_t i = 0; i < inputs_.size(); ++i) q += rows_.col(Eigen::Index(i)) * value(i, t);
}

}  // namespace roughride
