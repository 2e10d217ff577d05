// `y6sim metrics`: the metric registry (study/metrics.hpp, src/study/metric_registry.cpp) as the
// Markdown table of docs/metrics.md, or with --names the truth metrics' keys one per line (for
// scripts: scripts/regenerate_golden.sh), or with --gated the keys the regression gate judges.
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "y6sim/study/metrics.hpp"

namespace y6sim::cli {
namespace {

struct MetricsOptions {
  bool names = false;
  bool gated = false;
};

int runMetrics(const MetricsOptions& o) {
  if (o.names || o.gated) {
    for (const auto& d : metricDefinitions())
      if (!o.gated || (d.uses & kGated)) std::printf("%s\n", d.name.c_str());
    return 0;
  }
  std::fputs(metricTableMarkdown().c_str(), stdout);
  return 0;
}

}  // namespace

void setupMetrics(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<MetricsOptions>();
  CLI::App* sub = app.add_subcommand("metrics", "List the tracking metrics (key, unit, reduction, use, definition)");
  sub->add_flag("--names", opt->names, "only the keys of the truth metrics, one per line");
  sub->add_flag("--gated", opt->gated, "only the keys the regression gate (check) judges, one per line");
  sub->callback([opt, &exit_code]() { exit_code = runMetrics(*opt); });
}

}  // namespace y6sim::cli
