// Airframes from a rotor table: every preset's hover trim, geometry and symmetry, quad_x's
// effectiveness matrix against the analytic one, rank-deficient and malformed tables refused, a
// tilted-rotor table hovering, the generic mixer on the Y6 against the closed-form allocation of
// the paper's eq. (1)-(2), every built-in controller flying the paper circle on every preset, and
// the vehicles and scenarios of scenarios/airframes/ (each validates, each vehicle hovers well
// inside its limits).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_helpers.hpp"
#include "y6sim/model/airframe.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/random.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"

namespace y6sim {
namespace {

/// The default Y6's body, rotor constants and motors on the airframe `preset` (arm 0.28 m,
/// lower-rotor efficiency 0.75 where there are coaxial pairs).
VehicleParams presetVehicle(const AirframePreset& preset) {
  VehicleParams p = test::defaultVehicle();
  Rotor shared = p.rotors[0];
  p.airframe = preset.name;
  p.rotors = expandAirframe(preset, 0.28, 0.75, shared);
  return p;
}

StateVector derivativeOf(const VehicleParams& p, const StateVector& x, const RotorArray& cmd) {
  StateVector xdot(x.size());
  stateDerivative(p, makeGeometry(p), x.data(), cmd, Eigen::Vector3d::Zero(), xdot.data());
  return xdot;
}

class EveryPreset : public ::testing::TestWithParam<std::string> {
 protected:
  const AirframePreset& preset() const { return *findAirframePreset(GetParam()); }
};

TEST_P(EveryPreset, TrimHoldsHoverTo1e12) {
  // Given the preset level at rest with rotors at the computed trim speeds, at several headings
  const VehicleParams p = presetVehicle(preset());
  const RotorArray trim = trimRotorSpeeds(p);
  for (double yaw_deg : {0.0, 37.0, -120.0}) {
    const StateVector x = hoverState(p, Eigen::Vector3d(1, 2, 10), yaw_deg * M_PI / 180.0);
    const StateVector xdot = derivativeOf(p, x, trim);
    // Then linear and angular accelerations, motor and attitude rates vanish
    EXPECT_LT(xdot.segment<3>(sx::kV).norm(), 1e-12) << GetParam() << " yaw " << yaw_deg;
    EXPECT_LT(xdot.segment<3>(sx::kOmega).norm(), 1e-12) << GetParam() << " yaw " << yaw_deg;
    EXPECT_LT(xdot.segment(sx::kRotor, p.rotorCount()).norm(), 1e-12) << GetParam();
    EXPECT_LT(xdot.segment<4>(sx::kQ).norm(), 1e-14) << GetParam();
  }
  // And every rotor turns between its limits
  for (int i = 0; i < p.rotorCount(); ++i) {
    EXPECT_GT(trim[i], p.rotors[i].omega_min_rad_s) << GetParam() << " rotor " << i + 1;
    EXPECT_LT(trim[i], p.rotors[i].omega_max_rad_s) << GetParam() << " rotor " << i + 1;
  }
}

TEST_P(EveryPreset, EveryRotorsYawTorqueHasTheSignOfItsDirection) {
  // A clockwise rotor (seen from above) turns the body counter-clockwise: +tau_z, and the other
  // way round; alone, at any speed.
  const VehicleParams p = presetVehicle(preset());
  const Mixer mixer(p);
  for (int i = 0; i < p.rotorCount(); ++i) {
    RotorArray w = RotorArray::Zero(p.rotorCount());
    w[i] = 700.0;
    const double tau_z = mixer.forward(w).torque_B.z();
    EXPECT_GT(tau_z * p.rotors[i].spin, 0.0) << GetParam() << " rotor " << i + 1;
    const double expected = p.rotors[i].spin * p.rotors[i].efficiency * p.rotors[i].k_tau * 700.0 * 700.0;
    EXPECT_NEAR(tau_z, expected, 1e-15) << GetParam() << " rotor " << i + 1;
  }
  // And the spins balance: the sum of s_i over the rotors is zero.
  double spins = 0.0;
  for (const Rotor& r : p.rotors) spins += r.spin;
  EXPECT_EQ(spins, 0.0) << GetParam();
}

/// The rotor of `p` at `position` with efficiency `eta` and spin `spin`, or -1.
int rotorAt(const VehicleParams& p, const Eigen::Vector3d& position, double eta, double spin) {
  for (int j = 0; j < p.rotorCount(); ++j) {
    const Rotor& r = p.rotors[j];
    if ((r.position_B_m - position).norm() < 1e-12 && r.efficiency == eta && r.spin == spin) return j;
  }
  return -1;
}

TEST_P(EveryPreset, IsRotationallySymmetric) {
  // Rotating the table about z_B by 360 deg / k, k the number of arms whose rotor turns as the
  // first arm's (Y6: 3, 120 deg; quad: 2, 180 deg; hex: 3; octo: 4; X8: 2), gives the same
  // table: the same rotors at the same points with the same spins and efficiencies.
  const VehicleParams p = presetVehicle(preset());
  int k = 0;
  for (const PresetArm& a : preset().arms) k += a.spin == preset().arms[0].spin ? 1 : 0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.0 * M_PI / k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<int> image;
  for (const Rotor& r : p.rotors) {
    const int j = rotorAt(p, R * r.position_B_m, r.efficiency, r.spin);
    ASSERT_GE(j, 0) << GetParam() << ": no rotor at the image of " << r.position_B_m.transpose();
    image.push_back(j);
  }
  std::sort(image.begin(), image.end());
  EXPECT_EQ(std::unique(image.begin(), image.end()), image.end()) << GetParam() << ": the image is not a permutation";
}

TEST_P(EveryPreset, IsMirrorSymmetric) {
  // A vertical mirror plane through the centre (the body x-z plane for X layouts, the Y6 and the
  // X8; the diagonal between two arms for + layouts, whose nose rotor a mirror would reverse) maps
  // each rotor to the rotor at the mirrored point with the same efficiency and, without coaxial
  // pairs, the opposite spin (a mirror turns clockwise into counter-clockwise). Speeds carried
  // along that map give the same thrust and the mirrored torque: tau' = -M tau (a torque is a
  // pseudovector), the yaw torque flipping too where the spins are reversed.
  const VehicleParams p = presetVehicle(preset());
  const Mixer mixer(p);
  const int n = p.rotorCount();
  const double half_gap = M_PI / static_cast<double>(preset().arms.size());
  std::vector<int> mirror;
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  double used_theta = -1.0;
  bool reversed = true;
  for (const bool reverse : {true, false}) {
    // Same spins only as a fallback for coaxial presets: the Y6's upper rotors all turn
    // clockwise, so its mirror image is another vehicle (it is chiral); thrust, roll and pitch
    // still mirror, the yaw torque does not.
    if (!reverse && !preset().coaxial) break;
    for (const double theta : {0.0, half_gap}) {
      const Eigen::Vector3d u(std::cos(theta), std::sin(theta), 0.0);
      M = 2.0 * u * u.transpose() - Eigen::Matrix3d::Identity();
      M(2, 2) = 1.0;
      mirror.assign(n, -1);
      bool found = true;
      for (int i = 0; i < n && found; ++i) {
        const Rotor& r = p.rotors[i];
        mirror[i] = rotorAt(p, M * r.position_B_m, r.efficiency, reverse ? -r.spin : r.spin);
        found = mirror[i] >= 0;
      }
      used_theta = theta;
      reversed = reverse;
      if (found) break;
      mirror.clear();
    }
    if (!mirror.empty()) break;
  }
  ASSERT_FALSE(mirror.empty()) << GetParam() << ": no mirror plane found";
  const bool plus = GetParam().find("plus") != std::string::npos;
  EXPECT_EQ(used_theta, plus ? half_gap : 0.0) << GetParam();  // the x-z plane unless a + layout
  EXPECT_EQ(reversed, GetParam() != "y6") << GetParam();        // only the Y6 is chiral
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    RotorArray w(n), m(n);
    for (int i = 0; i < n; ++i) w[i] = rng.uniform(200.0, 1000.0);
    for (int i = 0; i < n; ++i) m[mirror[i]] = w[i];
    const Wrench a = mixer.forward(w), b = mixer.forward(m);
    const Eigen::Vector3d mirrored = -M * a.torque_B;
    EXPECT_NEAR(a.thrust_N, b.thrust_N, 1e-12) << GetParam();
    EXPECT_NEAR(b.torque_B.x(), mirrored.x(), 1e-12) << GetParam();
    EXPECT_NEAR(b.torque_B.y(), mirrored.y(), 1e-12) << GetParam();
    if (reversed) {
      EXPECT_NEAR(b.torque_B.z(), mirrored.z(), 1e-14) << GetParam();
    }
  }
}

TEST_P(EveryPreset, MixerReproducesAnUnsaturatedWrenchAndReportsSaturation) {
  const VehicleParams p = presetVehicle(preset());
  const Mixer mixer(p);
  Wrench w;
  w.thrust_N = p.mass_kg * p.gravity_m_s2 * 1.1;
  w.torque_B = 0.1 * mixer.maxTorque().cwiseProduct(Eigen::Vector3d(0.5, -0.7, 0.9));
  const MixerOutput out = mixer.allocate(w);
  EXPECT_FALSE(out.saturated()) << GetParam();
  EXPECT_NEAR(out.achieved.thrust_N, w.thrust_N, 1e-9) << GetParam();
  EXPECT_LT((out.achieved.torque_B - w.torque_B).norm(), 1e-10) << GetParam();
  // A yaw torque beyond the authority is given up first: thrust and roll/pitch are kept.
  Wrench big = w;
  big.torque_B.z() = 3.0 * mixer.maxTorque().z();
  const MixerOutput sat = mixer.allocate(big);
  EXPECT_TRUE(sat.yaw_saturated) << GetParam();
  EXPECT_FALSE(sat.thrust_saturated || sat.roll_pitch_saturated) << GetParam();
  EXPECT_NEAR(sat.achieved.thrust_N, w.thrust_N, 1e-9) << GetParam();
  EXPECT_NEAR(sat.achieved.torque_B.x(), w.torque_B.x(), 1e-9) << GetParam();
  EXPECT_GT(sat.achieved.torque_B.z(), w.torque_B.z()) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Airframes, EveryPreset,
                         ::testing::Values("y6", "quad_x", "quad_plus", "hex_x", "hex_plus", "octo_x", "x8"));

TEST(Airframes, EveryPresetIsTested) {
  // The list above is the registry's: a preset added there must be added to the tests.
  std::vector<std::string> names;
  for (const AirframePreset& a : airframePresets()) names.push_back(a.name);
  EXPECT_EQ(names, (std::vector<std::string>{"y6", "quad_x", "quad_plus", "hex_x", "hex_plus", "octo_x", "x8"}));
}

TEST(Airframes, QuadXEffectivenessMatrixIsTheAnalyticOne) {
  // PX4's quad X: 1 front right ccw, 2 rear left ccw, 3 front left cw, 4 rear right cw, at
  // (+-a, +-a) with a = l / sqrt(2). Per newton: thrust 1, tau_x = y, tau_y = -x, tau_z = s c.
  const VehicleParams p = presetVehicle(*findAirframePreset("quad_x"));
  const double a = 0.28 / std::sqrt(2.0), c = p.rotors[0].k_tau / p.rotors[0].k_f;
  Eigen::Matrix4d expected;
  expected << 1, 1, 1, 1,    //
      -a, a, a, -a,          //
      -a, a, -a, a,          //
      -c, -c, c, c;
  const Mixer mixer(p);
  EXPECT_LT((Eigen::Matrix4d(mixer.effectiveness()) - expected).cwiseAbs().maxCoeff(), 1e-15)
      << Eigen::Matrix4d(mixer.effectiveness());
  // Its inverse: B B^T = diag(4, 4a^2, 4a^2, 4c^2), so P = B^T diag(1/4, 1/(4a^2), 1/(4a^2), 1/(4c^2)).
  const Eigen::Matrix4d P_expected =
      expected.transpose() * Eigen::Vector4d(0.25, 0.25 / (a * a), 0.25 / (a * a), 0.25 / (c * c)).asDiagonal();
  EXPECT_LT((Eigen::Matrix4d(mixer.allocation()) - P_expected).cwiseAbs().maxCoeff(), 1e-9);
  // And the hover speed is sqrt(m g / (4 K_F)) on every rotor.
  const RotorArray trim = trimRotorSpeeds(p);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(trim[i], std::sqrt(p.mass_kg * p.gravity_m_s2 / (4.0 * p.rotors[0].k_f)), 1e-9);
}

/// The closed-form Y6 allocation of the paper's eq. (1)-(2), as the mixer before the rotor table
/// computed it (docs/models.md, "Mixer"): arm forces from thrust, roll and pitch, the yaw torque
/// as an equal upper-lower difference d on every arm, the same saturation order.
RotorArray y6ClosedForm(const VehicleParams& p, const Wrench& w, bool flags[3]) {
  const double l = 0.28, s = std::sqrt(3.0) / 2.0 * l, kf = p.rotors[0].k_f, eta = p.rotors[1].efficiency;
  const double w_min2 = p.rotors[0].omega_min_rad_s * p.rotors[0].omega_min_rad_s;
  const double w_max2 = p.rotors[0].omega_max_rad_s * p.rotors[0].omega_max_rad_s;
  const double c = p.rotors[0].k_tau / kf;
  const double top_min = kf * w_min2, top_max = kf * w_max2, bot_min = eta * kf * w_min2, bot_max = eta * kf * w_max2;
  const double arm_min = 2.0 * std::max(top_min, bot_min), arm_max = 2.0 * std::min(top_max, bot_max);
  const double tx = w.torque_B.x(), ty = w.torque_B.y();
  Eigen::Vector3d delta(-tx / (2.0 * s) - ty / (3.0 * l), 2.0 * ty / (3.0 * l), tx / (2.0 * s) - ty / (3.0 * l));
  const double spread = delta.maxCoeff() - delta.minCoeff();
  flags[0] = spread > arm_max - arm_min;
  if (flags[0]) delta *= (arm_max - arm_min) / spread;
  const double base_wanted = w.thrust_N / 3.0;
  const double base = std::min(std::max(base_wanted, arm_min - delta.minCoeff()), arm_max - delta.maxCoeff());
  flags[1] = std::abs(base - base_wanted) > 1e-12 * std::max(1.0, std::abs(base_wanted));
  const Eigen::Vector3d arm = Eigen::Vector3d::Constant(base) + delta;
  double d_lo = -1e300, d_hi = 1e300;
  for (int a = 0; a < 3; ++a) {
    d_lo = std::max({d_lo, 2.0 * top_min - arm[a], arm[a] - 2.0 * bot_max});
    d_hi = std::min({d_hi, 2.0 * top_max - arm[a], arm[a] - 2.0 * bot_min});
  }
  const double d_wanted = w.torque_B.z() / (3.0 * c);
  const double d = std::clamp(d_wanted, std::min(d_lo, 0.0), std::max(d_hi, 0.0));
  flags[2] = std::abs(d - d_wanted) > 1e-12 * std::max(1.0, std::abs(d_wanted));
  RotorArray omega(6);
  for (int a = 0; a < 3; ++a) {
    const double f_top = 0.5 * (arm[a] + d), f_bot = 0.5 * (arm[a] - d);
    omega[2 * a] = std::clamp(std::sqrt(std::max(f_top, 0.0) / kf), 100.0, 1100.0);
    omega[2 * a + 1] = std::clamp(std::sqrt(std::max(f_bot, 0.0) / (eta * kf)), 100.0, 1100.0);
  }
  return omega;
}

TEST(Airframes, Y6PresetAllocatesAsTheClosedFormOfEquation2) {
  // The generic pseudo-inverse mixer on the Y6 preset against the closed form, over random
  // wrenches from gentle to far beyond every limit: the same commands to 1e-12 relative (the two
  // round differently, docs/models.md "Y6 results"), the same saturation flags.
  const VehicleParams p = test::defaultVehicle();
  const Mixer mixer(p);
  Rng rng(11);
  int saturated = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double scale = trial < 10000 ? 0.3 : 4.0;
    Wrench w;
    w.thrust_N = p.mass_kg * p.gravity_m_s2 * (1.0 + 0.3 * scale * rng.normal());
    w.torque_B = scale * Eigen::Vector3d(rng.normal(), rng.normal(), 0.1 * rng.normal());
    bool flags[3];
    const RotorArray expected = y6ClosedForm(p, w, flags);
    const MixerOutput out = mixer.allocate(w);
    for (int i = 0; i < 6; ++i) {
      ASSERT_NEAR(out.omega_cmd_rad_s[i], expected[i], 1e-12 * expected[i]) << "trial " << trial << " rotor " << i + 1;
    }
    ASSERT_EQ(out.roll_pitch_saturated, flags[0]) << "trial " << trial;
    ASSERT_EQ(out.thrust_saturated, flags[1]) << "trial " << trial;
    ASSERT_EQ(out.yaw_saturated, flags[2]) << "trial " << trial;
    saturated += out.saturated() ? 1 : 0;
  }
  EXPECT_GT(saturated, 5000);  // the saturated branches were exercised
}

