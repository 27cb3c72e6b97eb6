#pragma once
// walk-injector: publishes the scenario's perturbation (DESIGN.md: a mass M = fraction * robot
// mass falling from 0.5 m hits the trunk from the side at t = 2.5 s) ahead of its time, so that
// the plant applies it at exactly that tick, and reports when the plant time passes it.
//
// Topics
//   reads   plant/state            PlantState    for the plant time
//   writes  injector/perturbation  Perturbation  TRANSIENT_LOCAL
//           system/status          ServiceStatus

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/scenario/scenario.hpp"

namespace walk::injector {

/// The Perturbation sample of a push: M = fraction * robot_mass, v = sqrt(2 g h), impulse M v,
/// direction (0, +-1, 0), at the trunk's mid-height. Loop-safe.
msg::Perturbation makePerturbation(std::uint32_t id, const scenario::PushSpec& push, double robot_mass,
                                   double gravity);

class Injector {
 public:
  Injector(dds::Participant& participant, const scenario::Scenario& sc);
  /// Publishes the scheduled perturbation, if the scenario has one (after a reader matched).
  bool publishScheduled(std::chrono::milliseconds timeout);
  /// Follows the plant time; returns true once the perturbation time has passed.
  bool step(std::chrono::milliseconds timeout);
  dds::StatusPublisher& status() { return status_; }

 private:
  scenario::Scenario sc_;
  dds::Reader<msg::PlantState> state_reader_;
  dds::Writer<msg::Perturbation> writer_;
  dds::StatusPublisher status_;
  bool reported_ = false;
};

}  // namespace walk::injector
