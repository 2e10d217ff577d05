// Random parameters (README, "Random parameters"): a distribution in place of any number, read at
// its nominal value by `loadScenario` and drawn per seed by `scenarioForSeed`, with common random
// numbers across controllers and located errors for bad specs and bad draws.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_helpers.hpp"
#include "y6sim/config/distribution.hpp"
#include "y6sim/model/random.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

/// Reads `key` of `text` (a map {key: ...}) as a number (any value valid) with `draws`.
double readPositive(const std::string& text, const std::shared_ptr<ParameterDraws>& draws,
                    const std::string& key = "x") {
  ConfigMap m(YAML::Load(text), "test.yaml", "", nullptr, draws);
  return m.number(key);  // other keys of the text are left unread
}

double nominal(const std::string& text) { return readPositive(text, std::make_shared<ParameterDraws>()); }
double drawn(const std::string& text, std::uint64_t seed) {
  return readPositive(text, std::make_shared<ParameterDraws>(seed));
}

TEST(Distribution, NominalValueOfEachKind) {
  EXPECT_DOUBLE_EQ(nominal("x: {normal: [2.2, 0.1]}"), 2.2);
  EXPECT_DOUBLE_EQ(nominal("x: {uniform: [1, 3]}"), 2.0);
  EXPECT_DOUBLE_EQ(nominal("x: {lognormal: [0.5, 0.2]}"), std::exp(0.5));
  EXPECT_DOUBLE_EQ(nominal("x: {choice: [4, 5, 6]}"), 4.0);
  ConfigMap m(YAML::Load("x: {scale_normal: 0.2}"), "test.yaml", "", nullptr, std::make_shared<ParameterDraws>());
  EXPECT_DOUBLE_EQ(m.number("x", 7.5), 7.5);  // the fallback is what a scale_normal scales
}