/// Loads the vehicle block `yaml` from a temporary file; returns "" or the error message.
std::string vehicleError(const std::string& name, const std::string& yaml, VehicleParams* out = nullptr) {
  const std::string path = ::testing::TempDir() + "/y6sim_airframe_" + name + ".yaml";
  std::ofstream(path) << yaml;
  try {
    const VehicleParams p = loadVehicleFile(path);
    if (out) *out = p;
    return "";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    return what.rfind(path, 0) == 0 ? what.substr(path.size()) : what;
  }
}

const char* const kBody =
    "vehicle:\n"
    "  mass_kg: 2.2\n"
    "  inertia_kg_m2: [0.018, 0.025, 0.033]\n"
    "  k_f: 8.54858e-6\n"
    "  k_tau: 1.367773e-7\n"
    "  motor: {tau_up_s: 0.0125, tau_down_s: 0.025, omega_min_rad_s: 100, omega_max_rad_s: 1100}\n"
    "  drag: {rotor_drag: 0, body_cd_area_m2: 0}\n";

TEST(Airframes, RankDeficientTablesAreRefusedWithWhatTheyCannotControl) {
  // Four rotors all clockwise: thrust and yaw torque move together.
  EXPECT_EQ(vehicleError("all_cw", std::string(kBody) +
                                       "  rotors:\n"
                                       "    - {position_m: [0.2, 0.2, 0], direction: cw}\n"
                                       "    - {position_m: [-0.2, 0.2, 0], direction: cw}\n"
                                       "    - {position_m: [-0.2, -0.2, 0], direction: cw}\n"
                                       "    - {position_m: [0.2, -0.2, 0], direction: cw}\n"),
            ":9:5: vehicle.rotors: the rotor table cannot control a combination of thrust (force along z_B) and yaw "
            "torque (tau_z) (the effectiveness matrix has rank below 4)");
  // Four rotors on the x axis: no roll torque at all.
  EXPECT_EQ(vehicleError("inline", std::string(kBody) +
                                       "  rotors:\n"
                                       "    - {position_m: [0.3, 0, 0], direction: cw}\n"
                                       "    - {position_m: [0.1, 0, 0], direction: ccw}\n"
                                       "    - {position_m: [-0.1, 0, 0], direction: cw}\n"
                                       "    - {position_m: [-0.3, 0, 0], direction: ccw}\n"),
            ":9:5: vehicle.rotors: the rotor table cannot control roll torque (tau_x) (the effectiveness matrix has "
            "rank below 4)");
}

