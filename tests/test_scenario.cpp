// Scenario files: includes, overrides, and malformed files each rejected with file, line and key.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_helpers.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/control/open_loop.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

std::string dataPath(const std::string& file) { return test::sourcePath("tests/data/scenarios/" + file); }

TEST(Scenario, IncludesMergeAndTheScenarioOverrides) {
  const Scenario sc = loadScenario(dataPath("ok_base.yaml"));
  EXPECT_EQ(sc.name, "base");
  EXPECT_EQ(sc.seed, 4u);
  EXPECT_DOUBLE_EQ(sc.setup.vehicle.mass_kg, 2.2);  // from the included vehicle file
  EXPECT_EQ(sc.controllers, (std::vector<std::string>{"pid_pos", "ann_pd"}));
  EXPECT_DOUBLE_EQ(sc.setup.wind.speed_m_s, 2.0);
  EXPECT_NEAR(sc.setup.trajectory->duration_s(), 1.0 + 10.0 / 3.0 + 3.0 / 4.0, 1e-9);  // ramp at 4 m/s^2
}

TEST(Scenario, CommandLineOverridesApplyLastAndAreChecked) {
  const Scenario sc =
      loadScenario(dataPath("ok_base.yaml"), {parseOverride("vehicle.mass_kg=2.5"), parseOverride("pid_pos.kp_xy=3")});
  EXPECT_DOUBLE_EQ(sc.setup.vehicle.mass_kg, 2.5);
  // With the vehicle 1 m behind the reference in x and at rest, the first step's P term is k_p.
  ControllerInput in;
  in.p_ref_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  ControllerContext ctx;
  ctx.mass_kg = 2.5;
  ctx.gravity_m_s2 = 9.80665;
  EXPECT_DOUBLE_EQ(sc.controller_set.get("pid_pos").make(ctx)->update(in, 0.03).a_des_W.x(), 3.0);
  auto ann = sc.controller_set.get("ann_pd").make(ctx);  // ann_pd shares pid_pos's k_p
  ann->update(in, 0.03);
  std::vector<double> internals;
  ann->internals(internals);
  EXPECT_DOUBLE_EQ(internals.at(0), 3.0) << ann->internalNames().at(0);
  try {
    loadScenario(dataPath("ok_base.yaml"), {parseOverride("pid_pos.kp_xyz=3")});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set pid_pos.kp_xyz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pid_pos.kp_xyz: unknown key"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseOverride("no_equals_sign"), std::invalid_argument);
}

TEST(Scenario, ErrorsInAnIncludedFileNameThatFile) {
  // A bad key in the including scenario names the scenario...
  const std::string path = dataPath("bad_gain_negative.yaml");
  try {
    loadScenario(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
  // ...and a bad gust or trajectory element inside an included fragment names the fragment,
  // at the fragment's own line.
  const std::string fragment = dataPath("fragments/bad_gust.yaml");
  try {
    loadScenario(dataPath("includes_bad_fragment.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), fragment + ":7:19: wind.gusts[0].duration_s: must be positive, got '-2'");
  }
  const std::string traj = dataPath("fragments/bad_trajectory.yaml");
  try {
    loadScenario(dataPath("includes_bad_trajectory.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), traj + ":10:18: trajectory.elements[1].speed_m_s: must be positive, got '0'");
  }
}

TEST(Scenario, PaperScenariosLoad) {
  for (const char* f : {"zigzag_line", "zigzag", "circle", "circle_5m"}) {
    const Scenario sc = loadScenario(test::sourcePath(std::string("scenarios/") + f + ".yaml"));
    EXPECT_EQ(sc.name, f);
    EXPECT_GT(sc.setup.trajectory->duration_s(), 10.0);
  }
  const Scenario zl = loadScenario(test::sourcePath("scenarios/zigzag_line.yaml"));
  EXPECT_NEAR(zl.setup.trajectory->pathLength_m(), 151.4, 0.1);
  EXPECT_NEAR(zl.setup.wind.speed_m_s, 5.0, 1e-12);
  EXPECT_NEAR(zl.setup.gps.noise_std_h_m, 0.02, 1e-12);
}

TEST(Scenario, HoverBaseIsZigzagLineWithItsFinalHoverContinued) {
  // scenarios/hover/hover_zigzag_line.yaml repeats zigzag_line's elements (a list replaces) and
  // adds hover_hold: the repeated ones must stay zigzag_line's, so that hover_end is zigzag_line's.
  const Scenario zl = loadScenario(test::sourcePath("scenarios/zigzag_line.yaml"));
  const Scenario hv = loadScenario(test::sourcePath("scenarios/hover/hover_zigzag_line.yaml"));
  const std::vector<TrajectorySegment> a = zl.setup.trajectory->segments(), b = hv.setup.trajectory->segments();
  ASSERT_EQ(b.size(), a.size() + 1);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b[i].name, a[i].name);
    EXPECT_EQ(b[i].t_start_s, a[i].t_start_s) << a[i].name;
    EXPECT_EQ(b[i].t_end_s, a[i].t_end_s) << a[i].name;
  }
  EXPECT_EQ(b.back().name, "hover_hold");
  EXPECT_EQ(b.back().t_start_s, a.back().t_end_s);
  for (double t = 0.0; t <= a.back().t_end_s; t += 0.01) {
    const ReferenceSample r = zl.setup.trajectory->sample(t), q = hv.setup.trajectory->sample(t);
    ASSERT_EQ(r.p_W, q.p_W) << t;
    ASSERT_EQ(r.v_W, q.v_W) << t;
  }
  // The hold stays where the final hover is.
  EXPECT_EQ(hv.setup.trajectory->sample(b.back().t_end_s).p_W, zl.setup.trajectory->sample(a.back().t_end_s).p_W);
  // Flown: hover_end's metrics are zigzag_line's to the last bit (the continuation comes after).
  const RunRecord x = runAndMeasure(zl, "ann_pd", 1), y = runAndMeasure(hv, "ann_pd", 1);
  ASSERT_EQ(x.metrics.size() + 1, y.metrics.size());
  const Metrics& mx = x.metrics[a.size()].m;
  const Metrics& my = y.metrics[a.size()].m;
  ASSERT_EQ(x.metrics[a.size()].segment, "hover_end");
  ASSERT_EQ(y.metrics[a.size()].segment, "hover_end");
  for (const MetricDefinition& d : metricDefinitions()) {
    const double u = mx[d.name], v = my[d.name];
    EXPECT_TRUE(u == v || (std::isnan(u) && std::isnan(v))) << d.name << ": " << u << " vs " << v;
  }
}

TEST(Scenario, FinalInternalsAreTheControllersSignalsAtTheEnd) {
  // zigzag_line's last tick is logged (250 Hz ticks, 50 Hz rows) after the last update: the run's
  // final_internals are the last row's internal columns, in internalNames() order.
  const Scenario zl = loadScenario(test::sourcePath("scenarios/zigzag_line.yaml"));
  RunResult run;
  const RunRecord r = runAndMeasure(zl, "ann_pd", 1, &run, true);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  ASSERT_EQ(r.final_internals.size(), 9u);
  ASSERT_FALSE(run.series.rows.empty());
  for (const auto& [name, value] : r.final_internals) {
    const int col = run.series.column(name);
    ASSERT_GE(col, 0) << name;
    EXPECT_EQ(value, run.series.rows.back()[static_cast<std::size_t>(col)]) << name;
  }
  EXPECT_EQ(r.final_internals[6].first, "alpha_x");
  EXPECT_GT(r.final_internals[7].second, 1.0);  // alpha_y has grown from alpha0 = 0.1 over the flight
  // Each controller its own signals (pid_pos: its integrals), in the run JSON in that order.
  const RunRecord p = runAndMeasure(zl, "pid_pos", 1);
  ASSERT_EQ(p.final_internals.size(), 3u);
  EXPECT_EQ(p.final_internals[2].first, "int_z");
  EXPECT_NE(metricsJson(p).find("\"final_internals\": {\"int_x\": "), std::string::npos);
  EXPECT_NE(metricsJson(r).find("\"final_internals\": {\"u_pd_x\": "), std::string::npos);
}

struct BadScenario {
  const char* file;
  const char* message;  ///< expected text after "<path>:"; {controllers}: the registry's names
};
void PrintTo(const BadScenario& b, std::ostream* os) { *os << b.file; }

class ScenarioRejects : public ::testing::TestWithParam<BadScenario> {};

TEST_P(ScenarioRejects, WithFileLineAndKey) {
  const std::string path = dataPath(GetParam().file);
  std::string got;
  try {
    loadScenario(path);
  } catch (const ConfigError& e) {
    got = e.what();
  }
  // Messages name the path the way it was given (the missing-include message also shows it).
  std::string expected = std::string(GetParam().message);
  const std::string rel = "tests/data/scenarios/";
  for (std::size_t at = expected.find(rel); at != std::string::npos; at = expected.find(rel, at + 1)) {
    expected.replace(at, rel.size(), test::sourcePath(rel));
    at += test::sourcePath(rel).size() - rel.size();
  }
  const std::string names = "{controllers}";
  if (const std::size_t at = expected.find(names); at != std::string::npos) {
    expected.replace(at, names.size(), controllerNameList());
  }
  EXPECT_EQ(got, path + ":" + expected);
}

INSTANTIATE_TEST_SUITE_P(
    MalformedScenarios, ScenarioRejects,
    ::testing::Values(
        BadScenario{"bad_ann_neurons_zero.yaml", "10:21: ann_pd.ann.hidden_neurons: must be in [1, 5000], got '0'"},
        BadScenario{"bad_duplicate_key.yaml", "8:1: seed: duplicate key"},
        BadScenario{"bad_duration_negative.yaml", "8:13: duration_s: must be positive, got '-1'"},
        BadScenario{"bad_empty_trajectory.yaml", "15:13: trajectory.elements: expected at least 1 item, got a list of 0"},
        BadScenario{"bad_estimator_key.yaml", "10:3: estimator.accel_noise: unknown key"},
        BadScenario{"bad_fcu_typo.yaml", "9:3: pid_fcu.MPC_XY_VEL_MAXX: unknown key"},
        BadScenario{"bad_gain_negative.yaml", "9:10: pid_pos.kp_xy: must not be negative, got '-2.0'"},
        BadScenario{"bad_gps_preset.yaml", "12:11: gps.preset: must be one of rtk, ideal, got 'galileo'"},
        BadScenario{"bad_integrator_method.yaml", "9:11: integrator.method: must be one of cvode, rk4, got 'euler'"},
        BadScenario{"bad_list_type.yaml", "17:16: trajectory.elements[0].point_m: expected a list of 3 numbers, got '5.0'"},
        BadScenario{"bad_metrics_start.yaml", "9:12: metrics.start_s: must be before the end of the flight (5.08333 s), got '100'"},
        BadScenario{"bad_missing_include.yaml", "4:5: include: file not found, got '../../../scenarios/controllers/no_such_gains.yaml' (tests/data/scenarios/../../../scenarios/controllers/no_such_gains.yaml)"},
        BadScenario{"bad_missing_trajectory.yaml", "13:1: trajectry: unknown key (did you mean 'trajectory'?)"},
        BadScenario{"bad_negative_seed.yaml", "7:7: seed: expected a non-negative integer seed, got '-4'"},
        BadScenario{"bad_negative_speed.yaml", "21:18: trajectory.elements[1].speed_m_s: must be positive, got '-3.0'"},
        BadScenario{"bad_rates_position_above_inner.yaml", "10:16: rates.position_hz: must be in [1, 250], got '500'"},
        BadScenario{"bad_seed_type.yaml", "7:7: seed: expected a non-negative integer seed, got 'four'"},
        BadScenario{"bad_syntax_error.yaml", "7:5: YAML syntax error: end of sequence flow not found"},
        BadScenario{"bad_trajectory_kind.yaml", "19:13: trajectory.elements[1].kind: must be one of hover, line, polyline, zigzag, circle, waypoints, samples, polynomial, lissajous, got 'spiral'"},
        BadScenario{"bad_typo_top_key.yaml", "7:1: sede: unknown key"},
        BadScenario{"bad_unknown_controller.yaml", "6:24: controllers: unknown controller (expected {controllers}), got 'lqr'"},
        BadScenario{"bad_unknown_top_key.yaml", "8:1: colour: unknown key"},
        BadScenario{"bad_vehicle_override_mass.yaml", "9:12: vehicle.mass_kg: must be positive, got '0'"},
        BadScenario{"bad_wind_negative.yaml", "9:14: wind.speed_m_s: must not be negative, got '-2.0'"},
        BadScenario{"bad_wind_unknown_key.yaml", "11:3: wind.gustiness: unknown key"},
        // Hardening (issue 12): YAML reading.
        BadScenario{"bad_alias_bomb.yaml", "7:17: lol5[1]: aliases expand to more than 200000 nodes"},
        BadScenario{"bad_alias_recursive.yaml", "9:11: wind.gusts[0]: alias refers to a node that contains it (a recursive alias)"},
        BadScenario{"bad_deep_nesting.yaml", "22:45: description[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]: nesting deeper than 32 levels"},
        BadScenario{"bad_include_dev_zero.yaml", "5:5: include: not a regular file, got '/dev/zero' (/dev/zero)"},
        BadScenario{"bad_include_directory.yaml", "5:5: include: is a directory, not a regular file, got 'fragments' (tests/data/scenarios/fragments)"},
        BadScenario{"bad_key_is_a_list.yaml", "8:1: (top level): a key must be a plain name (not empty, a list, a map or an alias)"},
        BadScenario{"bad_neurons_octal.yaml", "24:21: ann_pd.ann.hidden_neurons: expected an integer in decimal (hexadecimal and octal forms are not accepted), got '0o17'"},
        BadScenario{"bad_quoted_number.yaml", "9:14: wind.speed_m_s: expected a number, not a quoted string, got \"2.0\""},
        BadScenario{"bad_seed_hex.yaml", "7:7: seed: expected a non-negative integer seed in decimal (hexadecimal and octal forms are not accepted), got '0x10'"},
        BadScenario{"bad_seed_leading_zero.yaml", "7:7: seed: expected a non-negative integer seed in decimal without a leading zero (a leading zero reads as octal elsewhere), got '010'"},
        BadScenario{"bad_two_documents.yaml", "22:1: only one YAML document per file (a second one starts here)"},
        // Hardening: values checked at validate.
        BadScenario{"bad_name_slash.yaml", "5:7: name: must not contain '/' (it names output files), got '../escape'"},
        BadScenario{"bad_reference_below_ground.yaml", "19:7: trajectory.elements[1]: every reference point must be above the ground (z > 0 m), got z = -1 m at t = 5.6373 s in 'line_1'"},
        BadScenario{"bad_zero_flight.yaml", "14:3: trajectory: the flight must last longer than 0 s, got 0 s"},
        // Hardening, second pass.
        BadScenario{"bad_tagged_number.yaml", "9:14: wind.speed_m_s: YAML tags are not accepted (write the value plainly), got '!!str'"},
        BadScenario{"bad_rate_leading_zero.yaml", "23:13: rates.inner_hz: expected a number in decimal without a leading zero (a leading zero reads as octal elsewhere), got '0250'"},
        BadScenario{"bad_vehicle_too_heavy.yaml", "9:12: vehicle.mass_kg: vehicle cannot hover: thrust limit with zero torques 46.547 N is not above the weight 49.0332 N, got '5.0'"},
        BadScenario{"bad_name_reserved.yaml", "5:7: name: must not be 'manifest.json' (y6sim writes a file of that name into --out), got 'manifest.json'"}),
    [](const ::testing::TestParamInfo<BadScenario>& info) {
      std::string name = info.param.file;
      name = name.substr(4, name.find('.') - 4);
      for (char& c : name) c = (c == '_') ? 'X' : c;
      return name;
    });

/// The message of the ConfigError that `f` throws ("" when it throws none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioHardening, IncludedFilesRefuseDuplicateKeysAndKeepTheirLines) {
  // Given an included fragment with a duplicate key, the fragment is named at its own line
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("includes_duplicate_key.yaml")); }),
            dataPath("fragments/duplicate_key.yaml") + ":4:3: gps.preset: duplicate key");
  // and a key merged in from a fragment keeps the fragment's file, line and column.
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("includes_unknown_key.yaml")); }),
            dataPath("fragments/unknown_key.yaml") + ":4:1: colour: unknown key");
}

