#include "services/footstep_planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/dds/topics.hpp"
#include "common/service/convert.hpp"
#include "common/service/validate.hpp"

namespace walk::planner {

lipm::SupportSchedule planFor(const msg::WalkCommand& cmd, const lipm::WalkParams& base,
                              const lipm::SupportSchedule* current, double now) {
  lipm::WalkParams w = service::toWalkParams(cmd, base);
  if (!cmd.start()) {
    // Stop: finish the current step, then stand on both feet from its end on.
    if (!current) throw std::invalid_argument("stop: there is no plan to stop");
    std::vector<lipm::SupportPhase> ph;
    for (const auto& p : current->phases()) {
      if (p.t_start > now && p.stance == lipm::Stance::Double) {
        ph.push_back(p);
        ph.back().t_end = std::max(p.t_end, now + 1e3);
        break;
      }
      ph.push_back(p);
    }
    std::vector<lipm::Footstep> steps;
    for (const auto& f : current->footsteps())
      if (f.touchdown_time <= ph.back().t_start + 1e-9) steps.push_back(f);
    return lipm::SupportSchedule(ph, steps);
  }
  // The walk must start in the future and end after it starts.
  const double dur = w.steps * w.single_support + std::max(0, w.steps - 1) * w.double_support;
  if (w.start_time < now + 0.2) {
    const double shift = std::ceil((now + 0.5) / 0.1 - 1e-9) * 0.1 - w.start_time;
    w.start_time += shift;
    w.end_time += shift;
  }
  if (w.end_time < w.start_time + dur) w.end_time = w.start_time + dur + 2.0;
  // Reach: a footprint more than 0.6 m from the previous one in x, or feet closer than a foot
  // width, is beyond what the robot can do.
  if (std::fabs(w.step_length) > 0.4) {
    std::ostringstream os;
    os << "walk.step_length = " << w.step_length << " m is beyond reach (|step_length| <= 0.4 m)";
    throw std::invalid_argument(os.str());
  }
  if (w.step_width < w.foot_width + 0.01) {
    std::ostringstream os;
    os << "walk.step_width = " << w.step_width << " m makes the feet cross or touch (>= foot_width + 0.01 = "
       << w.foot_width + 0.01 << " m)";
    throw std::invalid_argument(os.str());
  }
  w.validate();
  lipm::SupportSchedule fresh = lipm::makeWalk(w);
  if (!current) return fresh;
  // Continue from the current plan: keep its phases up to the new start, in double support.
  const int i = current->phaseAt(w.start_time);
  const auto& at = current->phases()[static_cast<std::size_t>(i)];
  if (at.stance != lipm::Stance::Double)
    throw std::invalid_argument("the new walk would start at t = " + std::to_string(w.start_time) +
                                " s, during a single support of the current plan");
  // Offset the new walk to where the feet are.
  const double ox = 0.5 * (at.bounds.x_min + at.bounds.x_max);
  std::vector<lipm::SupportPhase> ph;
  for (const auto& p : current->phases()) {
    if (p.t_start >= w.start_time - 1e-9) break;
    ph.push_back(p);
  }
  if (!ph.empty()) ph.back().t_end = std::min(ph.back().t_end, w.start_time);
  bool first = true;
  for (auto p : fresh.phases()) {
    p.bounds.x_min += ox;
    p.bounds.x_max += ox;
    if (p.t_end <= w.start_time + 1e-9) continue;
    if (first && !ph.empty()) {
      p.t_start = ph.back().t_end;
      first = false;
    }
    if (ph.empty()) p.t_start = std::min(p.t_start, 0.0);
    first = false;
    ph.push_back(p);
  }
  std::vector<lipm::Footstep> steps;
  for (const auto& f : current->footsteps())
    if (f.touchdown_time <= w.start_time + 1e-9) steps.push_back(f);
  for (auto f : fresh.footsteps()) {
    f.x += ox;
    steps.push_back(f);
  }
  return lipm::SupportSchedule(ph, steps);
}

lipm::SupportSchedule trimPast(const lipm::SupportSchedule& s, double cut) {
  const auto& phases = s.phases();
  std::size_t first = 0;
  while (first + 1 < phases.size() && phases[first].t_end <= cut) ++first;
  if (first == 0) return s;
  std::vector<lipm::SupportPhase> ph(phases.begin() + static_cast<std::ptrdiff_t>(first), phases.end());
  // The last footstep of each side that landed by the cut stays.
  int last_landed[2] = {-1, -1};
  const auto& steps = s.footsteps();
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (steps[i].touchdown_time <= cut) last_landed[steps[i].side == lipm::Stance::Left ? 0 : 1] = static_cast<int>(i);
  std::vector<lipm::Footstep> kept;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const int idx = static_cast<int>(i);
    if (steps[i].touchdown_time > cut || idx == last_landed[0] || idx == last_landed[1]) kept.push_back(steps[i]);
  }
  return lipm::SupportSchedule(std::move(ph), std::move(kept));
}

