// A flight as an MCAP file (include/y6sim/study/flight_mcap.hpp, docs/replay.md "Topics").
#include "y6sim/study/flight_mcap.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "y6sim/model/number_format.hpp"
#include "y6sim/model/version.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/mcap_writer.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The CSV's significant digits (formatNumber's default).
constexpr int kDataDigits = 10;

/// A short text copied whole with a fixed length (no call per copy): a /state key, a number, a stamp.
template <std::size_t N>
struct FixedText {
  char text[N] = {};
  std::size_t size = 0;
};
using Text = FixedText<32>;

/// A std::string as Json's output (the text formatted once per file).
struct StringOut {
  std::string& s;
  char buf[32] = {};
  char* room(std::size_t n) {
    if (n > sizeof buf) throw std::logic_error("StringOut::room: more than 32 bytes");
    return buf;
  }
  void advance(char* end) { s.append(buf, static_cast<std::size_t>(end - buf)); }
  void append(const char* p, std::size_t n) { s.append(p, n); }
};

/// The value of number text [first, last) as writeSignificant writes it, what std::from_chars
/// reads: the digits as an integer below 2^53 and its power of ten (at most 22) are both exact
/// in a double, so their one product or quotient is the correctly rounded value; from_chars
/// otherwise (NaN for text that is not a number).
double readBack(const char* first, const char* last) {
  static constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* p = first;
  const bool negative = p < last && *p == '-';
  if (negative) ++p;
  std::uint64_t m = 0;
  int digits = 0, scale = 0;
  auto isDigit = [](char c) { return c >= '0' && c <= '9'; };
  for (; p < last && isDigit(*p); ++p, ++digits) m = 10 * m + static_cast<std::uint64_t>(*p - '0');
  if (p < last && *p == '.') {
    for (++p; p < last && isDigit(*p); ++p, ++digits, --scale) m = 10 * m + static_cast<std::uint64_t>(*p - '0');
  }
  if (p < last && *p == 'e' && last - p <= 5) {
    ++p;
    const bool down = p < last && *p == '-';
    if (p < last && (*p == '-' || *p == '+')) ++p;
    int x = 0;
    for (; p < last && isDigit(*p); ++p) x = 10 * x + (*p - '0');
    scale += down ? -x : x;
  }
  if (p == last && digits > 0 && digits <= 18 && m < (std::uint64_t{1} << 53) && scale >= -22 && scale <= 22) {
    const double v = scale >= 0 ? static_cast<double>(m) * kPow10[scale] : static_cast<double>(m) / kPow10[-scale];
    return negative ? -v : v;
  }
  double v = std::numeric_limits<double>::quiet_NaN();
  std::from_chars(first, last, v);
  return v;
}

/// JSON text written to `Out` (McapWriter::Data: a message's data straight into the open chunk,
/// no call per number or literal; StringOut: once-per-file text). Numbers: 10 significant digits
/// and -0 as 0, as the CSV's (formatNumber's default; writeSignificant, no locale), so that
/// /state has the CSV's text; NaN and infinities as null.
template <typename Out>
struct Json {
  Out& b;
  template <std::size_t N>
  Json& raw(const char (&s)[N]) { b.append(s, N - 1); return *this; }  // a literal: its length known
  Json& raw(const std::string& s) { b.append(s.data(), s.size()); return *this; }
  template <std::size_t N>
  Json& raw(const FixedText<N>& t) {
    b.advance(static_cast<char*>(std::memcpy(b.room(sizeof t.text), t.text, sizeof t.text)) + t.size);
    return *this;
  }
  Json& num(double x, int digits = kDataDigits) {
    if (!std::isfinite(x)) return raw("null");
    if (x == 0.0) return raw("0");
    b.advance(writeSignificant(b.room(32), x, digits));
    return *this;
  }
  Json& uint(std::uint64_t v) {
    char* p = b.room(24);
    b.advance(std::to_chars(p, p + 24, v).ptr);
    return *this;
  }
  Json& vec3(const Eigen::Vector3d& v, int digits = kDataDigits) {
    raw("{\"x\":").num(v.x(), digits).raw(",\"y\":").num(v.y(), digits).raw(",\"z\":").num(v.z(), digits);
    return raw("}");
  }
  Json& quat(const Eigen::Quaterniond& q, int digits = kDataDigits) {
    raw("{\"x\":").num(q.x(), digits).raw(",\"y\":").num(q.y(), digits).raw(",\"z\":").num(q.z(), digits);
    return raw(",\"w\":").num(q.w(), digits).raw("}");
  }
  Json& pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, int digits = kDataDigits) {
    raw("{\"position\":").vec3(p, digits).raw(",\"orientation\":").quat(q, digits);
    return raw("}");
  }
  Json& stamp(std::uint64_t ns) { return raw("{\"sec\":").uint(ns / 1000000000u).raw(",\"nsec\":").uint(ns % 1000000000u).raw("}"); }
  Json& color(double r, double g, double bl, double a) {
    raw("{\"r\":").num(r, 3).raw(",\"g\":").num(g, 3).raw(",\"b\":").num(bl, 3);
    return raw(",\"a\":").num(a, 3).raw("}");
  }
};

