// circle: a horizontal circle at the centre's altitude, one arc leg (docs/trajectories.md, "circle").
#include <cmath>

#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace registered_trajectories {
const TrajectoryKindSpec& circle() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "circle";
    s.summary = "a horizontal circle: centre, radius, speed, turns";
    s.order = 50;
    s.variant_index = 4;
    s.read = [](ConfigMap& m, const KindReadContext& ctx, TrajectoryElement& e) {
      CircleSpec c;
      c.centre_W = readStartPoint(m, "centre_m", ctx);
      c.radius_m = m.positive("radius_m");
      c.speed_m_s = m.positive("speed_m_s");
      c.turns = m.positive("turns");
      c.start_angle_rad = kDegToRad * m.number("start_angle_deg", 0.0);
      c.clockwise = m.choice("direction", {"ccw", "cw"}, "ccw") == "cw";
      e.spec = c;
    };
    s.add = [](SequenceBuilder& b, const TrajectoryElement& e) {
      const CircleSpec& c = std::get<CircleSpec>(e.spec);
      b.requirePositive(c.radius_m, "radius_m");
      b.requirePositive(c.speed_m_s, "speed_m_s");
      b.requirePositive(c.turns, "turns");
      if (!std::isfinite(c.start_angle_rad)) b.fail("start_angle_deg", "must be a finite number", numberText(c.start_angle_rad));
      const Eigen::Vector3d radial(std::cos(c.start_angle_rad), std::sin(c.start_angle_rad), 0.0);
      LegGeometry g;
      g.arc = true;
      if (c.centre_W) {
        b.requirePoint(*c.centre_W, "centre_m");
        const Eigen::Vector3d p0 = *c.centre_W + c.radius_m * radial;
        if (b.cursor() && (p0 - *b.cursor()).norm() > kTrajectoryJoinTolerance_m) {
          b.fail("centre_m",
                 "circle '" + b.name() + "' must start where the previous element ends, " + pointText(*b.cursor()) +
                     " (its start is centre + r (cos a0, sin a0, 0))",
                 "start " + pointText(p0));
        }
        g.centre_W = *c.centre_W;
      } else {
        g.centre_W = b.start(std::nullopt, "centre_m") - c.radius_m * radial;
      }
      g.radius_m = c.radius_m;
      g.theta0_rad = c.start_angle_rad;
      g.sense = c.clockwise ? -1.0 : 1.0;
      g.length_m = 2.0 * M_PI * c.radius_m * c.turns;
      b.addLeg(g, c.speed_m_s, "circle '" + b.name() + "'");
    };
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
