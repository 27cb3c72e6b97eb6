// CoP tracking on the Simbody plant in one process: a standing robot, the whole-body controller
// holding its CoM, and robot::CopTracking (WholeBodyController::trackCop, measuring with the
// plant's ankle force/torque sensors) asked for a CoP 2 cm forward and 2 cm left of the one
// standing gives. The reference is the physics: the CoP of the plant's contact forces (ground
// truth), which the controller never reads.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/plant/plant.hpp"
#include "common/robot/wbc.hpp"

namespace walk::sim {
namespace {

// Largest |contact CoP - desired| per axis between `from` and `to` seconds after the step.
struct StepError {
  double x = 0.0, y = 0.0;
};

// Stands 1 s with the desired CoP under the CoM, then asks for `offset` from there for `hold` s;
// `track` false sends the IK's references only.
StepError stepResponse(const Eigen::Vector2d& offset, double from, double to, bool track) {
  Plant plant;
  plant.resetToStart();
  const robot::RobotConfig cfg = robot::loadRobotConfig(plant.config().robot_config);
  robot::WholeBodyController wbc(cfg, robot::WbcSettings());
  wbc.reset(plant.groundTruth().q);
  wbc.setPlan(robot::FootstepPlan());
  const Eigen::Vector3d c0 = plant.groundTruth().com_position;
  JointCommand cmd;
  StepError e;
  const int settle = 1000, n = settle + static_cast<int>(std::lround(to * 1000));
  for (int k = 0; k < n; ++k) {
    robot::WbcInput in;
    in.time = plant.time();
    in.com.position = c0;
    wbc.step(in);
    const Sensors& s = plant.sensors();
    const Eigen::Vector3d f[2] = {s.ankle_left.force, s.ankle_right.force};
    const Eigen::Vector3d t[2] = {s.ankle_left.torque, s.ankle_right.torque};
    const Eigen::Vector2d desired = c0.head<2>() + (k >= settle ? offset : Eigen::Vector2d::Zero());
    const robot::WbcOutput& out = track ? wbc.trackCop(desired, f, t, s.imu_orientation) : wbc.output();
    cmd.q_ref = out.q_ref;
    cmd.qd_ref = out.qd_ref;
    cmd.tau_ff = out.tau_ff;
    plant.step(cmd);
    const double after = plant.time() - settle * 1e-3;
    if (after >= from - 1e-9) {
      const Eigen::Vector2d d = plant.groundTruth().cop.head<2>() - desired;
      e.x = std::max(e.x, std::fabs(d.x()));
      e.y = std::max(e.y, std::fabs(d.y()));
    }
  }
  return e;
}

// Tracked, the contact CoP is within 4 mm of a 2 cm step from 20 ms to 150 ms after it (the CoM
// then has moved by less than a millimetre: 0.5 g/h 0.02 m t^2); untracked it stays near the CoP
// standing gives, so the error is about the step.
TEST(CopTrackingOnPlant, ContactCopReachesACommandedOffsetWithin20ms) {
  const Eigen::Vector2d offset(0.02, 0.02);
  const StepError on = stepResponse(offset, 0.02, 0.15, true);
  const StepError off = stepResponse(offset, 0.02, 0.15, false);
  std::printf("20-150 ms after a (2, 2) cm step: max |contact CoP - desired| tracked %.1f / %.1f mm (x / y), "
              "untracked %.1f / %.1f mm\n", 1e3 * on.x, 1e3 * on.y, 1e3 * off.x, 1e3 * off.y);
  EXPECT_LT(on.x, 0.004);
  EXPECT_LT(on.y, 0.004);
  EXPECT_GT(off.x, 0.015);
  EXPECT_GT(off.y, 0.015);
}

}  // namespace
}  // namespace walk::sim
