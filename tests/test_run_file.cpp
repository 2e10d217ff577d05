// The run-file reader (study/run_file.hpp): a run JSON read back field by field with the JSON
// parser, within bounds (size before reading, nesting, values, entries), each metric by name
// (NaN when the file predates it), and refusals naming the file and the fault: not JSON (YAML
// flow syntax, anchors), a key twice, a FIFO (without blocking), a file too large.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_helpers.hpp"
#include "y6sim/model/version.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/run_file.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path workDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("y6sim_run_file_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunRecord sampleRecord() {
  RunRecord r;
  r.scenario = "base";
  r.controller = "pid_pos";
  r.seed = 18446744073709551615ull;
  r.sweep_value = "p0001";
  r.point_values = {"3", "0.25"};
  r.config_hash = "0123456789abcdef";
  r.run_index = 7;
  r.status = RunStatus::kDiverged;
  r.message = "went \"away\"\n\ttab \\ back";
  r.end_time_s = 12.345678901234567;
  r.parameters = {{"vehicle.mass_kg", 2.0000000000000004}, {"a.first", 0.1}};  // file order, not sorted
  r.controllers_know = "mass";
  r.segments = {{"leg1", 0.0, 1.0 / 3.0}};
  r.metrics_start_s = 2.5;
  r.final_internals = {{"u_pd_x", -0.12345678901234568}, {"alpha_x", std::nan("")}, {"alpha_y", 5.9}};
  r.integrator_stats.steps = 1000;
  r.integrator_stats.rhs_evals = 4000;
  r.integrator_stats.resets = 3;
  SegmentMetrics s;
  s.segment = "whole";
  double x = 0.1;
  for (const auto& d : reportedMetricDefinitions()) {
    setMetricValue(s.m, d.name, x);
    x = x * 3.0 + 1.0 / 7.0;
  }
  setMetricValue(s.m, "rmse", std::nan(""));  // written as null
  r.metrics = {s};
  FaultSpec f;
  f.name = "rotor1_out";
  f.target = "rotor1";
  f.mode = "off";
  f.description = "rotor 1 off";
  f.start_s = 5.0;
  f.end_s = std::numeric_limits<double>::infinity();
  f.recovery_band_m = 0.5;
  f.recovery_hold_s = 1.0;
  r.fault_specs = {f};
  FaultOutcome o;
  o.name = f.name;
  o.survived = true;
  o.recovery_s = 1.25;
  r.faults = {o};
  return r;
}