TEST(ScenarioHardening, ErrorsCausedByASetAreBlamedOnTheSet) {
  // Given the paper's environment (Dryden turbulence keys in its own file), when --set turns the
  // turbulence off, the --set is blamed, naming the key it conflicts with.
  const std::string env = test::sourcePath("scenarios/common/paper_environment.yaml");
  EXPECT_EQ(errorOf([] { loadScenario(test::sourcePath("scenarios/circle.yaml"), {parseOverride("wind.turbulence=none")}); }),
            "--set wind.turbulence=none: wind.turbulence: conflicts with wind.turbulence_w20_m_s (" + env +
                ":12:23), which is only used with turbulence: dryden");
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("ok_base.yaml"), {parseOverride("seed=010")}); }),
            "--set seed=010: seed: expected a non-negative integer seed in decimal without a leading zero (a leading "
            "zero reads as octal elsewhere), got '010'");
  // A --set value is bounded like a file.
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("ok_base.yaml"), {parseOverride("seed=&a [*a]")}); }),
            "--set seed=&a [*a]: seed[0]: alias refers to a node that contains it (a recursive alias)");
}

TEST(ScenarioHardening, RatesAreWholeHzForTheTickClock) {
  const std::string circle = test::sourcePath("scenarios/circle.yaml");
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("rates.position_hz=30.5")}); }),
            "--set rates.position_hz=30.5: rates.position_hz: must be a whole number of Hz (the schedule counts whole "
            "inner ticks), got 30.5");
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("rates.inner_hz=250.25")}); }),
            "--set rates.inner_hz=250.25: rates.inner_hz: must be a whole number of Hz (the schedule counts whole "
            "inner ticks), got 250.25");
}