TEST(Distribution, DrawsFollowTheirLaws) {
  // 2000 seeds: sample mean and std within 4 standard errors of the law's.
  const int n = 2000;
  auto moments = [&](const std::string& text) {
    double s = 0.0, s2 = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double x = drawn(text, static_cast<std::uint64_t>(k));
      s += x, s2 += x * x;
    }
    const double mean = s / n;
    return std::pair<double, double>{mean, std::sqrt(s2 / n - mean * mean)};
  };
  const auto [m_n, s_n] = moments("x: {normal: [10, 2]}");
  EXPECT_NEAR(m_n, 10.0, 4 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(s_n, 2.0, 4 * 2.0 / std::sqrt(2.0 * n));
  const auto [m_u, s_u] = moments("x: {uniform: [1, 5]}");
  EXPECT_NEAR(m_u, 3.0, 4 * (4 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(s_u, 4 / std::sqrt(12.0), 0.05);
  double s = 0.0;
  for (int k = 1; k <= n; ++k) {
    ConfigMap c(YAML::Load("x: {scale_normal: 0.1}"), "test.yaml", "", nullptr,
                std::make_shared<ParameterDraws>(static_cast<std::uint64_t>(k)));
    s += c.number("x", 3.0);
  }
  EXPECT_NEAR(s / n, 3.0, 4 * 0.3 / std::sqrt(n));
  // Truncation is respected on every draw, and a choice only gives its listed values.
  for (std::uint64_t k = 1; k <= 500; ++k) {
    const double t = drawn("x: {normal: [1, 5], truncate: [0.5, 2]}", k);
    EXPECT_GE(t, 0.5);
    EXPECT_LE(t, 2.0);
    const double c = drawn("x: {choice: [3, 9, 20]}", k);
    EXPECT_TRUE(c == 3 || c == 9 || c == 20) << c;
  }
}

TEST(Distribution, DrawDependsOnSeedAndKeyPathOnly) {
  const double a = drawn("x: {normal: [5, 1]}\ny: 3", 11);
  EXPECT_EQ(a, drawn("x: {normal: [5, 1]}\ny: {uniform: [1, 2]}", 11));  // another random key changes nothing
  EXPECT_NE(a, drawn("x: {normal: [5, 1]}", 12));
  EXPECT_NE(a, readPositive("z: {normal: [5, 1]}", std::make_shared<ParameterDraws>(11), "z"));
}

TEST(Distribution, IntegerKeysTakeChoiceOrWholeUniform) {
  for (std::uint64_t k = 1; k <= 200; ++k) {
    ConfigMap m(YAML::Load("n: {uniform: [3, 5]}\nc: {choice: [9, 20]}"), "test.yaml", "", nullptr,
                std::make_shared<ParameterDraws>(k));
    const int n = m.integer("n", 1, 100);
    EXPECT_TRUE(n >= 3 && n <= 5) << n;
    const int c = m.integer("c", 1, 100);
    EXPECT_TRUE(c == 9 || c == 20) << c;
  }
  ConfigMap bad(YAML::Load("n: {normal: [3, 1]}"), "test.yaml", "");
  EXPECT_THROW(bad.integer("n", 1, 100), ConfigError);
}

TEST(Distribution, BadSpecsAreLocatedErrors) {
  const char* cases[][2] = {
      {"x: {normal: [1, -1]}", "x.normal[1]: must not be negative"},
      {"x: {normal: [1]}", "x.normal: expected [mean, std]"},
      {"x: {uniform: [3, 1]}", "x.uniform: lo must not exceed hi"},
      {"x: {gauss: [1, 2]}", "x.gauss: unknown key of a distribution"},
      {"x: {normal: [1, 1], uniform: [0, 1]}", "a distribution has one kind, got both normal and uniform"},
      {"x: {truncate: [0, 1]}", "x: expected a number or a distribution"},
      {"x: {normal: [1, 1], truncate: [2, 3]}", "x.truncate: must contain the nominal value 1"},
      {"x: {normal: [1, 0.01], truncate: [1, 1.0000001]}", "x.truncate: keeps only"},
      {"x: {choice: []}", "x.choice: expected a non-empty list of numbers"},
      {"x: {scale_normal: 0.1}", "scale_normal needs a nominal value to scale"},
      {"x: {normal: ['1', 2]}", "x.normal[0]: expected a number, not a quoted string"},
  };
  for (const auto& c : cases) {
    try {
      nominal(c[0]);
      ADD_FAILURE() << "accepted " << c[0];
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("test.yaml:1:")) << c[0];
      EXPECT_THAT(e.what(), HasSubstr(c[1])) << c[0];
    }
  }
}

// The sampler apart from the reader (config/distribution.hpp): a read that adds what it parses
// fills the table, and a seeded read of the same tree draws from the parsed description instead
// of its YAML, giving exactly the values of a read that parses everything itself.
TEST(Distribution, ParsedOnceThenDrawnFromTheDescription) {
  const std::string text =
      "a: {normal: [1, 0.5], truncate: [0.2, 2]}\nb: {uniform: [3, 4]}\nc: {lognormal: [0.1, 0.2]}\n"
      "d: {scale_normal: 0.1}\ne: {choice: [7, 8, 9]}\nn: {uniform: [2, 6]}\n";
  auto read_all = [&](const std::shared_ptr<ParameterDraws>& draws) {
    ConfigMap m(YAML::Load(text), "test.yaml", "", nullptr, draws);
    return std::vector<double>{m.positive("a"), m.number("b"), m.positive("c"), m.number("d", 5.0),
                               m.number("e"), static_cast<double>(m.integer("n", 0, 10))};
  };
  auto table = std::make_shared<ParsedDistributions>();
  auto first = std::make_shared<ParameterDraws>();
  first->parsed = table;
  first->adds_parsed = true;
  const std::vector<double> nominal = read_all(first);
  EXPECT_EQ(nominal, (std::vector<double>{1.0, 3.5, std::exp(0.1), 5.0, 7.0, 4.0}));
  ASSERT_EQ(table->size(), 6u);
  EXPECT_STREQ(table->at("c").distribution.kindName(), "lognormal");
  EXPECT_TRUE(table->at("n").distribution.integer);
  EXPECT_TRUE(table->at("d").nominal_from_fallback);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    auto from_table = std::make_shared<ParameterDraws>(seed);
    from_table->parsed = table;
    EXPECT_EQ(read_all(from_table), read_all(std::make_shared<ParameterDraws>(seed))) << seed;
  }
  EXPECT_EQ(table->size(), 6u);  // a read that does not add leaves the table as it was

  // The seeded read takes the description, not the YAML: one put in the table for `b` is drawn.
  table->at("b").distribution.law = UniformDistribution{100.0, 101.0};
  auto doctored = std::make_shared<ParameterDraws>(3);
  doctored->parsed = table;
  const double b = read_all(doctored)[1];
  EXPECT_GE(b, 100.0);
  EXPECT_LE(b, 101.0);
  // A description parsed for another fallback (a scale_normal) or for an integer key is not
  // reused for a read that differs: it parses its own.
  ConfigMap other(YAML::Load(text), "test.yaml", "", nullptr, doctored);
  EXPECT_DOUBLE_EQ(ConfigMap(YAML::Load(text), "test.yaml", "", nullptr, first).number("d", 9.0), 9.0);
  table->at("e").distribution.law = ChoiceDistribution{{100.0}};
  table->at("e").distribution.integer = true;
  const double e = other.number("e");  // read as a number, not as an integer key
  EXPECT_TRUE(e == 7 || e == 8 || e == 9) << e;
}