BatchIdentity sampleBatch() {
  BatchIdentity b;
  b.command = "sweep";
  b.scenarios = {"base"};
  b.controllers = {"pid_pos", "ann_pd"};
  b.sweep_keys = {"wind.speed_m_s", "gps.noise_m"};
  b.sweep_scenario = "base";
  b.runs = 12;
  b.hash = "fedcba9876543210";
  return b;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string refusal(const fs::path& p) {
  try {
    readRunFile(p.string());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(read)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(RunFileReader, ReadsBackEveryFieldOfWhatMetricsJsonWrites) {
  const fs::path dir = workDir("round_trip");
  const RunRecord r = sampleRecord();
  const BatchIdentity b = sampleBatch();
  const std::string text = metricsJson(r, &b);
  const RunFile f = readRunFile(write(dir, "run.json", text).string());
  EXPECT_TRUE(f.has_batch);
  EXPECT_EQ(f.batch.command, b.command);
  EXPECT_EQ(f.batch.scenarios, b.scenarios);
  EXPECT_EQ(f.batch.controllers, b.controllers);
  EXPECT_EQ(f.batch.sweep_keys, b.sweep_keys);
  EXPECT_EQ(f.batch.sweep_scenario, b.sweep_scenario);
  EXPECT_EQ(f.batch.runs, b.runs);
  EXPECT_EQ(f.batch.hash, b.hash);
  const RunRecord& g = f.record;
  EXPECT_TRUE(g.finished);
  EXPECT_EQ(g.scenario, r.scenario);
  EXPECT_EQ(g.controller, r.controller);
  EXPECT_EQ(g.seed, r.seed);
  EXPECT_EQ(g.sweep_value, r.sweep_value);
  EXPECT_EQ(g.point_values, r.point_values);
  EXPECT_EQ(g.config_hash, r.config_hash);
  EXPECT_EQ(g.run_index, r.run_index);
  EXPECT_EQ(g.status, r.status);
  EXPECT_EQ(g.message, r.message);
  EXPECT_EQ(g.end_time_s, r.end_time_s);
  ASSERT_EQ(g.parameters.size(), 2u);
  EXPECT_EQ(g.parameters[0].key_path, "vehicle.mass_kg");
  EXPECT_EQ(g.parameters[0].value, 2.0000000000000004);
  EXPECT_EQ(g.parameters[1].key_path, "a.first");
  EXPECT_EQ(g.controllers_know, "mass");
  ASSERT_EQ(g.segments.size(), 1u);
  EXPECT_EQ(g.segments[0].t_end_s, 1.0 / 3.0);
  EXPECT_EQ(g.metrics_start_s, 2.5);
  ASSERT_EQ(g.final_internals.size(), 3u);  // in the file's order, not sorted
  EXPECT_EQ(g.final_internals[0].first, "u_pd_x");
  EXPECT_EQ(g.final_internals[0].second, -0.12345678901234568);
  EXPECT_EQ(g.final_internals[1].first, "alpha_x");
  EXPECT_TRUE(std::isnan(g.final_internals[1].second));  // written as null
  EXPECT_EQ(g.final_internals[2].second, 5.9);
  EXPECT_EQ(g.integrator_stats.steps, 1000);
  EXPECT_EQ(g.integrator_stats.rhs_evals, 4000);
  EXPECT_EQ(g.integrator_stats.resets, 3);
  ASSERT_EQ(g.metrics.size(), 1u);
  for (const auto& d : reportedMetricDefinitions()) {
    const double want = metricValue(r.metrics[0].m, d.name), got = metricValue(g.metrics[0].m, d.name);
    EXPECT_TRUE(want == got || (std::isnan(want) && std::isnan(got))) << d.name;
  }
  ASSERT_EQ(g.faults.size(), 1u);
  EXPECT_TRUE(g.faults[0].survived);
  EXPECT_EQ(g.faults[0].recovery_s, 1.25);
  EXPECT_EQ(g.fault_specs[0].end_s, std::numeric_limits<double>::infinity());
  EXPECT_EQ(g.fault_specs[0].description, "rotor 1 off");
  // Written again from what was read: the same bytes.
  EXPECT_EQ(metricsJson(g, &f.batch), text);
  fs::remove_all(dir);
}

TEST(RunFileReader, FinalInternalsAreOptionalAndMustBeAnObjectOfNumbers) {
  const fs::path dir = workDir("final_internals");
  RunRecord r = sampleRecord();
  const std::string text = metricsJson(r, nullptr);
  EXPECT_THAT(text, HasSubstr("\"final_internals\": {\"u_pd_x\": -0.12345678901234568, \"alpha_x\": null, "
                              "\"alpha_y\": 5.9000000000000004},\n"));
  // A controller without internals writes no key, and such a file (or one from before) reads empty.
  r.final_internals.clear();
  const std::string none = metricsJson(r, nullptr);
  EXPECT_EQ(none.find("final_internals"), std::string::npos);
  EXPECT_TRUE(readRunFile(write(dir, "none.json", none).string()).record.final_internals.empty());
  const std::string from = "\"final_internals\": {\"u_pd_x\": -0.12345678901234568";
  EXPECT_THAT(refusal(write(dir, "list.json", replaced(text, from, "\"final_internals\": [1], \"x\": {\"u_pd_x\": 1"))),
              HasSubstr("'final_internals' is not an object"));
  EXPECT_THAT(refusal(write(dir, "text.json", replaced(text, from, "\"final_internals\": {\"u_pd_x\": \"big\""))),
              HasSubstr("'u_pd_x' is not a number"));
  fs::remove_all(dir);
}

TEST(RunFileReader, EachMetricIsReadByNameAndOneTheFileLacksIsNaN) {
  const fs::path dir = workDir("by_name");
  const std::string text = metricsJson(sampleRecord(), nullptr);
  // Any metric may be missing (an older file), whatever its place; the others keep their values.
  const auto& defs = reportedMetricDefinitions();
  for (const std::string& gone : {defs.front().name, defs[defs.size() / 2].name, defs.back().name}) {
    const std::size_t at = text.find(", \"" + gone + "\": ");
    ASSERT_NE(at, std::string::npos) << gone;
    const std::size_t end = text.find_first_of(",}", at + 2);
    std::string older = text;
    older.erase(at, end - at);
    const RunFile f = readRunFile(write(dir, "older.json", older).string());
    for (const auto& d : defs) {
      const double v = metricValue(f.record.metrics[0].m, d.name);
      const double want = metricValue(sampleRecord().metrics[0].m, d.name);
      if (d.name == gone) {
        EXPECT_TRUE(std::isnan(v)) << d.name;
      } else {
        EXPECT_TRUE(v == want || (std::isnan(v) && std::isnan(want))) << d.name << " without " << gone;
      }
    }
  }
  // A metric of the wrong type is refused, naming it.
  const fs::path p = write(dir, "typed.json", replaced(text, "\"mae\": ", "\"mae\": \"0.5\", \"x\": "));
  EXPECT_THAT(refusal(p), HasSubstr("'mae' is not a number"));
  fs::remove_all(dir);
}

TEST(RunFileReader, RefusesWhatIsNotJsonOrNotOfThisFormatNamingTheFile) {
  const fs::path dir = workDir("refusals");
  const std::string text = metricsJson(sampleRecord(), nullptr);
  struct Case {
    std::string name, content, expect;
  };
  const std::vector<Case> cases = {
      {"empty", "", "not valid JSON"},
      {"truncated", text.substr(0, text.size() / 2), "not valid JSON"},
      {"yaml_flow", "{y6sim_version: 0.1.0, seed: 1}", "not valid JSON"},
      {"yaml_anchor", "y6sim_version: &v 0.1.0\nconfig_hash: *v\n", "not valid JSON"},
      {"list", "[1, 2]", "not a JSON object"},
      {"no_version", replaced(text, "\"y6sim_version\"", "\"version\""), "no 'y6sim_version'"},
      {"twice", replaced(text, "\"seed\": ", "\"seed\": 1, \"seed\": "), "the key 'seed' twice in one object"},
      {"seed_negative", replaced(text, "\"seed\": ", "\"seed\": -"), "'seed' has the wrong type"},
      {"seed_text", replaced(text, "\"seed\": 18446744073709551615", "\"seed\": \"1\""), "'seed' has the wrong type"},
      {"status", replaced(text, "\"status\": \"diverged\"", "\"status\": \"fine\""), "unknown status 'fine'"},
      {"segments", replaced(text, "\"segments\": [", "\"segments\": 3, \"x\": ["), "'segments' is not a list"},
      {"segment_entry", replaced(text, "\"segments\": [", "\"segments\": [1, "), "an entry of 'segments' is not an object"},
      {"survived", replaced(text, "\"survived\": true", "\"survived\": 1"), "'survived' has the wrong type"},
      {"deep", replaced(text, "\"seed\": ", "\"deep\": " + std::string(40, '[') + std::string(40, ']') + ", \"seed\": "),
       "nested more than 16 deep"},
  };
  for (const Case& c : cases) {
    const fs::path p = write(dir, c.name + ".json", c.content);
    const std::string why = refusal(p);
    EXPECT_THAT(why, HasSubstr(p.string() + ": not a complete y6sim run file: ")) << c.name;
    EXPECT_THAT(why, HasSubstr(c.expect)) << c.name;
  }
  // Counts, refused in the first pass: more segments than a run file holds, more parameters.
  std::string many = "[";
  for (std::size_t i = 0; i <= kRunFileMaxEntries; ++i) many += i ? ",{}" : "{}";
  fs::path p = write(dir, "many.json", replaced(text, "\"segments\": [", "\"segments\": " + many + "], \"x\": ["));
  EXPECT_THAT(refusal(p), HasSubstr("not a complete y6sim run file: a list of more than 100000 entries"));
  std::string keys = "{";
  for (std::size_t i = 0; i <= kRunFileMaxKeys; ++i) keys += (i ? ", \"k" : "\"k") + std::to_string(i) + "\": 1";
  p = write(dir, "keys.json", replaced(text, "\"parameters\": {", "\"parameters\": " + keys + "}, \"x\": {"));
  EXPECT_THAT(refusal(p), HasSubstr("not a complete y6sim run file: an object of more than 10000 keys"));
  fs::remove_all(dir);
}

TEST(RunFileReader, RefusesAFifoWithoutBlockingAndALargeFileBeforeReadingIt) {
  const fs::path dir = workDir("special");
  const fs::path fifo = dir / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(refusal(fifo), HasSubstr("fifo.json: not a complete y6sim run file: not a regular file"));
  EXPECT_THAT(refusal(dir), HasSubstr("not a regular file"));
  EXPECT_THAT(refusal(dir / "absent.json"), HasSubstr("absent.json: not a complete y6sim run file: cannot be read"));
  // A sparse file over the cap: refused from its size, without reading 64 MiB.
  const fs::path big = write(dir, "big.json", "{");
  fs::resize_file(big, kRunFileMaxBytes + 1);
  EXPECT_THAT(refusal(big), HasSubstr("big.json: not a complete y6sim run file: larger than 67108864 bytes"));
  fs::remove_all(dir);
}

// The run JSON's bytes, pinned: the layout (one top-level key per line, `faults` and `segments`
// one item per line, an empty list as "[\n  ]"), floats at 17 significant digits, integers in
// decimal (a uint64 seed whole), null for what is not finite, strings escaped. Written by hand
// from the emitter that built the file with ostringstream; the nlohmann-built writer must match.
TEST(RunFileLayout, MetricsJsonBytesArePinned) {
  RunRecord r;
  r.scenario = "s\"q";
  r.controller = "ext";
  r.controller_external = "process: x";
  r.seed = 18446744073709551615ull;
  r.sweep_value = "p0001";
  r.point_values = {"1.5"};
  r.config_hash = "abc";
  r.run_index = 3;
  r.status = RunStatus::kFailed;
  r.message = "a\nb";
  r.end_time_s = std::nan("");
  r.integrator_stats.steps = 5;
  r.integrator_stats.rhs_evals = -1;
  r.metrics_start_s = 0.1;
  r.parameters = {{"vehicle.mass_kg", 2.2}};
  r.controllers_know = "told";
  FaultSpec f;
  f.name = "fault_1";
  f.target = "gps";
  f.mode = "off";
  f.description = "d";
  f.start_s = 3.0;
  r.fault_specs = {f};
  r.faults = {FaultOutcome{"fault_1", false}};
  r.segments = {{"hover", 0.0, 1.5}};
  BatchIdentity b;
  b.command = "sweep";
  b.scenarios = {"s\"q"};
  b.sweep_keys = {"k"};
  b.sweep_scenario = "s\"q";
  b.runs = 8;
  b.hash = "h";
  const std::string head = std::string("{\n  \"y6sim_version\": \"") + Y6SIM_VERSION + "\",\n  \"y6sim_build\": \"" +
                           buildId() + "\",\n";
  EXPECT_EQ(metricsJson(r, &b),
            head +
                "  \"config_hash\": \"abc\",\n"
                "  \"scenario\": \"s\\\"q\",\n"
                "  \"controller\": \"ext\",\n"
                "  \"controller_info\": {\"name\": \"ext\", \"display_name\": \"ext\", \"level\": \"acceleration\", "
                "\"rate\": \"position\", \"external\": \"process: x\"},\n"
                "  \"seed\": 18446744073709551615,\n"
                "  \"sweep_point\": \"p0001\",\n"
                "  \"sweep_values\": {\"k\": \"1.5\"},\n"
                "  \"batch\": {\"command\": \"sweep\", \"run_index\": 3, \"runs\": 8, \"hash\": \"h\", \"scenarios\": "
                "[\"s\\\"q\"], \"controllers\": [], \"sweep_keys\": [\"k\"], \"sweep_scenario\": \"s\\\"q\"},\n"
                "  \"status\": \"failed\",\n"
                "  \"message\": \"a\\nb\",\n"
                "  \"end_time_s\": null,\n"
                "  \"integrator\": {\"steps\": 5, \"rhs_evals\": -1, \"resets\": 0},\n"
                "  \"metrics_start_s\": 0.10000000000000001,\n"
                "  \"parameters\": {\"vehicle.mass_kg\": 2.2000000000000002},\n"
                "  \"controllers_know\": \"told\",\n"
                "  \"faults\": [\n"
                "    {\"name\": \"fault_1\", \"target\": \"gps\", \"mode\": \"off\", \"description\": \"d\", \"t_s\": 3, "
                "\"end_s\": null, \"recovery_band_m\": 0.5, \"recovery_hold_s\": 2, \"survived\": false, \"recovery_s\": "
                "null, \"max_deviation_after_m\": null, \"mae_after_m\": null}\n"
                "  ],\n"
                "  \"trajectory_segments\": [{\"name\": \"hover\", \"t_start_s\": 0, \"t_end_s\": 1.5}],\n"
                "  \"segments\": [\n"
                "  ]\n"
                "}\n");
  // A registered controller's info, no batch, no sweep, parameters or faults; two segments.
  RunRecord p;
  p.controller = "pid_pos";
  p.seed = 7;
  p.end_time_s = 52.948;
  p.metrics = {SegmentMetrics{}, SegmentMetrics{}};
  p.metrics[0].segment = "whole";
  p.metrics[1].segment = "circle";
  const std::string json = metricsJson(p);
  EXPECT_THAT(json, ::testing::HasSubstr("\n  \"controller_info\": {\"name\": \"pid_pos\", \"display_name\": \"PID_pos\", "
                                         "\"level\": \"acceleration\", \"rate\": \"position\"},\n  \"seed\": 7,\n  "
                                         "\"status\": \"completed\",\n  \"message\": \"\",\n  \"end_time_s\": 52.948,\n"));
  EXPECT_THAT(json, ::testing::HasSubstr("\n  \"trajectory_segments\": [],\n  \"segments\": [\n    {\"segment\": \"whole\", "));
  EXPECT_THAT(json, ::testing::HasSubstr("},\n    {\"segment\": \"circle\", "));
  EXPECT_THAT(json, ::testing::EndsWith("}\n  ]\n}\n"));
}

}  // namespace
}  // namespace y6sim
