#include "common/robot/wbc.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace walk::robot {
namespace {

// Rotation vector of r (log map).
Eigen::Vector3d logRotation(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d yawRotation(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// World-frame angular velocity integration of the base quaternion.
void integrate(Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt) {
  q.head<3>() += dt * v.segment<3>(3);
  const Eigen::Vector3d w = v.head<3>();
  const double angle = w.norm() * dt;
  Eigen::Quaterniond qb(q(3), q(4), q(5), q(6));
  if (angle > 1e-15) qb = Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / w.norm())) * qb;
  qb.normalize();
  q.segment<4>(3) << qb.w(), qb.x(), qb.y(), qb.z();
  q.tail(q.size() - 7) += dt * v.tail(v.size() - 6);
}

}  // namespace

FootTarget footTarget(const FootstepPlan& plan, Side side, const Eigen::Vector3d& initial,
                      double initial_yaw, double t, double height) {
  FootTarget f;
  f.position = initial;
  f.yaw = initial_yaw;
  for (const Footstep& s : plan.steps) {
    if (s.side != side) continue;
    if (t >= s.touchdown_time) {
      f.position = s.position;
      f.yaw = s.yaw;
      continue;
    }
    if (t > s.liftoff_time) {
      const double span = s.touchdown_time - s.liftoff_time;
      const double u = (t - s.liftoff_time) / span;
      const double sig = u * u * u * (10 - 15 * u + 6 * u * u);
      const double dsig = 30 * u * u * (1 - u) * (1 - u) / span;
      const double bump = 64 * std::pow(u * (1 - u), 3);
      const double dbump = 192 * std::pow(u * (1 - u), 2) * (1 - 2 * u) / span;
      const Eigen::Vector3d p0 = f.position;
      const double y0 = f.yaw;
      const double ddsig = 60 * u * (1 - u) * (1 - 2 * u) / (span * span);
      const double w = u * (1 - u), dw = 1 - 2 * u;
      const double ddbump = (384 * w * dw * dw - 384 * w * w) / (span * span);
      f.position = p0 + sig * (s.position - p0);
      f.position.z() += height * bump;
      f.velocity = dsig * (s.position - p0);
      f.velocity.z() += height * dbump;
      f.acceleration = ddsig * (s.position - p0);
      f.acceleration.z() += height * ddbump;
      f.yaw = y0 + sig * (s.yaw - y0);
      f.yaw_rate = dsig * (s.yaw - y0);
      f.yaw_acceleration = ddsig * (s.yaw - y0);
      f.in_contact = false;
    }
    break;
  }
  return f;
}

Quintic Quintic::between(double t0, double t1, double p0, double v0, double a0, double p1, double v1, double a1) {
  Quintic q;
  q.t0 = t0;
  q.T = std::max(t1 - t0, 1e-6);
  const double T = q.T;
  // p(tau) = p0 + v0 T tau + a0 T^2 tau^2 / 2 + c3 tau^3 + c4 tau^4 + c5 tau^5; the end
  // conditions on p, T p' and T^2 p'' at tau = 1 give c3..c5.
  const double h0 = p1 - p0 - v0 * T - 0.5 * a0 * T * T;
  const double h1 = v1 * T - v0 * T - a0 * T * T;
  const double h2 = a1 * T * T - a0 * T * T;
  q.c[0] = p0;
  q.c[1] = v0 * T;
  q.c[2] = 0.5 * a0 * T * T;
  q.c[3] = 10 * h0 - 4 * h1 + 0.5 * h2;
  q.c[4] = -15 * h0 + 7 * h1 - h2;
  q.c[5] = 6 * h0 - 3 * h1 + 0.5 * h2;
  return q;
}

void Quintic::at(double t, double& p, double& v, double& a) const {
  const double tau = std::clamp((t - t0) / T, 0.0, 1.0);
  p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
  v = (c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])))) / T;
  a = (2 * c[2] + tau * (6 * c[3] + tau * (12 * c[4] + tau * 20 * c[5]))) / (T * T);
  if (t > t0 + T) v = a = 0.0;  // held at its end (every use ends at rest)
}

