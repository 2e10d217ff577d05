// `y6sim validate FILE...`: checks scenario, vehicle or gains files without flying.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim::cli {
namespace {

struct ValidateOptions {
  std::vector<std::string> files;
  std::vector<std::string> sets;  ///< KEY.PATH=VALUE overrides, as `run --set` applies them
  std::string seeds;              ///< seeds whose draws of the random parameters are checked too
  std::vector<std::string> includes;  ///< --include FILE, merged into every scenario as run does
};

int runValidate(const ValidateOptions& o) {
  int failures = 0;
  std::vector<ConfigOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
  const std::vector<std::uint64_t> seeds = o.seeds.empty() ? std::vector<std::uint64_t>{} : parseSeeds(o.seeds);
  for (const auto& f : o.files) {
    try {
      std::vector<std::string> warnings;
      std::cout << validateFile(f, overrides, seeds, o.includes, &warnings) << '\n';
      for (const auto& w : warnings) std::cerr << w << '\n';  // accepted: the exit code stays 0
    } catch (const std::exception& e) {
      std::cerr << e.what() << '\n';
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace

void setupValidate(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand("validate", "Check scenario, vehicle or gains files without flying");
  sub->add_option("files", opt->files, "YAML files")->required();
  sub->add_option("--set", opt->sets, "override a scenario key as run does: KEY.PATH=VALUE (repeatable)");
  sub->add_option("--include", opt->includes,
                  "a YAML fragment merged into every scenario, as run, compare and sweep merge it (repeatable)")
      ->check(CLI::ExistingFile);
  sub->add_option("--seeds", opt->seeds,
                  "also draw the random parameters for these seeds (1-20, 1,3,5) and check every draw");
  sub->callback([opt, &exit_code]() { exit_code = runValidate(*opt); });
}

}  // namespace y6sim::cli
