// External controllers (control/external.hpp): the three routes flown on the circle (in-tree
// example, C plugin, Python process), their failures as run statuses, located errors in their
// blocks, process reuse without zombies, and batches byte-identical for any worker count.
#include <gtest/gtest.h>

#include <algorithm>

#include <sys/wait.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_helpers.hpp"
#include "y6sim/control/external.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace registered {
const RegisteredController& my_pd();  // examples/in_tree/my_pd.cpp, compiled into this binary
}  // namespace registered

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kCircle = test::sourcePath("scenarios/circle.yaml");
const std::string kPythonPd = test::sourcePath("examples/python_pd/controller.yaml");

/// A fragment file with `text` in a fresh folder under the test's temporary directory.
std::string writeFragment(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_external_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

/// A fault-plugin block (tests/plugins/fault_plugin.c) named `name`.
std::string faultPlugin(const std::string& name, const std::string& fault, int after) {
  return name + ":\n  plugin: " + Y6SIM_TEST_FAULT_PLUGIN + "\n  level: acceleration\n  config: {fault: " + fault +
         ", after: " + std::to_string(after) + "}\n";
}

/// A faulty-process block (tests/data/controllers/faulty_process.py) named `name`.
std::string faultyProcess(const std::string& name, const std::string& fault, int after, double timeout_s = 10.0) {
  return name + ":\n  process: [/usr/bin/python3, " + test::sourcePath("tests/data/controllers/faulty_process.py") +
         "]\n  level: acceleration\n  timeout_s: " + std::to_string(timeout_s) + "\n  config: {fault: " + fault +
         ", after: " + std::to_string(after) + "}\n";
}

/// The circle, shortened to `duration_s` (the hover and the first part of the circle).
Scenario shortCircle(const std::vector<std::string>& includes, double duration_s = 14.0,
                     std::vector<ConfigOverride> overrides = {}) {
  overrides.push_back({"duration_s", std::to_string(duration_s)});
  return loadScenario(kCircle, overrides, includes);
}

/// No child process is left: every process started was reaped (no zombie, none running).
void expectNoChildren() {
  errno = 0;
  EXPECT_EQ(waitpid(-1, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD) << "a controller process was left behind";
}

/// Whole-flight metrics of two runs equal within `rel` (relative, with a 1e-12 m floor).
void expectSameFlight(const RunRecord& a, const RunRecord& b, double rel) {
  ASSERT_EQ(a.status, RunStatus::kCompleted) << a.message;
  ASSERT_EQ(b.status, RunStatus::kCompleted) << b.message;
  ASSERT_FALSE(a.metrics.empty());
  const Metrics& x = a.metrics.front().m;
  const Metrics& y = b.metrics.front().m;
  const std::pair<const char*, std::pair<double, double>> values[] = {
      {"rmse_m", {x["rmse"], y["rmse"]}},           {"contour_m", {x["contour"], y["contour"]}},
      {"max_deviation_m", {x["max_deviation"], y["max_deviation"]}}, {"max_accel_m_s2", {x["max_accel"], y["max_accel"]}},
      {"max_tilt_deg", {x["max_tilt_deg"], y["max_tilt_deg"]}}};
  for (const auto& [name, v] : values) {
    EXPECT_NEAR(v.first, v.second, rel * std::abs(v.second) + 1e-12) << name << ": " << a.controller << " vs " << b.controller;
  }
}

// The Python PD of examples/python_pd is pid_pos without its integral, computed in the same
// order (k_p e + 0 + k_d de) in IEEE double precision, and the binary framing carries float64
// exactly, so the flights should agree to rounding. 1e-9 relative leaves room for a different
// evaluation order (a few ulp per update, damped by the stable closed loop) and is six orders
// below what a real difference does: a 1 % change of k_p moves the circle's rmse by about 1e-3.
TEST(ExternalProcess, PythonPdFliesTheCircleAsTheBuiltInPd) {
  const Scenario sc = loadScenario(kCircle, {{"pid_pos.ki_xy", "0"}, {"pid_pos.ki_z", "0"}}, {kPythonPd});
  const RunRecord builtin = runAndMeasure(sc, "pid_pos", 1);
  const RunRecord python = runAndMeasure(sc, "python_pd", 1);
  expectSameFlight(python, builtin, 1e-9);
  // With its integral pid_pos flies another flight: the comparison can tell them apart.
  const Scenario with_integral = loadScenario(kCircle, {}, {kPythonPd});
  const RunRecord pid = runAndMeasure(with_integral, "pid_pos", 1);
  EXPECT_GT(std::abs(pid.metrics.front().m["rmse"] - python.metrics.front().m["rmse"]), 1e-4);
}

// Protocol 2 carries any rotor table: the Python PD flies a quad X as pid_pos without its
// integral does (same tolerance as above).
TEST(ExternalProcess, PythonPdFliesAQuadXAsTheBuiltInPd) {
  const Scenario sc = loadScenario(
      kCircle, {{"pid_pos.ki_xy", "0"}, {"pid_pos.ki_z", "0"}, {"vehicle.airframe.preset", "quad_x"}}, {kPythonPd});
  const RunRecord builtin = runAndMeasure(sc, "pid_pos", 1);
  ASSERT_EQ(builtin.status, RunStatus::kCompleted) << builtin.message;
  expectSameFlight(runAndMeasure(sc, "python_pd", 1), builtin, 1e-9);
}

// The inputs INDI-style controllers need, on every frame of the quad X and the octo X: the
// rotor count, the rotor table, the measured rotor speeds and the accelerometer
// (tests/data/controllers/indi_inputs.py checks them and fails the run otherwise).
TEST(ExternalProcess, RotorSpeedsLevelSeesTheRotorCountSpeedsAndSpecificForce) {
  for (const auto& [preset, rotors] : {std::pair<std::string, int>{"quad_x", 4}, {"octo_x", 8}}) {
    const std::string block = "indi:\n  process: [/usr/bin/python3, " +
                              test::sourcePath("tests/data/controllers/indi_inputs.py") +
                              "]\n  level: rotor_speeds\n  rate: inner\n  config: {expect_rotors: " +
                              std::to_string(rotors) + "}\n";
    const Scenario sc = shortCircle({writeFragment("indi_" + preset + ".yaml", block)}, 2.0,
                                    {{"vehicle.airframe.preset", preset}, {"metrics.start_s", "0"}});
    RunResult result;
    const RunRecord r = runAndMeasure(sc, "indi", 1, &result, true);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << preset << ": " << r.message;
    // The logged accelerometer z is about g throughout the short hover, the rotor count N.
    const auto& cols = result.series.columns;
    const std::size_t f_z = std::find(cols.begin(), cols.end(), "f_z") - cols.begin();
    const std::size_t n = std::find(cols.begin(), cols.end(), "rotors") - cols.begin();
    ASSERT_LT(f_z, cols.size());
    ASSERT_LT(n, cols.size());
    EXPECT_EQ(std::count_if(cols.begin(), cols.end(), [](const std::string& c) { return c.rfind("rotor_", 0) == 0; }), rotors);
    for (const auto& row : result.series.rows) {
      EXPECT_NEAR(row[f_z], 9.80665, 1.0) << preset;
      EXPECT_EQ(row[n], rotors) << preset;
    }
  }
}

// JSON lines carry 17 significant digits each way (Python's repr is the shortest round trip),
// so the JSON framing gives the same flight as the binary one.
TEST(ExternalProcess, JsonFramingFliesTheSameFlight) {
  const Scenario binary = shortCircle({kPythonPd});
  const Scenario json = shortCircle({kPythonPd}, 14.0, {{"python_pd.framing", "json"}});
  expectSameFlight(runAndMeasure(json, "python_pd", 2), runAndMeasure(binary, "python_pd", 2), 1e-12);
}

TEST(ExternalProcess, StrayPrintsOnStdoutDoNotDisturbTheChannel) {
  const Scenario sc = shortCircle({writeFragment("print.yaml", faultyProcess("chatty", "print", 0))});
  const RunRecord r = runAndMeasure(sc, "chatty", 1);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
}

struct ProcessFault {
  const char* fault;
  const char* message;  ///< part of the run's message
};
void PrintTo(const ProcessFault& f, std::ostream* os) { *os << f.fault; }

class ProcessFails : public ::testing::TestWithParam<ProcessFault> {};

// Given a process that dies, hangs, replies garbage or refuses its init, when it flies two runs
// in a row on one worker, then each run ends with status controller_error and the fault's
// message (the second run got a fresh process: it fails the same way, not at its init), and no
// process is left once the scenario is gone.
TEST_P(ProcessFails, AsARunStatusWithAFreshProcessForTheNextRun) {
  {
    const Scenario sc = shortCircle({writeFragment(std::string(GetParam().fault) + ".yaml",
                                                   faultyProcess("faulty", GetParam().fault, 20, 0.5))});
    const std::vector<RunRecord> records = runBatch({{&sc, "faulty", 1, ""}, {&sc, "faulty", 2, ""}}, 1);
    for (const auto& r : records) {
      EXPECT_EQ(r.status, RunStatus::kControllerError) << r.message;
      EXPECT_THAT(r.message, HasSubstr("process controller 'faulty'"));
      EXPECT_THAT(r.message, HasSubstr(GetParam().message));
    }
    EXPECT_EQ(records[0].message, records[1].message);
  }
  expectNoChildren();
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ProcessFails,
    ::testing::Values(ProcessFault{"die", "the process closed the channel: it exited with status 3 at t = 0.6"},
                      ProcessFault{"hang", "no reply within 0.5 s (timeout_s, init_timeout_s) at t = 0.6"},
                      ProcessFault{"garbage", "garbled reply: expected kind 'U' with 5 float64, got kind 85 with 24 bytes"},
                      ProcessFault{"refuse", "init: refused: ValueError: refused on purpose at t = 0 s"},
                      ProcessFault{"bad_internals", "init: internals: a name of 1 to 64 letters, digits, '_', "
                                                    "'.' or '-' is expected (it is a column of the time series), got "
                                                    "'a,b' at t = 0 s"}),
    [](const auto& info) { return std::string(info.param.fault); });

// A healthy process serves every run of its worker: after a batch, no process is left running.
TEST(ExternalProcess, PooledProcessesEndWithTheScenario) {
  {
    const Scenario sc = shortCircle({kPythonPd}, 11.0);
    const auto records = runBatch({{&sc, "python_pd", 1, ""}, {&sc, "python_pd", 2, ""}, {&sc, "python_pd", 3, ""}}, 2);
    for (const auto& r : records) EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
  }
  expectNoChildren();
}

/// The values of column `name` of a run's time series.
std::vector<double> column(const RunResult& run, const std::string& name) {
  const int c = run.series.column(name);
  std::vector<double> out;
  if (c < 0) return out;
  for (const auto& row : run.series.rows) out.push_back(row[static_cast<std::size_t>(c)]);
  return out;
}

// Runs one after another share one process, also when the scenario is random and so read again
// for each seed (scenarioForSeed keeps the loaded external controllers); the tick counter
// restarts with each run's init.
TEST(ExternalProcess, OneProcessServesTheRunsOfAWorkerAlsoForRandomScenarios) {
  for (const bool random : {false, true}) {
    std::vector<ConfigOverride> overrides;
    if (random) overrides.push_back({"vehicle.mass_kg", "{scale_normal: 0.01, truncate: [1.5, 3]}"});
    const Scenario sc = shortCircle({writeFragment("reuse.yaml", faultyProcess("counted", "none", 0))}, 11.0, overrides);
    ASSERT_EQ(sc.random(), random);
    std::vector<double> pids, first_ticks;
    for (std::uint64_t seed : {1, 2, 3}) {
      RunResult run;
      const RunRecord r = runAndMeasure(sc, "counted", seed, &run, true);
      ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
      const std::vector<double> pid = column(run, "pid"), ticks = column(run, "ticks");
      ASSERT_GT(pid.size(), 1u);
      pids.push_back(pid.back());
      first_ticks.push_back(ticks.front());  // row 0 is logged after the first update
    }
    EXPECT_EQ(pids[0], pids[1]) << (random ? "random" : "fixed") << " scenario";
    EXPECT_EQ(pids[1], pids[2]) << (random ? "random" : "fixed") << " scenario";
    EXPECT_EQ(first_ticks[0], first_ticks[2]) << "each run starts from its own init";
  }
  expectNoChildren();
}

// Plugin ABI 3 and protocol 3 (and later) carry the reference jerk. On the circle (r = 2 m at 1 m/s, so
// omega = 0.5 rad/s, counter-clockwise about c) the jerk is analytic once the speed ramp is over:
// p - c = r (cos th, sin th) gives j = r omega^3 (sin th, -cos th) = omega^3 (p_y - c_y, -(p_x - c_x), 0),
// of size v^3 / r^2 = 0.25 m/s^3. Each controller logs the time and the jerk of its last update:
// they are the trajectory's at that time exactly (float64 end to end), and the analytic one.
TEST(External, PluginAndProcessReceiveTheReferenceJerk) {
  const std::string process = "echo:\n  process: [/usr/bin/python3, " +
                              test::sourcePath("tests/data/controllers/reference_echo.py") +
                              "]\n  level: acceleration\n";
  const std::string plugin = std::string("plugin_echo:\n  plugin: ") + Y6SIM_TEST_REFERENCE_PLUGIN + "\n  level: acceleration\n";
  const double omega = 0.5;
  const Eigen::Vector3d centre(0.0, 0.0, 10.0);
  {
    const Scenario sc = shortCircle({writeFragment("jerk.yaml", process + plugin)}, 14.0, {{"metrics.start_s", "0"}});
    for (const char* name : {"echo", "plugin_echo"}) {
      RunResult result;
      const RunRecord r = runAndMeasure(sc, name, 1, &result, true);
      ASSERT_EQ(r.status, RunStatus::kCompleted) << name << ": " << r.message;
      const std::vector<double> t = column(result, "t_in"), jx = column(result, "j_ref_x"), jy = column(result, "j_ref_y"),
                                jz = column(result, "j_ref_z");
      ASSERT_FALSE(t.empty()) << name;
      int on_circle = 0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        const ReferenceSample ref = sc.setup.trajectory->sample(t[i]);
        const Eigen::Vector3d j(jx[i], jy[i], jz[i]);
        EXPECT_EQ(j, ref.j_W) << name << " at t = " << t[i];
        if (t[i] < 10.5) continue;  // the hover and the speed ramp
        const Eigen::Vector3d q = ref.p_W - centre;
        const Eigen::Vector3d analytic = std::pow(omega, 3) * Eigen::Vector3d(q.y(), -q.x(), 0.0);
        EXPECT_LT((j - analytic).norm(), 1e-9) << name << " at t = " << t[i] << ": " << j.transpose();
        EXPECT_NEAR(j.norm(), 0.25, 1e-9) << name;
        ++on_circle;
      }
      EXPECT_GT(on_circle, 100) << name;  // 3.5 s of the circle at the series' 50 Hz
    }
  }  // the scenario, and with it the process, is gone
  expectNoChildren();
}

// Plugin ABI 4 and protocol 4 carry each rotor's known health: 1 until a detected fault is
// told (docs/faults.md), then the fault's effectiveness (0 for a lost propeller).
TEST(External, PluginAndProcessAreToldOfADetectedRotorFault) {
  const std::string process = "echo:\n  process: [/usr/bin/python3, " +
                              test::sourcePath("tests/data/controllers/reference_echo.py") +
                              "]\n  level: acceleration\n";
  const std::string plugin = std::string("plugin_echo:\n  plugin: ") + Y6SIM_TEST_REFERENCE_PLUGIN + "\n  level: acceleration\n";
  {
    const Scenario sc = shortCircle({writeFragment("health.yaml", process + plugin)}, 14.0,
                                    {{"metrics.start_s", "0"},
                                     {"faults", "[{t_s: 11, rotor: 1, mode: loss, effectiveness: 0.0, detected: true, "
                                                "detection_delay_s: 0.1}]"}});
    for (const char* name : {"echo", "plugin_echo"}) {
      RunResult result;
      const RunRecord r = runAndMeasure(sc, name, 1, &result, true);
      ASSERT_EQ(r.status, RunStatus::kCompleted) << name << ": " << r.message;
      const std::vector<double> t = column(result, "t_in"), h = column(result, "health_1");
      ASSERT_FALSE(t.empty()) << name;
      int told = 0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        EXPECT_EQ(h[i], t[i] < 11.1 - 1e-9 ? 1.0 : 0.0) << name << " at t = " << t[i];
        told += h[i] == 0.0;
      }
      EXPECT_GT(told, 100) << name;  // 2.9 s after the detection at the series' 50 Hz
    }
  }
  expectNoChildren();
}