FootTarget SwingReplan::at(double t) const {
  FootTarget f;
  x.at(t, f.position.x(), f.velocity.x(), f.acceleration.x());
  y.at(t, f.position.y(), f.velocity.y(), f.acceleration.y());
  yaw.at(t, f.yaw, f.yaw_rate, f.yaw_acceleration);
  if (settle) {
    z.at(t, f.position.z(), f.velocity.z(), f.acceleration.z());
    f.in_contact = true;
    return f;
  }
  double s = 0, ds = 0, dds = 0;
  phase.at(t, s, ds, dds);
  s = std::clamp(s, 0.0, 1.0);
  const double w = s * (1 - s), dw = 1 - 2 * s;
  const double b = 64 * w * w * w, db = 192 * w * w * dw, ddb = 384 * w * dw * dw - 384 * w * w;
  const double sig = s * s * s * (10 - 15 * s + 6 * s * s), dsig = 30 * w * w, ddsig = 60 * w * dw;
  const double dz = z1 - z0;
  const double zs = dsig * dz + height * db, zss = ddsig * dz + height * ddb;  // d/ds, d2/ds2
  f.position.z() = z0 + sig * dz + height * b;
  f.velocity.z() = zs * ds;
  f.acceleration.z() = zss * ds * ds + zs * dds;
  f.in_contact = t >= t1;
  return f;
}

namespace {

Eigen::Vector2d halfSole(const RobotModel& model, const RobotConfig& config) {
  const Eigen::Vector3d size = model.description().collisionBox(config.left.link).size;
  return Eigen::Vector2d(0.5 * size.x(), 0.5 * size.y());
}

}  // namespace

WholeBodyController::WholeBodyController(const RobotConfig& config, const WbcSettings& settings)
    : model_(config),
      settings_(settings),
      cop_tracking_(settings.cop, model_.totalMass() * settings.gravity, settings.dt, halfSole(model_, config)) {
  left_sole_ = model_.frameIndex(config.left.sole_frame);
  right_sole_ = model_.frameIndex(config.right.sole_frame);
  trunk_ = model_.frameIndex(config.trunk_frame);
  {
    const Eigen::VectorXd q0 = model_.startConfiguration();
    model_.setState(q0, Eigen::VectorXd::Zero(model_.nv()));
    imu_in_trunk_ = model_.framePose(trunk_).linear().transpose() *
                    model_.framePose(model_.frameIndex(config.imu_frame)).linear();
  }
  const FootConfig* feet[2] = {&config.left, &config.right};
  for (int i = 0; i < 2; ++i) {
    ankle_[i] = model_.frameIndex(feet[i]->ankle_frame);
    const FrameDescription& f = model_.description().frames[static_cast<std::size_t>(ankle_[i])];
    const BodyDescription& b = model_.description().bodies[static_cast<std::size_t>(f.body)];
    foot_mass_[i] = b.mass;
    ankle_to_foot_com_[i] = f.body_to_frame.inverse() * b.com;
  }
  const int nv = model_.nv(), nj = model_.numJoints();
  jac_.resize(18, nv);
  jjt_.resize(18, 18);
  rhs_.resize(18);
  ik_dual_.resize(18);
  vd_ = Eigen::VectorXd::Zero(nv);
  zero_v_ = Eigen::VectorXd::Zero(nv);
  out_.q_ref.resize(static_cast<size_t>(nj));
  out_.qd_ref.resize(static_cast<size_t>(nj));
  out_.tau_ff.resize(static_cast<size_t>(nj));
  wrenches_.resize(2);
  ik_q_ref_.resize(static_cast<size_t>(nj));
  ik_qd_ref_.resize(static_cast<size_t>(nj));
  // Each leg: the joints that move its sole (nonzero columns of the sole Jacobian), six of them.
  model_.setState(model_.startConfiguration(), zero_v_);
  for (int s = 0; s < 2; ++s) {
    model_.frameJacobian(s == 0 ? left_sole_ : right_sole_, jframe_);
    int n = 0;
    for (int j = 0; j < nj; ++j) {
      if (jframe_.col(6 + j).norm() < 1e-9) continue;
      if (n == 6) throw ModelError("WholeBodyController: more than 6 joints move a sole (CoP tracking needs 6-joint legs)");
      leg_joints_[s][n++] = j;
    }
    if (n != 6)
      throw ModelError("WholeBodyController: " + std::to_string(n) + " joints move a sole, CoP tracking needs 6");
  }
  if (settings.dynamics_filter.enabled) {
    lipm::LipmParams lipm;
    lipm.gravity = settings.gravity;
    lipm.com_height = settings.dynamics_filter.com_height;
    filter_ = std::make_unique<DynamicsFilter>(settings.dynamics_filter, lipm, settings.dt);
    WbcSettings la = settings;
    la.dynamics_filter.enabled = false;
    la.stabilizer = false;
    if (settings.dynamics_filter.lookahead) lookahead_ = std::make_unique<WholeBodyController>(config, la);
  }
  reset(model_.startConfiguration());
}

