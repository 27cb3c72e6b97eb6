#include "services/viz/viz_service.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "service/service.hpp"

#include "dds/topics.hpp"

namespace walk::viz {

namespace {

/// A reader that never holds a writer back: BEST_EFFORT, VOLATILE (the latest samples are all a
/// 50 Hz scene needs). `exclusive` must match the writers' ownership kind (mpc/com_plan).
dds::EndpointQosOverride bestEffort(bool exclusive = false, double deadline_s = 0.0) {
  dds::EndpointQosOverride ov;
  ov.set = true;
  ov.reliable = false;
  ov.transient_local = false;
  ov.exclusive_ownership = exclusive;
  ov.deadline_s = deadline_s;
  ov.history_depth = 100;
  return ov;
}

/// Scenes are large (a few kB to tens of kB): the writers keep 2 s of them, not 5000 samples.
dds::EndpointQosOverride sceneWriter() {
  dds::EndpointQosOverride ov;
  ov.set = true;
  ov.reliable = true;
  ov.transient_local = true;
  ov.history_depth = 100;
  return ov;
}

foxglove::Time wallNow() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  foxglove::Time t;
  t.sec(static_cast<std::uint32_t>(ns / 1000000000));
  t.nsec(static_cast<std::uint32_t>(ns % 1000000000));
  return t;
}

}  // namespace

VizService::VizService(dds::Participant& participant, const VizSettings& settings,
                       const std::optional<robot::RobotConfig>& robot)
    : settings_(settings),
      builder_(robot ? SceneBuilder(settings.scene, *robot) : SceneBuilder(settings.scene)),
      state_reader_(participant, dds::topics::kPlantState, bestEffort(), 4096),
      truth_reader_(participant, dds::topics::kGroundTruth, bestEffort(), 4096),
      com_reader_(participant, dds::topics::kComState, bestEffort(), 4096),
      // mpc/com_plan is an exclusive-ownership stream: the reader must say so to match, and its
      // deadline (the writers' 50 ms) lets a standby's plans through once the primary stops.
      plan_reader_(participant, dds::topics::kComPlan, bestEffort(true, 0.05), 1024),
      steps_reader_(participant, dds::topics::kFootstepPlan),
      push_reader_(participant, dds::topics::kPerturbation),
      scene_writer_(participant, topics::kScene, sceneWriter()),
      tf_writer_(participant, topics::kTf, sceneWriter()),
      limits_writer_(participant, topics::kCopLimits, sceneWriter()),
      status_(participant, "walk-viz") {
  if (settings_.period_ticks == 0) throw std::invalid_argument("walk-viz: period_ticks must be >= 1, got 0");
}

int VizService::step(std::chrono::milliseconds timeout) {
  msg::FootstepPlan plan;
  while (steps_reader_.take(plan)) in_.steps = plan;
  msg::Perturbation push;
  while (push_reader_.take(push)) {
    in_.push = push;
    // A request for "now" (time <= the plant time) hits at the next tick.
    in_.push_time = std::max(push.time(), last_time_);
  }
  msg::ComState com;
  while (com_reader_.take(com)) in_.com = com;
  msg::ComPlan cp;
  while (plan_reader_.take(cp)) in_.plan = cp;
  msg::PlantState s;
  while (state_reader_.take(s)) {
    const std::size_t i = static_cast<std::size_t>(s.tick() % states_.size());
    states_[i] = std::move(s);
  }
  int scenes = 0;
  msg::GroundTruth g;
  bool any = truth_reader_.waitForSample(g, timeout);
  while (any) {
    last_time_ = g.time();
    const std::uint64_t slot = g.tick() / settings_.period_ticks;
    if (!last_slot_ || slot > *last_slot_) {
      last_slot_ = slot;
      publish(g);
      ++scenes;
    }
    any = truth_reader_.take(g);
  }
  return scenes;
}

void VizService::publish(const msg::GroundTruth& truth) {
  in_.truth = truth;
  // The encoders of the same tick if they are here, else the newest earlier ones held.
  in_.state.reset();
  for (std::size_t back = 0; back < states_.size() && back <= truth.tick(); ++back) {
    const auto& s = states_[static_cast<std::size_t>((truth.tick() - back) % states_.size())];
    if (s && s->tick() == truth.tick() - back) {
      in_.state = s;
      break;
    }
  }
  const auto stamp = wallNow();
  scene_writer_.write(builder_.scene(in_, stamp));
  tf_writer_.write(builder_.transforms(in_, stamp));
  if (in_.steps && !in_.steps->phases().empty()) {
    try {
      const auto schedule = service::toSchedule(*in_.steps);
      const double t = truth.time();
      const auto& phase = schedule.phases()[static_cast<std::size_t>(schedule.phaseAt(t))];
      const lipm::Box b = phase.bounds.inset(settings_.scene.inset);
      msg::SupportPhase out;
      out.t_start(phase.t_start);
      out.t_end(phase.t_end);
      out.stance(static_cast<std::int32_t>(phase.stance));
      out.x_min(b.x_min);
      out.x_max(b.x_max);
      out.y_min(b.y_min);
      out.y_max(b.y_max);
      limits_writer_.write(out);
    } catch (const std::invalid_argument&) {
      // No limits from an invalid plan; the scene says so by drawing none.
    }
  }
  ++published_;
}

}  // namespace walk::viz
