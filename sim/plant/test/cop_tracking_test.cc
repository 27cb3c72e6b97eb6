// CoP tracking on the Simbody plant in one process: a standing robot, the whole-body controller
// holding its CoM, and robot::CopTracking (through WholeBodyController::trackCop) asked for a CoP
// away from the one standing gives.

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "plant/plant.hpp"
#include "robot/wbc.hpp"

namespace walk::sim {
namespace {

struct StepResponse {
  std::vector<Eigen::Vector2d> cop;  // contact CoP (ground truth) per ms after the step
  Eigen::Vector2d before = Eigen::Vector2d::Zero();
};

// Stands 1 s with the desired CoP under the CoM, then asks for `offset` from there for `hold` s.
StepResponse stepResponse(const Eigen::Vector2d& offset, double hold, bool track, bool verbose) {
  Plant plant;
  plant.resetToStart();
  const robot::RobotConfig cfg = robot::loadRobotConfig(plant.config().robot_config);
  robot::WbcSettings ws;
  if (std::getenv("KA")) ws.cop.ankle_gain = std::atof(std::getenv("KA"));
  if (std::getenv("KF")) ws.cop.force_gain = std::atof(std::getenv("KF"));
  robot::WholeBodyController wbc(cfg, ws);
  wbc.reset(plant.groundTruth().q);
  wbc.setPlan(robot::FootstepPlan());
  const Eigen::Vector3d c0 = plant.groundTruth().com_position;
  JointCommand cmd;
  StepResponse r;
  const int settle = 1000, n = settle + static_cast<int>(std::lround(hold * 1000));
  for (int k = 0; k < n; ++k) {
    robot::WbcInput in;
    in.time = plant.time();
    in.com.position = c0;
    wbc.step(in);
    const Sensors& s = plant.sensors();
    const Eigen::Vector3d f[2] = {s.ankle_left.force, s.ankle_right.force};
    const Eigen::Vector3d t[2] = {s.ankle_left.torque, s.ankle_right.torque};
    const Eigen::Vector2d desired = c0.head<2>() + (k >= settle ? offset : Eigen::Vector2d::Zero());
    cmd.q_ref = wbc.output().q_ref;
    cmd.qd_ref = wbc.output().qd_ref;
    cmd.tau_ff = wbc.output().tau_ff;
    const robot::WbcOutput& out = wbc.trackCop(desired, f, t);
    if (track) {
      cmd.q_ref = out.q_ref;
      cmd.qd_ref = out.qd_ref;
    }
    plant.step(cmd);
    const Eigen::Vector2d cop = plant.groundTruth().cop.head<2>();
    if (k == settle - 1) r.before = cop;
    if (k >= settle) r.cop.push_back(cop);
    if (verbose && (k % 10 == 0 || k < 40))
      std::printf("pitchL %.4f rollL %.4f liftL %.4f t %.3f cop %.4f %.4f desired %.4f %.4f measured %.4f %.4f com %.4f %.4f\n", wbc.copTracking().foot[0].pitch, wbc.copTracking().foot[0].roll, wbc.copTracking().foot[0].lift, plant.time(), cop.x(),
                  cop.y(), desired.x(), desired.y(), wbc.copTracking().measured_cop.x(),
                  wbc.copTracking().measured_cop.y(), plant.groundTruth().com_position.x(),
                  plant.groundTruth().com_position.y());
  }
  return r;
}

TEST(CopTrackingOnPlant, Explore) {
  const bool verbose = std::getenv("WALK_VERBOSE") != nullptr;
  const StepResponse r = stepResponse(Eigen::Vector2d(0.02, 0.02), 0.3, std::getenv("TRACK") != nullptr, verbose);
  (void)r;
}

}  // namespace
}  // namespace walk::sim