void WholeBodyController::reset(const Eigen::VectorXd& q) {
  if (q.size() != model_.nq()) {
    std::ostringstream os;
    os << "WholeBodyController::reset: expected q of size " << model_.nq() << ", got " << q.size();
    throw std::invalid_argument(os.str());
  }
  q_ik_ = q;
  v_ik_ = Eigen::VectorXd::Zero(model_.nv());
  v_prev_ = v_ik_;
  model_.setState(q_ik_, v_ik_);
  for (int s = 0; s < 2; ++s) {
    const Eigen::Isometry3d x = model_.framePose(s == 0 ? left_sole_ : right_sole_);
    initial_[s] = x.translation();
    const Eigen::Matrix3d& r = x.linear();
    initial_yaw_[s] = std::atan2(r(1, 0), r(0, 0));
  }
  first_ = true;
  cop_tracking_.reset();
  if (filter_) {
    filter_->reset();
    if (lookahead_) {
      lookahead_->reset(q);
      computeNominal();
    }
  }
  swing_turn_[0].setZero();
  swing_turn_[1].setZero();
  replan_[0].active = replan_[1].active = false;
  ground_z_ = 0.0;
  ground_found_ = false;
}

bool WholeBodyController::replan(const FootstepPlan& plan, double t, double cutoff) {
  if (lookahead_ || plan.steps.size() != plan_.steps.size()) return false;
  for (std::size_t i = 0; i < plan.steps.size(); ++i)
    if (plan.steps[i].side != plan_.steps[i].side) return false;
  // The feet in the air now, on the plan in force, and their state on it.
  FootTarget now[2];
  int swing[2] = {-1, -1};
  for (int s = 0; s < 2; ++s) {
    now[s] = target(static_cast<Side>(s), t);
    if (now[s].in_contact) continue;
    for (std::size_t i = 0; i < plan_.steps.size(); ++i) {
      const Footstep& f = plan_.steps[i];
      if (static_cast<int>(f.side) == s && t > f.liftoff_time && t < f.touchdown_time) swing[s] = static_cast<int>(i);
    }
  }
  FootstepPlan& old = replan_old_;
  old.steps = plan_.steps;   // same sizes once sized: no allocation
  plan_.steps = plan.steps;
  // What has happened stays: a step that has landed keeps where and when (landOnContact may
  // have landed it before the time the new plan still has).
  for (std::size_t i = 0; i < plan_.steps.size(); ++i) {
    if (old.steps[i].touchdown_time <= t) plan_.steps[i] = old.steps[i];
    else if (ground_found_) plan_.steps[i].position.z() = ground_z_;
  }
  for (int s = 0; s < 2; ++s) {
    if (swing[s] < 0) continue;
    const auto i = static_cast<std::size_t>(swing[s]);
    const Footstep& was = old.steps[i];
    Footstep& f = plan_.steps[i];
    f.liftoff_time = was.liftoff_time;  // it has lifted
    const bool moved = (f.position - was.position).norm() > 1e-9 || std::fabs(f.yaw - was.yaw) > 1e-12 ||
                       std::fabs(f.touchdown_time - was.touchdown_time) > 1e-9;
    if (t >= was.touchdown_time - cutoff) {
      f = was;  // too close to the ground to change
      continue;
    }
    if (!moved) continue;
    f.touchdown_time = std::max(f.touchdown_time, t + cutoff);
    SwingReplan& r = replan_[s];
    // The bump's phase now: on a re-planned swing its own; on the plan's, (t - lift-off) / span.
    double s0 = 0, ds0 = 0, dds0 = 0;
    if (r.active && t >= r.t0 && t < r.t1) {
      r.phase.at(t, s0, ds0, dds0);
    } else {
      const double span = was.touchdown_time - was.liftoff_time;
      s0 = (t - was.liftoff_time) / span;
      ds0 = 1.0 / span;
    }
    const FootTarget& c = now[s];
    r.t0 = t;
    r.t1 = f.touchdown_time;
    r.height = settings_.swing_height;
    // The lift-off's height: the foot's last landing before this step (or where it started).
    r.z0 = initial_[s].z();
    for (std::size_t j = 0; j < i; ++j)
      if (static_cast<int>(old.steps[j].side) == s) r.z0 = old.steps[j].position.z();
    r.z1 = f.position.z();
    r.x = Quintic::between(t, r.t1, c.position.x(), c.velocity.x(), c.acceleration.x(), f.position.x(), 0, 0);
    r.y = Quintic::between(t, r.t1, c.position.y(), c.velocity.y(), c.acceleration.y(), f.position.y(), 0, 0);
    r.yaw = Quintic::between(t, r.t1, c.yaw, c.yaw_rate, c.yaw_acceleration, f.yaw, 0, 0);
    r.phase = Quintic::between(t, r.t1, s0, ds0, dds0, 1.0, (1.0 - s0) / (r.t1 - t), 0.0);
    r.settle = false;
    r.active = true;
  }
  return true;
}

