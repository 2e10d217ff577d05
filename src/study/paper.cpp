#include "y6sim/study/paper.hpp"
#include "y6sim/study/metrics.hpp"

#include <cmath>

#include "y6sim/config/config.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/version.hpp"
#include "y6sim/study/batch.hpp"
#include "study/json_writer.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim {

extern const char* const kPaperTablesYaml;  // generated from scenarios/paper/paper_tables.yaml

const char* paperTablesYaml() { return kPaperTablesYaml; }

namespace {

constexpr const char* kFile = "scenarios/paper/paper_tables.yaml (built in)";

PaperData parse() {
  ConfigMap root(YAML::Load(kPaperTablesYaml), kFile, "");
  PaperData d;
  d.source = root.string("source");
  auto controllerValues = [](ConfigMap& m) {
    std::map<std::string, double> out;
    const YAML::Node n = m.node("paper");
    if (!n.IsMap()) m.fail("paper", "expected a map of controller: value", describeNode(n));
    ConfigMap values(n, kFile, m.keyPath("paper"));
    for (const auto& kv : n) out[kv.first.Scalar()] = values.number(kv.first.Scalar());
    values.finish();
    return out;
  };
  for (ConfigMap& t : root.mapList("tables", 1)) {
    PaperTable table;
    table.id = t.string("id");
    table.title = t.string("title");
    table.scenario = t.string("scenario");
    table.label = t.string("label");
    for (ConfigMap& c : t.mapList("columns", 1)) {
      PaperColumn col;
      col.title = c.string("title");
      col.metric = c.string("metric");
      col.higher_is_better = c.boolean("higher_is_better", false);
      col.note = c.string("note");
      col.paper = controllerValues(c);
      c.finish();
      table.columns.push_back(std::move(col));
    }
    t.finish();
    d.tables.push_back(std::move(table));
  }
  for (ConfigMap& s : root.mapList("sweeps")) {
    PaperSweep sweep;
    sweep.id = s.string("id");
    sweep.title = s.string("title");
    sweep.key = s.string("key");
    sweep.scenario = s.string("scenario");
    sweep.controller = s.string("controller");
    sweep.note = s.string("note");
    for (ConfigMap& r : s.mapList("rows", 1)) {
      PaperSweepRow row;
      row.value = r.string("value");
      row.time_ms = r.nonNegative("time_ms");
      row.error_m = r.nonNegative("error_m");
      r.finish();
      sweep.rows.push_back(row);
    }
    s.finish();
    d.sweeps.push_back(std::move(sweep));
  }
  {
    ConfigMap md = root.map("max_deviation");
    d.max_deviation_scenario = md.string("scenario");
    const YAML::Node segs = md.node("segments");
    ConfigMap segments(segs, kFile, "max_deviation.segments");
    for (const auto& kv : segs) {
      ConfigMap seg = segments.map(kv.first.Scalar());
      for (const auto& c : kv.second) d.max_deviation[kv.first.Scalar()][c.first.Scalar()] = seg.number(c.first.Scalar());
      seg.finish();
    }
    segments.finish();
    md.finish();
  }
  for (ConfigMap& c : root.mapList("claims")) {
    PaperClaim claim;
    claim.id = c.string("id");
    claim.kind = c.choice("kind", {"relative_difference", "final_hover", "flat_sweep"});
    claim.text = c.string("text");
    if (claim.kind == "relative_difference") {
      claim.table = c.string("table");
      claim.metric = c.string("metric");
      claim.a = c.string("a");
      claim.b = c.string("b");
      const PaperTable* table = nullptr;
      for (const PaperTable& t : d.tables) {
        if (t.id == claim.table) table = &t;
      }
      if (!table) c.fail("table", "not the id of a table of this file", claim.table);
      const PaperColumn* column = nullptr;
      for (const PaperColumn& col : table->columns) {
        if (col.metric == claim.metric) column = &col;
      }
      if (!column) c.fail("metric", "not the metric of a column of table " + claim.table, claim.metric);
      if (!column->paper.count(claim.a)) c.fail("a", "the column has no paper value for it", claim.a);
      if (!column->paper.count(claim.b)) c.fail("b", "the column has no paper value for it", claim.b);
    } else if (claim.kind == "final_hover") {
      claim.scenario = c.string("scenario");
      claim.segment = c.string("segment");
      claim.controller = c.string("controller");
    } else {
      claim.sweep = c.string("sweep");
      bool found = false;
      for (const PaperSweep& s : d.sweeps) found = found || s.id == claim.sweep;
      if (!found) c.fail("sweep", "not the id of a sweep of this file", claim.sweep);
    }
    c.finish();
    d.claims.push_back(std::move(claim));
  }
  {
    ConfigMap fs = root.map("figure_statements");
    d.statements_scenario = fs.string("scenario");
    for (ConfigMap& st : fs.mapList("statements", 1)) {
      PaperStatement s;
      s.check = st.choice("check", {"fastest_on_segment", "first_near_end", "overshoot_past_end", "max_abs_e_z_from"});
      s.segment = st.string("segment");
      s.text = st.string("text");
      if (s.check == "first_near_end") s.radius_m = st.positive("radius_m");
      st.finish();
      d.statements.push_back(std::move(s));
    }
    fs.finish();
  }
  root.finish();
  return d;
}

/// The paper's data as the manifest's `paper` object.
Json paperValue() {
  const PaperData& d = paperData();
  Json tables = Json::array();
  for (const PaperTable& t : d.tables) {
    Json columns = Json::array();
    for (const PaperColumn& c : t.columns) {
      columns.push_back({{"title", c.title}, {"metric", c.metric}, {"higher_is_better", c.higher_is_better},
                         {"note", c.note}, {"paper", Json(c.paper)}});
    }
    tables.push_back({{"id", t.id}, {"title", t.title}, {"scenario", t.scenario}, {"label", t.label}, {"columns", columns}});
  }
  Json sweeps = Json::array();
  for (const PaperSweep& s : d.sweeps) {
    Json rows = Json::array();
    for (const PaperSweepRow& r : s.rows) rows.push_back({{"value", r.value}, {"time_ms", r.time_ms}, {"error_m", r.error_m}});
    sweeps.push_back({{"id", s.id}, {"title", s.title}, {"key", s.key}, {"scenario", s.scenario},
                      {"controller", s.controller}, {"note", s.note}, {"rows", rows}});
  }
  Json claims = Json::array();
  for (const PaperClaim& c : d.claims) {
    Json claim = {{"id", c.id}, {"kind", c.kind}, {"text", c.text}};
    for (const auto& [key, value] : {std::pair<const char*, const std::string*>{"table", &c.table}, {"metric", &c.metric},
                                     {"a", &c.a}, {"b", &c.b}, {"scenario", &c.scenario}, {"segment", &c.segment},
                                     {"controller", &c.controller}, {"sweep", &c.sweep}}) {
      if (!value->empty()) claim[key] = *value;
    }
    claims.push_back(std::move(claim));
  }
  Json statements = Json::array();
  for (const PaperStatement& st : d.statements) {
    Json e = {{"check", st.check}, {"segment", st.segment}};
    if (!std::isnan(st.radius_m)) e["radius_m"] = st.radius_m;
    e["text"] = st.text;
    statements.push_back(std::move(e));
  }
  return {{"source", d.source},
          {"tables", tables},
          {"sweeps", sweeps},
          {"max_deviation", {{"scenario", d.max_deviation_scenario}, {"segments", Json(d.max_deviation)}}},
          {"claims", claims},
          {"figure_statements", {{"scenario", d.statements_scenario}, {"statements", statements}}}};
}

}  // namespace

