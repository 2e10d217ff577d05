// line: a straight leg from the start (or the previous end) to a point (docs/trajectories.md, "line").
#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"

namespace y6sim {
namespace registered_trajectories {
const TrajectoryKindSpec& line() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "line";
    s.summary = "a straight leg at a cruise speed";
    s.order = 20;
    s.variant_index = 1;
    s.read = [](ConfigMap& m, const KindReadContext& ctx, TrajectoryElement& e) {
      LineSpec l;
      l.from_W = readStartPoint(m, "from_m", ctx);
      l.to_W = m.vec3("to_m");
      l.speed_m_s = m.positive("speed_m_s");
      e.spec = l;
    };
    s.add = [](SequenceBuilder& b, const TrajectoryElement& e) {
      const LineSpec& l = std::get<LineSpec>(e.spec);
      const Eigen::Vector3d a = b.start(l.from_W, "from_m");
      b.requirePoint(l.to_W, "to_m");
      if ((l.to_W - a).norm() <= kTrajectoryJoinTolerance_m) {
        b.fail("to_m", "line has zero length: it ends where it starts", pointText(l.to_W));
      }
      b.requirePositive(l.speed_m_s, "speed_m_s");
      b.addLine(a, l.to_W, l.speed_m_s, "line '" + b.name() + "'");
    };
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
