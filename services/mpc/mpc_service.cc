#include "services/mpc/mpc_service.hpp"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <limits>

#include <chrono>
#include <cmath>

#include "common/lipm/plant_period.hpp"
#include "common/dds/malformed.hpp"
#include "common/dds/topics.hpp"
#include "common/service/process.hpp"
#include "common/service/convert.hpp"
#include "common/service/validate.hpp"
#include "common/service/matching.hpp"

namespace walk::mpc {

using service::vec3;

void toComPlanMsg(const lipm::Mpc& mpc, const lipm::MpcResult& r, double com_height, std::uint32_t plan_id,
                  std::vector<lipm::Footstep>& adapted, msg::ComPlan& out) {
  out.jerk(vec3(r.jerk_x, r.jerk_y, 0.0));
  out.next_com_position(vec3(r.next_x(0), r.next_y(0), com_height));
  out.next_com_velocity(vec3(r.next_x(1), r.next_y(1), 0.0));
  out.next_com_acceleration(vec3(r.next_x(2), r.next_y(2), 0.0));
  const auto& h = mpc.horizon();
  out.horizon().resize(h.t.size());
  for (std::size_t i = 0; i < out.horizon().size(); ++i) {
    auto& hs = out.horizon()[i];
    hs.t(h.t[i]);
    hs.com_position(vec3(h.x[i](0), h.y[i](0), com_height));
    hs.com_velocity(vec3(h.x[i](1), h.y[i](1), 0));
    hs.com_acceleration(vec3(h.x[i](2), h.y[i](2), 0));
    hs.cop_x(h.cop_x[i]);
    hs.cop_y(h.cop_y[i]);
  }
  if (const lipm::AdaptiveMpc* a = mpc.adaptive()) {
    // The walk as adapted: the whole-body controller lands the feet there and then.
    a->adaptedFootsteps(adapted);
    out.footstep_plan_id(plan_id);
    auto& fs = out.footsteps();
    fs.resize(adapted.size());
    for (std::size_t i = 0; i < adapted.size(); ++i) fs[i] = service::toFootstepMsg(adapted[i]);
  }
}

MpcService::MpcService(dds::Participant& participant, const scenario::Scenario& sc, const std::string& name,
                       int strength)
    : sc_(sc),
      period_ticks_(service::ticksPerControl(sc.mpc.control_period)),
      mpc_(sc.mpc),
      com_reader_(participant, dds::topics::kComState, 4096),
      plan_reader_(participant, dds::topics::kFootstepPlan, 16),
      plan_writer_(participant, dds::topics::kComPlan, strength),
      status_(participant, name) {
  out_.scheme(lipm::to_string(sc.mpc.scheme));
  out_.control_period(sc.mpc.control_period);
  out_.horizon().resize(mpc_.horizon().t.size());
}

void MpcService::takePlans() {
  msg::FootstepPlan p;
  while (plan_reader_.take(p)) {
    if (have_schedule_ && p.plan_id() == plan_id_) continue;
    try {
      const auto s = service::toSchedule(p);
      const service::AxisStates x0 = have_state_ ? service::toLipmStates(last_state_) : service::AxisStates{};
      mpc_.setSchedule(s, x0.x, x0.y);
      have_schedule_ = true;
      plan_id_ = p.plan_id();
    } catch (const std::invalid_argument& e) {
      status_.publishError(dds::status::kDegraded,
                           "footstep plan " + std::to_string(p.plan_id()) + " rejected: " + e.what());
    }
  }
}

bool MpcService::waitForPeers(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!com_reader_.waitForWriters(1, timeout) || !plan_writer_.waitForMatched(1, timeout)) return false;
  while (!have_schedule_) {
    plan_reader_.waitFor(std::chrono::milliseconds(50));
    takePlans();
    if (std::chrono::steady_clock::now() > deadline || service::stopRequested()) return have_schedule_;
  }
  return true;
}

std::uint64_t MpcService::malformedStates() const { return dds::malformedSamples(dds::MsgType<msg::ComState>::kName); }

bool MpcService::step(std::chrono::milliseconds timeout) {
  if (const auto bad = malformedStates(); bad > malformed_reported_) {
    // Said on the first and then on every 1000th: a flood must not flood system/status too.
    if (malformed_reported_ == 0 || bad / 1000 > malformed_reported_ / 1000)
      status_.publishError(dds::status::kDegraded, std::to_string(bad) + " malformed " +
                                                       std::string(dds::topics::kComState) +
                                                       " samples refused (a foreign or broken writer)");
    malformed_reported_ = bad;
  }
  msg::ComState s;
  if (!com_reader_.waitForSample(s, timeout)) {
    if (have_out_) {
      plan_writer_.write(out_);
      ++repeated_;
    }
    return false;
  }
  if (s.tick() % static_cast<std::uint64_t>(period_ticks_) != 0) return true;
  if (die_at_ >= 0.0 && s.time() >= die_at_ - 1e-9) std::raise(SIGKILL);  // fault injection (tests)
  takePlans();
  const std::string err = service::checkComState(s);
  lipm::MpcStatus st;
  if (!err.empty()) {
    // Keep the last valid plan; answer the tick so the loop goes on.
    ++rejected_;
    status_.publishError(dds::status::kDegraded, "com_state tick " + std::to_string(s.tick()) + " rejected: " + err);
    st = lipm::MpcStatus::InvalidInput;
  } else {
    last_state_ = s;
    have_state_ = true;
    auto [xs, ys] = service::toLipmStates(s);
    if (sc_.mpc.model_acceleration && have_out_) {
      // The model's acceleration (and so its CoP), predicted by the previous plan (MpcParams).
      xs(2) = result_.next_x(2);
      ys(2) = result_.next_y(2);
    }
    if (sensed_touchdown_) mpc_.senseContact(s.stance() == 2);
    st = mpc_.step(static_cast<std::int64_t>(s.tick()) / period_ticks_, xs, ys, result_);
    toComPlanMsg(mpc_, result_, sc_.mpc.lipm.com_height, plan_id_, adapted_, out_);
  }
  out_.tick(s.tick());
  out_.time(s.time());
  out_.status(lipm::to_string(st));
  out_.solve_time_us(result_.solve_us);
  out_.iterations(result_.iterations);
  out_.active_constraints(result_.active_constraints);
  if (published_ == 0) service::requireMatchedReaders("walk-mpc", plan_writer_.base(), std::chrono::milliseconds(3000));
  if (corrupt_at_ >= 0.0 && std::fabs(s.time() - corrupt_at_) < 0.5 * kPlantPeriod) {
    msg::ComPlan bad = out_;  // fault injection: the next plan is valid again
    const double nan = std::numeric_limits<double>::quiet_NaN();
    bad.jerk(vec3(nan, nan, 0.0));
    if (!bad.horizon().empty()) bad.horizon()[0].com_position(vec3(nan, nan, sc_.mpc.lipm.com_height));
    plan_writer_.write(bad);
  } else {
    plan_writer_.write(out_);
  }
  have_out_ = true;
  ++published_;
  // Bound how far any reader (the recorder) can fall behind: see walk-lipm-plant.
  flow_.afterWrite(plan_writer_.base(), published_);
  if (st == lipm::MpcStatus::Relaxed || st == lipm::MpcStatus::Failed) {
    status_.publishError(dds::status::kDegraded, std::string("qp ") + lipm::to_string(st) + " at tick " +
                                                     std::to_string(s.tick()));
  } else if (published_ % 40 == 1) {
    status_.publish(dds::status::kRunning, s.tick(), s.time(), result_.solve_us);
  }
  return true;
}

}  // namespace walk::mpc