Planner::Planner(dds::Participant& participant, const scenario::Scenario& sc)
    : sc_(sc),
      cmd_reader_(participant, dds::topics::kWalkCommand, 16),
      com_reader_(participant, dds::topics::kComState, 8),
      plan_writer_(participant, dds::topics::kFootstepPlan),
      status_(participant, "walk-planner") {}

void Planner::publish(const lipm::SupportSchedule& s, const lipm::WalkParams& w) {
  current_ = s;
  have_current_ = true;
  ++plan_id_;
  plan_writer_.write(service::toPlanMsg(s, w, plan_id_, tick_));
}

void Planner::publishInitial() { publish(lipm::makeWalk(sc_.walk), sc_.walk); }

void Planner::step(std::chrono::milliseconds timeout) {
  if (auto c = com_reader_.latest()) {
    now_ = c->time();
    tick_ = c->tick();
  }
  auto wait = timeout;
  if (gate_.holding())
    wait = std::min(timeout, std::chrono::milliseconds(1 + static_cast<long>(1000 * gate_.untilRelease(service::gateClock()))));
  dds::Received<msg::WalkCommand> r;
  if (cmd_reader_.waitForSample(r, wait)) {
    gate_.offer(std::move(r.data), service::arrivalTime(r.meta.reception_time_ns));
    while (cmd_reader_.take(r)) gate_.offer(std::move(r.data), service::arrivalTime(r.meta.reception_time_ns));
  }
  while (auto c = gate_.release(service::gateClock())) apply(*c);
  reportFlood();
}

service::ControlGateCounts Planner::commandCounts() const {
  auto c = gate_.counts();
  c.refused += cmd_reader_.dropped();
  return c;
}

void Planner::reportFlood() {
  const auto refused = commandCounts().refused;
  if (service::floodNews(refused, refused_reported_))
    status_.publishError(dds::status::kDegraded, service::floodMessage(refused, dds::topics::kWalkCommand));
}

void Planner::apply(const msg::WalkCommand& cmd) {
  // A command is acted on once, however often it arrives (a tool that repeats it, a writer's kept
  // history delivered again after a re-match).
  const auto seen_end = applied_ids_.begin() + static_cast<std::ptrdiff_t>(std::min(next_applied_, applied_ids_.size()));
  if (std::find(applied_ids_.begin(), seen_end, cmd.id()) != seen_end) return;
  applied_ids_[next_applied_++ % applied_ids_.size()] = cmd.id();
  const std::string err = cmd.start() ? service::checkWalkCommand(cmd) : "";
  if (!err.empty()) {
    status_.publishError(dds::status::kRunning, "walk command " + std::to_string(cmd.id()) + " refused: " + err);
    return;
  }
  try {
    // 10 s of the past stay in each plan (what a late reader or a replay looks back on).
    const auto s = trimPast(planFor(cmd, sc_.walk, have_current_ ? &current_ : nullptr, now_), now_ - 10.0);
    publish(s, service::toWalkParams(cmd, sc_.walk));
    status_.publish(dds::status::kRunning, tick_, now_);
  } catch (const std::invalid_argument& e) {
    status_.publishError(dds::status::kRunning, "walk command " + std::to_string(cmd.id()) + " refused: " + e.what());
  }
}

}  // namespace walk::planner
