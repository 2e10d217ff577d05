// A flight as an MCAP file (include/y6sim/study/flight_mcap.hpp, docs/replay.md "Topics").
#include "y6sim/study/flight_mcap.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "y6sim/model/version.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/mcap_writer.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A JSON number: 9 significant digits (std::to_chars: no locale), NaN and infinities as null.
std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::general, 9).ptr;
  return std::string(buf, end);
}
std::string vec3(const Eigen::Vector3d& v) {
  return "{\"x\":" + num(v.x()) + ",\"y\":" + num(v.y()) + ",\"z\":" + num(v.z()) + "}";
}
std::string quat(const Eigen::Quaterniond& q) {
  return "{\"x\":" + num(q.x()) + ",\"y\":" + num(q.y()) + ",\"z\":" + num(q.z()) + ",\"w\":" + num(q.w()) + "}";
}
std::string pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return "{\"position\":" + vec3(p) + ",\"orientation\":" + quat(q) + "}";
}
std::string stamp(std::uint64_t ns) {
  return "{\"sec\":" + std::to_string(ns / 1000000000u) + ",\"nsec\":" + std::to_string(ns % 1000000000u) + "}";
}
std::string color(double r, double g, double b, double a) {
  return "{\"r\":" + num(r) + ",\"g\":" + num(g) + ",\"b\":" + num(b) + ",\"a\":" + num(a) + "}";
}

// JSON schemas with the field names of Foxglove's published schemas (docs/replay.md, "Schemas").
const char* const kTime = R"({"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}})";
const char* const kVec3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
const char* const kQuat =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})";
const char* const kColor =
    R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
std::string poseSchema() {
  return std::string(R"({"type":"object","properties":{"position":)") + kVec3 + R"(,"orientation":)" + kQuat + "}}";
}
std::string frameTransformSchema() {
  return std::string(R"({"title":"foxglove.FrameTransform","type":"object","properties":{"timestamp":)") + kTime +
         R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":)" + kVec3 +
         R"(,"rotation":)" + kQuat + "}}";
}
std::string poseInFrameSchema() {
  return std::string(R"({"title":"foxglove.PoseInFrame","type":"object","properties":{"timestamp":)") + kTime +
         R"(,"frame_id":{"type":"string"},"pose":)" + poseSchema() + "}}";
}
std::string sceneUpdateSchema() {
  const std::string P = poseSchema();
  const std::string arr = R"({"type":"array","items":)";
  const std::string line = R"({"type":"object","properties":{"type":{"type":"integer"},"pose":)" + P +
                           R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":)" + arr +
                           kVec3 + R"(},"color":)" + kColor + R"(,"colors":)" + arr + kColor +
                           R"(},"indices":{"type":"array","items":{"type":"integer"}}}})";
  const std::string cylinder = R"({"type":"object","properties":{"pose":)" + P + R"(,"size":)" + kVec3 +
                               R"(,"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},"color":)" + kColor + "}}";
  const std::string arrow = R"({"type":"object","properties":{"pose":)" + P +
                            R"(,"shaft_length":{"type":"number"},"shaft_diameter":{"type":"number"},)"
                            R"("head_length":{"type":"number"},"head_diameter":{"type":"number"},"color":)" + kColor + "}}";
  const std::string any = R"({"type":"array","items":{"type":"object"}})";
  const std::string entity = std::string(R"({"type":"object","properties":{"timestamp":)") + kTime +
                             R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + kTime +
                             R"(,"frame_locked":{"type":"boolean"},"metadata":)" + any + R"(,"arrows":)" + arr + arrow +
                             R"(},"cubes":)" + any + R"(,"spheres":)" + any + R"(,"cylinders":)" + arr + cylinder +
                             R"(},"lines":)" + arr + line + R"(},"triangles":)" + any + R"(,"texts":)" + any +
                             R"(,"models":)" + any + "}}";
  return R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":)" + any + R"(,"entities":)" + arr +
         entity + "}}}";
}
std::string logSchema() {
  return std::string(R"({"title":"foxglove.Log","type":"object","properties":{"timestamp":)") + kTime +
         R"(,"level":{"type":"integer"},"message":{"type":"string"},"name":{"type":"string"},)"
         R"("file":{"type":"string"},"line":{"type":"integer"}}})";
}
std::string stateSchema(const std::vector<std::string>& columns) {
  std::string s = R"({"title":"y6sim.State","type":"object","properties":{)";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) s += ',';
    s += jsonString(columns[i]) + R"(:{"type":["number","null"]})";
  }
  return s + "}}";
}