TEST(ScenarioHardening, UpperBoundsAdmitAnHourAndRefuseWhatWouldNotFit) {
  const std::string circle = test::sourcePath("scenarios/circle.yaml");
  // A 3600 s flight at the paper's rates fits.
  const Scenario hour = loadScenario(circle, {parseOverride("duration_s=3600")});
  EXPECT_DOUBLE_EQ(hour.setup.duration_s, 3600.0);
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("duration_s=7201")}); }),
            "--set duration_s=7201: duration_s: the flight must last at most 7200 s, got 7201 s");
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("wind.turbulence_rate_hz=1e12")}); }),
            "--set wind.turbulence_rate_hz=1e12: wind.turbulence_rate_hz: must be at most 10000 Hz, got 1e+12");
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("rates.log_hz=0.000001")}); }),
            "--set rates.log_hz=0.000001: rates.log_hz: must be 0 (no time series) or at least 1 Hz, got 1e-06");
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("duration_s=3601"), parseOverride("rates.inner_hz=10000"), parseOverride("rates.log_hz=10000")}); }),
            circle + ": a run would need about 18135 MiB, above the limit of 1024 MiB (flight 3601 s, rates.inner_hz "
                     "10000 Hz, rates.log_hz 10000 Hz, path 37.6991 m)");
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("name=a,b")}); }),
            "--set name=a,b: name: must not contain a comma (it is a CSV field), got 'a,b'");
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("name=\"a\xff\"")}); }),
            "--set name=\"a\\xff\": name: must be valid UTF-8, got 'a\\xff'");  // a stray byte as an escape
  EXPECT_EQ(errorOf([&] { loadScenario(circle, {parseOverride("name=''")}); }),
            "--set name='': name: must not be empty (it names output files), got ''");
}

