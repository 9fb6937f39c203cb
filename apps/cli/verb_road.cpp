// Placeholder: filled in by its issue.
#include "cli_common.hpp"

namespace roughride::cli {
void register_road_verbs(CLI::App& app) { (void)app; }
}  // namespace roughride::cli