TEST(Airframes, MalformedTablesAreRefusedWithTheirLocation) {
  const std::string quad =
      "    - {position_m: [0.2, 0.2, 0], direction: cw}\n"
      "    - {position_m: [-0.2, 0.2, 0], direction: ccw}\n"
      "    - {position_m: [-0.2, -0.2, 0], direction: cw}\n";
  EXPECT_EQ(vehicleError("three", std::string(kBody) + "  rotors:\n" + quad),
            ":9:5: vehicle.rotors: must list from 4 to 16 rotors, got 3");
  EXPECT_EQ(vehicleError("axis", std::string(kBody) + "  rotors:\n" + quad +
                                     "    - {position_m: [0.2, -0.2, 0], axis: [0, 0, 2], direction: ccw}\n"),
            ":12:42: vehicle.rotors[3].axis: must be a unit vector (norm 1 within 1e-6), got norm 2");
  EXPECT_EQ(vehicleError("same_point", std::string(kBody) + "  rotors:\n" + quad +
                                           "    - {position_m: [0.2, 0.2, 0], direction: cw}\n"),
            ":12:20: vehicle.rotors[3].position_m: rotor 4 is at the point of rotor 1: only a coaxial pair (two "
            "rotors, same axis, opposite directions) may share a point, got [0.2, 0.2, 0]");
  EXPECT_EQ(vehicleError("direction", std::string(kBody) + "  rotors:\n" + quad +
                                          "    - {position_m: [0.2, -0.2, 0], direction: left}\n"),
            ":12:47: vehicle.rotors[3].direction: must be one of cw, ccw, got 'left'");
  EXPECT_EQ(vehicleError("omega_min", std::string(kBody) + "  rotors:\n" + quad +
                                          "    - {position_m: [0.2, -0.2, 0], direction: ccw, omega_min_rad_s: 1200}\n"),
            ":12:69: vehicle.rotors[3].omega_min_rad_s: must be below omega_max_rad_s (1100), got 1200");
  EXPECT_EQ(vehicleError("both", std::string(kBody) + "  airframe: {preset: quad_x, arm_length_m: 0.2}\n  rotors:\n" + quad),
            ":10:5: vehicle.rotors: give either airframe: (a preset) or rotors: (a table), not both");
  EXPECT_EQ(vehicleError("preset", std::string(kBody) + "  airframe: {preset: tricopter, arm_length_m: 0.2}\n"),
            ":8:22: vehicle.airframe.preset: must be one of y6, quad_x, quad_plus, hex_x, hex_plus, octo_x, x8, got "
            "'tricopter'");
  EXPECT_EQ(vehicleError("x8_eta", std::string(kBody) + "  airframe: {preset: x8, arm_length_m: 0.2}\n"),
            ":8:13: vehicle.airframe.lower_efficiency: required key is missing");
}