TEST(ScenarioHardening, OpenLoopCsvNeedsAHeaderAndARegularFile) {
  const std::string dir = test::sourcePath("tests/data/open_loop/");
  EXPECT_EQ(errorOf([&] { loadScenario(dir + "no_header.yaml"); }),
            dir + "no_header.csv:1: expected a header line (t,omega_1,...,omega_N), got '0,0,0,0,0,0,0'");
  EXPECT_EQ(errorOf([&] { loadScenario(dir + "csv_directory.yaml"); }),
            dir + "csv_directory.yaml:9:17: open_loop.commands_csv: not a regular file, got '.' (" + dir + ".)");
}

TEST(ScenarioHardening, ChecksOfSeveralKeysBlameTheSetThatChangedOne) {
  const std::string base = dataPath("ok_base.yaml");
  const auto withSet = [&](const std::string& set) { return errorOf([&] { loadScenario(base, {parseOverride(set)}); }); };
  // An unknown key under a map that only the --set made.
  EXPECT_EQ(withSet("bogus.key=1"), "--set bogus.key=1: bogus: unknown key");
  // A rate that no longer divides by the (default) log rate: the --set rate, not log_hz.
  EXPECT_EQ(withSet("rates.inner_hz=375"),
            "--set rates.inner_hz=375: rates.inner_hz: must be a whole multiple of rates.log_hz (50 Hz), got 375");
  // The vehicle's feasibility: the --set mass, not the included file's motor block.
  EXPECT_EQ(withSet("vehicle.mass_kg=5"),
            "--set vehicle.mass_kg=5: vehicle.mass_kg: vehicle cannot hover: thrust limit with zero torques "
            "46.547 N is not above the weight 49.0332 N, got '5'");
  // A check of the whole trajectory: the --set inside it.
  EXPECT_EQ(withSet("trajectory.elements[0].point_m[2]=-1"),
            "--set trajectory.elements[0].point_m[2]=-1: trajectory: every reference point must be above the ground "
            "(z > 0 m), got z = -1 m at t = 0 s in 'hover_0'");
}

