// roughride command-line entry point: builds the verb tree and maps errors to
// exit statuses (0 success, 2 bad usage or input, 1 any other failure).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#include "cli_common.hpp"
#include "python_module.hpp"
#include "roughride/error.hpp"
#include "roughride/version.hpp"

namespace roughride::cli {
void register_sweep_verb(CLI::App& app);      // sweep (verb_sweep.cpp)
void register_coastdown_verb(CLI::App& app);  // coastdown (verb_coastdown.cpp)
void register_calibrate_verb(CLI::App& app);  // calibrate (verb_calibrate.cpp)
void register_plot_verb(CLI::App& app);       // plot (verb_plot.cpp)
void register_network_verb(CLI::App& app);    // network (verb_network.cpp)
}

int main(int argc, char** argv) {
  CLI::App app{"roughride — what a road does to a vehicle, and to the people and cargo in it."};
  app.set_version_flag("--version", std::string(roughride::kVersion));
  app.require_subcommand(1);
  app.fallthrough(false);

  using namespace roughride::cli;
  register_model_verbs(app);
  register_simulate_verb(app);
  register_road_verbs(app);
  register_spectral_verbs(app);
  register_signal_verbs(app);
  register_impact_verb(app);
  register_sweep_verb(app);
  register_coastdown_verb(app);
  register_calibrate_verb(app);
  register_plot_verb(app);
  register_network_verb(app);
  set_command_line(argc, argv);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const roughride::cli::ChildExitStatus& e) {
    return e.status;
  } catch (const roughride::InputError& e) {
    std::cerr << "roughride: error: " << e.what() << "\n";
    return 2;
  } catch (const roughride::NumericalError& e) {
    std::cerr << "roughride: numerical error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "roughride: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