namespace {

// A landing's settle (SwingReplan::settle) from the target `c` at t: each coordinate at rest
// after its time (x, y, yaw: Txy; height: Tz; 0: at once), by a quintic from (p, v, a) to
// (p + (v + a T / 6) T / 2, 0, 0), the end the symmetric one lands on (any end would do; this one
// keeps the peak deceleration low). Writes the rest pose into the step `f`.
void settleToRest(SwingReplan& r, const FootTarget& c, double t, double Txy, double Tz, double dt, Footstep& f) {
  const auto toRest = [t](double p, double v, double a, double T, double& end) {
    if (!(T > 0.0)) {
      end = p;
      return Quintic::between(t, t + 1e-6, p, 0, 0, p, 0, 0);
    }
    end = p + 0.5 * T * (v + a * T / 6.0);
    return Quintic::between(t, t + T, p, v, a, end, 0, 0);
  };
  r.x = toRest(c.position.x(), c.velocity.x(), c.acceleration.x(), Txy, f.position.x());
  r.y = toRest(c.position.y(), c.velocity.y(), c.acceleration.y(), Txy, f.position.y());
  r.z = toRest(c.position.z(), c.velocity.z(), c.acceleration.z(), Tz, f.position.z());
  r.yaw = toRest(c.yaw, c.yaw_rate, c.yaw_acceleration, Txy, f.yaw);
  r.t0 = t;
  r.t1 = t + std::max({Txy, Tz, dt});
  r.settle = true;
  r.active = true;
}

}  // namespace

bool WholeBodyController::landOnContact(const double ankle_fz[2], double t, double threshold, double settle,
                                        double settle_z) {
  if (lookahead_) return false;
  bool landed = false;
  for (int s = 0; s < 2; ++s) {
    if (!(ankle_fz[s] + foot_mass_[s] * settings_.gravity > threshold)) continue;
    for (Footstep& f : plan_.steps) {
      if (static_cast<int>(f.side) != s || !(t > f.liftoff_time && t < f.touchdown_time)) continue;
      if (t < f.liftoff_time + 0.5 * (f.touchdown_time - f.liftoff_time)) break;  // a lift-off's last load
      const FootTarget c = target(static_cast<Side>(s), t);
      SwingReplan& r = replan_[s];
      f.touchdown_time = t;
      ground_found_ = true;
      landed = true;
      if (settle > 0.0 || settle_z > 0.0) {
        settleToRest(r, c, t, std::max(settle, 0.0), std::max(settle_z, 0.0), settings_.dt, f);
      } else {
        // At once: where it is, at rest (the ground stopped the foot).
        f.position = c.position;
        f.yaw = c.yaw;
        r.active = false;
      }
      ground_z_ = f.position.z();
      break;
    }
  }
  if (landed) {
    // The footholds not yet reached are on that ground too. A swing in flight (the other foot's,
    // if both touched at once: never in single support) keeps its own.
    for (Footstep& f : plan_.steps)
      if (f.liftoff_time > t) f.position.z() = ground_z_;
  }
  return landed;
}

void WholeBodyController::setPlan(const FootstepPlan& plan) {
  replan_[0].active = replan_[1].active = false;
  plan_ = plan;
  if (lookahead_) {
    lookahead_->setPlan(plan);
    computeNominal();
  }
}

