#pragma once
// walk-estimator: the CoM state from what a robot measures (never from ground truth).
//
// Topics
//   reads   plant/state            PlantState    every tick
//           planner/footstep_plan  FootstepPlan  for the stance (latest)
//   writes  estimator/com_state    ComState      every tick, same tick as its input
//           system/status          ServiceStatus
//
// On the reduced plant ("joints" cart_x, cart_y) the cart encoders give the CoM position and
// velocity and the IMU the acceleration, and the measured CoP comes from the ankle wrenches (the
// ground reaction's moment about the origin divided by its vertical force). On the robot a
// RobotComSource (robot_source.hpp: IMU orientation, kinematics anchored on the feet in contact,
// ground reactions from the ankle sensors) plugs in through the same interface.

#include <functional>
#include <memory>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/lipm/support.hpp"
#include "common/scenario/scenario.hpp"
#include "common/service/matching.hpp"

namespace walk::estimator {

/// CoP [m] on the ground (z = 0) of the two ankle wrenches (world frame, each about its sensor
/// point p_i): total moment about the origin tau_o = sum(tau_i + p_i x F_i), CoP = (-tau_o,y,
/// tau_o,x) / F_z. Returns false when F_z is too small (no contact). Loop-safe.
bool copFromWrenches(const msg::Wrench& left, const msg::Vec3& p_left, const msg::Wrench& right,
                     const msg::Vec3& p_right, double& cop_x, double& cop_y, double& fz);

/// Turns one PlantState into a ComState (CoM position, velocity, acceleration; on the robot also
/// the measured CoP and stance, which the source computes with its own kinematics). Returns ""
/// or the reason it could not.
using ComSource = std::function<std::string(const msg::PlantState&, msg::ComState&)>;

/// The reduced plant's source: cart encoders and IMU.
std::string cartComSource(const msg::PlantState& s, msg::ComState& out, double com_height);

class Estimator {
 public:
  /// Setup-only.
  Estimator(dds::Participant& participant, const scenario::Scenario& sc, ComSource robot_source = nullptr);
  /// Setup-only: waits until the plant state has a writer and the CoM state a reader.
  /// Lockstep (default): every 1000 states, wait up to 0.5 s until every reader (the recorder)
  /// has acknowledged. Off in real time, where a dead reader would hold the loop that long.
  void setFlowControl(bool on) { flow_.setEnabled(on); }
  /// Fault injection (tests): the CoM state of the tick at this plant time [s] goes out with a NaN
  /// position and quality 1, as a broken writer would send it (the estimator's own check skipped).
  void setCorruptAt(double t) { corrupt_at_ = t; }
  bool waitForPeers(std::chrono::milliseconds timeout);
  /// One tick: waits up to `timeout` for a plant state; publishes its ComState (quality 0, status
  /// degraded, when the source failed or the state is out of range). Returns false on timeout.
  /// Loop-safe.
  bool step(std::chrono::milliseconds timeout);
  dds::StatusPublisher& status() { return status_; }
  std::uint64_t published() const { return published_; }

 private:
  scenario::Scenario sc_;
  ComSource robot_source_;
  dds::Reader<msg::PlantState> state_reader_;
  dds::Reader<msg::FootstepPlan> plan_reader_;
  dds::Writer<msg::ComState> com_writer_;
  dds::StatusPublisher status_;
  lipm::SupportSchedule schedule_;
  bool have_plan_ = false;
  double corrupt_at_ = -1.0;
  std::uint64_t published_ = 0;
  service::FlowControl flow_{"walk-estimator", 1000};
  std::uint64_t rejected_ = 0;
};

}  // namespace walk::estimator