TEST(ScenarioHardening, TagsAndLeadingZerosAreRefusedInEveryNumber) {
  const std::string base = dataPath("ok_base.yaml");
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("vehicle.mass_kg=!!str 2.0")}); }),
            "--set vehicle.mass_kg=!!str 2.0: vehicle.mass_kg: YAML tags are not accepted (write the value plainly), "
            "got '!!str'");
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("gps.rate_hz=010")}); }),
            "--set gps.rate_hz=010: gps.rate_hz: expected a number in decimal without a leading zero (a leading zero "
            "reads as octal elsewhere), got '010'");
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("wind.speed_m_s=0x2")}); }),
            "--set wind.speed_m_s=0x2: wind.speed_m_s: expected a number in decimal (hexadecimal and octal forms are "
            "not accepted), got '0x2'");
  // A leading zero before a decimal point is not an octal form.
  EXPECT_DOUBLE_EQ(loadScenario(base, {parseOverride("wind.speed_m_s=02.5")}).setup.wind.speed_m_s, 2.5);
}

TEST(ScenarioHardening, NamesLeaveRoomForFileSuffixesAndAvoidReservedFiles) {
  const std::string base = dataPath("ok_base.yaml");
  // 200 bytes leave room for `_p0000_seed<20 digits>.json` and a temporary suffix within 255.
  const std::string longest(kMaxNameBytes, 'n');
  EXPECT_EQ(loadScenario(base, {parseOverride("name=" + longest)}).name, longest);
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("name=" + longest + "n")}); }),
            "--set name=" + longest + "n: name: is 201 bytes long, at most 200 are allowed (it names output files, "
            "with suffixes such as _p0000_seed<N>.json), got '" + longest + "n'");
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("name=.y6sim.lock")}); }),
            "--set name=.y6sim.lock: name: must not be '.y6sim.lock' (y6sim writes a file of that name into --out), "
            "got '.y6sim.lock'");
  // NEL (U+0085) is a C1 control character, refused and written in the message as the escape \u0085.
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("name=\"a\\u0085b\"")}); }),
            "--set name=\"a\\u0085b\": name: must not contain control characters, got 'a\\u0085b'");
}

