// The cost of the MCAP replay file (docs/replay.md, "Size and cost"): 60 s of the circle
// scenario with se3, logged at 100 Hz (rates.inner_hz 500, rates.log_hz 100):
//   BM_Fly60s100Hz    flying it with the time series kept (runAndMeasure, as `y6sim run` does);
//   BM_Mcap60s100Hz/0 building its MCAP file's bytes from that flight (runMcap); the counters
//                     `bytes` (the file's size) and `over_flight` (this benchmark's time over
//                     the flight's, measured in the same process, same load: the target is
//                     under 0.10); /1 the same with zstd chunks (--mcap-zstd);
//   BM_McapWrite60s100Hz  writing those bytes with writeFileAtomic (temporary, fsync, rename)
//                     into the system's temporary folder.
// Times are the thread's CPU time (real time per core: the machine is shared) except the write,
// which is wall time (it waits for the disk).
#include <benchmark/benchmark.h>

#include <time.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/flight_mcap.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const Scenario& scenario60s100Hz() {
  static const Scenario sc = loadScenario(std::string(Y6SIM_SOURCE_DIR) + "/scenarios/circle.yaml",
                                          {{"duration_s", "60"}, {"rates.inner_hz", "500"}, {"rates.log_hz", "100"}});
  return sc;
}

struct Flight {
  RunRecord record;
  RunResult run;
  double fly_cpu_s = 0.0;
};
const Flight& flight() {
  static const Flight f = [] {
    Flight f;
    const double t0 = cpuSeconds();
    f.record = runAndMeasure(scenario60s100Hz(), "se3", 1, &f.run, true);
    f.fly_cpu_s = cpuSeconds() - t0;
    return f;
  }();
  return f;
}

void BM_Fly60s100Hz(benchmark::State& state) {
  RunResult run;
  for (auto _ : state) {
    const RunRecord r = runAndMeasure(scenario60s100Hz(), "se3", 1, &run, true);
    benchmark::DoNotOptimize(r.end_time_s);
  }
  state.counters["rows"] = static_cast<double>(run.series.rows.size());
}

void BM_Mcap60s100Hz(benchmark::State& state) {
  const Flight& f = flight();
  // The flight's time again, once per benchmark run, beside this one's (same process and load).
  double fly = 0.0;
  for (int i = 0; i < 3; ++i) {
    RunResult run;
    const double t0 = cpuSeconds();
    runAndMeasure(scenario60s100Hz(), "se3", 1, &run, true);
    const double s = cpuSeconds() - t0;
    fly = i == 0 ? s : std::min(fly, s);
  }
  std::size_t bytes = 0;
  double mcap_s = 0.0;
  for (auto _ : state) {
    const double t0 = cpuSeconds();
    const std::string file = runMcap(scenario60s100Hz(), f.record, f.run, state.range(0) != 0);
    mcap_s += cpuSeconds() - t0;
    bytes = file.size();
    benchmark::DoNotOptimize(file.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["rows"] = static_cast<double>(f.run.series.rows.size());
  state.counters["over_flight"] = mcap_s / static_cast<double>(state.iterations()) / fly;
}

void BM_McapWrite60s100Hz(benchmark::State& state) {
  const Flight& f = flight();
  const std::string file = runMcap(scenario60s100Hz(), f.record, f.run);
  const std::string path = (std::filesystem::temp_directory_path() / "y6sim_bench_mcap.mcap").string();
  for (auto _ : state) writeFileAtomic(path, file);
  std::remove(path.c_str());
  state.counters["bytes"] = static_cast<double>(file.size());
}

BENCHMARK(BM_Fly60s100Hz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mcap60s100Hz)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_McapWrite60s100Hz)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace y6sim
