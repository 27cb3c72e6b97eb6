#include "services/wbc/wbc_service.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/lipm/plant_period.hpp"
#include "common/dds/topics.hpp"
#include "common/service/convert.hpp"
#include "common/service/process.hpp"
#include "common/service/validate.hpp"
#include "common/service/matching.hpp"

namespace walk::wbc {

using namespace std::chrono;

namespace {

bool finite3(const msg::Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

robot::RobotConfig configFor(const std::string& path) {
  return robot::loadRobotConfig(path.empty() ? robot::defaultRobotConfigPath() : path);
}

}  // namespace

std::string checkPlanForRobot(const msg::ComPlan& p) {
  std::string err = service::checkComPlan(p);
  if (!err.empty()) return err;
  if (p.horizon().empty()) return "com_plan.horizon is empty (horizon[0] is the state to integrate)";
  const auto& h = p.horizon()[0];
  if (!finite3(h.com_position()) || !finite3(h.com_velocity()) || !finite3(h.com_acceleration()))
    return "com_plan.horizon[0] is not finite";
  const auto big = [](const msg::Vec3& v, double lim) {
    return std::fabs(v.x()) > lim || std::fabs(v.y()) > lim || std::fabs(v.z()) > lim;
  };
  if (big(h.com_position(), 100.0)) return "com_plan.horizon[0].com_position out of range (|c| <= 100 m)";
  if (big(h.com_velocity(), 10.0)) return "com_plan.horizon[0].com_velocity out of range (|c'| <= 10 m/s)";
  if (big(h.com_acceleration(), 100.0))
    return "com_plan.horizon[0].com_acceleration out of range (|c''| <= 100 m/s^2)";
  if (!(h.com_position().z() > 0.1)) return "com_plan.horizon[0].com_position.z must be > 0.1 m";
  return "";
}


void toReferencePlan(const msg::ComPlan& p, reference::ComPlan& out) {
  out.jerk = Eigen::Vector2d(p.jerk().x(), p.jerk().y());
  out.horizon.resize(p.horizon().size());
  for (std::size_t i = 0; i < p.horizon().size(); ++i) {
    const auto& h = p.horizon()[i];
    out.horizon[i].t = h.t();
    out.horizon[i].position = service::toEigen(h.com_position());
    out.horizon[i].velocity = service::toEigen(h.com_velocity());
    out.horizon[i].acceleration = service::toEigen(h.com_acceleration());
  }
}
std::string toRobotSteps(const std::vector<msg::Footstep>& steps, const char* what, robot::FootstepPlan& out) {
  out.steps.resize(steps.size());
  double last[2] = {-1e9, -1e9};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto& f = steps[i];
    const auto where = [&] { return std::string(what) + " step " + std::to_string(i) + ": "; };
    if (f.side() != msg::SIDE_LEFT && f.side() != msg::SIDE_RIGHT)
      return where() + "side " + std::to_string(f.side()) + ", expected 0 or 1";
    if (!finite3(f.position()) || !std::isfinite(f.yaw()) || !std::isfinite(f.liftoff_time()) ||
        !std::isfinite(f.touchdown_time()))
      return where() + "non-finite position, yaw or time";
    if (!(f.touchdown_time() > f.liftoff_time()))
      return where() + "touchdown " + std::to_string(f.touchdown_time()) + " s must follow liftoff " +
             std::to_string(f.liftoff_time()) + " s";
    if (f.liftoff_time() < last[f.side()]) return where() + "overlaps the previous step of the same foot";
    last[f.side()] = f.touchdown_time();
    robot::Footstep& s = out.steps[i];
    s.side = f.side() == msg::SIDE_LEFT ? robot::Side::Left : robot::Side::Right;
    s.position = Eigen::Vector3d(f.position().x(), f.position().y(), f.position().z());
    s.yaw = f.yaw();
    s.liftoff_time = f.liftoff_time();
    s.touchdown_time = f.touchdown_time();
  }
  return "";
}

robot::FootstepPlan toRobotPlan(const msg::FootstepPlan& p) {
  robot::FootstepPlan out;
  const std::string what = "footstep_plan " + std::to_string(p.plan_id());
  const std::string err = toRobotSteps(p.footsteps(), what.c_str(), out);
  if (!err.empty()) throw std::invalid_argument(err);
  return out;
}

reference::FallbackSupport cutFootstepPlan(const robot::FootstepPlan& plan, double t,
                                           const Eigen::Vector2d feet_now[2], robot::FootstepPlan& kept) {
  reference::FallbackSupport s;
  kept.steps.clear();
  Eigen::Vector2d rest[2] = {feet_now[0], feet_now[1]};
  for (const auto& st : plan.steps) {
    if (st.liftoff_time <= t) {
      kept.steps.push_back(st);
      if (st.touchdown_time > t) rest[static_cast<int>(st.side)] = st.position.head<2>();
    } else {
      s.first_cancelled_liftoff = std::min(s.first_cancelled_liftoff, st.liftoff_time);
    }
  }
  s.cancels_steps = kept.steps.size() < plan.steps.size();
  s.rest_goal = (rest[0] + rest[1]) / 2;
  return s;
}

double autoVelocityBlend(lipm::Scheme scheme, bool cop_tracking) {
  return scheme == lipm::Scheme::Adaptive && !cop_tracking ? 0.05 : 0.0;
}

namespace {

reference::ReferenceParams referenceParams(const WbcServiceOptions& o) {
  reference::ReferenceParams p;
  p.dt = kPlantPeriod;
  p.blend = o.reference_blend;
  p.velocity_blend = o.reference_velocity_blend;
  p.rest_omega = o.rest_omega;
  return p;
}

robot::WbcSettings wbcSettings(const WbcServiceOptions& o) {
  robot::WbcSettings w = o.settings;
  w.dt = kPlantPeriod;
  w.gravity = o.scenario.mpc.lipm.gravity;
  w.dynamics_filter.com_height = o.scenario.mpc.lipm.com_height;
  // The filter's lookahead follows a fixed footstep plan 1.6 s ahead; the adaptive scheme moves
  // the footsteps under it: there the correction answers the residual feedback alone.
  if (o.scenario.mpc.scheme == lipm::Scheme::Adaptive) w.dynamics_filter.lookahead = false;
  return w;
}

// An infinite wait: while the MPC is alive.
constexpr double kWhileAlive = std::numeric_limits<double>::infinity();

}  // namespace

WbcService::WbcService(dds::Participant& participant, WbcServiceOptions options)
    : opt_(std::move(options)),
      period_ticks_(service::ticksPerControl(opt_.scenario.mpc.control_period)),
      wbc_(configFor(opt_.robot_config), wbcSettings(opt_)),
      generator_(referenceParams(opt_)),
      state_reader_(participant, dds::topics::kPlantState, 4096),
      plan_reader_(participant, dds::topics::kComPlan, 4096),
      steps_reader_(participant, dds::topics::kFootstepPlan, 16),
      command_writer_(participant, dds::topics::kJointCommand),
      diagnostics_writer_(participant, dds::topics::kWbcDiagnostics),
      status_(participant, "walk-wbc") {
  if (opt_.settings.stabilizer)
    com_reader_ = std::make_unique<dds::Reader<msg::ComState>>(participant, dds::topics::kComState, 4096);
  compute_us_.reserve(200000);
  const auto& names = wbc_.model().jointNames();
  cmd_.joint_names(names);
  in_.q = wbc_.referenceConfiguration();
  in_.v = Eigen::VectorXd::Zero(wbc_.model().nv());
  status_.publish(dds::status::kStarting);
}

void WbcService::takeFootstepPlans() {
  msg::FootstepPlan p;
  while (steps_reader_.take(p)) {
    if (have_steps_ && p.plan_id() == steps_id_) continue;
    if (inFallback()) {
      status_.publishError(dds::status::kDegraded, "footstep plan " + std::to_string(p.plan_id()) +
                                                       " ignored: no com_plan, the robot is coming to rest");
      continue;
    }
    try {
      pending_steps_ = toRobotPlan(p);
      wbc_.setPlan(pending_steps_);
      have_steps_ = true;
      steps_id_ = p.plan_id();
    } catch (const std::invalid_argument& e) {
      status_.publishError(dds::status::kDegraded, std::string("footstep plan rejected: ") + e.what());
    }
  }
}

bool WbcService::waitForPeers(milliseconds timeout) {
  const auto deadline = steady_clock::now() + timeout;
  if (!state_reader_.waitForWriters(1, timeout) || !command_writer_.waitForMatched(1, timeout)) return false;
  while (!have_steps_) {
    steps_reader_.waitFor(milliseconds(50));
    takeFootstepPlans();
    if (steady_clock::now() > deadline || service::stopRequested()) return have_steps_;
  }
  return true;
}

bool WbcService::mpcAlive() const { return plan_reader_.matched() > 0 && plan_reader_.aliveWriters() > 0; }

bool WbcService::waitPlan(std::uint64_t tick, msg::ComPlan& out, double deadline_s) {
  const bool bounded = std::isfinite(deadline_s);
  const auto deadline = steady_clock::now() + duration_cast<steady_clock::duration>(
                                                  duration<double>(bounded ? deadline_s : 0.0));
  for (;;) {
    const auto left = deadline - steady_clock::now();
    if (bounded && left <= nanoseconds(0)) return false;
    const auto slice = bounded ? std::min(duration_cast<milliseconds>(left) + milliseconds(1), milliseconds(20))
                               : milliseconds(20);
    if (plan_reader_.waitForSample(out, slice)) {
      // A later tick's plan (real time only: in lockstep no state after this tick exists yet):
      // the MPC is alive and the controller is late, or this tick's plan was dropped in an
      // ownership hand-over to the standby. It is the plan in force now.
      if (out.tick() >= tick) return true;
      continue;  // older ticks (or the MPC's repeats of its last plan)
    }
    if (service::stopRequested()) return false;
    if (!bounded && !mpcAlive()) return false;
  }
}

void WbcService::start(const msg::PlantState& s) {
  const int nj = wbc_.model().numJoints();
  if (static_cast<int>(s.q().size()) != nj)
    throw std::runtime_error("plant/state has " + std::to_string(s.q().size()) + " joints, the robot model " +
                             std::to_string(nj));
  Eigen::VectorXd joints(nj);
  for (int j = 0; j < nj; ++j) joints(j) = s.q()[static_cast<std::size_t>(j)];
  wbc_.reset(wbc_.model().standingConfiguration(joints));
  started_ = true;
}

WbcService::LateNews WbcService::takeLatePlan() {
  if (ref_.mode != reference::ReferenceMode::kPlanLate) return LateNews::kNone;
  bool have = false;
  while (plan_reader_.take(plan_scratch_))
    if (plan_scratch_.tick() >= ref_.late_tick) {
      std::swap(late_plan_, plan_scratch_);
      have = true;
    }
  if (have) return LateNews::kArrived;
  const bool over =
      opt_.plan_deadline > 0.0 ? steady_clock::now() - late_since_ > duration<double>(opt_.plan_deadline) : !mpcAlive();
  return over ? LateNews::kGone : LateNews::kNone;
}

bool WbcService::takeTickPlan(std::uint64_t k, double t, reference::Outcome& outcome) {
  using M = reference::ReferenceMode;
  msg::ComPlan& p = plan_in_;
  bool got = false;
  const auto t_wait = steady_clock::now();
  switch (ref_.mode) {
    case M::kFallback:
    case M::kResting:
      // Only a plan already there for this tick (a restarted MPC) ends the fallback.
      while (!got && plan_reader_.take(p)) got = p.tick() == k;
      if (!got) return !service::stopRequested();
      break;
    case M::kNoPlan:
      got = waitPlan(k, p, opt_.plan_timeout);
      if (!got) {
        if (service::stopRequested()) return false;
        throw std::runtime_error("no com_plan for tick " + std::to_string(k) + " from walk-mpc within " +
                                 std::to_string(opt_.plan_timeout) + " s");
      }
      break;
    case M::kTracking:
    case M::kPlanLate:
      if (opt_.plan_wait >= 0.0) {
        // Real time: the plan in force goes on; the next ticks take this one as soon as it comes.
        got = waitPlan(k, p, opt_.plan_wait);
        if (!got) {
          if (service::stopRequested()) return false;
          outcome = onLate(k);
          return true;
        }
      } else {
        got = waitPlan(k, p, opt_.plan_deadline > 0.0 ? opt_.plan_deadline : kWhileAlive);
        if (!got) {
          if (service::stopRequested()) return false;
          outcome = onLost(k, t, duration<double>(steady_clock::now() - t_wait).count());
          return true;
        }
      }
      break;
  }
  outcome = onPlan(p, k, t);
  return true;
}

reference::Outcome WbcService::onPlan(const msg::ComPlan& p, std::uint64_t k, double t) {
  using reference::Outcome;
  const std::string err = checkPlanForRobot(p);
  if (!err.empty()) {
    ++rejected_;
    status_.publishError(dds::status::kDegraded,
                         "com_plan tick " + std::to_string(k) + " rejected: " + err +
                             (ref_.mode != reference::ReferenceMode::kNoPlan ? "; the last valid plan goes on" : ""));
    return Outcome::kNone;
  }
  toReferencePlan(p, plan_taken_);
  const Outcome o = generator_.update(ref_, reference::Event::planAt(k, plan_taken_));
  if (!p.footsteps().empty() && have_steps_ && p.footstep_plan_id() == steps_id_ &&
      (o == Outcome::kPlanTaken || o == Outcome::kNone)) {
    const std::string bad = toRobotSteps(p.footsteps(), "com_plan adapted footsteps", adapted_);
    if (bad.empty()) {
      adapted_pending_ = true;
    } else {
      ++rejected_;
      status_.publishError(dds::status::kDegraded, bad + "; the footsteps in force go on");
    }
  }
  if (o == Outcome::kPlanIgnored && !told_plans_ignored_) {
    // The MPC plans for the footstep plan it knows, whose cancelled steps will not be taken:
    // following it would put the CoP where no foot is.
    told_plans_ignored_ = true;
    status_.publishError(dds::status::kDegraded, "com_plan back at tick " + std::to_string(k) + ", ignored: " +
                                                     std::to_string(cancelled_steps_) +
                                                     " steps were cancelled, the robot stays at rest");
    std::fprintf(stderr, "walk-wbc: plans back at t = %.3f s, ignored (%zu steps cancelled): staying at rest\n", t,
                 cancelled_steps_);
  } else if (o == Outcome::kFallbackEnded) {
    status_.publishError(dds::status::kDegraded, "com_plan back at tick " + std::to_string(k) +
                                                     ": fallback ended (cancelled steps stay cancelled)");
    std::fprintf(stderr, "walk-wbc: plans back at t = %.3f s, fallback ended\n", t);
  }
  return o;
}

reference::Outcome WbcService::onLate(std::uint64_t k) {
  const reference::Outcome o = generator_.update(ref_, reference::Event::lateAt(k));
  if (o == reference::Outcome::kLateEntered)
    late_since_ = steady_clock::now() - duration_cast<steady_clock::duration>(duration<double>(opt_.plan_wait));
  return o;
}

reference::Outcome WbcService::onLost(std::uint64_t k, double t, double waited) {
  Eigen::Vector2d feet[2];
  for (int i = 0; i < 2; ++i) feet[i] = wbc_.target(static_cast<robot::Side>(i), t).position.head<2>();
  robot::FootstepPlan kept;
  const reference::FallbackSupport support = cutFootstepPlan(pending_steps_, t, feet, kept);
  const reference::Outcome o = generator_.update(ref_, reference::Event::lostAt(k, support));
  if (o != reference::Outcome::kFallbackEntered) return o;
  cancelled_steps_ += pending_steps_.steps.size() - kept.steps.size();
  pending_steps_ = kept;
  wbc_.setPlan(kept);
  if (opt_.cop_tracking) {
    // The CoM offset of the CoP tracking goes into the fallback's reference, whose offset from
    // the horizon played then decays with it: the CoM target does not jump where the tracking
    // lets go.
    const Eigen::Vector2d off = wbc_.takeComOffset();
    ref_.x(0) += off.x();
    ref_.y(0) += off.y();
    ref_.offset(0, 0) += off.x();
    ref_.offset(1, 0) += off.y();
    std::fprintf(stderr, "walk-wbc: the CoP tracking's CoM offset (%.4f, %.4f) m goes into the fallback's reference\n",
                 off.x(), off.y());
  }
  std::ostringstream os;
  os.precision(3);
  os << "no com_plan for tick " << k << " (";
  if (opt_.plan_deadline > 0.0)
    os << "none within " << opt_.plan_deadline << " s";
  else
    os << "walk-mpc's writer lost, after " << waited << " s of wall time";
  os << "): playing the last horizon until t = " << ref_.play_end
     << " s, then resting in double support over (" << ref_.rest_goal.x() << ", " << ref_.rest_goal.y() << ")";
  status_.publishError(dds::status::kDegraded, os.str());
  std::fprintf(stderr, "walk-wbc: FALLBACK at t = %.3f s: %s\n", t, os.str().c_str());
  return o;
}

bool WbcService::waitComState(std::uint64_t tick, msg::ComState& out) {
  const auto deadline = steady_clock::now() + duration<double>(opt_.plan_timeout);
  for (;;) {
    if (com_reader_->waitForSample(out, milliseconds(100))) {
      if (out.tick() == tick) return true;
      continue;
    }
    if (service::stopRequested()) return false;
    if (steady_clock::now() > deadline)
      throw std::runtime_error("no com_state for tick " + std::to_string(tick) + " from walk-estimator within " +
                               std::to_string(opt_.plan_timeout) + " s");
  }
}

bool WbcService::step(milliseconds timeout) {
  msg::PlantState s;
  if (!state_reader_.waitForSample(s, timeout)) return false;
  // Answer the newest state: in lockstep there is never more than one; in real time a late
  // controller skips the ticks it can no longer answer in time instead of staying behind.
  while (state_reader_.take(s)) {
  }
  const auto t0 = steady_clock::now();
  const std::uint64_t k = s.tick();
  const bool mpc_tick = k % static_cast<std::uint64_t>(period_ticks_) == 0;
  const LateNews late = takeLatePlan();
  const bool landed = landOnContact(s);
  const bool ahead = keepAhead(k, late, landed);  // on an MPC tick, its plan decides below
  if (ahead && !mpc_tick) {
    sendAhead(s, t0);
    return true;
  }
  takeFootstepPlans();
  if (!started_) start(s);
  generator_.update(ref_, reference::Event::advanceTo(k));
  const double z_before = ref_.z;
  if (late == LateNews::kArrived) onPlan(late_plan_, k, s.time());
  if (late == LateNews::kGone) onLost(k, s.time(), duration<double>(steady_clock::now() - late_since_).count());
  reference::Outcome outcome = reference::Outcome::kNone;
  if (mpc_tick && !takeTickPlan(k, s.time(), outcome)) return false;
  if (ahead) {
    // With reference_blend 0 the command of an MPC tick does not depend on its plan (the plan's
    // jerk acts from this tick on): the one computed ahead stands once the plan has come, valid,
    // with the same CoM height.
    if (outcome == reference::Outcome::kPlanTaken && ref_.z == z_before && opt_.reference_blend == 0.0 &&
        opt_.reference_velocity_blend == 0.0) {
      sendAhead(s, t0);
      return true;
    }
    dropAhead();  // the reference is this tick's: recompute from it
  }
  if (ref_.mode == reference::ReferenceMode::kNoPlan) {
    holdPosture(k, s.time());
    return true;
  }
  if (opt_.settings.stabilizer) {
    msg::ComState cs;
    if (!waitComState(k, cs)) return false;
    in_.measured_com = Eigen::Vector3d(cs.com_position().x(), cs.com_position().y(), cs.com_position().z());
  }
  computeCommand(k, s.time(), ref_);
  applyMeasuredWrenches(s);
  applyCopTracking(s);
  publishCommand(k, s.time(), t0);
  applyAdaptedSteps(s.time());
  computeAhead(k, s.time());
  return true;
}

void WbcService::holdPosture(std::uint64_t k, double t) {
  // No valid plan yet: servos hold the posture.
  cmd_.tick(k);
  cmd_.time(t);
  cmd_.hold(true);
  if (published_ == 0) service::requireMatchedReaders("walk-wbc", command_writer_.base(), std::chrono::milliseconds(3000));
  command_writer_.write(cmd_);
  ++published_;
}

void WbcService::applyMeasuredWrenches(const msg::PlantState& s) {
  if (!opt_.settings.measured_wrenches) return;
  const msg::Wrench* w[2] = {&s.ankle_left(), &s.ankle_right()};
  Eigen::Vector3d f[2], t[2];
  for (int i = 0; i < 2; ++i) {
    f[i] = Eigen::Vector3d(w[i]->force().x(), w[i]->force().y(), w[i]->force().z());
    t[i] = Eigen::Vector3d(w[i]->torque().x(), w[i]->torque().y(), w[i]->torque().z());
  }
  cmd_.tau_ff(wbc_.feedForwardWithMeasuredWrenches(f, t).tau_ff);
}

void WbcService::applyCopTracking(const msg::PlantState& s) {
  if (!opt_.cop_tracking) return;
  // Without a plan to follow (fallback, resting) the tracking lets go: its offsets leak back to
  // zero and the servos hold the reference, which is what brings the robot to rest (a CoP pinned
  // to an open-loop reference would not).
  Eigen::Vector2d desired = wbc_.output().zmp.head<2>();
  const bool following = ref_.mode == reference::ReferenceMode::kTracking ||
                         ref_.mode == reference::ReferenceMode::kPlanLate;
  if (following && !ref_.plan.horizon.empty()) {
    // The CoP the MPC planned for this tick: (1) on its plan's CoM motion.
    lipm::State x, y;
    reference::horizonStateAt(ref_.plan.horizon, s.time(), x, y);
    desired = Eigen::Vector2d(x(0), y(0)) - ref_.z / opt_.settings.gravity * Eigen::Vector2d(x(2), y(2));
  }
  const msg::Wrench* w[2] = {&s.ankle_left(), &s.ankle_right()};
  Eigen::Vector3d f[2], t[2];
  for (int i = 0; i < 2; ++i) {
    f[i] = Eigen::Vector3d(w[i]->force().x(), w[i]->force().y(), w[i]->force().z());
    t[i] = Eigen::Vector3d(w[i]->torque().x(), w[i]->torque().y(), w[i]->torque().z());
  }
  const auto& qi = s.imu_orientation();
  const robot::WbcOutput& out =
      wbc_.trackCop(desired, f, t, Eigen::Quaterniond(qi.w(), qi.x(), qi.y(), qi.z()), following);
  cmd_.q_ref(out.q_ref);
  cmd_.qd_ref(out.qd_ref);
}

void WbcService::computeCommand(std::uint64_t k, double t, const reference::ReferenceState& r) {
  in_.time = t;
  // The dynamics filter evaluates the footstep plan ahead only while a plan is followed.
  in_.lookahead_valid = r.mode == reference::ReferenceMode::kTracking || r.mode == reference::ReferenceMode::kPlanLate;
  in_.com.position = Eigen::Vector3d(r.x(0), r.y(0), r.z);
  in_.com.velocity = Eigen::Vector3d(r.x(1), r.y(1), 0.0);
  in_.com.acceleration = Eigen::Vector3d(r.x(2), r.y(2), 0.0);
  const auto tc = steady_clock::now();
  const robot::WbcOutput& out = wbc_.step(in_);
  if (compute_us_.size() < compute_us_.capacity())
    compute_us_.push_back(duration<double, std::micro>(steady_clock::now() - tc).count());
  cmd_.tick(k);
  cmd_.time(t);
  cmd_.hold(false);
  cmd_.q_ref(out.q_ref);
  cmd_.qd_ref(out.qd_ref);
  cmd_.tau_ff(out.tau_ff);
  diag_.model_cop().x(out.model_cop.x());
  diag_.model_cop().y(out.model_cop.y());
  diag_.model_cop().z(out.model_cop.z());
  diag_.model_lipm_cop().x(out.model_lipm_cop.x());
  diag_.model_lipm_cop().y(out.model_lipm_cop.y());
  diag_.model_lipm_cop().z(out.model_lipm_cop.z());
  diag_.model_cop_uncorrected().x(out.model_cop_uncorrected.x());
  diag_.model_cop_uncorrected().y(out.model_cop_uncorrected.y());
  diag_.model_cop_uncorrected().z(out.model_cop_uncorrected.z());
  diag_.com_correction().x(out.com_correction.position.x());
  diag_.com_correction().y(out.com_correction.position.y());
  diag_.com_correction().z(0.0);
}

void WbcService::publishCommand(std::uint64_t k, double t, steady_clock::time_point t0) {
  if (published_ == 0) service::requireMatchedReaders("walk-wbc", command_writer_.base(), std::chrono::milliseconds(3000));
  command_writer_.write(cmd_);
  ++published_;
  // Fig. 2's diagnostics after the command, off the plant's critical path.
  diag_.tick(cmd_.tick());
  diag_.time(cmd_.time());
  diagnostics_writer_.write(diag_);
  if (published_ % 200 == 1) {
    status_.publish(rejected_ > 0 || ref_.fallbacks > 0 ? dds::status::kDegraded : dds::status::kRunning, k, t,
                    duration<double, std::micro>(steady_clock::now() - t0).count());
  }
}

void WbcService::computeAhead(std::uint64_t k, double t) {
  using M = reference::ReferenceMode;
  const std::uint64_t n = k + 1;
  if (!opt_.pipeline || opt_.settings.stabilizer || (ref_.mode != M::kTracking && ref_.mode != M::kPlanLate) ||
      (n % static_cast<std::uint64_t>(period_ticks_) == 0 &&
       (opt_.reference_blend != 0.0 || opt_.reference_velocity_blend != 0.0)) ||
      steps_reader_.pending() > 0)
    return;
  wbc_.save(ahead_wbc_);
  ahead_ref_ = ref_;
  generator_.update(ahead_ref_, reference::Event::advanceTo(n));
  computeCommand(n, t + kPlantPeriod, ahead_ref_);
  ahead_ = true;
  ahead_tick_ = n;
}

bool WbcService::landOnContact(const msg::PlantState& s) {
  using M = reference::ReferenceMode;
  if (!opt_.land_on_contact || !started_ || (ref_.mode != M::kTracking && ref_.mode != M::kPlanLate)) return false;
  const double fz[2] = {s.ankle_left().force().z(), s.ankle_right().force().z()};
  if (!wbc_.landOnContact(fz, s.time(), opt_.touchdown_force, opt_.touchdown_settle,
                           opt_.touchdown_settle_z)) return false;
  pending_steps_.steps = wbc_.plan().steps;  // same size: no allocation
  ++early_landings_;
  return true;
}

bool WbcService::keepAhead(std::uint64_t k, LateNews late, bool landed) {
  if (!ahead_) return false;
  ahead_ = false;
  if (late != LateNews::kNone || k != ahead_tick_ || steps_reader_.pending() > 0 || landed) {
    dropAhead();
    return false;
  }
  std::swap(ref_, ahead_ref_);  // the reference stepped ahead is this tick's
  return true;
}

void WbcService::dropAhead() {
  wbc_.restore(ahead_wbc_);
  ++ahead_undone_;
}

void WbcService::sendAhead(const msg::PlantState& s, steady_clock::time_point t0) {
  ++ahead_used_;
  cmd_.time(s.time());
  applyMeasuredWrenches(s);
  applyCopTracking(s);
  publishCommand(s.tick(), s.time(), t0);
  applyAdaptedSteps(s.time());
  computeAhead(s.tick(), s.time());
}

void WbcService::applyAdaptedSteps(double t) {
  if (!adapted_pending_) return;
  adapted_pending_ = false;
  if (inFallback()) return;
  bool same = adapted_.steps.size() == pending_steps_.steps.size();
  for (std::size_t i = 0; same && i < adapted_.steps.size(); ++i) {
    const robot::Footstep &a = adapted_.steps[i], &b = pending_steps_.steps[i];
    same = a.position == b.position && a.yaw == b.yaw && a.liftoff_time == b.liftoff_time &&
           a.touchdown_time == b.touchdown_time;
  }
  if (same) return;
  // From the next tick on (the command of this one went out): the same with or without the pipeline.
  if (!wbc_.replan(adapted_, t + kPlantPeriod)) {
    status_.publishError(dds::status::kDegraded, "com_plan adapted footsteps do not match the footstep plan in force");
    return;
  }
  pending_steps_.steps = wbc_.plan().steps;
  ++adapted_applied_;
}

double WbcService::medianComputeUs() const {
  if (compute_us_.empty()) return 0.0;
  std::vector<double> v = compute_us_;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace walk::wbc
