// robot::CopTracking against closed forms: the CoP of a wrench built from a known point of
// application, the ankle admittance and force-difference laws against the solution of their
// ODEs x' = u - x / T under a constant error, and the CoM offset against what the ankle leak
// removes (the body's rotation about the ankle, h times the angle).

#include <cmath>

#include <gtest/gtest.h>

#include "common/robot/cop_tracking.hpp"

namespace walk::robot {
namespace {

constexpr double kWeight = 569.0;  // [N]
constexpr double kDt = 1e-3;
const Eigen::Vector2d kHalfSole(0.12, 0.07);

// A ground reaction of vertical force fz (plus a horizontal part) applied at p on the ground with a
// free moment mz, as its wrench about the ankle a: m = (p - a) x f + (0, 0, mz).
CopFootInput footWithCop(const Eigen::Vector3d& sole, double yaw, const Eigen::Vector2d& p, double fz,
                         bool planned = true) {
  CopFootInput f;
  f.planned_contact = planned;
  f.sole = sole;
  f.yaw = yaw;
  f.ankle = sole + Eigen::Vector3d(0.01, -0.005, 0.08);
  f.force = Eigen::Vector3d(0.03 * fz, -0.02 * fz, fz);
  const Eigen::Vector3d pp(p.x(), p.y(), sole.z());
  f.moment = (pp - f.ankle).cross(f.force) + Eigen::Vector3d(0, 0, 1.5);
  return f;
}

TEST(CopTracking, CopOfWrenchIsThePointOfApplication) {
  const Eigen::Vector3d sole(0.3, -0.1, 0.02);
  const Eigen::Vector2d p(0.33, -0.12);
  const CopFootInput f = footWithCop(sole, 0.0, p, 400.0);
  const Eigen::Vector2d c = copOfWrench(f.force, f.moment, f.ankle, sole.z());
  EXPECT_NEAR(c.x(), p.x(), 1e-12);
  EXPECT_NEAR(c.y(), p.y(), 1e-12);
}

// Single support on the right foot (yawed), a constant CoP error: roll and pitch follow
// x(t) = u T (1 - exp(-t / T)) with u_pitch = k (Fz / W) e_x, u_roll = -k (Fz / W) e_y (foot axes).
TEST(CopTracking, AnkleAdmittanceFollowsTheLeakyIntegratorUnderAConstantError) {
  CopTrackingSettings s;
  s.max_rotation = 10.0;
  CopTracking t(s, kWeight, kDt, kHalfSole);
  const double yaw = 0.3, fz = 0.9 * kWeight;
  const Eigen::Vector3d sole(0.2, -0.1, 0.0);
  const Eigen::Vector2d measured(0.21, -0.095);
  const Eigen::Vector2d e_local(0.015, -0.01);  // desired - measured, foot axes
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  const Eigen::Vector2d desired = measured + r * e_local;
  CopFootInput feet[2] = {footWithCop(Eigen::Vector3d(0.0, 0.1, 0.3), 0.0, Eigen::Vector2d(0.0, 0.1), 0.0, false),
                          footWithCop(sole, yaw, measured, fz)};
  const int n = 150;
  for (int k = 0; k < n; ++k) t.update(desired, feet, 0.8);
  const double time = n * kDt, T = s.ankle_leak, g = T * (1.0 - std::exp(-time / T));
  const double u_pitch = s.ankle_gain * fz / kWeight * e_local.x(), u_roll = -s.ankle_gain * fz / kWeight * e_local.y();
  const CopFootOutput& o = t.output().foot[1];
  EXPECT_TRUE(o.loaded);
  EXPECT_NEAR(o.measured_cop.x(), measured.x(), 1e-12);
  EXPECT_NEAR(o.desired_cop.x(), desired.x(), 1e-12);
  EXPECT_NEAR(o.pitch, u_pitch * g, 1e-9 * std::fabs(u_pitch * g));
  EXPECT_NEAR(o.roll, u_roll * g, 1e-9 * std::fabs(u_roll * g));
  EXPECT_NEAR(o.pitch_rate, u_pitch * std::exp(-time / T), 1e-9);
  // The foot in the air keeps no offset and no lift.
  EXPECT_EQ(t.output().foot[0].pitch, 0.0);
  EXPECT_EQ(t.output().foot[0].lift, 0.0);
}

// Double support, feet side by side (left (0.05, 0.1), right (0.05, -0.1)): along the segment
// between the sole centres each sole less its margin reaches 0.055 / 0.2 = 0.275 of it (half its
// width). A CoP at 0.3875 of the way, 1 cm forward, is a quarter of the way from the left reach
// (0.275) to the right one (0.725): shares 0.75 / 0.25, each foot pressing at its reach, 1 cm
// forward, the weighted CoPs summing to the desired one. The left foot carrying more than its
// share is lifted: dz(t) = u T_f (1 - exp(-t / T_f)), u = -k_f ((F_L,des - F_L) - (F_R,des - F_R)).
// A CoP within the left reach (0.2 of the way) loads the left foot alone, at that CoP.
TEST(CopTracking, DoubleSupportSplitsTheCopAndLiftsTheOverloadedFoot) {
  CopTrackingSettings s;
  s.max_lift = 1.0;
  CopTracking t(s, kWeight, kDt, kHalfSole);
  const Eigen::Vector3d left(0.05, 0.1, 0.0), right(0.05, -0.1, 0.0);
  const Eigen::Vector2d ab = (right - left).head<2>();
  const double reach = (0.07 - s.sole_margin) / ab.norm();
  ASSERT_NEAR(reach, 0.275, 1e-12);
  const Eigen::Vector2d normal(1.0, 0.0);  // perpendicular to the segment
  const Eigen::Vector2d desired = left.head<2>() + 0.3875 * ab + 0.01 * normal;
  const double fl = 0.8 * kWeight, fr = 0.2 * kWeight;
  CopFootInput feet[2] = {footWithCop(left, 0.0, left.head<2>(), fl), footWithCop(right, 0.0, right.head<2>(), fr)};
  const int n = 80;
  for (int k = 0; k < n; ++k) t.update(desired, feet, 0.8);
  const CopTrackingOutput& o = t.output();
  EXPECT_NEAR(o.foot[0].share, 0.75, 1e-12);
  EXPECT_NEAR(o.foot[1].share, 0.25, 1e-12);
  const Eigen::Vector2d at[2] = {left.head<2>() + 0.275 * ab + 0.01 * normal, left.head<2>() + 0.725 * ab + 0.01 * normal};
  for (int i = 0; i < 2; ++i) EXPECT_NEAR((o.foot[i].desired_cop - at[i]).norm(), 0.0, 1e-12) << i;
  EXPECT_NEAR((0.75 * o.foot[0].desired_cop + 0.25 * o.foot[1].desired_cop - desired).norm(), 0.0, 1e-12);
  const double total = fl + fr;
  const double u = -s.force_gain * ((0.75 * total - fl) - (0.25 * total - fr));
  const double dz = u * s.force_leak * (1.0 - std::exp(-n * kDt / s.force_leak));
  EXPECT_GT(u, 0.0);
  EXPECT_NEAR(o.foot[0].lift, 0.5 * dz, 1e-12);
  EXPECT_NEAR(o.foot[1].lift, -0.5 * dz, 1e-12);
  EXPECT_NEAR(o.measured_cop.x(), (fl * left.x() + fr * right.x()) / total, 1e-12);
  // Within the left foot's reach: the left foot alone, at the desired CoP.
  CopTracking w(s, kWeight, kDt, kHalfSole);
  const Eigen::Vector2d inside = left.head<2>() + 0.2 * ab + 0.01 * normal;
  w.update(inside, feet, 0.8);
  EXPECT_DOUBLE_EQ(w.output().foot[0].share, 1.0);
  EXPECT_DOUBLE_EQ(w.output().foot[1].share, 0.0);
  EXPECT_NEAR((w.output().foot[0].desired_cop - inside).norm(), 0.0, 1e-12);
}

// A desired CoP outside the sole is clamped to the sole minus the margin.
TEST(CopTracking, DesiredFootCopStaysInsideTheSole) {
  CopTracking t(CopTrackingSettings(), kWeight, kDt, kHalfSole);
  const Eigen::Vector3d sole(0.0, -0.1, 0.0);
  CopFootInput feet[2] = {footWithCop(Eigen::Vector3d(0.0, 0.1, 0.3), 0.0, Eigen::Vector2d(0.0, 0.1), 0.0, false),
                          footWithCop(sole, 0.0, sole.head<2>(), kWeight)};
  t.update(Eigen::Vector2d(0.5, -0.5), feet, 0.8);
  const double m = CopTrackingSettings().sole_margin;
  EXPECT_NEAR(t.output().foot[1].desired_cop.x(), 0.12 - m, 1e-12);
  EXPECT_NEAR(t.output().foot[1].desired_cop.y(), -0.1 - (0.07 - m), 1e-12);
}

// With no CoP error the ankle offset decays, and the CoM offset takes what it gives up: the body
// above the ankle turned by -pitch about y moves the CoM by -h pitch in x, so the CoM offset
// grows by h (pitch_before - pitch_after), h the CoM height above the ankle.
TEST(CopTracking, ComOffsetTakesWhatTheAnkleGivesUp) {
  CopTrackingSettings s;
  s.com_leak = 1e12;
  CopTracking t(s, kWeight, kDt, kHalfSole);
  const Eigen::Vector3d sole(0.0, -0.1, 0.0);
  const double com_height = 0.8;
  CopFootInput feet[2] = {footWithCop(Eigen::Vector3d(0.0, 0.1, 0.3), 0.0, Eigen::Vector2d(0.0, 0.1), 0.0, false),
                          footWithCop(sole, 0.0, Eigen::Vector2d(0.0, -0.1), kWeight)};
  for (int k = 0; k < 100; ++k) t.update(Eigen::Vector2d(0.01, -0.1), feet, com_height);
  const double pitch0 = t.output().foot[1].pitch;
  const Eigen::Vector2d c0 = t.output().com_offset;
  ASSERT_GT(pitch0, 0.01);
  for (int k = 0; k < 300; ++k) t.update(Eigen::Vector2d(0.0, -0.1), feet, com_height);
  const double pitch1 = t.output().foot[1].pitch;
  EXPECT_NEAR(pitch1, pitch0 * std::exp(-0.3 / s.ankle_leak), 1e-9);
  const double h = com_height - 0.08;
  EXPECT_NEAR(t.output().com_offset.x() - c0.x(), -h * (pitch0 - pitch1), 1e-9);
  EXPECT_NEAR(t.output().com_offset.y() - c0.y(), 0.0, 1e-12);
}

// Early touchdown: a foot the plan has in the air that carries fz rises at k_t fz (an integrator:
// lift = k_t fz t); once the plan puts it down the lift decays as exp(-t / T_touch); in the air and
// unloaded it decays with T_air. The other foot, in the air and unloaded, takes no lift.
TEST(CopTracking, EarlyTouchdownLiftsTheFootByItsForceUntilThePlanPutsItDown) {
  CopTrackingSettings s;
  s.max_lift = 1.0;
  CopTracking t(s, kWeight, kDt, kHalfSole);
  const Eigen::Vector3d sole(0.2, -0.1, 0.0);
  const double fz = 0.2 * kWeight;
  CopFootInput feet[2] = {footWithCop(Eigen::Vector3d(0.0, 0.1, 0.3), 0.0, Eigen::Vector2d(0.0, 0.1), 0.0, false),
                          footWithCop(sole, 0.0, sole.head<2>(), fz, false)};
  const int n = 10;
  for (int k = 0; k < n; ++k) t.update(sole.head<2>(), feet, 0.8);
  const double lift0 = s.touch_gain * fz * n * kDt;
  EXPECT_NEAR(t.output().foot[1].lift, lift0, 1e-6 * lift0);
  EXPECT_NEAR(t.output().foot[1].lift_rate, s.touch_gain * fz, 1e-6 * s.touch_gain * fz);
  EXPECT_EQ(t.output().foot[0].lift, 0.0);
  // The plan puts it down: the lift hands the load over with T_touch.
  feet[1].planned_contact = true;
  const int m = 40;
  for (int k = 0; k < m; ++k) t.update(sole.head<2>(), feet, 0.8);
  EXPECT_NEAR(t.output().foot[1].lift, lift0 * std::exp(-m * kDt / s.touch_leak), 1e-9);
  // Lifted again by an early contact, then in the air unloaded: T_air.
  CopTracking a(s, kWeight, kDt, kHalfSole);
  feet[1].planned_contact = false;
  for (int k = 0; k < n; ++k) a.update(sole.head<2>(), feet, 0.8);
  feet[1].force.setZero();
  feet[1].moment.setZero();
  for (int k = 0; k < m; ++k) a.update(sole.head<2>(), feet, 0.8);
  EXPECT_NEAR(a.output().foot[1].lift, lift0 * std::exp(-m * kDt / s.air_leak), 1e-6 * lift0);
  // Never below the ground's offset nor above max_lift.
  CopTrackingSettings c = s;
  c.max_lift = 0.002;
  CopTracking b(c, kWeight, kDt, kHalfSole);
  feet[1] = footWithCop(sole, 0.0, sole.head<2>(), kWeight, false);
  for (int k = 0; k < 100; ++k) b.update(sole.head<2>(), feet, 0.8);
  EXPECT_DOUBLE_EQ(b.output().foot[1].lift, 0.002);
}

TEST(CopTracking, BadSettingsAreErrorsThatNameTheField) {
  CopTrackingSettings s;
  s.ankle_leak = 0.0;
  try {
    CopTracking t(s, kWeight, kDt, kHalfSole);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ankle_leak"), std::string::npos) << e.what();
  }
  CopTrackingSettings l;
  l.touch_leak = -1.0;
  try {
    CopTracking t(l, kWeight, kDt, kHalfSole);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("touch_leak"), std::string::npos) << e.what();
  }
  CopTrackingSettings m;
  m.sole_margin = 0.08;
  EXPECT_THROW(CopTracking(m, kWeight, kDt, kHalfSole), std::invalid_argument);
}

}  // namespace
}  // namespace walk::robot
