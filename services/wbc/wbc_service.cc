#include "services/wbc/wbc_service.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "dds/topics.hpp"
#include "service/service.hpp"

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

void planJerkAt(const msg::ComPlan& p, double t, double& jx, double& jy) {
  jx = p.jerk().x();
  jy = p.jerk().y();
  const auto& h = p.horizon();
  if (h.size() < 3 || t < h[1].t() - 1e-9) return;
  std::size_t i = 1;
  while (i + 2 < h.size() && h[i + 1].t() <= t + 1e-9) ++i;
  const double span = h[i + 1].t() - h[i].t();
  if (span <= 1e-9) return;
  jx = (h[i + 1].com_acceleration().x() - h[i].com_acceleration().x()) / span;
  jy = (h[i + 1].com_acceleration().y() - h[i].com_acceleration().y()) / span;
}

robot::ComReference referenceFromPlan(const msg::ComPlan& p, double t) {
  const auto& h = p.horizon()[0];
  robot::ComReference r;
  const double jx = p.jerk().x(), jy = p.jerk().y();
  const auto axis = [t](double c, double v, double a, double j, double& pc, double& pv, double& pa) {
    pc = c + v * t + a * t * t / 2 + j * t * t * t / 6;
    pv = v + a * t + j * t * t / 2;
    pa = a + j * t;
  };
  axis(h.com_position().x(), h.com_velocity().x(), h.com_acceleration().x(), jx, r.position.x(), r.velocity.x(),
       r.acceleration.x());
  axis(h.com_position().y(), h.com_velocity().y(), h.com_acceleration().y(), jy, r.position.y(), r.velocity.y(),
       r.acceleration.y());
  r.position.z() = h.com_position().z();
  r.velocity.z() = 0.0;
  r.acceleration.z() = 0.0;
  return r;
}

robot::FootstepPlan toRobotPlan(const msg::FootstepPlan& p) {
  robot::FootstepPlan out;
  double last[2] = {-1e9, -1e9};
  for (std::size_t i = 0; i < p.footsteps().size(); ++i) {
    const auto& f = p.footsteps()[i];
    std::ostringstream where;
    where << "footstep_plan " << p.plan_id() << " step " << i << ": ";
    if (f.side() != msg::SIDE_LEFT && f.side() != msg::SIDE_RIGHT)
      throw std::invalid_argument(where.str() + "side " + std::to_string(f.side()) + ", expected 0 or 1");
    if (!finite3(f.position()) || !std::isfinite(f.yaw()) || !std::isfinite(f.liftoff_time()) ||
        !std::isfinite(f.touchdown_time()))
      throw std::invalid_argument(where.str() + "non-finite position, yaw or time");
    if (!(f.touchdown_time() > f.liftoff_time()))
      throw std::invalid_argument(where.str() + "touchdown " + std::to_string(f.touchdown_time()) +
                                  " s must follow liftoff " + std::to_string(f.liftoff_time()) + " s");
    if (f.liftoff_time() < last[f.side()])
      throw std::invalid_argument(where.str() + "overlaps the previous step of the same foot");
    last[f.side()] = f.touchdown_time();
    robot::Footstep s;
    s.side = f.side() == msg::SIDE_LEFT ? robot::Side::Left : robot::Side::Right;
    s.position = Eigen::Vector3d(f.position().x(), f.position().y(), f.position().z());
    s.yaw = f.yaw();
    s.liftoff_time = f.liftoff_time();
    s.touchdown_time = f.touchdown_time();
    out.steps.push_back(s);
  }
  return out;
}