const PaperData& paperData() {
  static const PaperData data = parse();
  return data;
}

Json controllerInfo(const RunRecord& r) {
  if (const ControllerSpec* s = findController(r.controller)) {
    return {{"name", s->name}, {"display_name", s->display_name}, {"level", toString(s->level)}, {"rate", toString(s->rate)}};
  }
  if (r.controller_external.empty()) return nullptr;
  Json info = {{"name", r.controller},
               {"display_name", r.controller},
               {"level", toString(r.controller_level)},
               {"rate", toString(r.controller_rate)},
               {"external", r.controller_external}};
  if (!r.controller_external_hash.empty()) info["external_hash"] = r.controller_external_hash;
  return info;
}

std::string controllerInfoJson(const RunRecord& r) { return inlineJson(controllerInfo(r)); }

void addExternal(ManifestBatch& batch, const RunRecord& r) {
  // A registered name is never an external one (a run file that says otherwise was edited).
  if (r.controller_external.empty() || findController(r.controller)) return;
  ControllerDefinition d;
  d.name = r.controller;
  d.level = r.controller_level;
  d.rate = r.controller_rate;
  d.external = r.controller_external;
  d.external_hash = r.controller_external_hash;
  addExternal(batch, d);
}

void addExternal(ManifestBatch& batch, const ControllerDefinition& d) {
  if (d.external.empty()) return;
  for (const auto& e : batch.external) {
    if (e.name == d.name) return;
  }
  batch.external.push_back(d);
}