TEST(Airframes, ATableOverridesSharedValuesPerRotor) {
  VehicleParams p;
  EXPECT_EQ(vehicleError("override", std::string(kBody) +
                                         "  rotors:\n"
                                         "    - {position_m: [0.2, 0.2, 0], direction: cw, k_f: 9.0e-6}\n"
                                         "    - {position_m: [-0.2, 0.2, 0], direction: ccw, omega_max_rad_s: 1200}\n"
                                         "    - {position_m: [-0.2, -0.2, 0], direction: cw, efficiency: 0.9}\n"
                                         "    - {position_m: [0.2, -0.2, 0], direction: ccw, tau_up_s: 0.02}\n",
                         &p),
            "");
  ASSERT_EQ(p.rotorCount(), 4);
  EXPECT_EQ(p.airframe, "table");
  EXPECT_EQ(p.rotors[0].k_f, 9.0e-6);
  EXPECT_EQ(p.rotors[1].k_f, 8.54858e-6);
  EXPECT_EQ(p.rotors[1].omega_max_rad_s, 1200.0);
  EXPECT_EQ(p.rotors[0].omega_max_rad_s, 1100.0);
  EXPECT_EQ(p.rotors[2].efficiency, 0.9);
  EXPECT_EQ(p.rotors[3].tau_up_s, 0.02);
  EXPECT_EQ(p.rotors[0].tau_up_s, 0.0125);
  EXPECT_EQ(p.rotors[1].spin, -1.0);
  // Every rotor must get its K_F somewhere.
  std::string no_kf = kBody;
  no_kf.replace(no_kf.find("  k_f: 8.54858e-6\n"), 18, "");
  EXPECT_EQ(vehicleError("no_kf", no_kf + "  rotors:\n"
                                          "    - {position_m: [0.2, 0.2, 0], direction: cw}\n"
                                          "    - {position_m: [-0.2, 0.2, 0], direction: ccw}\n"
                                          "    - {position_m: [-0.2, -0.2, 0], direction: cw}\n"
                                          "    - {position_m: [0.2, -0.2, 0], direction: ccw}\n"),
            ":8:7: vehicle.rotors[0].k_f: required: give it for this rotor or once as vehicle.k_f");
}