WbcService::WbcService(dds::Participant& participant, WbcServiceOptions options)
    : opt_(std::move(options)),
      period_ticks_(service::ticksPerControl(opt_.scenario.mpc.control_period)),
      wbc_(configFor(opt_.robot_config), opt_.settings),
      state_reader_(participant, dds::topics::kPlantState, 4096),
      plan_reader_(participant, dds::topics::kComPlan, 4096),
      steps_reader_(participant, dds::topics::kFootstepPlan, 16),
      command_writer_(participant, dds::topics::kJointCommand),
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
    if (fallback_) {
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

bool WbcService::waitPlan(std::uint64_t tick, msg::ComPlan& out, double deadline_s) {
  const auto deadline = steady_clock::now() + duration<double>(deadline_s);
  for (;;) {
    const auto left = deadline - steady_clock::now();
    if (left <= nanoseconds(0)) return false;
    if (plan_reader_.waitForSample(out, std::min(duration_cast<milliseconds>(left) + milliseconds(1), milliseconds(20)))) {
      // A later tick's plan (real time only: in lockstep no state after this tick exists yet):
      // the MPC is alive and the controller is late, or this tick's plan was dropped in an
      // ownership hand-over to the standby. It is the plan in force now.
      if (out.tick() >= tick) return true;
      continue;  // older ticks (or the MPC's repeats of its last plan)
    }
    if (service::stopRequested()) return false;
  }
}

void WbcService::enterFallback(std::uint64_t tick, double t) {
  fallback_ = true;
  ++fallbacks_;
  // Keep the steps already in the air, cancel the others: the feet that were to lift stay down,
  // so the support only grows and the planned CoP stays inside it until the first cancelled
  // step would have lifted off.
  robot::FootstepPlan kept;
  double first_cancelled = 1e300;
  for (const auto& st : pending_steps_.steps) {
    if (st.liftoff_time <= t) {
      kept.steps.push_back(st);
    } else {
      first_cancelled = std::min(first_cancelled, st.liftoff_time);
    }
  }
  cancelled_steps_ += pending_steps_.steps.size() - kept.steps.size();
  pending_steps_ = kept;
  wbc_.setPlan(kept);
  const auto& h = plan_.horizon();
  const double horizon_end = h.empty() ? t : h.back().t();
  // The reference's offset from the horizon at the current tick (ref_ holds tick ref_tick_).
  fallback_t0_ = static_cast<double>(ref_tick_) * service::kPlantDt;
  fallback_offset_.setZero();
  if (h.size() >= 2) {
    std::size_t i = 0;
    while (i + 2 < h.size() && h[i + 1].t() <= fallback_t0_) ++i;
    const double span = h[i + 1].t() - h[i].t(), s = fallback_t0_ - h[i].t();
    for (int a = 0; a < 2; ++a) {
      const auto pick = [a](const msg::Vec3& v) { return a == 0 ? v.x() : v.y(); };
      const double a0 = pick(h[i].com_acceleration());
      const double j = span > 1e-9 ? (pick(h[i + 1].com_acceleration()) - a0) / span : 0.0;
      const double c = pick(h[i].com_position()) + pick(h[i].com_velocity()) * s + a0 * s * s / 2 + j * s * s * s / 6;
      const double v = pick(h[i].com_velocity()) + a0 * s + j * s * s / 2;
      const lipm::State& r = a == 0 ? ref_x_ : ref_y_;
      fallback_offset_(a, 0) = r(0) - c;
      fallback_offset_(a, 1) = r(1) - v;
    }
  }
  play_end_ = std::min(horizon_end, first_cancelled);
  double settle = t;
  for (const auto& st : kept.steps) settle = std::max(settle, st.touchdown_time);
  const auto l = wbc_.target(robot::Side::Left, settle + 1.0).position;
  const auto r = wbc_.target(robot::Side::Right, settle + 1.0).position;
  rest_goal_ = Eigen::Vector2d((l.x() + r.x()) / 2, (l.y() + r.y()) / 2);
  std::ostringstream os;
  os.precision(3);
  os << "no com_plan for tick " << tick << " within " << opt_.plan_deadline << " s: playing the last horizon until t = "
     << play_end_ << " s, then resting in double support over (" << rest_goal_.x() << ", " << rest_goal_.y() << ")";
  status_.publishError(dds::status::kDegraded, os.str());
  std::fprintf(stderr, "walk-wbc: FALLBACK at t = %.3f s: %s\n", t, os.str().c_str());
}

void WbcService::advanceFallback(double t) {
  // One plant tick of the reference: the jerk of the horizon interval containing t (constant
  // jerk between the horizon's samples, recovered from their accelerations), then the rest.
  const double dt = service::kPlantDt;
  const auto& h = plan_.horizon();
  if (t < play_end_ && h.size() >= 2) {
    std::size_t i = 0;
    while (i + 2 < h.size() && h[i + 1].t() <= t) ++i;
    const double span = h[i + 1].t() - h[i].t();
    const double jx = span > 1e-9 ? (h[i + 1].com_acceleration().x() - h[i].com_acceleration().x()) / span : 0.0;
    const double jy = span > 1e-9 ? (h[i + 1].com_acceleration().y() - h[i].com_acceleration().y()) / span : 0.0;
    // The horizon's own state at t + dt (from sample i, constant jerk), plus the controller's
    // offset from it at the fallback, decaying critically damped over 0.3 s: played open loop,
    // an offset in velocity or acceleration would otherwise grow for the rest of the horizon.
    const double s = std::min(t + dt, h.back().t()) - h[i].t();
    const double tau = t + dt - fallback_t0_, k = 1.0 / 0.3, e = std::exp(-k * tau);
    for (int a = 0; a < 2; ++a) {
      const auto& p = h[i].com_position();
      const auto& v = h[i].com_velocity();
      const auto& acc = h[i].com_acceleration();
      const double c0 = a == 0 ? p.x() : p.y(), v0 = a == 0 ? v.x() : v.y(), a0 = a == 0 ? acc.x() : acc.y();
      const double j = a == 0 ? jx : jy;
      const double d = fallback_offset_(a, 0), dv = fallback_offset_(a, 1);
      const double off = (d + (dv + k * d) * tau) * e;
      const double off_v = (dv - k * (dv + k * d) * tau) * e;
      const double off_a = (-2.0 * k * dv - k * k * d + k * k * (dv + k * d) * tau) * e;
      lipm::State& r = a == 0 ? ref_x_ : ref_y_;
      r(0) = c0 + v0 * s + a0 * s * s / 2 + j * s * s * s / 6 + off;
      r(1) = v0 + a0 * s + j * s * s / 2 + off_v;
      r(2) = a0 + j * s + off_a;
    }
    return;
  }
  const double w = opt_.rest_omega;
  for (int a = 0; a < 2; ++a) {
    lipm::State& r = a == 0 ? ref_x_ : ref_y_;
    const double acc = -w * w * (r(0) - rest_goal_(a)) - 2.0 * w * r(1);
    r(1) += acc * dt;
    r(0) += r(1) * dt;
    r(2) = acc;
  }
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
  // A late plan (options.plan_wait): take it as soon as it comes, or fall back once none has come
  // within plan_deadline.
  bool have_late = false, overdue_event = false;
  if (overdue_ && !fallback_) {
    while (plan_reader_.take(plan_scratch_))
      if (plan_scratch_.tick() >= overdue_tick_) {
        std::swap(late_plan_, plan_scratch_);
        have_late = true;
      }
    overdue_event = have_late || steady_clock::now() - overdue_since_ > duration<double>(opt_.plan_deadline);
  }
  bool ahead_mpc = false;  // an MPC tick's command computed ahead: its plan decides below
  if (ahead_ && overdue_event) undoAhead();
  if (ahead_) {
    if (k == ahead_tick_ && steps_reader_.pending() == 0) {
      ahead_ = false;
      if (!mpc_tick) {
        sendAhead(s, t0);  // cmd_ is this tick's command, computed while the plant stepped
        return true;
      }
      ahead_mpc = true;
    } else {
      undoAhead();
    }
  }
  takeFootstepPlans();
  const int nj = wbc_.model().numJoints();
  if (!started_) {
    if (static_cast<int>(s.q().size()) != nj)
      throw std::runtime_error("plant/state has " + std::to_string(s.q().size()) + " joints, the robot model " +
                               std::to_string(nj));
    Eigen::VectorXd joints(nj);
    for (int j = 0; j < nj; ++j) joints(j) = s.q()[static_cast<std::size_t>(j)];
    wbc_.reset(wbc_.model().standingConfiguration(joints));
    started_ = true;
  }
  // The reference at tick k: integrated tick by tick with the jerk of the plan in force (in the
  // fallback, with the last horizon, then the rest motion).
  advanceReference(k);
  const double z_before = ref_z_;
  bool accepted = false;  // a valid plan for this tick was applied
  if (overdue_event) {
    if (have_late) {
      applyPlan(late_plan_, k, s.time());
    } else {
      overdue_ = false;
      enterFallback(k, s.time());
    }
  }
  if (mpc_tick || !have_plan_) {
    msg::ComPlan& p = plan_in_;
    if (k % static_cast<std::uint64_t>(period_ticks_) == 0) {
      // In the fallback, only a plan already there for this tick (a restarted MPC) ends it.
      const bool tolerate_late = opt_.plan_wait >= 0.0 && have_plan_ && !fallback_;
      const double wait = fallback_ ? 0.0 : (tolerate_late ? opt_.plan_wait : have_plan_ ? opt_.plan_deadline : opt_.plan_timeout);
      bool got = waitPlan(k, p, wait);
      if (!got && fallback_) {
        while (plan_reader_.take(p)) {
          if (p.tick() == k) {
            got = true;
            break;
          }
        }
      }
      if (!got) {
        if (service::stopRequested()) return false;
        if (!have_plan_)
          throw std::runtime_error("no com_plan for tick " + std::to_string(k) + " from walk-mpc within " +
                                   std::to_string(opt_.plan_timeout) + " s");
        if (tolerate_late) {
          // The plan in force goes on; the next ticks take this one as soon as it comes.
          if (!overdue_) {
            overdue_ = true;
            overdue_tick_ = k;
            overdue_since_ = steady_clock::now() - duration_cast<steady_clock::duration>(duration<double>(opt_.plan_wait));
            ++late_plans_;
          }
        } else if (!fallback_) {
          enterFallback(k, s.time());
        }
      } else {
        accepted = applyPlan(p, k, s.time());
      }
    }
  }
  if (ahead_mpc) {
    // With reference_blend 0 the command of an MPC tick does not depend on its plan (the plan's
    // jerk acts from this tick on): the one computed ahead stands once the plan has come, valid,
    // with the same CoM height, and the controller did not fall back.
    if (accepted && !fallback_ && ref_z_ == z_before && opt_.reference_blend == 0.0) {
      sendAhead(s, t0);
      return true;
    }
    wbc_.restore(ahead_wbc_);  // the reference is already this tick's: recompute from it
    ++ahead_undone_;
  }
  if (!have_plan_) {
    // No valid plan yet: servos hold the posture.
    cmd_.tick(k);
    cmd_.time(s.time());
    cmd_.hold(true);
    if (published_ == 0) service::requireMatchedReaders("walk-wbc", command_writer_.base(), std::chrono::milliseconds(3000));
    command_writer_.write(cmd_);
    ++published_;
    return true;
  }
  if (opt_.settings.stabilizer) {
    msg::ComState cs;
    if (!waitComState(k, cs)) return false;
    in_.measured_com = Eigen::Vector3d(cs.com_position().x(), cs.com_position().y(), cs.com_position().z());
  }
  computeCommand(k, s.time());
  applyMeasuredWrenches(s);
  applyCopTracking(s);
  publishCommand(k, s.time(), t0);
  computeAhead(k, s.time());
  return true;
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
  Eigen::Vector2d desired = wbc_.output().zmp.head<2>();
  if (have_plan_ && !fallback_ && s.tick() >= plan_.tick()) {
    // The CoP the MPC planned for this tick: (1) on its plan's CoM motion.
    const robot::ComReference r = referenceFromPlan(plan_, static_cast<double>(s.tick() - plan_.tick()) * service::kPlantDt);
    desired = r.position.head<2>() - r.position.z() / opt_.settings.gravity * r.acceleration.head<2>();
  }
  const msg::Wrench* w[2] = {&s.ankle_left(), &s.ankle_right()};
  Eigen::Vector3d f[2], t[2];
  for (int i = 0; i < 2; ++i) {
    f[i] = Eigen::Vector3d(w[i]->force().x(), w[i]->force().y(), w[i]->force().z());
    t[i] = Eigen::Vector3d(w[i]->torque().x(), w[i]->torque().y(), w[i]->torque().z());
  }
  const auto& qi = s.imu_orientation();
  const robot::WbcOutput& out = wbc_.trackCop(desired, f, t, Eigen::Quaterniond(qi.w(), qi.x(), qi.y(), qi.z()));
  cmd_.q_ref(out.q_ref);
  cmd_.qd_ref(out.qd_ref);
}

bool WbcService::applyPlan(msg::ComPlan& p, std::uint64_t k, double t) {
  bool accepted = false;
  const std::string err = checkPlanForRobot(p);
  if (err.empty() && fallback_ && cancelled_steps_ > 0) {
    // The MPC plans for the footstep plan it knows, whose cancelled steps will not be
    // taken: following it would put the CoP where no foot is. The robot stays at rest.
    if (!told_plans_ignored_) {
      told_plans_ignored_ = true;
      status_.publishError(dds::status::kDegraded,
                           "com_plan back at tick " + std::to_string(k) + ", ignored: " +
                               std::to_string(cancelled_steps_) +
                               " steps were cancelled, the robot stays at rest");
      std::fprintf(stderr, "walk-wbc: plans back at t = %.3f s, ignored (%zu steps cancelled): staying at rest\n",
                   t, cancelled_steps_);
    }
  } else if (err.empty()) {
    if (fallback_) {
      fallback_ = false;
      status_.publishError(dds::status::kDegraded,
                           "com_plan back at tick " + std::to_string(k) + ": fallback ended (cancelled steps stay cancelled)");
      std::fprintf(stderr, "walk-wbc: plans back at t = %.3f s, fallback ended\n", t);
    }
    const auto& h = p.horizon()[0];
    const lipm::State hx(h.com_position().x(), h.com_velocity().x(), h.com_acceleration().x());
    const lipm::State hy(h.com_position().y(), h.com_velocity().y(), h.com_acceleration().y());
    const double a = have_plan_ ? opt_.reference_blend : 1.0;
    ref_x_ += a * (hx - ref_x_);
    ref_y_ += a * (hy - ref_y_);
    ref_z_ = h.com_position().z();
    ref_tick_ = k;
    std::swap(plan_, p);  // p keeps the old plan's buffers for the next take
    accepted = have_plan_;  // (the first plan also sets the reference: blend 1)
    have_plan_ = true;
  } else {
    ++rejected_;
    status_.publishError(dds::status::kDegraded, "com_plan tick " + std::to_string(k) + " rejected: " + err +
                                                     (have_plan_ ? "; the last valid plan goes on" : ""));
  }
  if (accepted) overdue_ = false;
  return accepted;
}

void WbcService::advanceReference(std::uint64_t k) {
  if (!have_plan_) return;
  for (; ref_tick_ < k; ++ref_tick_) {
    if (fallback_) {
      advanceFallback(static_cast<double>(ref_tick_) * service::kPlantDt);
    } else {
      // The plan's jerk holds over its own control period. Past it (the next plan is late: an
      // ownership hand-over, a loaded machine in real time) the jerk is the one the plan
      // predicted for that interval of its horizon, not the first one held on.
      double jx = 0, jy = 0;
      planJerkAt(plan_, static_cast<double>(ref_tick_) * service::kPlantDt, jx, jy);
      ref_x_ = lipm::integrate(ref_x_, jx, service::kPlantDt);
      ref_y_ = lipm::integrate(ref_y_, jy, service::kPlantDt);
    }
  }
}

void WbcService::computeCommand(std::uint64_t k, double t) {
  in_.time = t;
  in_.com.position = Eigen::Vector3d(ref_x_(0), ref_y_(0), ref_z_);
  in_.com.velocity = Eigen::Vector3d(ref_x_(1), ref_y_(1), 0.0);
  in_.com.acceleration = Eigen::Vector3d(ref_x_(2), ref_y_(2), 0.0);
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
  cmd_.model_cop().x(out.model_cop.x());
  cmd_.model_cop().y(out.model_cop.y());
  cmd_.model_cop().z(out.model_cop.z());
  cmd_.model_lipm_cop().x(out.model_lipm_cop.x());
  cmd_.model_lipm_cop().y(out.model_lipm_cop.y());
  cmd_.model_lipm_cop().z(out.model_lipm_cop.z());
}

void WbcService::publishCommand(std::uint64_t k, double t, steady_clock::time_point t0) {
  if (published_ == 0) service::requireMatchedReaders("walk-wbc", command_writer_.base(), std::chrono::milliseconds(3000));
  command_writer_.write(cmd_);
  ++published_;
  if (published_ % 200 == 1) {
    status_.publish(rejected_ > 0 || fallbacks_ > 0 ? dds::status::kDegraded : dds::status::kRunning, k, t,
                    duration<double, std::micro>(steady_clock::now() - t0).count());
  }
}

void WbcService::computeAhead(std::uint64_t k, double t) {
  const std::uint64_t n = k + 1;
  if (!opt_.pipeline || opt_.settings.stabilizer || !have_plan_ || fallback_ || !started_ ||
      (n % static_cast<std::uint64_t>(period_ticks_) == 0 && opt_.reference_blend != 0.0) ||
      steps_reader_.pending() > 0)
    return;
  wbc_.save(ahead_wbc_);
  ahead_ref_x_ = ref_x_;
  ahead_ref_y_ = ref_y_;
  ahead_ref_tick_ = ref_tick_;
  advanceReference(n);
  computeCommand(n, t + service::kPlantDt);
  ahead_ = true;
  ahead_tick_ = n;
}

void WbcService::sendAhead(const msg::PlantState& s, steady_clock::time_point t0) {
  ++ahead_used_;
  cmd_.time(s.time());
  applyMeasuredWrenches(s);
  applyCopTracking(s);
  publishCommand(s.tick(), s.time(), t0);
  computeAhead(s.tick(), s.time());
}

void WbcService::undoAhead() {
  wbc_.restore(ahead_wbc_);
  ref_x_ = ahead_ref_x_;
  ref_y_ = ahead_ref_y_;
  ref_tick_ = ahead_ref_tick_;
  ahead_ = false;
  ++ahead_undone_;
}

double WbcService::medianComputeUs() const {
  if (compute_us_.empty()) return 0.0;
  std::vector<double> v = compute_us_;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace walk::wbc
