// polyline: straight legs through waypoints, a speed per leg, corners sharp or blended
// (docs/trajectories.md, "polyline").
#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"

namespace y6sim {
namespace registered_trajectories {
const TrajectoryKindSpec& polyline() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "polyline";
    s.summary = "straight legs through waypoints, a cruise speed per leg";
    s.order = 30;
    s.variant_index = 2;
    s.read = [](ConfigMap& m, const KindReadContext&, TrajectoryElement& e) {
      PolylineSpec p;
      p.waypoints_W = readPoints(m, "waypoints_m", 2);
      if (m.has("speed_m_s") && m.has("leg_speeds_m_s")) {
        m.fail("leg_speeds_m_s", "give either speed_m_s (all legs) or leg_speeds_m_s (one per leg), not both");
      }
      if (m.has("speed_m_s")) {
        p.leg_speeds_m_s = {m.positive("speed_m_s")};
      } else {
        p.leg_speeds_m_s = m.numbers("leg_speeds_m_s", 1);
        const YAML::Node list = m.node("leg_speeds_m_s");
        const std::size_t legs = p.waypoints_W.size() - 1;
        if (p.leg_speeds_m_s.size() != legs && p.leg_speeds_m_s.size() != 1) {
          m.failAt(list, "leg_speeds_m_s",
                   "expected " + std::to_string(legs) + " speeds (one per leg) or 1 (all legs)", describeNode(list));
        }
        for (std::size_t i = 0; i < p.leg_speeds_m_s.size(); ++i) {
          if (!(p.leg_speeds_m_s[i] > 0.0)) {
            m.failAt(list[i], "leg_speeds_m_s[" + std::to_string(i) + "]", "must be positive", describeNode(list[i]));
          }
        }
      }
      p.blend_radius_m = m.nonNegative("blend_radius_m", 0.0);
      e.spec = p;
    };
    s.add = [](SequenceBuilder& b, const TrajectoryElement& e) {
      const PolylineSpec& p = std::get<PolylineSpec>(e.spec);
      if (p.waypoints_W.size() < 2) {
        b.fail("waypoints_m", "expected at least 2 waypoints", "a list of " + std::to_string(p.waypoints_W.size()));
      }
      b.start(p.waypoints_W.front(), "waypoints_m");
      b.addPolyline(p.waypoints_W, p.leg_speeds_m_s, "polyline", "waypoints_m", "leg_speeds_m_s", p.blend_radius_m);
    };
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
