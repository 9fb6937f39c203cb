// models, model show, model check, modes.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "python_module.hpp"
#include "roughride/solve/motion_json.hpp"
#include "roughride/error.hpp"
#include "roughride/model/builtin.hpp"
#include "roughride/model/axles.hpp"
#include "roughride/model/kinematics.hpp"
#include "roughride/model/model.hpp"
#include "roughride/solve/modal.hpp"

namespace roughride::cli {
namespace {

struct ModelArgs {
  std::string model;
  std::vector<std::string> sets;
  bool json = false;
  bool matrices = false;
  std::string sprung;  // model check: the body held for the suspension kinematics
  std::string html;    // modes: the animated page
  bool verbose = false;  // model check: every tyre's load and kinematics, every coordinate
};

// model check's suspension table: per tyre, wheel rate, camber gain, track
// change, roll centre and each moving element's motion ratio.
nlohmann::json kinematics_json(const SuspensionKinematics& k) {
  nlohmann::json corners = nlohmann::json::object();
  for (const CornerKinematics& c : k.corners) {
    nlohmann::json ratios = nlohmann::json::object();
    for (const auto& [element, mr] : c.motion_ratios) ratios[element] = mr;
    nlohmann::json j = {{"moves", c.moves}, {"wheel_rate_n_per_m", c.wheel_rate}, {"motion_ratios", ratios}};
    if (c.independent) {
      j["camber_gain_deg_per_m"] = c.camber_gain;
      j["track_change_m_per_m"] = c.track_change;
      j["roll_centre_height_m"] = c.roll_centre_height;
    }
    corners[c.tire] = j;
  }
  return {{"sprung_body", k.sprung_body}, {"corners", corners}};
}

std::string kinematics_text(const SuspensionKinematics& k) {
  std::string s = fmt::format("suspension kinematics (wheel travel with '{}' and the other wheels held):\n",
                              k.sprung_body);
  s += fmt::format("  {:<16} {:>12} {:>12} {:>10} {:>9}  {}\n", "tyre", "rate N/m", "camber °/m", "track m/m",
                   "RC m", "motion ratios");
  for (const CornerKinematics& c : k.corners) {
    if (!c.moves) {
      s += fmt::format("  {:<16} (cannot move with the body held)\n", c.tire);
      continue;
    }
    std::string ratios;
    for (const auto& [element, mr] : c.motion_ratios) ratios += fmt::format("{}{} {:.4f}", ratios.empty() ? "" : ", ", element, mr);
    if (c.independent)
      s += fmt::format("  {:<16} {:>12.1f} {:>12.3f} {:>10.4f} {:>9.4f}  {}\n", c.tire, c.wheel_rate, c.camber_gain,
                       c.track_change, c.roll_centre_height, ratios);
    else
      s += fmt::format("  {:<16} {:>12.1f} {:>12} {:>10} {:>9}  {}\n", c.tire, c.wheel_rate, "-", "-", "-", ratios);
  }
  return s;
}

// The compiled equations as plain numbers, so an external program (the scipy
// comparison in bench/) integrates exactly the same model.
nlohmann::json matrices_json(const Model& m) {
  auto mat = [](const auto& a) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      std::vector<double> r(std::size_t(a.cols()));
      for (Eigen::Index j = 0; j < a.cols(); ++j) r[std::size_t(j)] = a(i, j);
      rows.push_back(r);
    }
    return rows;
  };
  nlohmann::json elements = nlohmann::json::array();
  for (std::size_t i = 0; i < m.elements.size(); ++i) {
    const ForceElement& e = m.elements[i];
    if (e.law != ForceLaw::linear)
      throw InputError(m.source, 0, "--matrices", fmt::format("element '{}' is not linear; only linear models export", m.element_names[i]));
    elements.push_back({{"name", m.element_names[i]}, {"stiffness", e.stiffness}, {"damping", e.damping}, {"preload", e.preload}});
  }
  nlohmann::json tires = nlohmann::json::array();
  for (std::size_t i = 0; i < m.tires.size(); ++i)
    tires.push_back({{"name", m.tire_names[i]}, {"kind", tire_kind_name(m.tires[i].kind)},
                     {"stiffness", m.tires[i].stiffness}, {"damping", m.tires[i].damping}, {"radius", m.tires[i].radius},
                     {"offset", m.tires[i].offset}});
  nlohmann::json channels = nlohmann::json::array();
  for (const Channel& ch : m.channels)
    channels.push_back({{"name", ch.name}, {"quantity", channel_quantity_name(ch.quantity)},
                        {"source", int(ch.source)}, {"index", ch.index}});
  return {{"mass", mat(m.mass)}, {"gravity_force", std::vector<double>(m.gravity_force.data(), m.gravity_force.data() + m.dof())},
          {"element_rows", mat(m.element_rows)}, {"elements", elements}, {"tire_rows", mat(m.tire_rows)}, {"tires", tires},
          {"kinematic_rows", mat(m.kinematic_rows)}, {"channels", channels}};
}

