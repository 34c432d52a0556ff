// The PA10 model: forward kinematics against hand-worked postures, the Jacobian against finite
// differences, inverse kinematics back to the poses of random postures (fixed seed) with the
// spare degree of freedom resolved smoothly, and one cycle of limited joint motion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mitori/robot/joint_motion.hpp"
#include "mitori/robot/kinematics.hpp"

namespace mitori::robot {
namespace {

constexpr double kPi = std::numbers::pi;

Joints random_posture(std::mt19937& rng, const ArmModel& m, double fraction) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Joints q;
  for (int i = 0; i < kJoints; ++i) q[i] = m.preferred_rad[i] + fraction * u(rng) * 1.2;
  return q.cwiseMax(m.limits.lower_rad).cwiseMin(m.limits.upper_rad);
}

TEST(ArmModel, ThePa10IsSound) {
  const ArmModel m = ArmModel::pa10(0.1);
  EXPECT_EQ(m.problem(), "");
  EXPECT_NEAR(m.limits.upper_rad[1], 91 * kPi / 180, 1e-12);
  ArmModel bad = m;
  bad.limits.velocity_rad_s[3] = 0;
  EXPECT_EQ(bad.problem(), "joint 4: velocity limit must be positive");
}

TEST(Kinematics, StraightUpTheFlangeIsTheLinksLengthAboveTheBase) {
  const ArmModel m = ArmModel::pa10(0.1);
  const Eigen::Isometry3d T = forward(m, Joints::Zero());
  EXPECT_NEAR((T.translation() - Eigen::Vector3d(0, 0, 0.317 + 0.450 + 0.480 + 0.070 + 0.1)).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
}

TEST(Kinematics, ShoulderPitchOfNinetyDegreesLaysTheArmAlongX) {
  const ArmModel m = ArmModel::pa10();
  Joints q = Joints::Zero();
  q[1] = kPi / 2;
  const Eigen::Vector3d p = forward(m, q).translation();
  // S2 turns about the base's -y (frame 1's z is the base's -y after alpha = -90 deg): the
  // arm swings over to +x, at shoulder height.
  EXPECT_NEAR((p - Eigen::Vector3d(0.450 + 0.480 + 0.070, 0, 0.317)).norm(), 0, 1e-12);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  const ArmModel m = ArmModel::pa10(0.12);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Joints q = random_posture(rng, m, 1.0);
    const Jacobian J = jacobian(m, q);
    const double h = 1e-7;
    for (int i = 0; i < kJoints; ++i) {
      Joints qh = q;
      qh[i] += h;
      const Twist d = pose_error(forward(m, q), forward(m, qh)) / h;
      EXPECT_LT((d - J.col(i)).norm(), 1e-5) << "joint " << i + 1 << " trial " << trial;
    }
  }
}

TEST(Kinematics, InverseReachesThePoseOfRandomPosturesFromNearbyStarts) {
  const ArmModel m = ArmModel::pa10(0.12);
  std::mt19937 rng(11);
  int converged = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Joints truth = random_posture(rng, m, 0.8);
    const Eigen::Isometry3d target = forward(m, truth);
    const Joints start = truth + 0.15 * random_posture(rng, m, 1.0).normalized();
    const IkResult r = inverse(m, target, start);
    if (!r.converged) continue;
    ++converged;
    EXPECT_LT(pose_error(forward(m, r.q_rad), target).norm(), 2e-6);
  }
  EXPECT_GE(converged, 98);
}

TEST(Kinematics, TheSpareJointMotionStaysSmoothAlongAPath) {
  // The control loop solves each cycle from the last solution: along a straight 10 cm move the
  // joints must change a little per step, never flip to another elbow.
  const ArmModel m = ArmModel::pa10(0.12);
  Joints q = m.preferred_rad;
  const Eigen::Isometry3d start = forward(m, q);
  for (int k = 1; k <= 100; ++k) {
    Eigen::Isometry3d target = start;
    target.translation() += Eigen::Vector3d(0.001 * k, -0.0005 * k, -0.0008 * k);
    const IkResult r = inverse(m, target, q);
    ASSERT_TRUE(r.converged) << "step " << k;
    EXPECT_LT((r.q_rad - q).cwiseAbs().maxCoeff(), 0.02) << "step " << k;
    q = r.q_rad;
  }
}

TEST(Kinematics, AnUnreachablePoseDoesNotConverge) {
  const ArmModel m = ArmModel::pa10(0.12);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0, 0.3);
  EXPECT_FALSE(inverse(m, far, m.preferred_rad).converged);
  EXPECT_FALSE(m.in_workspace(far.translation()));
  EXPECT_TRUE(m.in_workspace(forward(m, m.preferred_rad).translation()));
  EXPECT_FALSE(m.in_workspace(Eigen::Vector3d(0.5, 0, -0.01)));  // under the table
}

TEST(JointMotion, ASmallMoveIsFollowedExactly) {
  const ArmModel m = ArmModel::pa10();
  JointMotion now;
  now.q_rad = m.preferred_rad;
  Joints target = now.q_rad;
  target[0] += 1e-5;
  const LimitedStep s = step_toward(m.limits, now, target, 0.002);
  EXPECT_NEAR((s.next.q_rad - target).norm(), 0, 1e-15);
  EXPECT_EQ(s.limited, 0u);
}

TEST(JointMotion, AFarTargetIsApproachedWithinVelocityAndAcceleration) {
  const ArmModel m = ArmModel::pa10();
  const double dt = 0.002;
  JointMotion now;
  now.q_rad = m.preferred_rad;
  const Joints target = now.q_rad + Joints::Constant(0.5);
  uint32_t seen = 0;
  for (int k = 0; k < 3000; ++k) {
    const LimitedStep s = step_toward(m.limits, now, target, dt);
    seen |= s.limited;
    EXPECT_TRUE((s.next.v_rad_s.cwiseAbs().array() <= m.limits.velocity_rad_s.array() + 1e-12).all());
    EXPECT_TRUE(
        ((s.next.v_rad_s - now.v_rad_s).cwiseAbs().array() <= m.limits.acceleration_rad_s2.array() * dt + 1e-12).all());
    now = s.next;
  }
  EXPECT_NEAR((now.q_rad - target).norm(), 0, 1e-9);  // got there and stopped
  EXPECT_NEAR(now.v_rad_s.norm(), 0, 1e-9);
  EXPECT_TRUE(seen & kVelocityLimited);
  EXPECT_TRUE(seen & kAccelerationLimited);
}

TEST(JointMotion, NeverPastAPositionLimit) {
  const ArmModel m = ArmModel::pa10();
  JointMotion now;
  now.q_rad[1] = m.limits.upper_rad[1] - 1e-4;
  now.v_rad_s[1] = 0.9;
  Joints target = now.q_rad;
  target[1] += 0.5;
  const LimitedStep s = step_toward(m.limits, now, target, 0.002);
  EXPECT_EQ(s.next.q_rad[1], m.limits.upper_rad[1]);
  EXPECT_TRUE(s.limited & kAtPositionLimit);
}

}  // namespace
}  // namespace mitori::robot
