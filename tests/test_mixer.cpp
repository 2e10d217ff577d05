// Control allocation: round trip, yaw isolation, saturation priority, torque limits.
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/random.hpp"

namespace y6sim {
namespace {

class MixerTest : public ::testing::Test {
 protected:
  VehicleParams p_ = test::defaultVehicle();
  Mixer mixer_{p_};
  double weight_ = p_.mass_kg * p_.gravity_m_s2;
};

TEST_F(MixerTest, AllocationThenForwardMapReturnsTheWrench) {
  Rng rng(11);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Wrench w;
    w.thrust_N = rng.uniform(0.5, 1.8) * weight_;
    w.torque_B = Eigen::Vector3d(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-0.2, 0.2));
    const MixerOutput out = mixer_.allocate(w);
    if (out.saturated()) continue;
    ++checked;
    const Wrench back = mixer_.forward(out.omega_cmd_rad_s);
    EXPECT_NEAR(back.thrust_N, w.thrust_N, 1e-9);
    EXPECT_LT((back.torque_B - w.torque_B).norm(), 1e-9);
  }
  EXPECT_GT(checked, 1000);  // most of these requests are feasible
}

TEST_F(MixerTest, HoverAllocationIsTheTrim) {
  Wrench w;
  w.thrust_N = weight_;
  const MixerOutput out = mixer_.allocate(w);
  EXPECT_FALSE(out.saturated());
  EXPECT_LT((out.omega_cmd_rad_s - trimRotorSpeeds(p_)).norm(), 1e-9);
}

TEST_F(MixerTest, PureYawCommandChangesOnlyYawTorque) {
  Wrench hover;
  hover.thrust_N = weight_;
  Wrench yaw = hover;
  yaw.torque_B.z() = 0.2;
  const RotorArray a = mixer_.allocate(hover).omega_cmd_rad_s;
  const RotorArray b = mixer_.allocate(yaw).omega_cmd_rad_s;
  // Differential: tops speed up, bottoms slow down.
  for (int i = 0; i < 6; i += 2) {
    EXPECT_GT(b[i], a[i]);
    EXPECT_LT(b[i + 1], a[i + 1]);
  }
  const Wrench back = mixer_.forward(b);
  EXPECT_NEAR(back.thrust_N, weight_, 1e-9);
  EXPECT_NEAR(back.torque_B.x(), 0.0, 1e-9);
  EXPECT_NEAR(back.torque_B.y(), 0.0, 1e-9);
  EXPECT_NEAR(back.torque_B.z(), 0.2, 1e-9);
}

TEST_F(MixerTest, SaturationKeepsRollPitchBeforeThrustAndYaw) {
  // Given a large roll demand with full yaw at high thrust
  Wrench w;
  w.thrust_N = 2.0 * weight_;
  w.torque_B = Eigen::Vector3d(2.5, 0.0, 0.3);
  const MixerOutput out = mixer_.allocate(w);
  // Then roll is delivered in full, the thrust gives way and yaw is clipped
  EXPECT_FALSE(out.roll_pitch_saturated);
  EXPECT_TRUE(out.thrust_saturated);
  EXPECT_NEAR(out.achieved.torque_B.x(), 2.5, 1e-9);
  EXPECT_LT(out.achieved.thrust_N, w.thrust_N);
  EXPECT_TRUE(out.yaw_saturated);
  EXPECT_LT(out.achieved.torque_B.z(), 0.3);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(out.omega_cmd_rad_s[i], p_.rotors[i].omega_max_rad_s);
    EXPECT_GE(out.omega_cmd_rad_s[i], p_.rotors[i].omega_min_rad_s);
  }
}

TEST_F(MixerTest, ImpossibleRollPitchIsScaledKeepingDirection) {
  Wrench w;
  w.thrust_N = weight_;
  w.torque_B = Eigen::Vector3d(8.0, 6.0, 0.0);
  const MixerOutput out = mixer_.allocate(w);
  EXPECT_TRUE(out.roll_pitch_saturated);
  const Eigen::Vector2d got(out.achieved.torque_B.x(), out.achieved.torque_B.y());
  EXPECT_NEAR(got.normalized().dot(Eigen::Vector2d(0.8, 0.6)), 1.0, 1e-9);
  EXPECT_LT(got.norm(), 10.0);
}

TEST_F(MixerTest, MaxTorqueIsReachableAndTight) {
  for (int axis = 0; axis < 3; ++axis) {
    Wrench w;
    w.thrust_N = weight_;
    w.torque_B[axis] = mixer_.maxTorque()[axis] * (1.0 - 1e-9);
    MixerOutput out = mixer_.allocate(w);
    EXPECT_FALSE(out.saturated()) << "axis " << axis;
    w.torque_B[axis] = -w.torque_B[axis];
    out = mixer_.allocate(w);
    EXPECT_FALSE(out.saturated()) << "axis " << axis << " negative";
    // Tight: 1 % more saturates in at least one of the two directions.
    w.torque_B[axis] = mixer_.maxTorque()[axis] * 1.01;
    const bool pos = mixer_.allocate(w).saturated();
    w.torque_B[axis] = -w.torque_B[axis];
    const bool neg = mixer_.allocate(w).saturated();
    EXPECT_TRUE(pos || neg) << "axis " << axis << " beyond";
  }
  // Figures for the default Y6, from the geometry (see mixer.hpp): roll 3.40, pitch 2.95, yaw 0.337 N m.
  EXPECT_NEAR(mixer_.maxTorque().x(), 3.4048, 1e-3);
  EXPECT_NEAR(mixer_.maxTorque().y(), 2.9486, 1e-3);
  EXPECT_NEAR(mixer_.maxTorque().z(), 0.33699, 1e-4);
}

}  // namespace
}  // namespace y6sim