TEST(Airframes, ATiltedRotorTableHovers) {
  // A hexarotor whose rotors lean 15 deg alternately to either side of their arm (the tilt of
  // tilted-rotor hexarotors for yaw authority): the lateral forces cancel by symmetry, the trim
  // holds hover to 1e-12, and the yaw authority exceeds the upright hexarotor's.
  std::string table = std::string(kBody) + "  rotors:\n";
  const double tilt = 15.0 * M_PI / 180.0;
  for (int i = 0; i < 6; ++i) {
    const double b = i * M_PI / 3.0, side = i % 2 == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d pos(0.28 * std::cos(b), 0.28 * std::sin(b), 0.0);
    // Lean about the arm: the axis tips along the tangent (-sin b, cos b).
    const Eigen::Vector3d axis(-std::sin(b) * std::sin(side * tilt), std::cos(b) * std::sin(side * tilt), std::cos(tilt));
    char line[256];
    std::snprintf(line, sizeof line, "    - {position_m: [%.17g, %.17g, 0], axis: [%.17g, %.17g, %.17g], direction: %s}\n",
                  pos.x(), pos.y(), axis.x(), axis.y(), axis.z(), i % 2 == 0 ? "cw" : "ccw");
    table += line;
  }
  VehicleParams p;
  ASSERT_EQ(vehicleError("tilted", table, &p), "");
  const RotorGeometry g = makeGeometry(p);
  EXPECT_FALSE(g.upright);
  const RotorArray trim = trimRotorSpeeds(p);
  const Wrench w = wrenchFromRotorForces(p, g, rotorForces(p, g, trim));
  EXPECT_LT(w.force_xy_B.norm(), 1e-12);
  EXPECT_NEAR(w.thrust_N, p.mass_kg * p.gravity_m_s2, 1e-12);
  const StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 10), 0.3);
  const StateVector xdot = derivativeOf(p, x, trim);
  EXPECT_LT(xdot.segment<3>(sx::kV).norm(), 1e-12);
  EXPECT_LT(xdot.segment<3>(sx::kOmega).norm(), 1e-12);
  // Tilting trades some thrust for yaw torque from the thrust itself.
  const VehicleParams upright = presetVehicle(*findAirframePreset("hex_plus"));
  EXPECT_GT(Mixer(p).maxTorque().z(), 2.0 * Mixer(upright).maxTorque().z());
}