TEST(ExternalPlugin, FliesTheCircleAsTheBuiltInPd) {
  // fault_plugin.c with no fault is a PD with k_p 2, k_d 2.2 on every axis: my_pd's defaults.
  Scenario sc = loadScenario(kCircle, {}, {writeFragment("plugin.yaml", faultPlugin("plugin_pd", "none", 0))});
  ConfigMap empty(YAML::Node(YAML::NodeType::Map), "test", "");
  const RegisteredController& spec = registered::my_pd();
  sc.controller_set.definitions.push_back({spec.name, spec.level, spec.rate, *spec.load(empty), {}, {}, std::nullopt, {}});
  expectSameFlight(runAndMeasure(sc, "plugin_pd", 1), runAndMeasure(sc, "my_pd", 1), 1e-9);
}

TEST(ExternalPlugin, FliesAQuadXAsTheBuiltInPd) {
  // ABI 2 and later describe any rotor table: the same PD flies a quad X in and out of the plugin.
  Scenario sc = loadScenario(kCircle, {{"vehicle.airframe.preset", "quad_x"}},
                             {writeFragment("plugin_quad.yaml", faultPlugin("plugin_pd", "none", 0))});
  ConfigMap empty(YAML::Node(YAML::NodeType::Map), "test", "");
  const RegisteredController& spec = registered::my_pd();
  sc.controller_set.definitions.push_back({spec.name, spec.level, spec.rate, *spec.load(empty), {}, {}, std::nullopt, {}});
  const RunRecord builtin = runAndMeasure(sc, "my_pd", 1);
  ASSERT_EQ(builtin.status, RunStatus::kCompleted) << builtin.message;
  expectSameFlight(runAndMeasure(sc, "plugin_pd", 1), builtin, 1e-9);
}

