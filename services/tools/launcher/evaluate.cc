#include "services/tools/launcher/evaluate.hpp"

#include <algorithm>
#include <utility>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/lipm/plant_period.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"
#include "common/plot/figure.hpp"
#include "common/service/convert.hpp"

namespace walk::launcher {

namespace {
/// The longest wall-clock wait [ns] from one tick's first sample to the next tick's, over the
/// ticks `from`..`to` of `seen` (tick -> log time); `after` gets the tick before it.
std::uint64_t longestWait(const std::map<std::uint64_t, std::uint64_t>& seen, std::uint64_t from, std::uint64_t to,
                          std::uint64_t* after = nullptr) {
  std::uint64_t longest = 0;
  auto it = seen.lower_bound(from);
  if (it == seen.end()) return 0;
  for (auto prev = it++; it != seen.end() && prev->first <= to; prev = it++) {
    if (it->second > prev->second && it->second - prev->second > longest) {
      longest = it->second - prev->second;
      if (after) *after = prev->first;
    }
  }
  return longest;
}

struct TickSet {
  std::map<std::uint64_t, std::uint64_t> seen;       // tick -> log time of its first sample [ns]
  std::map<std::uint64_t, std::uint64_t> published;  // tick -> publish time of its first sample [ns]
  std::uint64_t count = 0, dup = 0, back = 0, last = 0;
  void add(std::uint64_t t, std::uint64_t log_ns, std::uint64_t publish_ns) {
    if (count > 0 && t < last) ++back;
    last = t;
    ++count;
    if (!seen.emplace(t, log_ns).second) ++dup;
    published.emplace(t, publish_ns);
  }
  /// Once, at the end: the counts, and the ticks' log times moved into the result.
  TopicCount finish(std::uint64_t period) {
    TopicCount c;
    c.count = count;
    c.duplicates = dup;
    c.out_of_order = back;
    c.distinct_ticks = seen.size();
    if (seen.empty()) return c;
    c.first_tick = seen.begin()->first;
    c.last_tick = seen.rbegin()->first;
    // The longest wall-clock wait for a new tick (with a hot standby, the failover).
    c.max_gap_ns = longestWait(seen, c.first_tick, c.last_tick, &c.max_gap_after_tick);
    const std::uint64_t expected = (c.last_tick - c.first_tick) / period + 1;
    c.missing_ticks = expected > seen.size() ? expected - seen.size() : 0;
    c.first_seen_ns = std::move(seen);
    return c;
  }
};
}  // namespace

std::uint64_t TopicCount::longestWaitNear(std::uint64_t tick, std::uint64_t window) const {
  return longestWait(first_seen_ns, tick > window ? tick - window : 0, tick + window);
}

std::string Evaluation::toJson() const {
  std::ostringstream os;
  os << std::setprecision(9) << "{\"file\":\"" << file << "\",\"truncated\":" << (truncated ? "true" : "false")
     << ",\"survived\":" << (survived ? "true" : "false") << ",\"reason\":\"" << reason << "\",\"fell\":"
     << (fell ? "true" : "false") << ",\"max_tilt_deg\":" << max_tilt_deg << ",\"min_com_height\":" << min_com_height
     << ",\"min_margin_true_outside_impact\":" << min_margin_true_outside_impact
     << ",\"relaxed_plans\":" << relaxed_plans;
  if (!verdict_by.empty())
    os << ",\"verdict_by\":\"" << verdict_by << "\",\"plan_check\":{\"survived\":"
       << (plan_check_survived ? "true" : "false") << ",\"reason\":\"" << plan_check_reason << "\"}";
  if (failover_ms >= 0) os << ",\"failover_ms\":" << failover_ms;
  if (command_latency.count > 0)
    os << ",\"command_latency\":{\"topic\":\"" << command_latency.topic << "\",\"ticks\":" << command_latency.count
       << ",\"median_ms\":" << command_latency.median_ms << ",\"p99_ms\":" << command_latency.p99_ms
       << ",\"max_ms\":" << command_latency.max_ms << ",\"over_1ms\":" << command_latency.over_1ms << "}";
  os << ",\"failed_plans\":" << failed_plans << ",\"lipm_summary\":"
     << summary.toJson() << ",\"messages\":{";
  bool first = true;
  for (const auto& [t, n] : messages) {
    os << (first ? "" : ",") << "\"" << t << "\":" << n;
    first = false;
  }
  os << "},\"ticks\":{";
  first = true;
  for (const auto& [t, c] : ticks) {
    os << (first ? "" : ",") << "\"" << t << "\":{\"count\":" << c.count << ",\"first\":" << c.first_tick
       << ",\"last\":" << c.last_tick << ",\"distinct\":" << c.distinct_ticks << ",\"missing\":" << c.missing_ticks
       << ",\"duplicates\":" << c.duplicates << ",\"out_of_order\":" << c.out_of_order << ",\"max_gap_ms\":" << static_cast<double>(c.max_gap_ns) / 1e6
       << ",\"max_gap_after_tick\":" << c.max_gap_after_tick << "}";
    first = false;
  }
  os << "}}";
  return os.str();
}

Evaluation evaluateRecording(const std::string& path, double inset, double impact_window) {
  return evaluateRecordings({path}, inset, impact_window);
}

Evaluation evaluateRecordings(const std::vector<std::string>& paths, double inset, double impact_window) {
  return evaluate(recording::read(paths), inset, impact_window);
}

namespace {

// The footstep plan in force while walking through the recording: the last valid one recorded
// before a sample.
struct PlanInForce {
  lipm::SupportSchedule schedule;
  bool have_plan = false;
  msg::FootstepPlan steps_msg;
  std::size_t next = 0;
  void upTo(const recording::Recording& rec, std::size_t seq) {
    for (; next < rec.footstep_plans.size() && rec.footstep_plans[next].seq < seq; ++next) {
      try {
        schedule = service::toSchedule(rec.footstep_plans[next].msg);
        have_plan = true;
        steps_msg = rec.footstep_plans[next].msg;
      } catch (const std::invalid_argument&) {
      }
    }
  }
};

// One record per ground-truth sample, with the support of the plan in force and the jerk the MPC
// chose at that tick; the fall criteria on the way.
void readSamples(const recording::Recording& rec, double inset, PlanInForce& plan, Evaluation& e) {
  for (const auto& s : rec.truth) {
    const msg::GroundTruth& gt = s.msg;
    plan.upTo(rec, s.seq);
    lipm::TickRecord r;
    r.t = gt.time();
    const service::AxisStates c = service::toLipmStates(gt);
    r.x = c.x;
    r.y = c.y;
    r.cop_x = gt.cop().x();
    r.cop_y = gt.cop().y();
    if (plan.have_plan) {
      r.bounds_true = plan.schedule.boundsAt(r.t);
      r.bounds = r.bounds_true.inset(inset);
    }
    if (const msg::ComPlan* p = rec.planOfTick(gt.tick()); p != nullptr && std::fabs(p->time() - r.t) < 1e-9) {
      r.jerk_x = p->jerk().x();
      r.jerk_y = p->jerk().y();
    }
    e.samples.push_back(r);
    e.fell = e.fell || gt.fall();
    e.max_tilt_deg = std::max(e.max_tilt_deg, gt.trunk_tilt() * 180.0 / M_PI);
    e.min_com_height = std::min(e.min_com_height, gt.com_position().z());
  }
  plan.upTo(rec, static_cast<std::size_t>(-1));
}

// The command's latency: from the plant's state of a tick to the answer the plant waits for (the
// joint command on the robot, the plan on the reduced plant), by the writers' source timestamps
// (one clock on one host).
CommandLatency commandLatency(const std::map<std::string, TickSet>& ticksets) {
  CommandLatency l;
  const auto state = ticksets.find(dds::topics::kPlantState);
  auto answer = ticksets.find(dds::topics::kJointCommand);
  if (answer == ticksets.end()) answer = ticksets.find(dds::topics::kComPlan);
  if (state == ticksets.end() || answer == ticksets.end()) return l;
  std::vector<double> ms;
  for (const auto& [tick, pub] : answer->second.published) {
    const auto it = state->second.published.find(tick);
    if (it == state->second.published.end() || pub < it->second) continue;
    ms.push_back(static_cast<double>(pub - it->second) / 1e6);
  }
  l.topic = answer->first;
  l.count = ms.size();
  if (ms.empty()) return l;
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) {
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
  };
  l.median_ms = at(0.5);
  l.p99_ms = at(0.99);
  l.max_ms = ms.back();
  for (const double v : ms) l.over_1ms += v > 1.0 ? 1 : 0;
  return l;
}

// The adaptive scheme moved the footsteps: the support is the adapted plan's (where and when the
// feet landed), the walk's kept for the figure. True if the samples are judged on adapted steps.
bool useAdaptedSupport(const recording::Recording& rec, PlanInForce& plan, Evaluation& e) {
  std::vector<msg::Footstep> adapted;  // the last plan's adapted footsteps
  std::uint64_t adapted_tick = 0;
  for (const auto& s : rec.plans)
    if (!s.msg.footsteps().empty() && s.msg.tick() >= adapted_tick) {
      adapted = s.msg.footsteps();
      adapted_tick = s.msg.tick();
    }
  if (!plan.have_plan || adapted.empty() || adapted.size() != plan.steps_msg.footsteps().size()) return false;
  std::vector<lipm::Footstep> fs;
  for (const auto& a : adapted) fs.push_back(service::toLipmFootstep(a));
  const msg::FootstepPlan& m = plan.steps_msg;
  try {
    const lipm::SupportSchedule walk = plan.schedule;
    plan.schedule = lipm::scheduleFromFootsteps({m.initial_left().x(), m.initial_left().y()},
                                                {m.initial_right().x(), m.initial_right().y()}, fs, m.foot_length(),
                                                m.foot_width(), walk.endTime());
    e.walk_bounds.reserve(e.samples.size());
    for (const auto& r : e.samples) e.walk_bounds.push_back(walk.boundsAt(r.t));
    return true;
  } catch (const std::invalid_argument&) {
    return false;  // inconsistent adapted steps: judged against the walk's support
  }
}

// The verdict of DESIGN.md's survival criteria.
void judge(bool have_plan, Evaluation& e) {
  std::ostringstream why;
  if (!have_plan) why << "no footstep plan recorded; ";
  if (e.samples.empty()) why << "no ground truth recorded; ";
  if (e.fell) why << "fall flag raised; ";
  if (e.max_tilt_deg >= 20.0) why << "trunk tilt " << e.max_tilt_deg << " deg >= 20; ";
  if (e.min_com_height <= 0.6) why << "CoM height " << e.min_com_height << " m <= 0.6; ";
  if (e.min_margin_true_outside_impact < -1e-6)
    why << "CoP left the support by " << -e.min_margin_true_outside_impact << " m; ";
  if (!e.summary.com_in_final_support) why << "CoM not over the final support at the end; ";
  e.reason = why.str();
  if (!e.reason.empty()) e.reason.resize(e.reason.size() - 2);
  e.survived = e.reason.empty();
}

}  // namespace

