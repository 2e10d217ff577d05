// zigzag: a polyline along +x whose corners alternate between two edges in y
// (docs/trajectories.md, "zigzag").
#include <cmath>

#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"

namespace y6sim {
namespace registered_trajectories {
const TrajectoryKindSpec& zigzag() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "zigzag";
    s.summary = "a polyline along +x, corners alternating between y = c - A and c + A";
    s.order = 40;
    s.variant_index = 3;
    s.read = [](ConfigMap& m, const KindReadContext& ctx, TrajectoryElement& e) {
      ZigzagSpec z;
      z.start_W = readStartPoint(m, "start_m", ctx);
      z.length_m = m.positive("length_m");
      z.amplitude_m = m.positive("amplitude_m");
      if (m.has("centre_y_m")) z.centre_y_m = m.number("centre_y_m");
      z.legs = m.integer("legs", 1, 10000);
      z.speed_m_s = m.positive("speed_m_s");
      z.blend_radius_m = m.nonNegative("blend_radius_m", 0.0);
      e.spec = z;
    };
    s.add = [](SequenceBuilder& b, const TrajectoryElement& e) {
      const ZigzagSpec& z = std::get<ZigzagSpec>(e.spec);
      const Eigen::Vector3d p0 = b.start(z.start_W, "start_m");
      b.requirePositive(z.length_m, "length_m");
      b.requirePositive(z.amplitude_m, "amplitude_m");
      if (z.legs < 1) b.fail("legs", "must be at least 1", std::to_string(z.legs));
      const double c = z.centre_y_m.value_or(p0.y() + z.amplitude_m);
      if (!std::isfinite(c)) b.fail("centre_y_m", "must be a finite number", numberText(c));
      double edge = 0.0;  // +1: the start is on the high edge, -1: on the low edge
      if (std::abs(p0.y() - (c - z.amplitude_m)) <= kTrajectoryJoinTolerance_m) {
        edge = -1.0;
      } else if (std::abs(p0.y() - (c + z.amplitude_m)) <= kTrajectoryJoinTolerance_m) {
        edge = 1.0;
      } else {
        b.fail(z.centre_y_m ? "centre_y_m" : "start_m",
               "the start y must be on an edge of the zig-zag (y = " + numberText(c - z.amplitude_m) + " or " +
                   numberText(c + z.amplitude_m) + ")",
               "y = " + numberText(p0.y()));
      }
      std::vector<Eigen::Vector3d> w{p0};
      for (int k = 1; k <= z.legs; ++k) {
        const double sign = (k % 2 == 1) ? -edge : edge;
        w.emplace_back(p0.x() + z.length_m * k / z.legs, c + sign * z.amplitude_m, p0.z());
      }
      b.addPolyline(w, {z.speed_m_s}, "zigzag", "start_m", "speed_m_s", z.blend_radius_m);
    };
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