/// A number as Json::num writes it (kDataDigits), written into t in place: a copy of a text just
/// written would wait for its bytes (a load over several fresh stores is not forwarded from them).
void setDataText(Text& t, double x) {
  if (!std::isfinite(x)) {
    std::memcpy(t.text, "null", 4);
    t.size = 4;
  } else if (x == 0.0) {
    t.text[0] = '0';
    t.size = 1;
  } else {
    t.size = static_cast<std::size_t>(writeSignificant(t.text, x, kDataDigits) - t.text);
  }
}

/// Json::stamp's text.
FixedText<48> stampText(std::uint64_t ns) {
  FixedText<48> t;
  char* p = t.text;
  char* const end = t.text + sizeof t.text;
  std::memcpy(p, "{\"sec\":", 7);
  p = std::to_chars(p + 7, end, ns / 1000000000u).ptr;
  std::memcpy(p, ",\"nsec\":", 8);
  p = std::to_chars(p + 8, end, ns % 1000000000u).ptr;
  *p++ = '}';
  t.size = static_cast<std::size_t>(p - t.text);
  return t;
}

/// Geometry that is only drawn (the airframe, the reference line) has 6 significant digits.
constexpr int kDrawDigits = 6;

// JSON schemas with the field names of Foxglove's published schemas (docs/replay.md, "Schemas"),
// built with the project's JSON library once per file (the messages, written for every row, are
// formatted by hand: Json above).
using Schema = nlohmann::ordered_json;
/// {"type": type}
Schema typed(const char* type) { return {{"type", type}}; }
/// An object schema with these properties, and a title when given.
Schema object(Schema properties, const char* title = nullptr) {
  Schema s = Schema::object();
  if (title) s["title"] = title;
  s["type"] = "object";
  s["properties"] = std::move(properties);
  return s;
}
Schema arrayOf(Schema items) { return {{"type", "array"}, {"items", std::move(items)}}; }
Schema timeSchema() { return object({{"sec", typed("integer")}, {"nsec", typed("integer")}}); }
Schema vec3Schema() { return object({{"x", typed("number")}, {"y", typed("number")}, {"z", typed("number")}}); }
Schema quatSchema() {
  return object({{"x", typed("number")}, {"y", typed("number")}, {"z", typed("number")}, {"w", typed("number")}});
}
Schema colorSchema() {
  return object({{"r", typed("number")}, {"g", typed("number")}, {"b", typed("number")}, {"a", typed("number")}});
}
Schema poseSchema() { return object({{"position", vec3Schema()}, {"orientation", quatSchema()}}); }
std::string frameTransformSchema() {
  return object({{"timestamp", timeSchema()},
                 {"parent_frame_id", typed("string")},
                 {"child_frame_id", typed("string")},
                 {"translation", vec3Schema()},
                 {"rotation", quatSchema()}},
                "foxglove.FrameTransform")
      .dump();
}
std::string poseInFrameSchema() {
  return object({{"timestamp", timeSchema()}, {"frame_id", typed("string")}, {"pose", poseSchema()}}, "foxglove.PoseInFrame")
      .dump();
}
std::string sceneUpdateSchema() {
  const Schema line = object({{"type", typed("integer")},
                              {"pose", poseSchema()},
                              {"thickness", typed("number")},
                              {"scale_invariant", typed("boolean")},
                              {"points", arrayOf(vec3Schema())},
                              {"color", colorSchema()},
                              {"colors", arrayOf(colorSchema())},
                              {"indices", arrayOf(typed("integer"))}});
  const Schema cylinder = object({{"pose", poseSchema()},
                                  {"size", vec3Schema()},
                                  {"bottom_scale", typed("number")},
                                  {"top_scale", typed("number")},
                                  {"color", colorSchema()}});
  const Schema arrow = object({{"pose", poseSchema()},
                               {"shaft_length", typed("number")},
                               {"shaft_diameter", typed("number")},
                               {"head_length", typed("number")},
                               {"head_diameter", typed("number")},
                               {"color", colorSchema()}});
  const Schema any = arrayOf(typed("object"));
  const Schema entity = object({{"timestamp", timeSchema()},
                                {"frame_id", typed("string")},
                                {"id", typed("string")},
                                {"lifetime", timeSchema()},
                                {"frame_locked", typed("boolean")},
                                {"metadata", any},
                                {"arrows", arrayOf(arrow)},
                                {"cubes", any},
                                {"spheres", any},
                                {"cylinders", arrayOf(cylinder)},
                                {"lines", arrayOf(line)},
                                {"triangles", any},
                                {"texts", any},
                                {"models", any}});
  return object({{"deletions", any}, {"entities", arrayOf(entity)}}, "foxglove.SceneUpdate").dump();
}
std::string logSchema() {
  return object({{"timestamp", timeSchema()},
                 {"level", typed("integer")},
                 {"message", typed("string")},
                 {"name", typed("string")},
                 {"file", typed("string")},
                 {"line", typed("integer")}},
                "foxglove.Log")
      .dump();
}
/// The fields /state adds to the CSV's columns: the position error p - p_ref and its norm (m).
const char* const kErrorFields[4] = {"err_x", "err_y", "err_z", "err_norm"};