TEST(InTree, ExampleControllerFliesTheCircle) {
  Scenario sc = loadScenario(kCircle);
  ConfigMap empty(YAML::Node(YAML::NodeType::Map), "test", "");
  const RegisteredController& spec = registered::my_pd();
  sc.controller_set.definitions.push_back({spec.name, spec.level, spec.rate, *spec.load(empty), {}, {}, std::nullopt, {}});
  const RunRecord r = runAndMeasure(sc, "my_pd", 1);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  // A PD without integral lags the 1 m/s circle in the paper's wind, but stays within 1.5 m.
  EXPECT_LT(r.metrics.front().m["max_deviation"], 1.5);
}

TEST(ExternalPlugin, ErrorCodeAndNanOutputAreRunStatuses) {
  const Scenario sc = shortCircle({writeFragment("faults.yaml", faultPlugin("plugin_error", "error", 10) +
                                                                    faultPlugin("plugin_nan", "nan", 10) +
                                                                    faultPlugin("plugin_create", "create", 0))});
  const RunRecord error = runAndMeasure(sc, "plugin_error", 1);
  EXPECT_EQ(error.status, RunStatus::kControllerError);
  EXPECT_THAT(error.message, HasSubstr("plugin controller 'plugin_error': update returned status 3: failed on purpose at t = 0.3"));
  const RunRecord nan = runAndMeasure(sc, "plugin_nan", 1);
  EXPECT_EQ(nan.status, RunStatus::kControllerError);
  EXPECT_THAT(nan.message, HasSubstr("update returned a non-finite a_des_W at t = 0.3"));
  const RunRecord create = runAndMeasure(sc, "plugin_create", 1);
  EXPECT_EQ(create.status, RunStatus::kControllerError);
  EXPECT_THAT(create.message, HasSubstr("create returned status 1: refused on purpose"));
}