void add_model_args(CLI::App* cmd, ModelArgs& a) {
  cmd->add_option("MODEL", a.model, "Built-in model name (see `roughride models`) or a model file (YAML)")->required();
  cmd->add_option("--set", a.sets, "Override a model parameter: NAME=VALUE (repeatable)");
}

// JSON output carries names and text from the model file; text that is not
// UTF-8 is the file's fault (the parser refuses it; this is the last guard).
nlohmann::json axles_json(const Model& m) {
  nlohmann::json out = nlohmann::json::array();
  for (const AxleGroup& g : axle_groups(m)) {
    std::vector<std::string> tires;
    for (int i : g.tires) tires.push_back(m.tire_names[std::size_t(i)]);
    out.push_back({{"name", g.name}, {"offset_m", g.offset_m}, {"tires", tires}, {"load_N", g.load_N},
                   {"load_kg", g.load_kg}, {"load_share", g.load_share}, {"static_deflection_m", g.deflection_m}});
  }
  return out;
}

void print_model_json(const std::string& file, const nlohmann::json& j) {
  std::string text;
  try {
    text = j.dump(2);
  } catch (const nlohmann::json::type_error& e) {
    throw InputError(file, 0, "", fmt::format("the model's text cannot be written as JSON ({})", e.what()));
  }
  std::cout << text << std::endl;
}

void warn_ignored(const std::vector<std::string>& ignored) {
  for (const auto& what : ignored)
    if (what.rfind("friction", 0) == 0)
      std::cerr << "roughride: warning: linearisation ignores " << what << "\n";
}

}  // namespace