TEST(ScenarioHardening, WholeNumberRatesTakeWholeNumberDistributionsOnly) {
  const std::string base = dataPath("ok_base.yaml");
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("rates.inner_hz={choice: [250, 250.5]}")}); }),
            "--set rates.inner_hz={choice: [250, 250.5]}: rates.inner_hz.choice[1]: expected an integer, got '250.5'");
  EXPECT_EQ(errorOf([&] { loadScenario(base, {parseOverride("rates.position_hz={uniform: [20, 30.5]}")}); }),
            "--set rates.position_hz={uniform: [20, 30.5]}: rates.position_hz.uniform: the bounds of an integer key "
            "must be whole numbers, got [20, 30.5]");
  // Whole-number draws are flown as they are.
  const Scenario sc = loadScenario(base, {parseOverride("rates.position_hz={choice: [25, 50]}")});
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const double hz = scenarioForSeed(sc, seed).setup.rates.position_hz;
    EXPECT_TRUE(hz == 25.0 || hz == 50.0) << hz;
  }
}

TEST(ScenarioHardening, ACircularIncludeIsLocatedAtTheIncludeThatClosesIt) {
  const std::string a = fs::weakly_canonical(dataPath("include_cycle_a.yaml")).string();
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("include_cycle_a.yaml")); }),
            dataPath("include_cycle_b.yaml") + ":3:5: include: circular include of " + a + ", got 'include_cycle_a.yaml'");
}

