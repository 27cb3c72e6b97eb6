#include "services/viz/viz_service.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "common/service/convert.hpp"

#include "common/dds/topics.hpp"

namespace walk::viz {

namespace {

/// A raw reader that never holds a writer back: BEST_EFFORT, VOLATILE (the latest samples are
/// all a 50 Hz scene needs). `exclusive` must match the writers' ownership kind (mpc/com_plan);
/// its deadline (the writers' 50 ms) lets a standby's plans through once the primary stops.
dds::RawTopic bestEffort(const char* topic, const char* type_name, bool exclusive = false, double deadline_s = 0.0) {
  dds::RawTopic t;
  t.topic = topic;
  t.type_name = type_name;
  t.keyed = false;
  t.exclusive_ownership = exclusive;
  t.reliable = false;
  t.transient_local = false;
  t.deadline_s = deadline_s;
  return t;
}

/// The tick of a serialized PlantState, GroundTruth, ComState or ComPlan: their first member, a
/// little- or big-endian uint64 right after the 4-byte encapsulation header. false if too short.
bool peekTick(const std::vector<std::uint8_t>& b, std::uint64_t& tick) {
  if (b.size() < 12) return false;
  const bool little = b[1] == 1;
  tick = 0;
  for (int i = 0; i < 8; ++i) {
    const std::uint64_t byte = b[static_cast<std::size_t>(little ? 4 + i : 11 - i)];
    tick |= byte << (8 * i);
  }
  return true;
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
      state_reader_(participant, bestEffort(dds::topics::kPlantState, dds::MsgType<msg::PlantState>::kName), 4096, 100),
      truth_reader_(participant, bestEffort(dds::topics::kGroundTruth, dds::MsgType<msg::GroundTruth>::kName), 4096,
                    100),
      com_reader_(participant, bestEffort(dds::topics::kComState, dds::MsgType<msg::ComState>::kName), 4096, 100),
      plan_reader_(participant, bestEffort(dds::topics::kComPlan, dds::MsgType<msg::ComPlan>::kName, true, 0.05), 1024,
                   100),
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
  dds::RawSample raw;
  while (com_reader_.take(raw)) com_raw_ = std::move(raw);
  while (plan_reader_.take(raw)) plan_raw_ = std::move(raw);
  std::uint64_t tick = 0;
  while (state_reader_.take(raw)) {
    if (!peekTick(raw.payload, tick)) continue;
    const std::uint64_t slot = tick / settings_.period_ticks;
    HeldState& h = states_[static_cast<std::size_t>(slot % states_.size())];
    if (!h.valid || h.slot != slot || tick < h.tick) {
      h.raw = std::move(raw);
      h.tick = tick;
      h.slot = slot;
      h.valid = true;
    }
  }
  int scenes = 0;
  bool any = truth_reader_.waitForSample(raw, timeout);
  while (any) {
    if (peekTick(raw.payload, tick)) {
      const std::uint64_t slot = tick / settings_.period_ticks;
      msg::GroundTruth g;
      if ((!last_slot_ || slot > *last_slot_) && dds::decodeCdr(raw.payload, g)) {
        last_slot_ = slot;
        last_time_ = g.time();
        publish(g);
        ++scenes;
      }
    }
    any = truth_reader_.take(raw);
  }
  return scenes;
}

void VizService::publish(const msg::GroundTruth& truth) {
  in_.truth = truth;
  // The encoders of the same tick if they are here, else the newest earlier ones held.
  in_.state.reset();
  const std::uint64_t slot = truth.tick() / settings_.period_ticks;
  for (std::uint64_t back = 0; back < states_.size() && back <= slot; ++back) {
    const HeldState& h = states_[static_cast<std::size_t>((slot - back) % states_.size())];
    msg::PlantState decoded;
    if (h.valid && h.slot == slot - back && h.tick <= truth.tick() && dds::decodeCdr(h.raw.payload, decoded)) {
      in_.state = std::move(decoded);
      break;
    }
  }
  if (!com_raw_.payload.empty()) {
    msg::ComState c;
    if (dds::decodeCdr(com_raw_.payload, c)) in_.com = std::move(c);
    com_raw_.payload.clear();
  }
  if (!plan_raw_.payload.empty()) {
    msg::ComPlan p;
    if (dds::decodeCdr(plan_raw_.payload, p)) in_.plan = std::move(p);
    plan_raw_.payload.clear();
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