struct BadBlockCase {
  const char* name;
  std::string yaml;
  const char* message;  ///< part of the ConfigError
};
void PrintTo(const BadBlockCase& c, std::ostream* os) { *os << c.name; }
class ExternalBlockRejected : public ::testing::TestWithParam<BadBlockCase> {};

TEST_P(ExternalBlockRejected, WithALocatedError) {
  const std::string file = writeFragment(std::string(GetParam().name) + ".yaml", GetParam().yaml);
  try {
    loadScenario(kCircle, {}, {file});
    ADD_FAILURE() << "accepted:\n" << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file + ":"));
    EXPECT_THAT(e.what(), HasSubstr(GetParam().message));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Blocks, ExternalBlockRejected,
    ::testing::Values(
        BadBlockCase{"missing_library", "mine:\n  plugin: libnothere.so\n  level: acceleration\n",
                     "2:11: mine.plugin: library not found, got '"},
        // Every older ABI is refused, naming both versions (docs/external_controllers.md, "Versions").
        BadBlockCase{"old_abi1", std::string("mine:\n  plugin: ") + Y6SIM_TEST_OLD_ABI1_PLUGIN + "\n  level: acceleration\n",
                     "mine.plugin: ABI version 1, this y6sim supports 4"},
        BadBlockCase{"old_abi2", std::string("mine:\n  plugin: ") + Y6SIM_TEST_OLD_ABI2_PLUGIN + "\n  level: acceleration\n",
                     "mine.plugin: ABI version 2, this y6sim supports 4"},
        BadBlockCase{"old_abi3", std::string("mine:\n  plugin: ") + Y6SIM_TEST_OLD_ABI3_PLUGIN + "\n  level: acceleration\n",
                     "mine.plugin: ABI version 3, this y6sim supports 4"},
        BadBlockCase{"builtin_name", "pid_pos:\n  process: [/usr/bin/python3]\n  level: acceleration\n",
                     "2:3: pid_pos.process: unknown key"},
        BadBlockCase{"unknown_key", "mine:\n  process: [/usr/bin/python3]\n  level: acceleration\n  rates: inner\n",
                     "4:3: mine.rates: unknown key"},
        BadBlockCase{"bad_level", "mine:\n  process: [/usr/bin/python3]\n  level: velocity\n", "mine.level:"},
        BadBlockCase{"no_program", "mine:\n  process: [./nothere.py]\n  level: acceleration\n",
                     "mine.process: program not found"},
        BadBlockCase{"bad_framing", "mine:\n  process: [/usr/bin/python3]\n  level: acceleration\n  framing: xml\n",
                     "mine.framing:"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(External, UnknownControllerNameListsTheExternalOnes) {
  const Scenario sc = loadScenario(kCircle, {}, {kPythonPd});
  try {
    sc.controller_set.get("python_pdd");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(", python_pd;"));
  }
}

// Each worker has its own process or plugin instance, and every run starts with its own init:
// the records are the same whatever the number of workers.
TEST(External, BatchIsIdenticalForAnyWorkerCount) {
  std::string outputs[2];
  {
    const Scenario sc = shortCircle({kPythonPd, writeFragment("det.yaml", faultPlugin("plugin_pd", "none", 0))}, 12.0);
    std::vector<BatchJob> jobs;
    for (const char* c : {"python_pd", "plugin_pd"}) {
      for (std::uint64_t seed : {1, 2, 3}) jobs.push_back({&sc, c, seed, ""});
    }
    for (unsigned workers : {1u, 3u}) {
      const auto records = runBatch(jobs, workers);
      std::string& o = outputs[workers == 1 ? 0 : 1];
      o = tidyCsv(records);
      for (const auto& r : records) o += metricsJson(r);
    }
  }
  EXPECT_EQ(outputs[0], outputs[1]);
  EXPECT_THAT(outputs[0], HasSubstr("python_pd,3,completed"));
  expectNoChildren();
}

}  // namespace
}  // namespace y6sim