/// A SceneEntity with every field Foxglove's schema requires; `parts` is the tail of
/// `"arrows":[...],...,"lines":[...]` already formatted.
std::string entity(std::uint64_t ns, const std::string& frame, const std::string& id, const std::string& arrows,
                   const std::string& cylinders, const std::string& lines) {
  return "{\"timestamp\":" + stamp(ns) + ",\"frame_id\":" + jsonString(frame) + ",\"id\":" + jsonString(id) +
         ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":true,\"metadata\":[],\"arrows\":[" + arrows +
         "],\"cubes\":[],\"spheres\":[],\"cylinders\":[" + cylinders + "],\"lines\":[" + lines +
         "],\"triangles\":[],\"texts\":[],\"models\":[]}";
}
std::string line(int type, double thickness, const std::vector<Eigen::Vector3d>& points, const std::string& rgba) {
  std::string s = "{\"type\":" + std::to_string(type) + ",\"pose\":" +
                  pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()) + ",\"thickness\":" + num(thickness) +
                  ",\"scale_invariant\":true,\"points\":[";
  for (std::size_t i = 0; i < points.size(); ++i) s += (i ? "," : "") + vec3(points[i]);
  return s + "],\"color\":" + rgba + ",\"colors\":[],\"indices\":[]}";
}

}  // namespace

