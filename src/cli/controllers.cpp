// `y6sim controllers`: the registered controllers (the registry, control/registry.hpp), as a
// table or, with --names, the names of those that fly a reference, one per line (for scripts).
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "y6sim/control/registry.hpp"

namespace y6sim::cli {
namespace {

struct ControllersOptions {
  bool names = false;
};

int runControllers(const ControllersOptions& o) {
  if (o.names) {
    for (const auto& n : referenceControllerNames()) std::printf("%s\n", n.c_str());
    return 0;
  }
  std::printf("%-10s %-10s %-15s %-9s %s\n", "name", "display", "level", "rate", "summary");
  for (const auto& s : controllerRegistry()) {
    std::printf("%-10s %-10s %-15s %-9s %s%s\n", s.name.c_str(), s.display_name.c_str(), toString(s.level),
                toString(s.rate), s.summary.c_str(), s.flies_reference ? "" : " [not in default lists]");
  }
  return 0;
}

}  // namespace

void setupControllers(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ControllersOptions>();
  CLI::App* sub = app.add_subcommand("controllers", "List the registered controllers (name, level, rate)");
  sub->add_flag("--names", opt->names, "only the names of the controllers that fly a reference, one per line");
  sub->callback([opt, &exit_code]() { exit_code = runControllers(*opt); });
}

}  // namespace y6sim::cli