Eigen::Vector2d WholeBodyController::plannedCop(double t, double transfer, double final_transfer) const {
  const FootTarget l = target(Side::Left, t), r = target(Side::Right, t);
  if (!l.in_contact) return r.position.head<2>();
  if (!r.in_contact) return l.position.head<2>();
  // Double support: the last touchdown before t and the next lift-off after it.
  double t_prev = -1.0, t_next = -1.0;
  Side landed = Side::Left, lifting = Side::Left;
  for (const Footstep& s : plan_.steps) {
    if (s.touchdown_time <= t && (t_prev < 0.0 || s.touchdown_time > t_prev)) {
      t_prev = s.touchdown_time;
      landed = s.side;
    }
    if (s.liftoff_time > t && (t_next < 0.0 || s.liftoff_time < t_next)) {
      t_next = s.liftoff_time;
      lifting = s.side;
    }
  }
  const Eigen::Vector2d middle = 0.5 * (l.position + r.position).head<2>();
  const auto other = [](Side s) { return s == Side::Left ? Side::Right : Side::Left; };
  // Before: the stance of the single support that ended at t_prev (the foot that did not land);
  // after: the stance of the one that starts at t_next (the foot that does not lift).
  const Eigen::Vector2d before = t_prev >= 0.0 ? target(other(landed), t_prev).position.head<2>() : middle;
  const Eigen::Vector2d after = t_next >= 0.0 ? target(other(lifting), t_next).position.head<2>() : middle;
  double alpha = 0.0;
  if (t_prev >= 0.0 && t_next >= 0.0)
    alpha = (t - t_prev) / (t_next - t_prev);
  else if (t_next >= 0.0)
    alpha = (t - (t_next - transfer)) / transfer;
  else if (t_prev >= 0.0)
    alpha = (t - t_prev) / final_transfer;
  alpha = std::clamp(alpha, 0.0, 1.0);
  return (1.0 - alpha) * before + alpha * after;
}

void WholeBodyController::computeNominal() {
  // The footstep plan's CoP reference to 3 s past its last touchdown, tracked by the filter's
  // preview controller: the CoM the lookahead evaluates the swing feet with.
  double end = 0.0;
  for (const Footstep& s : plan_.steps) end = std::max(end, s.touchdown_time);
  end += 3.0;
  const DynamicsFilterSettings& fs = filter_->settings();
  const double period = fs.period;
  std::vector<Eigen::Vector2d> cop(static_cast<std::size_t>(std::ceil(end / period)) + 1);
  for (std::size_t i = 0; i < cop.size(); ++i) cop[i] = plannedCop(static_cast<double>(i) * period, fs.transfer, fs.final_transfer);
  nominal_ = filter_->track(cop);
}

void WholeBodyController::save(Snapshot& s) const {
  s.q_ik = q_ik_;
  s.v_ik = v_ik_;
  s.v_prev = v_prev_;
  s.com_filtered = com_filtered_;
  s.first = first_;
  if (filter_) {
    if (lookahead_) {
      if (!s.lookahead) s.lookahead = std::make_unique<Snapshot>();
      lookahead_->save(*s.lookahead);
    }
    filter_->save(s.filter);
    s.has_filter = true;
  }
}

void WholeBodyController::restore(const Snapshot& s) {
  q_ik_ = s.q_ik;
  v_ik_ = s.v_ik;
  v_prev_ = s.v_prev;
  com_filtered_ = s.com_filtered;
  first_ = s.first;
  if (filter_ && s.has_filter) {
    if (lookahead_ && s.lookahead) lookahead_->restore(*s.lookahead);
    filter_->restore(s.filter);
  }
}

FootTarget WholeBodyController::target(Side side, double t) const {
  const int s = static_cast<int>(side);
  const SwingReplan& r = replan_[s];
  if (r.active && t >= r.t0 && t < r.t1) return r.at(t);
  return footTarget(plan_, side, initial_[s], initial_yaw_[s], t, settings_.swing_height);
}