TEST(ScenarioHardening, MessagesEscapeControlCharacters) {
  // A NUL inside a key would otherwise end the message (what() is a C string) before "unknown key".
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("ok_base.yaml"), {parseOverride("wind={\"speed\\x00x\": 1}")}); }),
            "--set wind={\"speed\\x00x\": 1}: wind.speed\\x00x: unknown key");
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("ok_base.yaml"), {parseOverride("name=\"a\\rb\"")}); }),
            "--set name=\"a\\rb\": name: must not contain control characters, got 'a\\rb'");
}

TEST(ScenarioHardening, ASequenceHoldsAtMostAThousandElements) {
  // Each element is a segment of every run's metrics and tables: 60000 of them would make a
  // batch's compare.csv gigabytes long.
  std::string elements = "trajectory.elements=[{kind: hover, point_m: [0, 0, 5], duration_s: 1}";
  for (std::size_t i = 0; i < kMaxTrajectoryElements; ++i) elements += ", {kind: hover, duration_s: 0.01}";
  elements += "]";
  EXPECT_EQ(errorOf([&] { loadScenario(dataPath("ok_base.yaml"), {parseOverride(elements)}); }),
            "--set " + elements + ": trajectory.elements: at most 1000 elements (each is a segment of every run's "
            "metrics), got a list of 1001");
  // The bound is checked before the list is read: a misspelt or missing list is still the
  // located error it was (the fuzzer found the first one crashing an early version of the bound).
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("ok_base.yaml"), {parseOverride("trajectory={kind: sequence, elemtens: []}")}); }),
            "--set trajectory={kind: sequence, elemtens: []}: trajectory.elemtens: unknown key (did you mean 'elements'?)");
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("ok_base.yaml"), {parseOverride("trajectory={kind: sequence}")}); }),
            "--set trajectory={kind: sequence}: trajectory.elements: required key is missing");
}

TEST(ScenarioHardening, AFlightLastsAtLeastOneInnerTick) {
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("ok_base.yaml"), {parseOverride("duration_s=1e-300")}); }),
            "--set duration_s=1e-300: duration_s: the flight must last at least one inner-loop tick (0.004 s), got "
            "1e-300 s");
}

TEST(ScenarioHardening, OpenLoopCsvIsDecimalWithAHeaderOfOnePlusNColumns) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_open_loop_csv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string csv = (dir / "c.csv").string();
  const auto errorFor = [&](const std::string& text) {
    std::ofstream(csv) << text;
    return errorOf([&] { RotorCommandSchedule::fromCsv(csv); });
  };
  const std::string header = "t,omega_1,omega_2,omega_3,omega_4,omega_5,omega_6\n";
  // strtod alone would read 0x10 as 16.
  EXPECT_EQ(errorFor(header + "0,0x10,1,1,1,1,1\n"), csv + ":2:3: expected a finite decimal number, got '0x10'");
  EXPECT_EQ(errorFor(header + "0,1,1,-1e-7,1,1,1\n"), csv + ":2:7: rotor speed must not be negative, got -1e-07");
  EXPECT_EQ(errorFor("t,a,b\n0,1,1,1,1,1,1\n"),
            csv + ":1: expected a header line of 1 + N columns (t,omega_1,...,omega_N) with N from 4 to 16 rotors, got 't,a,b'");
  EXPECT_EQ(errorFor(header + "0, 1,1,1,1,1,1\r\n"), "");  // spaces and CRLF are fine
  fs::remove_all(dir);
}

TEST(ScenarioHardening, AnExternalProgramWithoutASlashMustBeInPath) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_external_path_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string fragment = (dir / "c.yaml").string();
  std::ofstream(fragment) << "x:\n  process: [y6sim_no_such_program]\n  level: acceleration\n";
  EXPECT_EQ(errorOf([&] { loadScenario(dataPath("ok_base.yaml"), {}, {fragment}); }),
            fragment + ":2:12: x.process: program not found in PATH, got 'y6sim_no_such_program'");
  fs::remove_all(dir);
}

TEST(ScenarioHardening, ScenarioFilesMustBeRegularFiles) {
  EXPECT_EQ(errorOf([] { loadScenario("/dev/zero"); }), "/dev/zero: not a regular file");
  EXPECT_EQ(errorOf([] { loadScenario(dataPath("fragments")); }), dataPath("fragments") + ": is a directory, not a regular file");
}

}  // namespace
}  // namespace y6sim
