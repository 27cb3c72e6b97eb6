#pragma once
// walk-lipm-plant: the reduced plant. Integrates the cart-table model of both axes at 1 kHz and
// consumes the MPC's jerk directly (no whole-body controller in this loop). It exposes its state
// through the robot's topics, so the estimator never reads ground truth:
//   plant/state: "joints" cart_x, cart_y (the cart positions and velocities, as encoders would
//                measure them), IMU specific force (xdd, ydd, g), and one ankle wrench carrying the
//                whole ground reaction m (xdd, ydd, g) at the CoP;
//   plant/ground_truth: the exact CoM and CoP.
//
// Topics
//   writes  plant/state          PlantState   every tick
//           plant/ground_truth   GroundTruth  every tick
//           system/status        ServiceStatus
//   reads   mpc/com_plan         ComPlan      waits for tick k's plan on every MPC tick (lockstep)
//           injector/perturbation Perturbation applied at its time
//           system/status        ServiceStatus readiness of the peers before tick 0
//
// Lockstep (default): state k is published, then on ticks k = 0 mod (control period / 1 ms) the
// plant waits for the plan answering k before it advances. Real time: tick k is due at
// t0 + k ms of wall time; a plan that has not arrived by then is a missed deadline and the
// previous jerk is held.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/service/gated_reader.hpp"
#include "common/lipm/lipm_model.hpp"
#include "common/scenario/scenario.hpp"

namespace walk::sim {

struct LipmPlantOptions {
  scenario::Scenario scenario;
  bool realtime = false;
  /// Lockstep: tick k is not published before k ms of wall time after the start, so the run
  /// goes no faster than the clock (answers are still awaited; none is a missed deadline).
  bool pace = false;
  std::vector<std::string> require;  ///< services that must report ready before tick 0
  double startup_timeout = 30.0;     ///< [s]
  double plan_timeout = 10.0;        ///< [s] lockstep: longest wait for one plan
  bool verbose = false;
};

struct LipmPlantReport {
  std::uint64_t ticks = 0;
  std::uint64_t missed_deadlines = 0;
  std::uint64_t perturbations_applied = 0;
  std::uint64_t perturbations_refused = 0;  ///< by the flood gate (control_gate.hpp)
  double wall_s = 0;
  double real_time_factor = 0;
};

class LipmPlant {
 public:
  /// Setup-only: creates every writer and reader.
  LipmPlant(dds::Participant& participant, LipmPlantOptions options);
  /// Runs the whole scenario. Throws std::runtime_error when a peer never becomes ready or a plan
  /// never arrives in lockstep (the message says which).
  LipmPlantReport run();
  /// The plant's status writer (for done / failed at exit).
  dds::StatusPublisher& status() { return status_; }

 private:
  void waitForPeers();
  void publishTick(std::uint64_t k);
  void applyPerturbations(std::uint64_t k);
  void takePerturbations();

  dds::Participant& participant_;
  LipmPlantOptions opt_;
  lipm::LipmParams lipm_;
  double mass_;
  dds::Writer<msg::PlantState> state_writer_;
  dds::Writer<msg::GroundTruth> truth_writer_;
  dds::StatusPublisher status_;
  dds::Reader<msg::ComPlan> plan_reader_;
  service::GatedReader<msg::Perturbation> perturbations_;  // a flood is refused (control_gate.hpp)
  dds::Reader<msg::ServiceStatus> status_reader_;

  lipm::State x_ = lipm::State::Zero(), y_ = lipm::State::Zero();
  double jerk_x_ = 0, jerk_y_ = 0;
  std::map<std::uint32_t, msg::Perturbation> pending_;
  std::set<std::uint32_t> applied_;
  LipmPlantReport report_;
  msg::PlantState state_msg_;
};

}  // namespace walk::sim