Evaluation evaluate(const recording::Recording& rec, double inset, double impact_window) {
  Evaluation e;
  for (const auto& path : rec.files) e.file += (e.file.empty() ? "" : ",") + path;
  e.truncated = rec.truncated;
  for (const auto& [topic, info] : rec.topics) e.messages[topic] = info.count;
  std::map<std::string, TickSet> ticksets;
  const auto count = [&](const char* topic, const auto& stream) {
    for (const auto& s : stream) ticksets[topic].add(s.msg.tick(), s.log_ns, s.publish_ns);
  };
  count(dds::topics::kGroundTruth, rec.truth);
  count(dds::topics::kPlantState, rec.states);
  count(dds::topics::kComState, rec.estimates);
  count(dds::topics::kComPlan, rec.plans);
  count(dds::topics::kJointCommand, rec.commands);
  PlanInForce plan;
  readSamples(rec, inset, plan, e);
  int period = 5;  // the MPC's, in plant ticks
  for (const auto& s : rec.plans) {
    period = std::max(1, static_cast<int>(std::lround(s.msg.control_period() / kPlantPeriod)));
    if (s.msg.status() == "relaxed") ++e.relaxed_plans;
    if (s.msg.status() == "failed" || s.msg.status() == "invalid_input") ++e.failed_plans;
  }
  e.command_latency = commandLatency(ticksets);
  for (auto& [t, ts] : ticksets)
    e.ticks[t] = ts.finish(t == dds::topics::kComPlan ? static_cast<std::uint64_t>(period) : 1u);
  std::vector<std::pair<double, double>> impacts;
  for (const auto& s : rec.perturbations)
    impacts.emplace_back(s.msg.time(), s.msg.time() + s.msg.duration() + impact_window);
  if (!impacts.empty()) {
    e.impact_start = impacts.front().first;
    e.impact_end = impacts.front().second;
  }
  const bool adapted_support = useAdaptedSupport(rec, plan, e);
  // Samples recorded before the first plan get the first plan's bounds.
  if (plan.have_plan)
    for (auto& r : e.samples)
      if (adapted_support || (r.bounds_true.x_max == 0 && r.bounds_true.x_min == 0)) {
        r.bounds_true = plan.schedule.boundsAt(r.t);
        r.bounds = r.bounds_true.inset(inset);
      }
  const lipm::Box final_support = plan.have_plan ? plan.schedule.phases().back().bounds : lipm::Box{};
  e.summary = lipm::summarize("recorded", e.samples, final_support);
  for (const auto& r : e.samples) {
    bool in_impact = false;
    for (const auto& [a, b] : impacts) in_impact = in_impact || (r.t >= a && r.t <= b);
    if (in_impact) continue;
    const double m = std::min({r.cop_x - r.bounds_true.x_min, r.bounds_true.x_max - r.cop_x,
                               r.cop_y - r.bounds_true.y_min, r.bounds_true.y_max - r.cop_y});
    e.min_margin_true_outside_impact = std::min(e.min_margin_true_outside_impact, m);
  }
  judge(plan.have_plan, e);
  return e;
}

