// Per-tick cost of the three controller routes (docs/external_controllers.md, "Overhead"): one
// Controller::update of the same PD on position (k_p 2, k_d 2.2 / 4, 3), called with a
// changing input, as
//   BM_ControllerTick/builtin         my_pd-like built-in: pid_pos with its integral off
//   BM_ControllerTick/plugin          examples/custom_controller/custom_pd.c, dlopen'ed (C ABI)
//   BM_ControllerTick/process_binary  examples/python_pd/pd.py, binary framing
//   BM_ControllerTick/process_json    the same process, JSON-lines framing
// Wall time (the process computes while y6sim waits): a tick of the process route is a round
// trip through the kernel and a Python update. Run with --benchmark_repetitions=5 and read the
// medians; the machine is shared, so compare ratios measured in the same run.
#include <benchmark/benchmark.h>

#include <string>

#include "y6sim/control/external.hpp"
#include "y6sim/scenario/scenario.hpp"

namespace y6sim {
namespace {

void BM_ControllerTick(benchmark::State& state, const std::string& route) {
  const std::string root = Y6SIM_SOURCE_DIR;
  std::vector<ConfigOverride> overrides{{"pid_pos.ki_xy", "0"}, {"pid_pos.ki_z", "0"}};
  if (route == "process_json") overrides.push_back({"python_pd.framing", "json"});
  std::vector<std::string> includes{root + "/examples/python_pd/controller.yaml"};
  const Scenario sc = loadScenario(root + "/scenarios/circle.yaml", overrides, includes);
  ControllerFactory make;
  if (route == "plugin") {
    ExternalControllerSpec spec;
    spec.name = "custom_pd";
    spec.plugin_path = Y6SIM_BENCH_PLUGIN;
    spec.config_json = R"({"kp_xy": 2.0, "kp_z": 4.0, "kd_xy": 2.2, "kd_z": 3.0})";
    make = makePluginFactory(spec);
  } else {
    make = sc.controller_set.get(route == "builtin" ? "pid_pos" : "python_pd").make;
  }
  ControllerContext ctx;
  ctx.mass_kg = 2.2;
  ctx.gravity_m_s2 = 9.81;
  ctx.inner_hz = 250.0;
  ctx.position_hz = 30.0;
  ctx.scenario = sc.name;
  const std::unique_ptr<Controller> c = make(ctx);
  ControllerInput in;
  in.p_ref_W = Eigen::Vector3d(2.0, 0.0, 10.0);
  long k = 0;
  for (auto _ : state) {
    in.t_s = static_cast<double>(k) / 30.0;
    in.p_W = Eigen::Vector3d(1.9 + 1e-6 * static_cast<double>(k % 1000), 0.1, 10.0);
    const ControllerOutput out = c->update(in, 1.0 / 30.0);
    benchmark::DoNotOptimize(out.a_des_W);
    ++k;
  }
  if (const std::string* why = c->failure()) state.SkipWithError(why->c_str());
}

BENCHMARK_CAPTURE(BM_ControllerTick, builtin, std::string("builtin"))->UseRealTime();
BENCHMARK_CAPTURE(BM_ControllerTick, plugin, std::string("plugin"))->UseRealTime();
BENCHMARK_CAPTURE(BM_ControllerTick, process_binary, std::string("process_binary"))->UseRealTime();
BENCHMARK_CAPTURE(BM_ControllerTick, process_json, std::string("process_json"))->UseRealTime();

}  // namespace
}  // namespace y6sim