std::string flightMcap(const FlightMcapInput& in) {
  if (!in.series || !in.vehicle) throw std::invalid_argument("flightMcap: no series or vehicle");
  const TimeSeries& ts = *in.series;
  const VehicleParams& vp = *in.vehicle;
  if (ts.rows.empty()) throw std::runtime_error("MCAP: the run has no time series to write (rates.log_hz: 0?)");
  auto col = [&ts](const std::string& name) {
    const int c = ts.column(name);
    if (c < 0) throw std::runtime_error("flightMcap: the time series has no column " + name);
    return static_cast<std::size_t>(c);
  };
  const std::size_t t = col("t"), px = col("p_x"), rx = col("p_ref_x"), roll = col("roll_deg"), pitch = col("pitch_deg"),
                    yaw = col("yaw_deg"), thrust = col("thrust_sp");
  std::vector<std::size_t> rotor_cols;
  for (int i = 0; i < vp.rotorCount(); ++i) rotor_cols.push_back(col("rotor_" + std::to_string(i + 1)));

  McapWriter w("", std::string("y6sim ") + Y6SIM_VERSION, in.chunk_bytes);
  const auto tf_schema = w.addSchema("foxglove.FrameTransform", "jsonschema", frameTransformSchema());
  const auto pose_schema = w.addSchema("foxglove.PoseInFrame", "jsonschema", poseInFrameSchema());
  const auto scene_schema = w.addSchema("foxglove.SceneUpdate", "jsonschema", sceneUpdateSchema());
  const auto state_schema = w.addSchema("y6sim.State", "jsonschema", stateSchema(ts.columns));
  const auto log_schema = w.addSchema("foxglove.Log", "jsonschema", logSchema());
  const auto tf = w.addChannel(tf_schema, "/tf", "json");
  const auto vehicle_pose = w.addChannel(pose_schema, "/vehicle/pose", "json");
  const auto reference_pose = w.addChannel(pose_schema, "/reference/pose", "json");
  const auto reference_path = w.addChannel(scene_schema, "/reference/path", "json");
  const auto model = w.addChannel(scene_schema, "/vehicle/model", "json");
  const auto state = w.addChannel(state_schema, "/state", "json");
  const auto events = w.addChannel(log_schema, "/events", "json");

  // The airframe, drawn in base_link (FLU): an arm from the centre to each rotor hub, each rotor a
  // flat disc across its thrust axis.
  double arm = 0.0;
  for (const auto& r : vp.rotors) arm = std::max(arm, r.position_B_m.norm());
  if (arm <= 0.0) arm = 0.25;
  const double disc = 0.5 * arm;
  std::vector<Eigen::Vector3d> arm_points;
  for (const auto& r : vp.rotors) {
    arm_points.push_back(Eigen::Vector3d::Zero());
    arm_points.push_back(r.position_B_m);
  }
  const std::string arms = line(2, 3.0, arm_points, color(0.2, 0.2, 0.2, 1.0));
  const Eigen::Quaterniond x_to_z(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));  // an arrow points along +x
  const double hover_N = vp.mass_kg * vp.gravity_m_s2;

  std::vector<std::string> keys;  // `"column":` of /state, with the comma before all but the first
  for (std::size_t c = 0; c < ts.columns.size(); ++c) keys.push_back((c ? "," : "") + jsonString(ts.columns[c]) + ":");
  std::string msg;
  for (std::size_t k = 0; k < ts.rows.size(); ++k) {
    const std::vector<double>& row = ts.rows[k];
    const double time_s = std::max(0.0, row[t]);
    const auto ns = static_cast<std::uint64_t>(std::llround(time_s * 1e9));
    const Eigen::Vector3d p(row[px], row[px + 1], row[px + 2]);
    const Eigen::Vector3d p_ref(row[rx], row[rx + 1], row[rx + 2]);
    const double d = kPi / 180.0;
    const Eigen::Quaterniond q = Eigen::AngleAxisd(row[yaw] * d, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(row[pitch] * d, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(row[roll] * d, Eigen::Vector3d::UnitX());
    const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();

    msg = "{\"timestamp\":" + stamp(ns) + ",\"parent_frame_id\":\"world\",\"child_frame_id\":\"base_link\",\"translation\":" +
          vec3(p) + ",\"rotation\":" + quat(q) + "}";
    w.addMessage(tf, ns, ns, msg);
    msg = "{\"timestamp\":" + stamp(ns) + ",\"frame_id\":\"world\",\"pose\":" + pose(p, q) + "}";
    w.addMessage(vehicle_pose, ns, ns, msg);
    msg = "{\"timestamp\":" + stamp(ns) + ",\"frame_id\":\"world\",\"pose\":" + pose(p_ref, identity) + "}";
    w.addMessage(reference_pose, ns, ns, msg);
    if (k == 0) {
      msg = "{\"deletions\":[],\"entities\":[" +
            entity(ns, "world", "reference", "", "", line(0, 2.0, in.reference_path, color(0.1, 0.8, 0.2, 1.0))) + "]}";
      w.addMessage(reference_path, ns, ns, msg);
    }
    // Rotors coloured by speed: blue at omega_min, red at omega_max.
    std::string discs;
    for (std::size_t i = 0; i < vp.rotors.size(); ++i) {
      const Rotor& r = vp.rotors[i];
      const double span = r.omega_max_rad_s - r.omega_min_rad_s;
      const double f = span > 0 ? std::clamp((row[rotor_cols[i]] - r.omega_min_rad_s) / span, 0.0, 1.0) : 0.0;
      const Eigen::Quaterniond tilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), r.axis_B);
      discs += (i ? "," : "") + std::string("{\"pose\":") + pose(r.position_B_m, tilt) + ",\"size\":" +
               vec3(Eigen::Vector3d(disc, disc, 0.01)) + ",\"bottom_scale\":1,\"top_scale\":1,\"color\":" +
               color(f, 0.2, 1.0 - f, 0.8) + "}";
    }
    const double shaft = std::isfinite(row[thrust]) && hover_N > 0 ? arm * row[thrust] / hover_N : 0.0;
    const std::string thrust_arrow = "{\"pose\":" + pose(Eigen::Vector3d::Zero(), x_to_z) + ",\"shaft_length\":" +
                                     num(std::max(0.0, shaft)) + ",\"shaft_diameter\":" + num(0.04 * arm) +
                                     ",\"head_length\":" + num(0.2 * arm) + ",\"head_diameter\":" + num(0.1 * arm) +
                                     ",\"color\":" + color(1.0, 0.6, 0.0, 1.0) + "}";
    msg = "{\"deletions\":[],\"entities\":[" + entity(ns, "base_link", "airframe", thrust_arrow, discs, arms) + "]}";
    w.addMessage(model, ns, ns, msg);
    msg = "{";
    for (std::size_t c = 0; c < ts.columns.size(); ++c) {
      msg += keys[c];
      msg += num(row[c]);
    }
    msg += "}";
    w.addMessage(state, ns, ns, msg);
    if (k + 1 == ts.rows.size() && !in.end_status.empty()) {
      msg = "{\"timestamp\":" + stamp(ns) + ",\"level\":" + (in.end_ok ? "2" : "4") + ",\"message\":" +
            jsonString(in.end_status) + ",\"name\":\"y6sim\",\"file\":\"\",\"line\":0}";
      w.addMessage(events, ns, ns, msg);
    }
  }
  if (!in.metadata.empty()) w.addMetadata("y6sim", in.metadata);
  if (!in.config_text.empty()) w.addAttachment("config.txt", "text/plain", 0, in.config_text);
  return w.finish();
}

std::string runMcap(const Scenario& scenario, const RunRecord& record, const RunResult& run) {
  const Scenario drawn = scenarioForSeed(scenario, record.seed);
  const SimulationSetup setup = setupFor(drawn, record.controller, record.seed);
  FlightMcapInput in;
  in.series = &run.series;
  in.vehicle = &setup.vehicle;
  in.reference_path = setup.trajectory->pathPolyline(0.05);
  in.metadata = {{"scenario", record.scenario},
                 {"controller", record.controller},
                 {"seed", std::to_string(record.seed)},
                 {"version", Y6SIM_VERSION},
                 {"config_hash", record.config_hash}};
  in.config_text = scenario.canonical_config;
  in.end_ok = record.status == RunStatus::kCompleted;
  in.end_status = std::string(toString(record.status)) + " at t = " + formatNumber(record.end_time_s) + " s" +
                  (record.message.empty() ? "" : ": " + record.message);
  return flightMcap(in);
}

}  // namespace y6sim
