// lissajous: p(theta) = c + A sin(2 pi f theta + phi) per axis (figure-8s, lemniscates, circles),
// with an optional smooth ramp of the rate d theta / dt from 0 to 1 and back, so that it can start
// and end at rest (docs/trajectories.md, "lissajous").
#include <algorithm>
#include <cmath>

#include "scenario/trajectories/kind.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/model/units.hpp"
#include "y6sim/scenario/min_snap.hpp"

namespace y6sim {
namespace {

struct LissajousParams {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  ///< c (m)
  Eigen::Vector3d amplitude_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();  ///< 2 pi f per axis
  Eigen::Vector3d phase_rad = Eigen::Vector3d::Zero();
  double duration_s = 0.0;  ///< D: theta runs from 0 to D
  double ramp_s = 0.0;      ///< R: the rate ramps over R at each end; the element lasts D + R
  bool tangent_yaw = false;
};

/// s(x) = 10 x^3 - 15 x^4 + 6 x^5 rises from 0 to 1 with zero slope and curvature at both ends;
/// S is its integral, s1 and s2 its derivatives.
double smoothS(double x) { return x * x * x * x * (2.5 - 3.0 * x + x * x); }
double smooth0(double x) { return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x); }
double smooth1(double x) { return 30.0 * x * x * (1.0 - 2.0 * x + x * x); }
double smooth2(double x) { return 60.0 * x - 180.0 * x * x + 120.0 * x * x * x; }

class LissajousCurve final : public TrajectoryCurve {
 public:
  explicit LissajousCurve(const LissajousParams& p) : p_(p) {}
  double duration_s() const override { return p_.duration_s + p_.ramp_s; }
  std::vector<double> breaks_s() const override {
    // Pieces of about a tenth of the fastest period, so the polyline follows the bends.
    const double w = std::max(p_.omega_rad_s.maxCoeff(), 1e-9);
    const double n = std::min(1e5, std::max(1.0, std::ceil(duration_s() / (0.1 * 2.0 * M_PI / w))));
    std::vector<double> b;
    for (double k = 0; k <= n; ++k) b.push_back(duration_s() * k / n);
    return b;
  }
  ReferenceSample at(double tau) const override {
    const double t = std::clamp(tau, 0.0, duration_s());
    // theta and its derivatives (file comment): ramp up, cruise at rate 1, ramp down.
    const double D = p_.duration_s, R = p_.ramp_s;
    double th = t, th1 = 1.0, th2 = 0.0, th3 = 0.0;
    if (R > 0.0 && t < R) {
      const double x = t / R;
      th = R * smoothS(x), th1 = smooth0(x), th2 = smooth1(x) / R, th3 = smooth2(x) / (R * R);
    } else if (R > 0.0 && t > D) {
      const double x = (D + R - t) / R;
      th = D - R * smoothS(x), th1 = smooth0(x), th2 = -smooth1(x) / R, th3 = smooth2(x) / (R * R);
    } else if (R > 0.0) {
      th = 0.5 * R + (t - R);
    }
    ReferenceSample r;
    for (int i = 0; i < 3; ++i) {
      const double w = p_.omega_rad_s[i], A = p_.amplitude_m[i];
      const double s = std::sin(w * th + p_.phase_rad[i]), c = std::cos(w * th + p_.phase_rad[i]);
      const double d1 = A * w * c, d2 = -A * w * w * s, d3 = -A * w * w * w * c;
      r.p_W[i] = p_.centre_W[i] + A * s;
      r.v_W[i] = d1 * th1;
      r.a_W[i] = d2 * th1 * th1 + d1 * th2;
      r.j_W[i] = d3 * th1 * th1 * th1 + 3.0 * d2 * th1 * th2 + d1 * th3;
    }
    if (p_.tangent_yaw) {
      // At rest (the ends of a ramp) the heading of the motion just after / before.
      ReferenceSample probe = r;
      if (r.v_W.head<2>().norm() <= kTangentMinSpeed_m_s) {
        for (int i = 0; i < 3; ++i) probe.v_W[i] = p_.amplitude_m[i] * p_.omega_rad_s[i] * std::cos(p_.omega_rad_s[i] * th + p_.phase_rad[i]);
      }
      r.yaw_rad = tangentYaw(probe, 0.0);
    }
    return r;
  }

 private:
  LissajousParams p_;
};

void readLissajous(ConfigMap& m, const KindReadContext& ctx, TrajectoryElement& e) {
  LissajousParams p;
  const std::optional<Eigen::Vector3d> centre = readStartPoint(m, "centre_m", ctx);
  if (centre) p.centre_W = *centre;
  p.amplitude_m = m.vec3("amplitude_m");
  p.omega_rad_s = 2.0 * M_PI * m.vec3NonNegative("frequency_hz");
  p.phase_rad = kDegToRad * m.vec3("phase_deg", Eigen::Vector3d::Zero());
  p.duration_s = m.positive("duration_s");
  p.ramp_s = m.nonNegative("ramp_s", 0.0);
  if (p.ramp_s > p.duration_s) m.fail("ramp_s", "must not exceed duration_s (" + numberText(p.duration_s) + " s)", numberText(p.ramp_s));
  p.tangent_yaw = m.choice("yaw", {"fixed", "tangent"}, "fixed") == "tangent";
  CurveSpec c;
  c.kind = "lissajous";
  c.start_key = "centre_m";
  c.relative = !centre;
  c.own_yaw = p.tangent_yaw;
  c.curve = std::make_shared<LissajousCurve>(p);
  e.spec = c;
}

}  // namespace

namespace registered_trajectories {
const TrajectoryKindSpec& lissajous() {
  static const TrajectoryKindSpec spec = [] {
    TrajectoryKindSpec s;
    s.name = "lissajous";
    s.summary = "c + A sin(2 pi f t + phi) per axis (figure-8, lemniscate), optional rest-to-rest ramps";
    s.order = 90;
    s.read = readLissajous;
    return s;
  }();
  return spec;
}
}  // namespace registered_trajectories
}  // namespace y6sim