// The sampler alone: the same draws as the reader for a seed and key path, and the support and
// kept mass its checks use.
TEST(Distribution, TheDescriptionDrawsWithoutYaml) {
  Distribution d;
  d.law = NormalDistribution{2.0, 0.5};
  d.nominal = 2.0;
  d.truncated = true;
  d.truncate_lo = 1.5;
  d.truncate_hi = 3.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(parameterStream(seed, "x"));
    EXPECT_EQ(*d.draw(rng), drawn("x: {normal: [2, 0.5], truncate: [1.5, 3]}", seed)) << seed;
  }
  EXPECT_EQ(d.support().lo, 1.5);
  EXPECT_EQ(d.support().hi, 3.0);
  EXPECT_NEAR(d.keptMass(), 0.5 * (std::erfc(-2.0 / std::sqrt(2.0)) - std::erfc(1.0 / std::sqrt(2.0))), 1e-15);
  // Rejection that never lands inside gives nothing (the reader reports it at `truncate`).
  d.truncate_lo = 100.0;
  d.truncate_hi = 101.0;
  Rng rng(1);
  EXPECT_FALSE(d.draw(rng).has_value());
  Distribution l;
  l.law = LognormalDistribution{0.0, 1.0};
  EXPECT_EQ(l.support().lo, 0.0);
  EXPECT_TRUE(l.support().open_at_zero);
}

TEST(Distribution, ValuesOutsideTheKeysRangeAreRefusedUnlessTruncated) {
  // A positive key: a normal can draw any value, so it is refused until truncated.
  auto positive = [](const std::string& text, std::uint64_t seed) {
    ConfigMap m(YAML::Load(text), "test.yaml", "", nullptr, std::make_shared<ParameterDraws>(seed));
    return m.positive("x");
  };
  try {
    positive("x: {normal: [0.5, 2]}", 1);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:1:4: x: can draw values outside the key's valid range (0, inf) (the distribution's values span (-inf, inf))"));
    EXPECT_THAT(e.what(), HasSubstr("add truncate: [lo, hi]"));
  }
  EXPECT_THROW(positive("x: {uniform: [0, 1]}", 1), ConfigError);     // 0 is not positive
  EXPECT_THROW(positive("x: {choice: [1, -1]}", 1), ConfigError);
  for (std::uint64_t k = 1; k <= 50; ++k) {
    const double x = positive("x: {normal: [0.5, 2], truncate: [0.1, 3]}", k);
    EXPECT_GE(x, 0.1);
    EXPECT_LE(x, 3.0);
    EXPECT_GT(positive("x: {lognormal: [0, 1]}", k), 0.0);  // (0, inf): inside
  }
  ConfigMap m(YAML::Load("x: {uniform: [0, 20]}"), "test.yaml", "");
  EXPECT_THROW(m.inRange("x", 1.0, 10.0), ConfigError);
}