std::string stateSchema(const std::vector<std::string>& columns) {
  Schema properties = Schema::object();
  const Schema number_or_null = {{"type", {"number", "null"}}};
  for (const std::string& c : columns) properties[c] = number_or_null;
  for (const char* e : kErrorFields) properties[e] = number_or_null;
  return object(std::move(properties), "y6sim.State").dump();
}

/// A SceneEntity with every field Foxglove's schema requires, lifetime 0 (it stays until a
/// message replaces it by its id); `arrows`, `cylinders` and `lines` are the lists' contents.
void entity(Json<McapWriter::Data>& j, std::uint64_t ns, const char* frame, const char* id, const std::string& arrows,
            const std::string& cylinders, const std::string& lines) {
  j.raw("{\"timestamp\":").stamp(ns).raw(",\"frame_id\":\"").raw(std::string(frame)).raw("\",\"id\":\"").raw(std::string(id));
  j.raw("\",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":true,\"metadata\":[],\"arrows\":[").raw(arrows);
  j.raw("],\"cubes\":[],\"spheres\":[],\"cylinders\":[").raw(cylinders).raw("],\"lines\":[").raw(lines);
  j.raw("],\"triangles\":[],\"texts\":[],\"models\":[]}");
}
std::string line(int type, double thickness, const std::vector<Eigen::Vector3d>& points, double r, double g, double b) {
  std::string s;
  StringOut so{s};
  Json<StringOut> j{so};
  j.raw("{\"type\":").uint(static_cast<std::uint64_t>(type)).raw(",\"pose\":");
  j.pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()).raw(",\"thickness\":").num(thickness);
  j.raw(",\"scale_invariant\":true,\"points\":[");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i) j.raw(",");
    j.vec3(points[i], kDrawDigits);
  }
  j.raw("],\"color\":").color(r, g, b, 1.0).raw(",\"colors\":[],\"indices\":[]}");
  return s;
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
  for (const auto& row : ts.rows) {
    if (row.size() != ts.columns.size()) throw std::runtime_error("flightMcap: a row of the time series has the wrong width");
  }

  McapWriter w("", std::string("y6sim ") + Y6SIM_VERSION, in.chunk_bytes, in.zstd);
  const auto tf_schema = w.addSchema("foxglove.FrameTransform", "jsonschema", frameTransformSchema());
  const auto pose_schema = w.addSchema("foxglove.PoseInFrame", "jsonschema", poseInFrameSchema());
  const auto scene_schema = w.addSchema("foxglove.SceneUpdate", "jsonschema", sceneUpdateSchema());
  const auto state_schema = w.addSchema("y6sim.State", "jsonschema", stateSchema(ts.columns));
  const auto log_schema = w.addSchema("foxglove.Log", "jsonschema", logSchema());
  const auto tf = w.addChannel(tf_schema, "/tf", "json");
  const auto vehicle_pose = w.addChannel(pose_schema, "/vehicle/pose", "json");
  const auto reference_pose = w.addChannel(pose_schema, "/reference/pose", "json");
  const auto reference_path = w.addChannel(scene_schema, "/reference/path", "json");
  const auto airframe = w.addChannel(scene_schema, "/vehicle/airframe", "json");
  const auto model = w.addChannel(scene_schema, "/vehicle/model", "json");
  const auto state = w.addChannel(state_schema, "/state", "json");
  const auto events = w.addChannel(log_schema, "/events", "json");

  // The airframe, drawn in base_link (FLU): an arm from the centre to each rotor hub (once, on
  // /vehicle/airframe), each rotor a flat disc across its thrust axis (every row on
  // /vehicle/model, coloured by its speed). What does not change from row to row is formatted once.
  double arm = 0.0;
  for (const auto& r : vp.rotors) arm = std::max(arm, r.position_B_m.norm());
  if (arm <= 0.0) arm = 0.25;
  const double disc = 0.5 * arm;
  std::vector<Eigen::Vector3d> arm_points;
  for (const auto& r : vp.rotors) {
    arm_points.push_back(Eigen::Vector3d::Zero());
    arm_points.push_back(r.position_B_m);
  }
  const std::string arms = line(2, 3.0, arm_points, 0.2, 0.2, 0.2);
  std::vector<std::string> disc_head;  // a rotor's cylinder up to its colour's red
  for (const auto& r : vp.rotors) {
    std::string s;
    StringOut so{s};
    Json<StringOut> j{so};
    const Eigen::Quaterniond tilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), r.axis_B);
    j.raw("{\"pose\":").pose(r.position_B_m, tilt, kDrawDigits).raw(",\"size\":");
    j.vec3(Eigen::Vector3d(disc, disc, 0.01), kDrawDigits).raw(",\"bottom_scale\":1,\"top_scale\":1,\"color\":{\"r\":");
    disc_head.push_back(s);
  }
  const Eigen::Quaterniond x_to_z(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()));  // an arrow points along +x
  std::string arrow_head, arrow_tail;  // the thrust arrow around its shaft length
  {
    StringOut head_out{arrow_head}, tail_out{arrow_tail};
    Json<StringOut> j{head_out};
    j.raw("{\"pose\":").pose(Eigen::Vector3d::Zero(), x_to_z, kDrawDigits).raw(",\"shaft_length\":");
    Json<StringOut> k{tail_out};
    k.raw(",\"shaft_diameter\":").num(0.04 * arm, kDrawDigits).raw(",\"head_length\":").num(0.2 * arm, kDrawDigits);
    k.raw(",\"head_diameter\":").num(0.1 * arm, kDrawDigits).raw(",\"color\":").color(1.0, 0.6, 0.0, 1.0).raw("}");
  }
  const double hover_N = vp.mass_kg * vp.gravity_m_s2;

  std::vector<std::string> keys;  // `"column":` of /state, with the comma before all but the first
  for (std::size_t c = 0; c < ts.columns.size(); ++c) keys.push_back((c ? "," : "") + jsonString(ts.columns[c]) + ":");
  std::vector<Text> short_keys(keys.size());  // the same, copied with a fixed length where they fit
  bool keys_short = true;
  for (std::size_t c = 0; c < keys.size(); ++c) {
    keys_short = keys_short && keys[c].size() <= sizeof(Text::text);
    if (keys[c].size() > sizeof(Text::text)) continue;
    std::memcpy(short_keys[c].text, keys[c].data(), keys[c].size());
    short_keys[c].size = keys[c].size();
  }

  std::vector<FlightEvent> ev = in.events;
  std::stable_sort(ev.begin(), ev.end(), [](const FlightEvent& a, const FlightEvent& b) { return a.t_s < b.t_s; });
  std::size_t next_event = 0;
  auto nsOf = [](double time_s) { return static_cast<std::uint64_t>(std::llround(std::max(0.0, time_s) * 1e9)); };
  const double first_s = std::max(0.0, ts.rows.front()[t]), last_s = std::max(first_s, ts.rows.back()[t]);
  auto writeEvents = [&](double up_to_s, bool all) {
    for (; next_event < ev.size() && (all || ev[next_event].t_s <= up_to_s); ++next_event) {
      const FlightEvent& e = ev[next_event];
      const std::uint64_t ns = nsOf(std::clamp(e.t_s, first_s, last_s));
      Json<McapWriter::Data> j{w.beginMessage(events, ns, ns)};
      j.raw("{\"timestamp\":").stamp(ns).raw(",\"level\":").uint(static_cast<std::uint64_t>(std::clamp(e.level, 0, 5)));
      j.raw(",\"message\":").raw(jsonString(e.message)).raw(",\"name\":\"y6sim\",\"file\":\"\",\"line\":0}");
      w.endMessage();
    }
  };

  const std::string discs_sep = ",";
  std::size_t before_second_row = 0;
  // Each row's numbers at 10 digits, formatted in one pass before its messages are written (one
  // tight loop rather than a call between every piece of text): the columns (p and p_ref are in
  // /tf, /vehicle/pose, /reference/pose and /state), the error and the attitude. A value equal to
  // the row before's, to the bit (a fifth of them: GPS at its own rate, constant references),
  // keeps the row before's text.
  const std::size_t columns = ts.columns.size();
  std::vector<Text> text(columns), text_before(columns);
  std::vector<std::uint64_t> bits_before(columns);
  for (std::size_t k = 0; k < ts.rows.size(); ++k) {
    if (k == 1) before_second_row = w.bytesSoFar();
    const std::vector<double>& row = ts.rows[k];
    const std::uint64_t ns = nsOf(row[t]);
    const double d = kPi / 180.0;
    const Eigen::Quaterniond q = Eigen::AngleAxisd(row[yaw] * d, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(row[pitch] * d, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(row[roll] * d, Eigen::Vector3d::UnitX());
    writeEvents(std::max(0.0, row[t]), false);
    // The attitude (/tf, /vehicle/pose), formatted before the columns so that its text has
    // reached the cache when /tf copies it.
    Text qt[4];
    setDataText(qt[0], q.x());
    setDataText(qt[1], q.y());
    setDataText(qt[2], q.z());
    setDataText(qt[3], q.w());
    text.swap(text_before);
    for (std::size_t c = 0; c < columns; ++c) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &row[c], sizeof bits);
      if (k > 0 && bits == bits_before[c]) {
        text[c] = text_before[c];
      } else {
        setDataText(text[c], row[c]);
        bits_before[c] = bits;
      }
    }
    const Text* pt = &text[px];  // p
    const Text* rt = &text[rx];  // p_ref
    // The error from p and p_ref as written (the CSV's text, read back), so that a file exported
    // from the CSV has the same.
    double v[6];
    for (std::size_t i = 0; i < 3; ++i) {
      v[i] = readBack(pt[i].text, pt[i].text + pt[i].size);
      v[3 + i] = readBack(rt[i].text, rt[i].text + rt[i].size);
    }
    const Eigen::Vector3d err(v[0] - v[3], v[1] - v[4], v[2] - v[5]);
    Text et[4];
    setDataText(et[0], err.x());
    setDataText(et[1], err.y());
    setDataText(et[2], err.z());
    setDataText(et[3], err.norm());
    const FixedText<48> stamp_text = stampText(ns);  // the same in the row's four messages that have one
    auto vec3 = [](Json<McapWriter::Data>& j, const Text* xyz) {
      j.raw("{\"x\":").raw(xyz[0]).raw(",\"y\":").raw(xyz[1]).raw(",\"z\":").raw(xyz[2]).raw("}");
    };
    auto quat = [&qt](Json<McapWriter::Data>& j) {
      j.raw("{\"x\":").raw(qt[0]).raw(",\"y\":").raw(qt[1]).raw(",\"z\":").raw(qt[2]).raw(",\"w\":").raw(qt[3]).raw("}");
    };
    {
      Json<McapWriter::Data> j{w.beginMessage(tf, ns, ns)};
      j.raw("{\"timestamp\":").raw(stamp_text).raw(",\"parent_frame_id\":\"world\",\"child_frame_id\":\"base_link\",\"translation\":");
      vec3(j, pt);
      j.raw(",\"rotation\":");
      quat(j);
      j.raw("}");
      w.endMessage();
    }
    {
      Json<McapWriter::Data> j{w.beginMessage(vehicle_pose, ns, ns)};
      j.raw("{\"timestamp\":").raw(stamp_text).raw(",\"frame_id\":\"world\",\"pose\":{\"position\":");
      vec3(j, pt);
      j.raw(",\"orientation\":");
      quat(j);
      j.raw("}}");
      w.endMessage();
    }
    {
      Json<McapWriter::Data> j{w.beginMessage(reference_pose, ns, ns)};
      j.raw("{\"timestamp\":").raw(stamp_text).raw(",\"frame_id\":\"world\",\"pose\":{\"position\":");
      vec3(j, rt);
      j.raw(",\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}}}");
      w.endMessage();
    }
    if (k == 0) {
      {
        Json<McapWriter::Data> j{w.beginMessage(reference_path, ns, ns)};
        j.raw("{\"deletions\":[],\"entities\":[");
        entity(j, ns, "world", "reference", "", "", line(0, 2.0, in.reference_path, 0.1, 0.8, 0.2));
        j.raw("]}");
        w.endMessage();
      }
      Json<McapWriter::Data> j{w.beginMessage(airframe, ns, ns)};
      j.raw("{\"deletions\":[],\"entities\":[");
      entity(j, ns, "base_link", "airframe", "", "", arms);
      j.raw("]}");
      w.endMessage();
    }
    {
      // Rotors coloured by speed: blue at omega_min, red at omega_max; the thrust setpoint as an
      // arrow along z_B, its length the thrust over the hover thrust times the longest arm.
      Json<McapWriter::Data> j{w.beginMessage(model, ns, ns)};
      j.raw("{\"deletions\":[],\"entities\":[{\"timestamp\":").raw(stamp_text);
      j.raw(",\"frame_id\":\"base_link\",\"id\":\"rotors\",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":true,"
            "\"metadata\":[],\"arrows\":[");
      const double shaft = std::isfinite(row[thrust]) && hover_N > 0 ? arm * row[thrust] / hover_N : 0.0;
      j.raw(arrow_head).num(std::max(0.0, shaft), kDrawDigits).raw(arrow_tail);
      j.raw("],\"cubes\":[],\"spheres\":[],\"cylinders\":[");
      for (std::size_t i = 0; i < vp.rotors.size(); ++i) {
        const Rotor& r = vp.rotors[i];
        const double span = r.omega_max_rad_s - r.omega_min_rad_s;
        const double w_i = row[rotor_cols[i]];
        const double f = span > 0 && std::isfinite(w_i) ? std::clamp((w_i - r.omega_min_rad_s) / span, 0.0, 1.0) : 0.0;
        if (i) j.raw(discs_sep);
        j.raw(disc_head[i]).num(f, 3).raw(",\"g\":0.2,\"b\":").num(1.0 - f, 3).raw(",\"a\":0.8}}");
      }
      j.raw("],\"lines\":[],\"triangles\":[],\"texts\":[],\"models\":[]}]}");
      w.endMessage();
    }
    {
      Json<McapWriter::Data> j{w.beginMessage(state, ns, ns)};
      j.raw("{");
      for (std::size_t c = 0; c < columns; ++c) {
        if (keys_short) {
          j.raw(short_keys[c]);
        } else {
          j.raw(keys[c]);
        }
        j.raw(text[c]);
      }
      j.raw(",\"err_x\":").raw(et[0]).raw(",\"err_y\":").raw(et[1]).raw(",\"err_z\":").raw(et[2]).raw(",\"err_norm\":").raw(et[3]);
      j.raw("}");
      w.endMessage();
    }
    if (k == 1) {  // the whole file's size from the second row's share (one buffer, no regrowth)
      const double per_row = static_cast<double>(w.bytesSoFar() - before_second_row) + 48.0;  // + its message indexes
      w.reserve(w.bytesSoFar() + static_cast<std::size_t>(1.05 * per_row * static_cast<double>(ts.rows.size())) + (1u << 16));
    }
  }
  writeEvents(last_s, true);
  if (!in.metadata.empty()) w.addMetadata("y6sim", in.metadata);
  if (!in.config_text.empty()) w.addAttachment("config.txt", "text/plain", 0, in.config_text);
  if (!in.scenario_yaml.empty()) w.addAttachment("scenario.yaml", "application/yaml", 0, in.scenario_yaml);
  return w.finish();
}