std::string manifestJson(const ManifestBatch& b) {
  Json controllers = Json::array();
  for (const ControllerSpec& s : controllerRegistry()) {
    controllers.push_back({{"name", s.name}, {"display_name", s.display_name}, {"summary", s.summary},
                           {"level", toString(s.level)}, {"rate", toString(s.rate)}, {"flies_reference", s.flies_reference}});
  }
  for (const ControllerDefinition& d : b.external) {
    controllers.push_back({{"name", d.name}, {"display_name", d.name}, {"summary", "external controller (" + d.external + ")"},
                           {"level", toString(d.level)}, {"rate", toString(d.rate)}, {"flies_reference", true},
                           {"external", true}});
  }
  // The metric registry, for the scripts that read the outputs (scripts/report.py, plot.py).
  Json metrics = Json::array();
  for (const MetricDefinition& d : reportedMetricDefinitions()) {
    metrics.push_back({{"name", d.name}, {"unit", d.unit}, {"gated", (d.uses & kGated) != 0},
                       {"summary", (d.uses & kSummary) != 0}, {"lower_is_better", d.lower_is_better},
                       {"definition", d.definition}});
  }
  Json top = {{"y6sim_version", Y6SIM_VERSION}, {"controllers", controllers}, {"metrics", metrics}};
  top["batch"] = {{"command", b.command}, {"scenarios", b.scenarios}, {"controllers", b.controllers}, {"seeds", b.seeds}};
  top["sweep"] = nullptr;
  if (b.sweep_key) {
    top["sweep"] = {{"key", *b.sweep_key}, {"values", b.sweep_values},
                    {"scenario", b.scenarios.empty() ? std::string() : b.scenarios.front()}};
  }
  for (const auto& [key, text] : {std::pair<const char*, const std::string*>{"invocation", &b.invocation_json},
                                  {"rerun_invocation", &b.rerun_json}, {"reproduce", &b.reproduce_json}}) {
    if (!text->empty()) top[key] = Json::parse(*text);
  }
  top["paper"] = paperValue();
  JsonLayout layout;
  layout.broken = {"", "/controllers", "/metrics", "/paper"};
  layout.hugging = {"/paper/tables", "/paper/tables/*/columns", "/paper/sweeps", "/paper/claims"};
  layout.compact = {"/invocation", "/rerun_invocation", "/reproduce"};
  layout.digits = {{"/paper", 10}};
  return writeJson(top, layout) + "\n";
}

}  // namespace y6sim