/// A scenario file in a temporary folder that includes the source tree's circle and overrides.
class RandomScenario : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("y6sim_distributions_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& body) {
    const fs::path p = dir_ / "random.yaml";
    std::ofstream(p) << "include: [" << test::sourcePath("scenarios/circle_5m.yaml") << "]\nname: random\n" << body;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(RandomScenario, ScaleNormalScalesTheIncludedValueAndControllersKeepTheNominalVehicle) {
  const Scenario sc = loadScenario(write("vehicle:\n  mass_kg: {scale_normal: 0.1, truncate: [1.5, 3]}\n"));
  ASSERT_TRUE(sc.random());
  ASSERT_EQ(sc.parameters.size(), 1u);
  EXPECT_EQ(sc.parameters[0].key_path, "vehicle.mass_kg");
  EXPECT_DOUBLE_EQ(sc.setup.vehicle.mass_kg, 2.2);  // nominal: the included vehicle's 2.2 kg
  const Scenario a = scenarioForSeed(sc, 5), b = scenarioForSeed(sc, 5), c = scenarioForSeed(sc, 6);
  EXPECT_EQ(a.setup.vehicle.mass_kg, b.setup.vehicle.mass_kg);
  EXPECT_NE(a.setup.vehicle.mass_kg, c.setup.vehicle.mass_kg);
  EXPECT_NE(a.setup.vehicle.mass_kg, 2.2);
  EXPECT_EQ(a.parameters[0].value, a.setup.vehicle.mass_kg);
  ASSERT_TRUE(a.setup.nominal_vehicle.has_value());
  EXPECT_DOUBLE_EQ(a.setup.nominal_vehicle->mass_kg, 2.2);
}

TEST_F(RandomScenario, ListElementsAndSetOverridesAreReachable) {
  const std::string path = write("");
  const Scenario sc = loadScenario(path, {{"vehicle.inertia_kg_m2[0]", "{scale_normal: 0.05}"},
                                          {"trajectory.elements[0].duration_s", "{uniform: [2, 4]}"}});
  ASSERT_EQ(sc.parameters.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.setup.vehicle.inertia_kg_m2.x(), 0.018);
  const Scenario d = scenarioForSeed(sc, 3);
  EXPECT_NE(d.setup.vehicle.inertia_kg_m2.x(), 0.018);
  EXPECT_DOUBLE_EQ(d.setup.vehicle.inertia_kg_m2.y(), 0.025);
  for (const auto& p : d.parameters) EXPECT_THAT(p.key_path, ::testing::AnyOf("vehicle.inertia_kg_m2[0]", "trajectory.elements[0].duration_s"));
  EXPECT_THROW(loadScenario(path, {{"vehicle.inertia_kg_m2[3]", "1"}}), ConfigError);
  EXPECT_THROW(loadScenario(path, {{"vehicle.inertia_kg_m2[x]", "1"}}), ConfigError);
  EXPECT_THROW(loadScenario(path, {{"vehicle.mass_kg[0]", "1"}}), ConfigError);
}

// snapshotYaml (what the replay file attaches) is snapshotOf's text, with and without the
// include of what the distributions replaced.
TEST_F(RandomScenario, SnapshotYamlIsTheSnapshotsText) {
  const Scenario fixed = loadScenario(test::sourcePath("scenarios/circle.yaml"), {{"duration_s", "60"}});
  EXPECT_EQ(snapshotYaml(fixed), snapshotOf(fixed).yaml);
  EXPECT_THAT(snapshotYaml(fixed), Not(HasSubstr("include: [nominal/")));
  const Scenario scaled = loadScenario(write("vehicle:\n  mass_kg: {scale_normal: 0.1, truncate: [1.5, 3]}\n"));
  EXPECT_EQ(snapshotYaml(scaled), snapshotOf(scaled).yaml);
  EXPECT_THAT(snapshotYaml(scaled), HasSubstr("include: [nominal/random.yaml]\n"));
  const Scenario listed = loadScenario(write(""), {{"vehicle.inertia_kg_m2[0]", "{scale_normal: 0.05}"}});
  EXPECT_EQ(snapshotYaml(listed), snapshotOf(listed).yaml);
}

TEST_F(RandomScenario, EveryControllerMeetsTheSameDrawAndTheRecordsCarryIt) {
  const Scenario sc = loadScenario(write("duration_s: 4\n"), {{"wind.speed_m_s", "{uniform: [0, 5]}"},
                                                              {"vehicle.mass_kg", "{normal: [2.2, 0.1], truncate: [1.8, 2.6]}"}});
  const RunRecord p = runAndMeasure(sc, "pid_pos", 9);
  const RunRecord a = runAndMeasure(sc, "ann_pd", 9);
  ASSERT_EQ(p.parameters.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(p.parameters[i].key_path, a.parameters[i].key_path);
    EXPECT_EQ(p.parameters[i].value, a.parameters[i].value);
  }
  const std::string json = metricsJson(p);
  EXPECT_THAT(json, HasSubstr("\"parameters\": {\"vehicle.mass_kg\": " + formatNumber(p.parameters[0].value, 17)));
  const std::string csv = tidyCsv({p, a});
  EXPECT_THAT(csv, HasSubstr("scenario,controller,seed,vehicle.mass_kg,wind.speed_m_s,status,"));
  EXPECT_THAT(csv, HasSubstr(",9," + formatNumber(p.parameters[0].value, 17) + ","));
}

TEST_F(RandomScenario, ABadDrawIsAFailedRunNotACrash) {
  // Every mass in [1, 4.4] kg is a valid mass; above about 3.35 kg the vehicle cannot hold 45 deg
  // of tilt (a check on the vehicle as a whole, made when the run is drawn).
  const Scenario sc = loadScenario(write("duration_s: 2\n"), {{"vehicle.mass_kg", "{uniform: [1, 4.4]}"}});
  std::vector<BatchJob> jobs;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) jobs.push_back({&sc, "pid_pos", seed, ""});
  const std::vector<RunRecord> records = runBatch(jobs, 2);
  int failed = 0;
  for (const auto& r : records) {
    if (r.status != RunStatus::kFailed) continue;
    ++failed;
    EXPECT_THAT(r.message, HasSubstr("random parameters drawn for seed " + std::to_string(r.seed) + ": vehicle.mass_kg = "));
  }
  EXPECT_GT(failed, 0);
}