std::vector<FlightEvent> runEvents(const RunRecord& record) {
  std::vector<FlightEvent> ev;  // what happened before the end; the status last
  const double end = record.end_time_s;
  for (std::size_t i = 0; i < record.segments.size(); ++i) {
    const TrajectorySegment& s = record.segments[i];
    if (s.t_start_s > end) break;
    ev.push_back({s.t_start_s, 2, "segment " + s.name + " starts (" + formatNumber(s.t_start_s) + " s to " +
                                      formatNumber(s.t_end_s) + " s)"});
    const bool next_starts_here = i + 1 < record.segments.size() && record.segments[i + 1].t_start_s == s.t_end_s;
    if (!next_starts_here && s.t_end_s <= end) ev.push_back({s.t_end_s, 2, "segment " + s.name + " ends"});
  }
  for (const FaultSpec& f : record.fault_specs) {
    if (f.start_s > end) continue;
    ev.push_back({f.start_s, 3, f.name + " starts: " + (f.description.empty() ? f.target + " " + f.mode : f.description)});
    if (std::isfinite(f.end_s) && f.end_s <= end) ev.push_back({f.end_s, 2, f.name + " ends: " + f.target + " " + f.mode});
  }
  std::stable_sort(ev.begin(), ev.end(), [](const FlightEvent& a, const FlightEvent& b) { return a.t_s < b.t_s; });
  ev.push_back({end, record.status == RunStatus::kCompleted ? 2 : 4,
                std::string(toString(record.status)) + " at t = " + formatNumber(end) + " s" +
                    (record.message.empty() ? "" : ": " + record.message)});
  return ev;
}

std::string runMcap(const Scenario& scenario, const RunRecord& record, const RunResult& run, bool zstd) {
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
  in.scenario_yaml = snapshotYaml(scenario);
  in.events = runEvents(record);
  in.zstd = zstd;
  return flightMcap(in);
}

}  // namespace y6sim