void plotEvaluation(const Evaluation& e, const std::string& png, const std::string& title, double inset) {
  plot::Figure fig(1400, 900, 2, 1);
  for (int axis = 0; axis < 2; ++axis) {
    const bool lat = axis == 0;
    auto& ax = fig.axes(axis, 0);
    ax.title = title + (lat ? ": lateral (y)" : ": sagittal (x)");
    ax.xlabel = "time [s]";
    ax.ylabel = lat ? "y [m]" : "x [m]";
    plot::Series com, cop, lo, hi, tlo, thi, wlo, whi;
    for (std::size_t i = 0; i < e.walk_bounds.size() && i < e.samples.size(); ++i) {
      wlo.x.push_back(e.samples[i].t);
      whi.x.push_back(e.samples[i].t);
      wlo.y.push_back(lat ? e.walk_bounds[i].y_min : e.walk_bounds[i].x_min);
      whi.y.push_back(lat ? e.walk_bounds[i].y_max : e.walk_bounds[i].x_max);
    }
    wlo.label = "feet of the walk (before adaptation)";
    wlo.color = whi.color = {0.2, 0.65, 0.3};
    wlo.dashed = whi.dashed = true;
    wlo.width_px = whi.width_px = 0.8;
    for (const auto& r : e.samples) {
      for (auto* s : {&com, &cop, &lo, &hi, &tlo, &thi}) s->x.push_back(r.t);
      com.y.push_back(lat ? r.y(0) : r.x(0));
      cop.y.push_back(lat ? r.cop_y : r.cop_x);
      lo.y.push_back(lat ? r.bounds.y_min : r.bounds.x_min);
      hi.y.push_back(lat ? r.bounds.y_max : r.bounds.x_max);
      tlo.y.push_back(lat ? r.bounds_true.y_min : r.bounds_true.x_min);
      thi.y.push_back(lat ? r.bounds_true.y_max : r.bounds_true.x_max);
    }
    com.label = "CoM";
    com.color = {0.05, 0.2, 0.7};
    com.width_px = 3.5;
    cop.label = "CoP (ground truth)";
    cop.color = {0.8, 0.1, 0.1};
    cop.width_px = 1.0;
    lo.label = inset > 0 ? "CoP limits (inset)" : "CoP limits (feet)";
    lo.color = hi.color = {0.1, 0.1, 0.1};
    lo.dashed = hi.dashed = true;
    tlo.label = e.walk_bounds.empty() ? "feet" : "feet (adapted footsteps)";
    tlo.color = thi.color = {0.55, 0.55, 0.55};
    tlo.dashed = thi.dashed = true;
    tlo.width_px = thi.width_px = 0.8;
    if (!e.walk_bounds.empty()) {
      ax.series.push_back(wlo);
      ax.series.push_back(whi);
    }
    if (inset > 0 || !e.walk_bounds.empty()) {
      ax.series.push_back(tlo);
      ax.series.push_back(thi);
    }
    ax.series.push_back(lo);
    ax.series.push_back(hi);
    ax.series.push_back(cop);
    ax.series.push_back(com);
    if (e.impact_start >= 0) ax.vlines.push_back(e.impact_start);
  }
  fig.save(png);
}

}  // namespace walk::launcher
