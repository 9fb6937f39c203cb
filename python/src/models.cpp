// load_model, models, modes: the compiled Model as a read-only Python object.
#include <pybind11/eigen.h>

#include "common.hpp"
#include "roughride/error.hpp"
#include "roughride/model/builtin.hpp"
#include "roughride/model/model.hpp"
#include "roughride/solve/modal.hpp"
#include "roughride/solve/motion_json.hpp"

namespace roughride::python {

std::vector<std::pair<std::string, double>> named_numbers(py::handle dict, const char* field, const char* expected,
                                                          const char* what) {
  std::vector<std::pair<std::string, double>> out;
  if (dict.is_none()) return out;
  if (!py::isinstance<py::dict>(dict)) throw InputError("", 0, field, std::string("expected ") + expected);
  for (auto kv : py::reinterpret_borrow<py::dict>(dict)) {
    const std::string name = py::str(kv.first);
    double value = 0;
    try {
      value = kv.second.cast<double>();
    } catch (const py::cast_error&) {
      throw InputError("", 0, field, std::string(what) + " of '" + name + "' is not a number");
    }
    out.emplace_back(name, value);
  }
  return out;
}

ParameterOverrides overrides_from(py::handle set) {
  return named_numbers(set, "set", "a dict {name: value}", "the value");
}

namespace {

// The modal analysis with the interpreter free for other threads.
ModalResult modal_unlocked(const Model& model) {
  py::gil_scoped_release unlocked;
  return modal_analysis(model);
}

}  // namespace

void register_models(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>>(m, "Model",
                                            "A compiled vehicle model (immutable). Made by load_model().")
      .def_property_readonly("name", [](const Model& x) { return x.name; })
      .def_property_readonly("description", [](const Model& x) { return x.description; })
      .def_property_readonly("source", [](const Model& x) { return x.source; }, "The file it came from")
      .def_property_readonly("dof", &Model::dof, "Number of independent coordinates")
      .def_property_readonly("dof_names", [](const Model& x) { return x.dof_names; })
      .def_property_readonly("body_names", [](const Model& x) { return x.body_names; })
      .def_property_readonly("total_mass", [](const Model& x) { return x.total_mass; }, "kg")
      .def_property_readonly("gravity", [](const Model& x) { return x.gravity; }, "m/s²")
      .def_property_readonly("parameters",
                             [](const Model& x) {
                               py::dict d;
                               for (const auto& [k, v] : x.parameters) d[py::str(k)] = v;
                               return d;
                             },
                             "The parameters after overrides: {name: value}")
      .def_property_readonly("channels",
                             [](const Model& x) {
                               std::vector<std::string> out;
                               for (const auto& c : x.channels) out.push_back(c.name);
                               return out;
                             },
                             "Output channel names, in model order")
      .def_property_readonly("channel_units",
                             [](const Model& x) {
                               py::dict d;
                               for (const auto& c : x.channels) d[py::str(c.name)] = c.unit;
                               return d;
                             })
      .def_property_readonly("channel_quantities",
                             [](const Model& x) {
                               py::dict d;
                               for (const auto& c : x.channels) d[py::str(c.name)] = channel_quantity_name(c.quantity);
                               return d;
                             })
      .def_property_readonly("tires", [](const Model& x) { return x.tire_names; }, "Tyre names")
      .def_property_readonly("tire_tracks",
                             [](const Model& x) {
                               py::dict d;
                               for (std::size_t i = 0; i < x.tires.size(); ++i)
                                 d[py::str(x.tire_names[i])] = tire_track_name(x.tires[i].track);
                               return d;
                             })
      .def_property_readonly("elements", [](const Model& x) { return x.element_names; }, "Force element names")
      .def_property_readonly("static_tire_loads",
                             [](const Model& x) {
                               py::dict d;
                               for (std::size_t i = 0; i < x.tire_names.size(); ++i)
                                 d[py::str(x.tire_names[i])] = x.static_state.tire_load[Eigen::Index(i)];
                               return d;
                             },
                             "N, static equilibrium on a flat road")
      .def_property_readonly("mass_matrix", [](const Model& x) { return x.mass; }, "kg (independent coordinates; a copy)")
      .def_property_readonly(
          "sketch",
          [](const Model& x) {
            // The drawing geometry (Model::sketch_points): positions and the
            // displacement rows over the full coordinates (a Mode's shape).
            const Eigen::Index n = Eigen::Index(x.sketch_points.size()), nf = x.sketch_rows.cols();
            std::vector<std::string> names;
            std::vector<int> body;
            Eigen::MatrixXd position(n, 3), longitudinal(n, nf), lateral(n, nf), vertical(n, nf);
            for (Eigen::Index i = 0; i < n; ++i) {
              const auto& p = x.sketch_points[std::size_t(i)];
              names.push_back(p.name);
              body.push_back(p.body);
              position.row(i) = p.position.transpose();
              longitudinal.row(i) = x.sketch_rows.row(3 * i);
              lateral.row(i) = x.sketch_rows.row(3 * i + 1);
              vertical.row(i) = x.sketch_rows.row(3 * i + 2);
            }
            py::dict d;
            d["points"] = names;
            d["body"] = body;
            d["body_names"] = x.body_names;
            d["tires"] = x.tire_names;
            d["position"] = position;
            d["longitudinal"] = longitudinal;
            d["lateral"] = lateral;
            d["vertical"] = vertical;
            return d;
          },
          "Geometry for side views: points (each body's '<body>.cg', the points on bodies, 'tire:<name>' wheel "
          "points), body (index per point), body_names, tires, position (P×3, m, x forward, y left, z up) and "
          "longitudinal, lateral, vertical (P×n_full: a point's displacement = row · q, q in full coordinates "
          "as Mode.shape)")
      .def("__repr__", [](const Model& x) {
        return "<roughride.Model '" + x.name + "': " + std::to_string(x.dof()) + " DOF, " +
               std::to_string(x.channels.size()) + " channels, " + std::to_string(x.tires.size()) + " tyres>";
      });

  m.def(
      "load_model",
      [](const std::string& model, py::object set) {
        const ParameterOverrides o = overrides_from(set);
        py::gil_scoped_release unlocked;
        return std::make_shared<Model>(load_model(model, o));
      },
      py::arg("model"), py::arg("set") = py::none(),
      "A built-in model name or a model file, parsed and compiled with parameter overrides `set`.");

  m.def("models", [] {
    std::vector<std::string> out;
    for (const auto& f : builtin_model_files()) out.push_back(f.name);
    return out;
  }, "The built-in model names.");
  m.def("model_text", [](const std::string& name) {
    const BuiltinModelFile* f = find_builtin_model(name);
    if (!f) throw InputError("", 0, "model", "no built-in model '" + name + "'");
    return f->text;
  }, py::arg("name"), "The YAML source of a built-in model (`roughride model show`).");

  py::class_<Mode>(m, "Mode", "A natural mode about static equilibrium.")
      .def_readonly("index", &Mode::index, "1-based, in order of undamped frequency")
      .def_readonly("undamped_hz", &Mode::undamped_hz)
      .def_readonly("damped_hz", &Mode::damped_hz, "0 for an overdamped mode")
      .def_readonly("damping_ratio", &Mode::damping_ratio)
      .def_readonly("dominant", &Mode::dominant, "The full coordinate holding most of its kinetic energy")
      .def_readonly("shape", &Mode::shape, "Mass-normalised shape in full coordinates (a copy)")
      .def("__repr__", [](const Mode& x) {
        return "<Mode " + std::to_string(x.index) + ": " + std::to_string(x.undamped_hz) + " Hz, zeta " +
               std::to_string(x.damping_ratio) + ", " + x.dominant + ">";
      });
  m.def(
      "modes",
      [](const Model& model) {
        return modal_unlocked(model).modes;
      },
      py::arg("model"), "Natural frequencies, damping ratios and mode shapes (`roughride modes`).");
  m.def(
      "sketch_json", [](const Model& model) { return to_python(sketch_json(model)); }, py::arg("model"),
      "The model's drawing geometry as the animated pages read it: points, bodies, rest positions (m), tyres.");
  m.def(
      "mode_sketch_json",
      [](const Model& model) {
        return to_python(mode_sketch_json(model, modal_unlocked(model)));
      },
      py::arg("model"),
      "Each mode's displacement of the sketch points (points × 3, the largest point's displacement 1).");
  m.def(
      "modal_notes",
      [](const Model& model) {
        return modal_notes(modal_unlocked(model));
      },
      py::arg("model"), "What `roughride modes` notes below its table (damped frequencies above the undamped ones).");
}

}  // namespace roughride::python