class PaperCircleOn : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperCircleOn, EveryBuiltInControllerCompletesItOverFiveSeeds) {
  // The paper's circle (wind, RTK GPS, estimator) flown by every registered controller that
  // flies a reference, with no change but the airframe preset: their gains are in acceleration
  // and rate units, the inner loop's torque normalisation and se3's inertia are the airframe's.
  const Scenario scenario =
      loadScenario(test::sourcePath("scenarios/circle.yaml"), {parseOverride("vehicle.airframe.preset=" + GetParam())});
  for (const std::string& c : referenceControllerNames()) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const RunRecord r = runAndMeasure(scenario, c, seed);
      ASSERT_EQ(r.status, RunStatus::kCompleted) << GetParam() << " / " << c << " / seed " << seed << ": " << r.message;
      const SegmentMetrics& whole = r.metrics.front();
      ASSERT_EQ(whole.segment, "whole");
      // Within a metre of the path on average (the Y6 flies it at 0.24-0.9 m, docs/models.md).
      EXPECT_LT(whole.m["contour"], 1.0) << GetParam() << " / " << c << " / seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Airframes, PaperCircleOn,
                         ::testing::Values("y6", "quad_x", "quad_plus", "hex_x", "hex_plus", "octo_x", "x8"));

// The vehicle fragments of scenarios/vehicles/ (docs/models.md, "Airframe vehicles of
// scenarios/airframes/"): each hovers with every rotor well inside its speed range and enough
// thrust to spare.
class VehicleFragment : public ::testing::TestWithParam<std::string> {};

