// hover: hold a point for a duration (docs/trajectories.md, "hover").
#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"

namespace y6sim {
namespace registered_trajectories {
const TrajectoryKindSpec& hover() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "hover";
    s.summary = "hold a point for a duration";
    s.order = 10;
    s.variant_index = 0;
    s.read = [](ConfigMap& m, const KindReadContext& ctx, TrajectoryElement& e) {
      HoverSpec h;
      h.point_W = readStartPoint(m, "point_m", ctx);
      // A standalone hover needs a duration; inside a sequence 0 s is a stop between two legs.
      h.duration_s = ctx.in_sequence ? m.nonNegative("duration_s") : m.positive("duration_s");
      e.spec = h;
    };
    s.add = [](SequenceBuilder& b, const TrajectoryElement& e) {
      const HoverSpec& h = std::get<HoverSpec>(e.spec);
      const Eigen::Vector3d p = b.start(h.point_W, "point_m");
      if (!(h.duration_s >= 0.0) || !std::isfinite(h.duration_s)) {
        b.fail("duration_s", "must not be negative", numberText(h.duration_s));
      }
      b.addHold(p, h.duration_s);
    };
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