const WbcOutput& WholeBodyController::step(const WbcInput& in) {
  const int nv = model_.nv(), nj = model_.numJoints();
  const double dt = settings_.dt, g = settings_.gravity;
  ComReference ref = in.com;
  // The CoP tracking's CoM offset from the last tick (trackCop).
  ref.position.head<2>() += cop_tracking_.output().com_offset;
  if (settings_.stabilizer) {
    // Low-passed measured CoM, so estimator noise does not reach the servo references.
    if (first_) com_filtered_ = in.measured_com;
    const double alpha = dt / (settings_.stabilizer_filter_time + dt);
    com_filtered_ += alpha * (in.measured_com - com_filtered_);
    ref.position.head<2>() += settings_.stabilizer_gain * (in.com.position.head<2>() - com_filtered_.head<2>());
  }
  // Dynamics filter: the whole model's CoP error of the planned motion `preview` ahead, and the
  // CoM correction that answers the errors of the preview window.
  if (filter_) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    if (lookahead_ && in.lookahead_valid) {
      // The planned motion `preview` ahead: the footstep plan's swing feet and the nominal CoM
      // there, moved by the reference's offset from the nominal CoM now.
      const double tau = in.time + filter_->settings().preview;
      lipm::State nx, ny, tx, ty;
      nominal_.at(in.time, nx, ny);
      nominal_.at(tau, tx, ty);
      lookahead_in_.time = tau;
      lookahead_in_.com.position = Eigen::Vector3d(tx(0) + in.com.position.x() - nx(0),
                                                   ty(0) + in.com.position.y() - ny(0), in.com.position.z());
      lookahead_in_.com.velocity = Eigen::Vector3d(tx(1), ty(1), 0.0);
      lookahead_in_.com.acceleration = Eigen::Vector3d(tx(2), ty(2), 0.0);
      const WbcOutput& lo = lookahead_->step(lookahead_in_);
      e = (lo.model_cop - lo.model_lipm_cop).head<2>();
    }
    out_.com_correction = filter_->tick(e);
    ref.position.head<2>() += out_.com_correction.position;
    ref.velocity.head<2>() += out_.com_correction.velocity;
    ref.acceleration.head<2>() += out_.com_correction.acceleration;
  }
  const FootTarget ft[2] = {target(Side::Left, in.time), target(Side::Right, in.time)};
  in_contact_[0] = ft[0].in_contact;
  in_contact_[1] = ft[1].in_contact;

  // Task rows: CoM (3), left sole (6), right sole (6), trunk orientation (3).
  model_.setState(q_ik_, v_ik_);
  model_.comJacobian(jcom_);
  jac_.block(0, 0, 3, nv) = jcom_;
  rhs_.segment<3>(0) = ref.velocity + settings_.com_gain * (ref.position - model_.comPosition());
  double err = (ref.position - model_.comPosition()).squaredNorm();
  for (int s = 0; s < 2; ++s) {
    const int frame = s == 0 ? left_sole_ : right_sole_;
    model_.frameJacobian(frame, jframe_);
    jac_.block(3 + 6 * s, 0, 6, nv) = jframe_;
    const Eigen::Isometry3d x = model_.framePose(frame);
    const Eigen::Vector3d e_rot = logRotation(yawRotation(ft[s].yaw) * x.linear().transpose());
    const Eigen::Vector3d e_pos = ft[s].position - x.translation();
    rhs_.segment<3>(3 + 6 * s) = Eigen::Vector3d(0, 0, ft[s].yaw_rate) + settings_.foot_gain * e_rot;
    rhs_.segment<3>(6 + 6 * s) = ft[s].velocity + settings_.foot_gain * e_pos;
    err += e_rot.squaredNorm() + e_pos.squaredNorm();
  }
  model_.frameJacobian(trunk_, jframe_);
  jac_.block(15, 0, 3, nv) = jframe_.topRows<3>();
  {
    const double yaw = 0.5 * (ft[0].yaw + ft[1].yaw);
    const Eigen::Vector3d e_rot = logRotation(yawRotation(yaw) * model_.framePose(trunk_).linear().transpose());
    rhs_.segment<3>(15) = settings_.trunk_gain * e_rot;
    err += e_rot.squaredNorm();
  }
  out_.ik_error = std::sqrt(err);
  // Damped least squares: v = J^T (J J^T + lambda I)^-1 rhs.
  jjt_.noalias() = jac_ * jac_.transpose();
  jjt_.diagonal().array() += settings_.damping;
  ldlt_.compute(jjt_);
  ik_dual_ = ldlt_.solve(rhs_);  // into a sized buffer: a solve inside the product allocates its result
  v_ik_.noalias() = jac_.transpose() * ik_dual_;
  // Reference acceleration by finite differences of the IK velocity.
  if (first_) {
    vd_.setZero();
  } else {
    vd_ = (v_ik_ - v_prev_) / dt;
  }
  first_ = false;
  v_prev_ = v_ik_;
  // References for this tick: the configuration at its start and the IK velocity over it.
  for (int j = 0; j < nj; ++j) {
    out_.q_ref[static_cast<size_t>(j)] = ik_q_ref_[static_cast<size_t>(j)] = q_ik_(7 + j);
    out_.qd_ref[static_cast<size_t>(j)] = ik_qd_ref_[static_cast<size_t>(j)] = v_ik_(6 + j);
  }

  // Contact wrenches: total force m (g e_z + CoM acceleration) at the ZMP, split over stance feet.
  model_.setState(q_ik_, v_ik_);
  const double m = model_.totalMass();
  const Eigen::Vector3d force = m * (ref.acceleration + Eigen::Vector3d(0, 0, g));
  const Eigen::Vector3d c = ref.position;
  // The ground under the feet in contact (a swing foot's height is not the ground's).
  const double ground_z = ft[0].in_contact && !ft[1].in_contact   ? ft[0].position.z()
                          : ft[1].in_contact && !ft[0].in_contact ? ft[1].position.z()
                                                                  : 0.5 * (ft[0].position.z() + ft[1].position.z());
  Eigen::Vector3d zmp;
  zmp.head<2>() = c.head<2>() - (c.z() - ground_z) / force.z() * force.head<2>();
  zmp.z() = ground_z;
  // With the dynamics filter the whole model's CoP is the plan's cart-table CoP, not the
  // corrected reference's: the contact wrenches go there.
  zmp.head<2>() -= out_.com_correction.cop;
  double share[2] = {0.0, 0.0};
  if (ft[0].in_contact && ft[1].in_contact) {
    const Eigen::Vector2d a = ft[0].position.head<2>(), b = ft[1].position.head<2>();
    const Eigen::Vector2d ab = b - a;
    const double s = std::clamp((zmp.head<2>() - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    share[0] = 1.0 - s;
    share[1] = s;
    out_.stance = 2;
  } else if (ft[0].in_contact) {
    share[0] = 1.0;
    out_.stance = 0;
  } else if (ft[1].in_contact) {
    share[1] = 1.0;
    out_.stance = 1;
  }
  out_.zmp = zmp;
  const Eigen::Vector3d mid = share[0] * ft[0].position + share[1] * ft[1].position;
  for (int s = 0; s < 2; ++s) {
    FrameWrench& w = wrenches_[static_cast<size_t>(s)];
    w.frame = s == 0 ? left_sole_ : right_sole_;
    w.force = share[s] * force;
    // Each foot's CoP is its sole centre shifted by the ZMP's offset from the weighted centre.
    const Eigen::Vector3d cop = ft[s].position + (zmp - mid);
    const Eigen::Vector3d sole = model_.framePose(w.frame).translation();
    w.torque = (cop - sole).cross(w.force);
  }
  model_.inverseDynamics(vd_, wrenches_, tau_);
  RobotModel::Cop cop;
  if (model_.wholeBodyCop(vd_, ground_z, cop)) {
    out_.model_cop = cop.whole;
    out_.model_lipm_cop = cop.lipm;
    out_.model_lipm_cop.head<2>() -= out_.com_correction.cop;
  } else {
    // A reference accelerating down faster than gravity has no CoP: keep the last one, counted.
    ++out_.model_cop_undefined;
  }
  out_.model_cop_uncorrected = out_.model_cop;
  if (filter_) {
    // The uncorrected motion's whole-model CoP: as the lookahead evaluated it `preview` earlier
    // (to 0.34 mm on the footstep plan's motion, DynamicsFilterOnTheRobot); without a lookahead,
    // the whole model's less the correction's cart-table CoP (within 5.5 mm there).
    if (lookahead_)
      out_.model_cop_uncorrected.head<2>() = out_.model_lipm_cop.head<2>() + filter_->errorNow();
    else
      out_.model_cop_uncorrected.head<2>() -= out_.com_correction.cop;
    // What the correction left: fed back into the next window update (residual feedback).
    filter_->observe((out_.model_cop - out_.model_lipm_cop).head<2>());
  }
  for (int j = 0; j < nj; ++j) out_.tau_ff[static_cast<size_t>(j)] = tau_(6 + j);
  integrate(q_ik_, v_ik_, dt);
  return out_;
}

const WbcOutput& WholeBodyController::feedForwardWithMeasuredWrenches(const Eigen::Vector3d force[2],
                                                                     const Eigen::Vector3d torque[2]) {
  // The model still holds this tick's reference state (step sets it before its inverse dynamics).
  const double g = settings_.gravity, mg = model_.totalMass() * g;
  for (int s = 0; s < 2; ++s) {
    FrameWrench& w = wrenches_[static_cast<size_t>(s)];
    w.frame = s == 0 ? left_sole_ : right_sole_;
    const Eigen::Vector3d weight(0, 0, foot_mass_[s] * g);
    const Eigen::Isometry3d xa = model_.framePose(ankle_[s]);
    const Eigen::Vector3d a = xa.translation(), fc = xa * ankle_to_foot_com_[s];
    const Eigen::Vector3d grf = force[s] + weight;
    if (!(grf.z() > 0.01 * mg) || !grf.allFinite() || !torque[s].allFinite()) {
      w.force.setZero();
      w.torque.setZero();
      continue;
    }
    const Eigen::Vector3d m_ankle = torque[s] + (fc - a).cross(weight);
    const Eigen::Vector3d sole = model_.framePose(w.frame).translation();
    w.force = grf;
    w.torque = m_ankle + (a - sole).cross(grf);
  }
  model_.inverseDynamics(vd_, wrenches_, tau_);
  for (int j = 0; j < model_.numJoints(); ++j) out_.tau_ff[static_cast<size_t>(j)] = tau_(6 + j);
  return out_;
}

const WbcOutput& WholeBodyController::trackCop(const Eigen::Vector2d& desired_cop, const Eigen::Vector3d force[2],
                                              const Eigen::Vector3d torque[2],
                                              const Eigen::Quaterniond& imu_orientation, bool engaged) {
  // The model still holds this tick's reference state (step sets it before its inverse dynamics).
  const double g = settings_.gravity;
  CopFootInput feet[2];
  for (int s = 0; s < 2; ++s) {
    const int sole = s == 0 ? left_sole_ : right_sole_;
    const Eigen::Isometry3d xs = model_.framePose(sole), xa = model_.framePose(ankle_[s]);
    const Eigen::Vector3d weight(0, 0, foot_mass_[s] * g);
    CopFootInput& f = feet[s];
    f.planned_contact = in_contact_[s];
    f.sole = xs.translation();
    f.yaw = std::atan2(xs.linear()(1, 0), xs.linear()(0, 0));
    f.ankle = xa.translation();
    // Ground reaction on a static foot: the sensor's wrench plus the foot's weight.
    f.force = force[s] + weight;
    f.moment = torque[s] + (xa * ankle_to_foot_com_[s] - f.ankle).cross(weight);
  }
  const double com_height = model_.comPosition().z() - 0.5 * (feet[0].sole.z() + feet[1].sole.z());
  const CopTrackingOutput& o = cop_tracking_.update(desired_cop, feet, com_height, engaged);
  const size_t nj = ik_q_ref_.size();
  for (size_t j = 0; j < nj; ++j) {
    out_.q_ref[j] = ik_q_ref_[j];
    out_.qd_ref[j] = ik_qd_ref_[j];
  }
  // Each foot's offset as a twist of its sole relative to the trunk, world axes [rotation; lift].
  Eigen::Matrix<double, 6, 1> pose[2];
  for (int s = 0; s < 2; ++s) {
    const CopFootOutput& fo = o.foot[s];
    const double cy = std::cos(feet[s].yaw), sy = std::sin(feet[s].yaw);
    pose[s] << cy * fo.roll - sy * fo.pitch, sy * fo.roll + cy * fo.pitch, 0, 0, 0, fo.lift;
  }
  // In single support the swing foot turns with the trunk about the stance sole: the measured
  // trunk orientation is the reference's turned by d (stance leg compliance, the ankle admittance),
  // so the swing foot's pose relative to the trunk turns by -d about the stance sole, to stay on
  // its path (and not land early).
  const Eigen::Matrix3d r_trunk = imu_orientation.normalized().toRotationMatrix() * imu_in_trunk_.transpose();
  const Eigen::Vector3d d = logRotation(r_trunk * model_.framePose(trunk_).linear().transpose());
  // Once the swing foot is down that turn fades out over swing_fade (no step in its reference).
  const double fade = std::exp(-settings_.dt / swing_fade_);
  for (int s = 0; s < 2; ++s) {
    const int o_s = 1 - s;
    swing_turn_[o_s] *= fade;
    if (!(in_contact_[s] && o.foot[s].loaded) || in_contact_[o_s] || !d.allFinite()) continue;
    // Taken on over swing_fade_in_ after the lift-off (a step there would press the lifting foot
    // into the ground).
    Eigen::Matrix<double, 6, 1> turn;
    turn.head<3>() = -d;
    turn.tail<3>() = -d.cross(feet[o_s].sole - feet[s].sole);
    const double in = std::exp(-settings_.dt / swing_fade_in_);
    swing_turn_[o_s] = in * swing_turn_[o_s] / fade + (1.0 - in) * turn;
  }
  pose[0] += swing_turn_[0];
  pose[1] += swing_turn_[1];
  for (int s = 0; s < 2; ++s) {
    if (pose[s].isZero(0.0)) continue;
    model_.frameJacobian(s == 0 ? left_sole_ : right_sole_, jframe_);
    for (int c = 0; c < 6; ++c) leg_jacobian_.col(c) = jframe_.col(6 + leg_joints_[s][c]);
    const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(leg_jacobian_);
    const Eigen::Matrix<double, 6, 1> dq = lu.solve(pose[s]);
    for (int c = 0; c < 6; ++c) out_.q_ref[static_cast<size_t>(leg_joints_[s][c])] += dq(c);
  }
  return out_;
}

}  // namespace walk::robot