TEST_P(VehicleFragment, HoversWellInsideItsLimits) {
  const VehicleParams p = loadVehicleFile(test::sourcePath("scenarios/vehicles/" + GetParam() + ".yaml"));
  const RotorArray trim = trimRotorSpeeds(p);
  for (int i = 0; i < p.rotorCount(); ++i) {
    EXPECT_GT(trim[i], p.rotors[i].omega_min_rad_s) << GetParam() << " rotor " << i + 1;
    // Well inside: at most 80 % of Omega_max (the X500 and the Neo 9 hover at 77 %, the others below 70 %).
    EXPECT_LT(trim[i], 0.8 * p.rotors[i].omega_max_rad_s) << GetParam() << " rotor " << i + 1;
  }
  const double weight = p.mass_kg * p.gravity_m_s2;
  EXPECT_GT(Mixer(p).thrustLimit() / weight, 1.6) << GetParam();  // the X500 and the Neo 9: 1.69
  // And the trim holds the hover (the equilibrium the flight starts from).
  const StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 10), 0.0);
  const StateVector xdot = derivativeOf(p, x, trim);
  EXPECT_LT(xdot.segment<3>(sx::kV).norm(), 1e-12) << GetParam();
  EXPECT_LT(xdot.segment<3>(sx::kOmega).norm(), 1e-12) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Airframes, VehicleFragment, ::testing::Values("y6_default", "quad_x", "hex_x", "x8"));

