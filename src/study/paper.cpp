#include "y6sim/study/paper.hpp"
#include "y6sim/study/metrics.hpp"

#include <cmath>
#include <sstream>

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

void appendValues(std::ostringstream& o, const std::map<std::string, double>& values) {
  o << "{";
  bool first = true;
  for (const auto& [k, v] : values) {
    o << (first ? "" : ", ") << jsonString(k) << ": " << formatNumber(v);
    first = false;
  }
  o << "}";
}

std::string paperJson() {
  const PaperData& d = paperData();
  std::ostringstream o;
  o << "{\n    \"source\": " << jsonString(d.source) << ",\n    \"tables\": [";
  for (std::size_t i = 0; i < d.tables.size(); ++i) {
    const PaperTable& t = d.tables[i];
    o << (i ? "," : "") << "\n      {\"id\": " << jsonString(t.id) << ", \"title\": " << jsonString(t.title)
      << ", \"scenario\": " << jsonString(t.scenario) << ", \"label\": " << jsonString(t.label) << ", \"columns\": [";
    for (std::size_t j = 0; j < t.columns.size(); ++j) {
      const PaperColumn& c = t.columns[j];
      o << (j ? "," : "") << "\n        {\"title\": " << jsonString(c.title) << ", \"metric\": " << jsonString(c.metric)
        << ", \"higher_is_better\": " << (c.higher_is_better ? "true" : "false") << ", \"note\": " << jsonString(c.note)
        << ", \"paper\": ";
      appendValues(o, c.paper);
      o << "}";
    }
    o << "]}";
  }
  o << "],\n    \"sweeps\": [";
  for (std::size_t i = 0; i < d.sweeps.size(); ++i) {
    const PaperSweep& s = d.sweeps[i];
    o << (i ? "," : "") << "\n      {\"id\": " << jsonString(s.id) << ", \"title\": " << jsonString(s.title)
      << ", \"key\": " << jsonString(s.key) << ", \"scenario\": " << jsonString(s.scenario)
      << ", \"controller\": " << jsonString(s.controller) << ", \"note\": " << jsonString(s.note) << ", \"rows\": [";
    for (std::size_t j = 0; j < s.rows.size(); ++j) {
      o << (j ? ", " : "") << "{\"value\": " << jsonString(s.rows[j].value)
        << ", \"time_ms\": " << formatNumber(s.rows[j].time_ms) << ", \"error_m\": " << formatNumber(s.rows[j].error_m)
        << "}";
    }
    o << "]}";
  }
  o << "],\n    \"max_deviation\": {\"scenario\": " << jsonString(d.max_deviation_scenario) << ", \"segments\": {";
  bool first = true;
  for (const auto& [seg, values] : d.max_deviation) {
    o << (first ? "" : ", ") << jsonString(seg) << ": ";
    appendValues(o, values);
    first = false;
  }
  o << "}},\n    \"claims\": [";
  for (std::size_t i = 0; i < d.claims.size(); ++i) {
    const PaperClaim& c = d.claims[i];
    o << (i ? "," : "") << "\n      {\"id\": " << jsonString(c.id) << ", \"kind\": " << jsonString(c.kind)
      << ", \"text\": " << jsonString(c.text);
    for (const auto& [key, value] : {std::pair<const char*, const std::string*>{"table", &c.table}, {"metric", &c.metric},
                                     {"a", &c.a}, {"b", &c.b}, {"scenario", &c.scenario}, {"segment", &c.segment},
                                     {"controller", &c.controller}, {"sweep", &c.sweep}}) {
      if (!value->empty()) o << ", " << jsonString(key) << ": " << jsonString(*value);
    }
    o << "}";
  }
  o << "],\n    \"figure_statements\": {\"scenario\": " << jsonString(d.statements_scenario) << ", \"statements\": [";
  for (std::size_t i = 0; i < d.statements.size(); ++i) {
    const PaperStatement& st = d.statements[i];
    o << (i ? ", " : "") << "{\"check\": " << jsonString(st.check) << ", \"segment\": " << jsonString(st.segment);
    if (!std::isnan(st.radius_m)) o << ", \"radius_m\": " << formatNumber(st.radius_m);
    o << ", \"text\": " << jsonString(st.text) << "}";
  }
  o << "]}\n  }";
  return o.str();
}

template <class T, class F>
std::string jsonList(const std::vector<T>& items, F each) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + each(items[i]);
  return out + "]";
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
  std::ostringstream o;
  o << "{\n  \"y6sim_version\": " << jsonString(Y6SIM_VERSION) << ",\n  \"controllers\": [";
  const auto& reg = controllerRegistry();
  for (std::size_t i = 0; i < reg.size(); ++i) {
    const ControllerSpec& s = reg[i];
    o << (i ? "," : "") << "\n    {\"name\": " << jsonString(s.name) << ", \"display_name\": " << jsonString(s.display_name)
      << ", \"summary\": " << jsonString(s.summary) << ", \"level\": " << jsonString(toString(s.level))
      << ", \"rate\": " << jsonString(toString(s.rate)) << ", \"flies_reference\": " << (s.flies_reference ? "true" : "false")
      << "}";
  }
  for (const ControllerDefinition& d : b.external) {
    o << (reg.empty() ? "" : ",") << "\n    {\"name\": " << jsonString(d.name) << ", \"display_name\": " << jsonString(d.name)
      << ", \"summary\": " << jsonString("external controller (" + d.external + ")")
      << ", \"level\": " << jsonString(toString(d.level)) << ", \"rate\": " << jsonString(toString(d.rate))
      << ", \"flies_reference\": true, \"external\": true}";
  }
  // The metric registry, for the scripts that read the outputs (scripts/report.py, plot.py).
  o << "\n  ],\n  \"metrics\": [";
  const auto& metrics = reportedMetricDefinitions();
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const MetricDefinition& d = metrics[i];
    o << (i ? "," : "") << "\n    {\"name\": " << jsonString(d.name) << ", \"unit\": " << jsonString(d.unit)
      << ", \"gated\": " << ((d.uses & kGated) ? "true" : "false")
      << ", \"summary\": " << ((d.uses & kSummary) ? "true" : "false")
      << ", \"lower_is_better\": " << (d.lower_is_better ? "true" : "false")
      << ", \"definition\": " << jsonString(d.definition) << "}";
  }
  auto str = [](const std::string& x) { return jsonString(x); };
  o << "\n  ],\n  \"batch\": {\"command\": " << jsonString(b.command) << ", \"scenarios\": " << jsonList(b.scenarios, str)
    << ", \"controllers\": " << jsonList(b.controllers, str)
    << ", \"seeds\": " << jsonList(b.seeds, [](std::uint64_t s) { return std::to_string(s); }) << "},\n  \"sweep\": ";
  if (b.sweep_key) {
    o << "{\"key\": " << jsonString(*b.sweep_key) << ", \"values\": " << jsonList(b.sweep_values, str)
      << ", \"scenario\": " << jsonString(b.scenarios.empty() ? "" : b.scenarios.front()) << "}";
  } else {
    o << "null";
  }
  if (!b.invocation_json.empty()) o << ",\n  \"invocation\": " << b.invocation_json;
  if (!b.rerun_json.empty()) o << ",\n  \"rerun_invocation\": " << b.rerun_json;
  if (!b.reproduce_json.empty()) o << ",\n  \"reproduce\": " << b.reproduce_json;
  o << ",\n  \"paper\": " << paperJson() << "\n}\n";
  return o.str();
}

}  // namespace y6sim
