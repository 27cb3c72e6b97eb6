#pragma once
// walk-plant: the Simbody robot (walk::sim::Plant) as the lockstep master of the distributed
// system.
//
// Topics
//   writes  plant/state           PlantState    every tick: joint encoders, trunk IMU, ankle
//                                               wrenches (world axes, at the ankle sensors) and
//                                               the ankle sensor positions in the base frame
//                                               (from the encoders)
//           plant/ground_truth    GroundTruth   every tick (evaluation and recording only)
//           system/status         ServiceStatus starting, running, done or failed
//   reads   wbc/joint_command     JointCommand  waits for tick k's command on every tick; the
//                                               joint order (joint_names) is checked once, on
//                                               the first command that carries it (walk-wbc's
//                                               first), not on every tick
//           injector/perturbation Perturbation  applied at its time, once per id
//           system/status         ServiceStatus readiness of the peers before tick 0
//
// Lockstep (default): state k is published, then the plant waits for the joint command that
// answers k before it advances to k + 1. Real time: tick k is due at t0 + k ms of wall time; a
// command that has not arrived by then (or within 0.6 ms of the state, when the tick itself
// started late) is a missed deadline and the servos go on along the last reference at its
// velocity (and with its feed-forward) for hold_extrapolate seconds, then hold its position.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/service/gated_reader.hpp"
#include "sim/plant/plant.hpp"
#include "common/scenario/scenario.hpp"

namespace walk::sim {

struct PlantServiceOptions {
  scenario::Scenario scenario;
  std::string robot_config;          ///< robot YAML ("" = the default robot)
  bool realtime = false;
  /// Lockstep: tick k is not published before k ms of wall time after the start, so the run
  /// goes no faster than the clock (answers are still awaited; none is a missed deadline).
  bool pace = false;
  std::vector<std::string> require;  ///< services that must report ready before tick 0
  double startup_timeout = 30.0;     ///< [s]
  double command_timeout = 10.0;     ///< [s] lockstep: longest wait for one joint command
  /// [s] the run ends this long after the fall flag rises (the rest of a fall says nothing and a
  /// body tumbling on the ground can stall the integrator); <= 0: run to the scenario's end.
  double stop_after_fall = 0.5;
  double imu_noise = 0.0;            ///< scale of the IMU noise (1: 1 mrad, 2 mrad/s, 0.02 m/s^2)
  std::uint32_t seed = 1;
  /// CPodes relative accuracy (1e-2 against 1e-3: README, "Speed" under "CoP tracking").
  double accuracy = 1e-2;
  bool verbose = false;
  /// Fault injection: this fraction of the joint commands (drawn with `seed`) is treated as lost
  /// after it arrived, as a missed real-time deadline would be; deterministic in lockstep.
  double drop_commands = 0.0;
  /// How a lost command is held (see holdLastReference): extrapolate the last reference at its
  /// velocity for this long [s], then hold its position (0: hold at once with zero velocity).
  double hold_extrapolate = 0.02;
};

struct PlantServiceReport {
  std::uint64_t ticks = 0;
  std::uint64_t missed_deadlines = 0;
  std::uint64_t perturbations_applied = 0;
  std::uint64_t perturbations_refused = 0;  ///< by the flood gate (control_gate.hpp)
  std::uint64_t rejected_commands = 0;
  std::uint64_t dropped_commands = 0;  ///< lost on purpose (PlantServiceOptions::drop_commands)
  double wall_s = 0;
  double real_time_factor = 0;       ///< simulated / wall time of the whole loop
  double plant_real_time_factor = 0; ///< simulated / wall time spent in Plant::step alone
  double plant_cpu_per_sim_s = 0;    ///< CPU seconds of Plant::step per simulated second
  bool fell = false;
};

class PlantService {
 public:
  /// Setup-only: builds the Simbody plant (with an impactor body when the scenario's push uses
  /// the impactor model, its mass fixed from the scenario) and every writer and reader.
  PlantService(dds::Participant& participant, PlantServiceOptions options);
  /// Runs the whole scenario. Throws std::runtime_error when a peer never becomes ready or a
  /// command never arrives in lockstep (the message says which).
  PlantServiceReport run();
  dds::StatusPublisher& status() { return status_; }
  const Plant& plant() const { return plant_; }

 private:
  void waitForPeers();
  void publishTick();
  void takePerturbations();
  /// Once, on the first command with joint_names: throws std::runtime_error (naming both orders)
  /// unless they are the plant's joint order. Commands without names are in the plant's order.
  void checkJointNames(const msg::JointCommand& c);
  /// Fills cmd_ from a received command; "" or the reason it was rejected.
  std::string acceptCommand(const msg::JointCommand& c);
  void holdLastReference();
  bool dropThisCommand();

  PlantServiceOptions opt_;
  Plant plant_;
  robot::RobotModel kin_;  // encoder kinematics for the ankle positions in the base frame
  int ankle_frame_[2] = {0, 0};
  dds::Writer<msg::PlantState> state_writer_;
  dds::Writer<msg::GroundTruth> truth_writer_;
  dds::StatusPublisher status_;
  dds::Reader<msg::JointCommand> command_reader_;
  service::GatedReader<msg::Perturbation> perturbations_;  // a flood is refused (control_gate.hpp)
  dds::Reader<msg::ServiceStatus> status_reader_;

  JointCommand cmd_;
  bool names_checked_ = false;  ///< checkJointNames saw the commands' joint_names
  double held_for_ = 0.0;  ///< [s] the current command has been held (extrapolated) this long
  std::uint64_t drop_state_ = 0;  ///< generator of drop_commands
  std::set<std::uint32_t> seen_perturbations_;
  PlantServiceReport report_;
  msg::PlantState state_msg_;
  msg::GroundTruth truth_msg_;
  Eigen::VectorXd q_kin_, v_kin_;
};

/// PlantConfig for a scenario: the impactor body (mass = push fraction x scenario robot mass)
/// when its push uses the impactor model, IMU noise scaled by `imu_noise`.
PlantConfig plantConfigFor(const scenario::Scenario& sc, const std::string& robot_config, double imu_noise,
                           std::uint32_t seed, double accuracy);

}  // namespace walk::sim