TEST(AirframeScenarios, EachValidatesAndFliesTheVehicleItNames) {
  // Every file of scenarios/airframes/ is a scenario `y6sim validate` accepts, named
  // <vehicle>_<paper scenario>, flying exactly scenarios/vehicles/<vehicle>.yaml (the include
  // order: the vehicle after the paper scenario) on the paper scenario's trajectory.
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(test::sourcePath("scenarios/airframes"))) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 6u);
  for (const fs::path& f : files) {
    EXPECT_NO_THROW(validateFile(f.string())) << f;
    const Scenario sc = loadScenario(f.string());
    const std::string stem = f.stem().string();
    EXPECT_EQ(sc.name, stem);
    std::string vehicle, base;
    for (const std::string v : {"quad_x", "hex_x", "x8"}) {
      if (stem.rfind(v + "_", 0) == 0) vehicle = v, base = stem.substr(v.size() + 1);
    }
    ASSERT_FALSE(vehicle.empty()) << stem;
    ASSERT_TRUE(base == "circle" || base == "zigzag_line") << stem;
    const VehicleParams want = loadVehicleFile(test::sourcePath("scenarios/vehicles/" + vehicle + ".yaml"));
    const VehicleParams& got = sc.setup.vehicle;
    EXPECT_EQ(got.airframe, vehicle) << stem;
    EXPECT_EQ(got.mass_kg, want.mass_kg) << stem;
    EXPECT_EQ(got.inertia_kg_m2, want.inertia_kg_m2) << stem;
    ASSERT_EQ(got.rotorCount(), want.rotorCount()) << stem;
    for (int i = 0; i < got.rotorCount(); ++i) {
      EXPECT_EQ(got.rotors[i].position_B_m, want.rotors[i].position_B_m) << stem << " rotor " << i + 1;
      EXPECT_EQ(got.rotors[i].efficiency, want.rotors[i].efficiency) << stem << " rotor " << i + 1;
      EXPECT_EQ(got.rotors[i].omega_max_rad_s, want.rotors[i].omega_max_rad_s) << stem << " rotor " << i + 1;
    }
    EXPECT_EQ(got.rotor_drag, want.rotor_drag) << stem;
    const Scenario paper = loadScenario(test::sourcePath("scenarios/" + base + ".yaml"));
    EXPECT_EQ(sc.setup.trajectory->duration_s(), paper.setup.trajectory->duration_s()) << stem;
  }
}

}  // namespace
}  // namespace y6sim
