#pragma once
// walk-viz: the walk as a 3D scene for Foxglove, every 20 ms of plant time (50 Hz), from what the
// system already publishes. A pure reader beside the control loop: the 1 kHz streams are read
// BEST_EFFORT and VOLATILE, so no writer ever waits for walk-viz (lockstep flow control waits
// for reliable readers only) and a lockstep run's result does not depend on it. They are read
// raw and decoded only when a scene needs them (the tick is peeked from the CDR bytes), so
// walk-viz spends little CPU beside the loop's processes.
//
// Topics
//   reads   plant/state            PlantState     BEST_EFFORT  encoders (robot)
//           plant/ground_truth     GroundTruth    BEST_EFFORT  base pose, CoM, contact CoP; its tick paces the scene
//           estimator/com_state    ComState       BEST_EFFORT  measured CoP, estimated CoM
//           mpc/com_plan           ComPlan        BEST_EFFORT  planned CoP and CoM over the horizon
//           planner/footstep_plan  FootstepPlan   TRANSIENT_LOCAL  footsteps, CoP bounds
//           injector/perturbation  Perturbation   TRANSIENT_LOCAL  the push
//   writes  viz/scene              foxglove::SceneUpdate      (services/viz/scene.hpp lists the entities)
//           viz/tf                 foxglove::FrameTransforms  world <- base and every robot body
//           viz/cop_limits         SupportPhase   the current phase's CoP bounds with the MPC's inset, for plots
//           system/status          ServiceStatus

#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "common/dds/participant.hpp"
#include "common/dds/raw.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/dds/writer.hpp"
#include "common/scenario/scenario.hpp"
#include "services/viz/scene.hpp"

namespace walk::viz {

namespace topics {
inline constexpr const char* kScene = "viz/scene";
inline constexpr const char* kTf = "viz/tf";
inline constexpr const char* kCopLimits = "viz/cop_limits";
}  // namespace topics

struct VizSettings {
  std::uint64_t period_ticks = 20;  ///< plant ticks between scenes (20 ms: 50 Hz of plant time)
  SceneSettings scene;
};

class VizService {
 public:
  /// Setup-only. `robot`: the robot the plant simulates, or nullopt for the reduced plant.
  VizService(dds::Participant& participant, const VizSettings& settings,
             const std::optional<robot::RobotConfig>& robot);
  /// Takes every queued sample; publishes one scene for each new 20 ms slot of ground-truth
  /// ticks. Returns the number of scenes published. Waits up to `timeout` for ground truth.
  int step(std::chrono::milliseconds timeout);
  std::uint64_t published() const { return published_; }
  dds::StatusPublisher& status() { return status_; }

 private:
  void publish(const msg::GroundTruth& truth);

  VizSettings settings_;
  SceneBuilder builder_;
  dds::RawReader state_reader_;
  dds::RawReader truth_reader_;
  dds::RawReader com_reader_;
  dds::RawReader plan_reader_;
  dds::Reader<msg::FootstepPlan> steps_reader_;
  dds::Reader<msg::Perturbation> push_reader_;
  dds::Writer<foxglove::SceneUpdate> scene_writer_;
  dds::Writer<foxglove::FrameTransforms> tf_writer_;
  dds::Writer<msg::SupportPhase> limits_writer_;
  dds::StatusPublisher status_;

  SceneInputs in_;
  /// Serialized states, one per scene slot (tick / period_ticks) of the last 64 slots (the
  /// slot's earliest state that came), so a scene poses the robot with the encoders of its own
  /// ground-truth tick, or the newest earlier ones, even when walk-viz runs up to 64 slots (1.28 s
  /// at the default 20 ticks) behind the stream (a ring of single ticks would cover only 64 ms).
  struct HeldState {
    dds::RawSample raw;
    std::uint64_t tick = 0;
    std::uint64_t slot = 0;
    bool valid = false;
  };
  std::array<HeldState, 64> states_;
  dds::RawSample com_raw_, plan_raw_;  ///< the newest of each, decoded at the next scene
  std::optional<std::uint64_t> last_slot_;
  std::uint64_t published_ = 0;
  double last_time_ = 0.0;
};

}  // namespace walk::viz