void register_model_verbs(CLI::App& app) {
  {
    auto json = std::make_shared<bool>(false);
    auto* cmd = app.add_subcommand("models", "List the built-in models");
    cmd->add_flag("--json", *json, "Print one JSON object");
    cmd->callback([json] {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& f : builtin_model_files()) {
        const Model m = compile_model(parse_model(f.text, "builtin:" + f.name));
        list.push_back({{"name", f.name}, {"dof", m.dof()}, {"description", m.description}});
      }
      if (*json) {
        print_json({{"models", list}});
        return;
      }
      std::cout << fmt::format("{:<22} {:>4}  {}\n", "name", "dof", "description");
      for (const auto& e : list) {
        std::string d = e["description"].get<std::string>();
        if (const auto cut = d.find(". "); cut != std::string::npos) d = d.substr(0, cut + 1);
        for (char& ch : d)
          if (ch == '\n') ch = ' ';
        std::cout << fmt::format("{:<22} {:>4}  {}\n", e["name"].get<std::string>(), e["dof"].get<int>(), d);
      }
    });
  }

  auto* model = app.add_subcommand("model", "Inspect a model: show its file, check it");
  model->require_subcommand(1);
  {
    auto a = std::make_shared<ModelArgs>();
    auto* cmd = model->add_subcommand(
        "show",
        "Print the model file as it is written (parameters and expressions kept, comments too); --set values are "
        "written over the parameters' values. `model show NAME > my.yaml` starts a model of your own");
    add_model_args(cmd, *a);
    cmd->add_flag("--json", a->json,
                  "Print the model as one JSON object with every parameter and expression resolved to its value");
    cmd->callback([a] {
      const ModelDescription d = load_model_description(a->model, parse_set_options(a->sets));
      if (a->json) {
        print_model_json(d.file, {{"model", d.name}, {"source", d.file}, {"file", yaml_to_json(d.resolved_yaml)}});
        return;
      }
      std::cout << d.source_text;
    });
  }
  {
    auto a = std::make_shared<ModelArgs>();
    auto* cmd = model->add_subcommand(
        "check", "Compile a model: DOF count, total mass, static tyre loads, and each wheel's suspension kinematics "
                 "(wheel rate, motion ratios, camber gain, track change, roll centre; docs/model-files.md)");
    add_model_args(cmd, *a);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->add_option("--sprung", a->sprung,
                    "The body held while each wheel travels (default: the heaviest body; `ground`: none)");
    cmd->add_flag("--verbose", a->verbose,
                  "Also each tyre's static load and suspension kinematics and every coordinate (shown anyway for "
                  "models of up to 6 tyres)");
    cmd->add_flag("--matrices", a->matrices,
                  "With --json: add the compiled equations (mass matrix, element and tyre rows, parameters; linear models)");
    cmd->callback([a] {
      const Model m = load_model(a->model, parse_set_options(a->sets));
      const SuspensionKinematics kinematics = suspension_kinematics(m, a->sprung);
      nlohmann::json loads = nlohmann::json::object();
      double sum = 0;
      for (std::size_t i = 0; i < m.tires.size(); ++i) {
        loads[m.tire_names[i]] = m.static_state.tire_load[Eigen::Index(i)];
        sum += m.static_state.tire_load[Eigen::Index(i)];
      }
      if (a->json) {
        std::vector<std::string> channel_names;
        for (const auto& ch : m.channels) channel_names.push_back(ch.name);
        nlohmann::json out = {{"model", m.name}, {"dof", m.dof()}, {"total_mass", m.total_mass},
                              {"static_tire_loads", loads}, {"coordinates", m.dof_names}, {"channels", channel_names},
                              {"suspension", kinematics_json(kinematics)}, {"axles", axles_json(m)}};
        if (a->matrices) out["matrices"] = matrices_json(m);
        print_model_json(m.source, out);
        return;
      }
      // A summary a reader takes in at once: the axles first; every tyre and
      // every coordinate for a small model or with --verbose.
      constexpr std::size_t kFewTires = 6;
      const bool detail = a->verbose || m.tires.size() <= kFewTires;
      std::cout << fmt::format("model       {}\n", m.name);
      if (detail || m.dof_names.size() <= 12)
        std::cout << fmt::format("dof         {} ({})\n", m.dof(), fmt::join(m.dof_names, ", "));
      else
        std::cout << fmt::format("dof         {} (--verbose lists them)\n", m.dof());
      std::cout << fmt::format("total mass  {:.1f} kg (weight {:.0f} N)\n", m.total_mass, m.total_mass * m.gravity);
      const std::vector<AxleGroup> axles = axle_groups(m);
      std::cout << "axles (tyres at one position along the vehicle):\n";
      std::cout << fmt::format("  {:<12} {:>8} {:>5} {:>10} {:>9} {:>7} {:>11}\n", "axle", "behind m", "tyres",
                               "load kN", "load kg", "share %", "static mm");
      for (const AxleGroup& g : axles)
        std::cout << fmt::format("  {:<12} {:>8.2f} {:>5} {:>10.2f} {:>9.0f} {:>7.1f} {:>11.1f}\n", g.name, g.offset_m,
                                 g.tires.size(), g.load_N / 1000, g.load_kg, 100 * g.load_share, 1000 * g.deflection_m);
      std::cout << fmt::format("  {:<12} {:>8} {:>5} {:>10.2f} {:>9.0f}\n", "sum", "", m.tires.size(), sum / 1000,
                               m.gravity > 0 ? sum / m.gravity : 0.0);
      if (detail) {
        std::cout << "static tyre loads:\n";
        for (std::size_t i = 0; i < m.tires.size(); ++i)
          std::cout << fmt::format("  {:<16} {:>10.1f} N\n", m.tire_names[i], m.static_state.tire_load[Eigen::Index(i)]);
        std::cout << fmt::format("  {:<16} {:>10.1f} N\n", "sum", sum) << kinematics_text(kinematics);
      } else {
        std::cout << "(--verbose: each tyre's static load and suspension kinematics)\n";
      }
      std::cout << "channels: ";
      for (const auto& ch : m.channels) std::cout << ch.name << " ";
      std::cout << "\nok\n";
    });
  }
  {
    auto a = std::make_shared<ModelArgs>();
    auto* cmd = app.add_subcommand("modes", "Natural frequencies, damping ratios and mode shapes about static equilibrium");
    add_model_args(cmd, *a);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->add_option("--html", a->html,
                    "Also write a self-contained page that animates each mode in three views (side, front, top), with "
                    "play, pause and a mode chooser, and draws the shapes beside them; drawn by the Python package "
                    "(docs/figures.md)");
    cmd->callback([a] {
      const Model m = load_model(a->model, parse_set_options(a->sets));
      const ModalResult r = modal_analysis(m);
      warn_ignored(r.ignored);
      if (!a->html.empty())
        write_html_report("modes", {{"model", m.name}, {"dof", m.dof()}, {"sketch", sketch_json(m)},
                                    {"modes", mode_sketch_json(m, r)}, {"notes", modal_notes(r)}},
                          {{"verb", "modes"}, {"model", a->model}, {"model_source", m.source}, {"set", a->sets}},
                          a->html);
      if (a->json) {
        nlohmann::json modes = nlohmann::json::array();
        for (const Mode& mode : r.modes)
          modes.push_back({{"index", mode.index}, {"undamped_hz", mode.undamped_hz}, {"damped_hz", mode.damped_hz},
                           {"damping_ratio", mode.damping_ratio}, {"dominant", mode.dominant}});
        print_json({{"model", m.name}, {"dof", m.dof()}, {"modes", modes}, {"notes", modal_notes(r)}});
        return;
      }
      std::cout << fmt::format("{:>5} {:>12} {:>10} {:>9}  {}\n", "mode", "undamped Hz", "damped Hz", "damping", "dominant");
      for (const Mode& mode : r.modes)
        std::cout << fmt::format("{:>5} {:>12.4f} {:>10.4f} {:>9.4f}  {}\n", mode.index, mode.undamped_hz, mode.damped_hz,
                                 mode.damping_ratio, mode.dominant);
      for (const std::string& note : modal_notes(r)) std::cout << "note: " << note << "\n";
    });
  }
}

}  // namespace roughride::cli
