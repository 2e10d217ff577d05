// The JSON inside a flight's MCAP file, read with the project's JSON library (nlohmann): the
// messages are formatted by hand for speed (study/flight_mcap.cpp, docs/replay.md), so every
// schema and message of a real flight must parse as JSON, /state must carry the time series'
// values and /tf the position, one message per row on each per-row topic.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include <unistd.h>

#include <filesystem>

#include "test_helpers.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/flight_mcap.hpp"
#include "y6sim/study/mcap_writer.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

using test::le;
std::string str(const std::string& b, std::size_t& at) {  // an MCAP string: u32 length, bytes
  const std::size_t n = le(b, at, 4);
  const std::string s = b.substr(at + 4, n);
  at += 4 + n;
  return s;
}

struct Parsed {
  std::map<std::uint16_t, nlohmann::json> schemas;
  std::map<std::uint16_t, std::string> topics;
  std::map<std::string, std::vector<nlohmann::json>> messages;  // by topic, in file order
};

/// The records of [from, to) of `b` (a file's data section or a chunk's records).
void walk(const std::string& b, std::size_t from, std::size_t to, Parsed& out) {
  for (std::size_t at = from; at < to;) {
    const auto op = static_cast<unsigned char>(b.at(at));
    const std::size_t n = le(b, at + 1, 8), body = at + 9;
    ASSERT_LE(body + n, to);
    if (op == 0x02) return;  // Footer
    if (op == 0x03) {        // Schema: id, name, encoding, data
      std::size_t p = body + 2;
      str(b, p);
      EXPECT_EQ(str(b, p), "jsonschema");
      const std::string data = str(b, p);
      out.schemas[static_cast<std::uint16_t>(le(b, body, 2))] = nlohmann::json::parse(data);  // throws if not JSON
    } else if (op == 0x04) {  // Channel: id, schema id, topic, encoding
      std::size_t p = body + 4;
      const std::string topic = str(b, p);
      EXPECT_EQ(str(b, p), "json");
      EXPECT_TRUE(out.schemas.count(static_cast<std::uint16_t>(le(b, body + 2, 2)))) << topic;
      out.topics[static_cast<std::uint16_t>(le(b, body, 2))] = topic;
    } else if (op == 0x05) {  // Message: channel, sequence, log time, publish time, data
      const std::string data = b.substr(body + 22, n - 22);
      const auto j = nlohmann::json::parse(data, nullptr, false);
      const std::string& topic = out.topics.at(static_cast<std::uint16_t>(le(b, body, 2)));
      EXPECT_FALSE(j.is_discarded()) << topic << ": " << data.substr(0, 200);
      out.messages[topic].push_back(j);
    } else if (op == 0x06) {  // Chunk: start, end, size, crc, compression, records
      std::size_t p = body + 28;
      EXPECT_EQ(str(b, p), "");  // uncompressed
      const std::size_t len = le(b, p, 8);
      walk(b, p + 8, p + 8 + len, out);
    }
    at = body + n;
  }
}

