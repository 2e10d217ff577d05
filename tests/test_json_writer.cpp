// The private JSON writer (src/study/json_writer.hpp): every layout style on known bytes, and the
// manifest's layout read back.
#include <gtest/gtest.h>

#include <string>

#include "study/json_writer.hpp"
#include "y6sim/study/paper.hpp"

namespace y6sim {
namespace {

Json sample() {
  Json v = {{"a", 0.1}, {"list", {1, 2}}, {"empty", Json::array()}, {"inner", {{"x", 0.1}, {"rows", {{{"k", 1}}, {{"k", 2}}}}}},
            {"raw", {{"k", 0.5}, {"s", "t"}}}};
  return v;
}

TEST(JsonLayout, InlineByDefaultWithRoundTripFloats) {
  EXPECT_EQ(writeJson(sample(), {}),
            R"({"a": 0.10000000000000001, "list": [1, 2], "empty": [], "inner": {"x": 0.10000000000000001, "rows": [{"k": 1}, {"k": 2}]}, "raw": {"k": 0.5, "s": "t"}})");
}

TEST(JsonLayout, BrokenHuggingCompactAndDigitsEachWhereNamed) {
  JsonLayout layout;
  layout.broken = {"", "/empty", "/inner"};
  layout.hugging = {"/inner/rows", "/list"};
  layout.compact = {"/raw"};
  layout.digits = {{"/inner", 10}};
  const std::string want =
      "{\n"
      "  \"a\": 0.10000000000000001,\n"
      "  \"list\": [\n"
      "    1,\n"
      "    2],\n"
      "  \"empty\": [\n"
      "  ],\n"
      "  \"inner\": {\n"
      "    \"x\": 0.1,\n"
      "    \"rows\": [\n"
      "      {\"k\": 1},\n"
      "      {\"k\": 2}]\n"
      "  },\n"
      "  \"raw\": {\"k\":0.5,\"s\":\"t\"}\n"
      "}";
  EXPECT_EQ(writeJson(sample(), layout), want);
}

TEST(JsonLayout, AWildcardNamesEveryItemAndAnInlineParentStillBreaksItsNamedChild) {
  const Json v = {{"tables", {{{"id", "a"}, {"cols", {1, 2}}}, {{"id", "b"}, {"cols", Json::array()}}}}};
  JsonLayout layout;
  layout.broken = {""};
  layout.hugging = {"/tables", "/tables/*/cols"};
  EXPECT_EQ(writeJson(v, layout),
            "{\n  \"tables\": [\n    {\"id\": \"a\", \"cols\": [\n      1,\n      2]},\n    {\"id\": \"b\", \"cols\": []}]\n}");
}

TEST(JsonLayout, WriteJsonFileBreaksTheTopAndTheNamedListsOnly) {
  const Json v = {{"segments", {{{"m", 1.5}}}}, {"other", {1}}};
  EXPECT_EQ(writeJsonFile(v, {"segments"}), "{\n  \"segments\": [\n    {\"m\": 1.5}\n  ],\n  \"other\": [1]\n}\n");
  EXPECT_THROW(writeJsonFile(Json::array()), std::logic_error);
}

TEST(JsonLayout, TheManifestParsesBackWithThePaperAtTenDigits) {
  ManifestBatch b;
  b.command = "compare";
  b.scenarios = {"circle"};
  b.controllers = {"se3"};
  b.seeds = {1, 2};
  b.invocation_json = R"({"argv":["y6sim"],"shard":null})";
  const std::string text = manifestJson(b);
  const Json m = Json::parse(text);
  EXPECT_EQ(m["batch"]["seeds"], Json({1, 2}));
  EXPECT_EQ(m["invocation"]["argv"][0], "y6sim");
  EXPECT_TRUE(m["sweep"].is_null());
  // The paper's values have the digits of paper_tables.yaml (0.861, not 0.86099999999999999).
  EXPECT_NE(text.find("\"paper\": {\"ann_pd\": 0.861, "), std::string::npos);
  EXPECT_NE(text.find("\n  \"invocation\": {\"argv\":[\"y6sim\"],\"shard\":null},\n"), std::string::npos);
  const std::string end = "\n  }\n}\n";
  ASSERT_GT(text.size(), end.size());
  EXPECT_EQ(text.substr(text.size() - end.size()), end);
}

}  // namespace
}  // namespace y6sim