TEST_F(RandomScenario, BatchOutputIsTheSameForAnyNumberOfWorkers) {
  const Scenario sc = loadScenario(write("duration_s: 4\n"), {{"vehicle.mass_kg", "{scale_normal: 0.05, truncate: [1.8, 2.6]}"},
                                                              {"wind.speed_m_s", "{uniform: [0, 4]}"}});
  std::vector<BatchJob> jobs;
  for (const char* c : {"pid_pos", "ann_pd"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) jobs.push_back({&sc, c, seed, ""});
  }
  EXPECT_EQ(tidyCsv(runBatch(jobs, 1)), tidyCsv(runBatch(jobs, 2)));
}

TEST(Distribution, ValidateDrawsTheSeedsItIsGiven) {
  const std::string path = test::sourcePath("scenarios/circle_5m.yaml");
  const std::vector<ConfigOverride> wide = {{"vehicle.mass_kg", "{uniform: [1.5, 4.5]}"}};
  EXPECT_THAT(validateFile(path, wide), HasSubstr("1 random parameter"));
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t k = 1; k <= 30; ++k) seeds.push_back(k);
  EXPECT_THROW(validateFile(path, wide, seeds), ConfigError);
  EXPECT_THAT(validateFile(path, {{"vehicle.mass_kg", "{normal: [2.2, 0.05], truncate: [2, 2.4]}"}}, seeds),
              HasSubstr("drawn for 30 seeds"));
  EXPECT_THROW(validateFile(path, {{"vehicle.mass_kg", "{normal: [2.2, 0.05]}"}}), ConfigError);  // untruncated
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(ValidateInclude, AFragmentIsMergedAsRunMergesIt) {
  // `validate --include`: the external controller's block is checked with the scenario.
  const std::string scenario = test::sourcePath("scenarios/circle.yaml");
  const std::string fragment = test::sourcePath("examples/python_pd/controller.yaml");
  EXPECT_THAT(validateFile(scenario, {}, {}, {fragment}), ::testing::HasSubstr("ok (scenario 'circle'"));
  const std::string bad = ::testing::TempDir() + "/y6sim_bad_fragment.yaml";
  std::ofstream(bad) << "python_pd:\n  process: [/usr/bin/python3, pd.py]\n  level: sideways\n";
  EXPECT_THROW(validateFile(scenario, {}, {}, {bad}), ConfigError);
}

}  // namespace
}  // namespace y6sim