TEST(McapJson, EverySchemaAndMessageOfAFlightParsesAndStateCarriesTheSeries) {
  const Scenario sc = loadScenario(std::string(Y6SIM_SOURCE_DIR) + "/scenarios/circle.yaml",
                                   {{"duration_s", "3"}, {"metrics.start_s", "0"}});
  RunResult run;
  const RunRecord r = runAndMeasure(sc, "ann_pd", 2, &run, true);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  const std::string f = runMcap(sc, r, run);
  ASSERT_EQ(0, std::memcmp(f.data(), kMcapMagic, 8));
  Parsed p;
  walk(f, 8, f.size() - 8, p);
  ASSERT_FALSE(HasFailure());
  const TimeSeries& ts = run.series;
  const std::size_t rows = ts.rows.size();
  ASSERT_GT(rows, 100u);
  for (const char* topic : {"/tf", "/vehicle/pose", "/reference/pose", "/vehicle/model", "/state"}) {
    EXPECT_EQ(p.messages[topic].size(), rows) << topic;
  }
  EXPECT_EQ(p.messages["/reference/path"].size(), 1u);
  EXPECT_EQ(p.messages["/vehicle/airframe"].size(), 1u);
  EXPECT_GE(p.messages["/events"].size(), 2u);  // a segment starts, the status at the end
  // /state: each column of the series at 10 significant digits (null for a non-finite value).
  const auto& state = p.messages["/state"];
  std::size_t checked = 0; 
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t c = 0; c < ts.columns.size(); ++c) {
      const nlohmann::json& v = state[k].at(ts.columns[c]);
      const double want = ts.rows[k][c];
      if (!std::isfinite(want)) {
        EXPECT_TRUE(v.is_null()) << ts.columns[c];
        continue;
      }
      ASSERT_TRUE(v.is_number()) << ts.columns[c] << " row " << k;
      EXPECT_LE(std::fabs(v.get<double>() - want), 5e-10 * std::fabs(want)) << ts.columns[c] << " row " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, rows * 20);
  // /tf: world -> base_link at the position of the row.
  const int px = ts.column("p_x");
  ASSERT_GE(px, 0);
  for (std::size_t k = 0; k < rows; k += 37) {
    const nlohmann::json& tf = p.messages["/tf"][k];
    EXPECT_EQ(tf.at("parent_frame_id"), "world");
    EXPECT_EQ(tf.at("child_frame_id"), "base_link");
    const double x = ts.rows[k][static_cast<std::size_t>(px)];
    EXPECT_LE(std::fabs(tf.at("translation").at("x").get<double>() - x), 5e-10 * std::fabs(x) + 1e-300);
  }
  // Each foxglove.* schema names its type; /state's lists every column.
  for (const auto& [id, s] : p.schemas) EXPECT_TRUE(s.contains("title")) << id;
  bool state_schema = false;
  for (const auto& [id, s] : p.schemas) {
    if (s.at("title") != "y6sim.State") continue;
    state_schema = true;
    for (const std::string& c : ts.columns) EXPECT_TRUE(s.at("properties").contains(c)) << c;
  }
  EXPECT_TRUE(state_schema);
}

// `export mcap` of a compare's run (no CSV beside it) flies the run again: the file is the one
// written in flight, byte for byte; a run file whose metrics were edited is refused, naming the
// metric, and nothing is written; so is one whose scenario name has a slash.
TEST(ExportMcap, ACompareRunIsFlownAgainToTheInFlightFileAndAnEditedOneIsRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("y6sim_export_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const test::CliResult c = test::runCli("compare " + test::sourcePath("scenarios/circle.yaml") +
                                             " --controllers pid_pos --seeds 2 --set duration_s=3 --set metrics.start_s=0 --mcap --out " +
                                             (dir / "c").string(),
                                         dir);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const fs::path json = dir / "c" / "runs" / "circle" / "pid_pos_seed2.json";
  ASSERT_FALSE(fs::exists(dir / "c" / "runs" / "circle" / "pid_pos_seed2.csv"));
  const test::CliResult e = test::runCli("export mcap " + json.string() + " --out " + (dir / "again.mcap").string(), dir);
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("flown again"), std::string::npos) << e.out;
  const std::string in_flight = test::readFile((dir / "c" / "runs" / "circle" / "pid_pos_seed2.mcap").string());
  ASSERT_FALSE(in_flight.empty());
  EXPECT_TRUE(test::readFile((dir / "again.mcap").string()) == in_flight);

  std::string text = test::readFile(json.string());
  const std::size_t at = text.find("\"rmse\": ");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 8, "1");  // another number (a leading digit)
  const fs::path edited = json.parent_path() / "pid_pos_seed2_edited.json";
  { std::ofstream(edited) << text; }
  const test::CliResult bad = test::runCli("export mcap " + edited.string() + " --out " + (dir / "bad.mcap").string(), dir);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("flown again the run differs from the file (rmse of whole"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad.mcap"));
  // A scenario name with a slash would point the search for the folder's scenario outside it.
  std::string slashed = test::readFile(json.string());
  const std::string name_key = "\"scenario\": \"circle\"";
  ASSERT_NE(slashed.find(name_key), std::string::npos);
  slashed.replace(slashed.find(name_key), name_key.size(), "\"scenario\": \"../../etc/circle\"");
  const fs::path slash = json.parent_path() / "pid_pos_seed2_slash.json";
  { std::ofstream(slash) << slashed; }
  const test::CliResult s = test::runCli("export mcap " + slash.string() + " --out " + (dir / "slash.mcap").string(), dir);
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_NE(s.err.find("scenario: "), std::string::npos) << s.err;
  EXPECT_NE(s.err.find("'../../etc/circle'"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(dir / "slash.mcap"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace y6sim
