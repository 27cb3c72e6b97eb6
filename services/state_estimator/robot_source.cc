#include "services/state_estimator/robot_source.hpp"

#include <cmath>

#include "common/service/convert.hpp"

namespace walk::estimator {

namespace {


double blend(double dt, double tau) { return tau > 0 ? dt / (tau + dt) : 1.0; }

}  // namespace

RobotComSource::RobotComSource(const robot::RobotConfig& config, const RobotSourceSettings& settings)
    : model_(config), st_(settings) {
  const robot::RobotDescription& d = model_.description();
  const robot::FootConfig* feet[2] = {&config.left, &config.right};
  q_ = model_.startConfiguration();
  v_ = Eigen::VectorXd::Zero(model_.nv());
  Eigen::VectorXd q0 = q_;
  q0.head<3>().setZero();
  q0.segment<4>(3) << 1, 0, 0, 0;
  model_.setState(q0, v_);
  for (int i = 0; i < 2; ++i) {
    sole_[i] = model_.frameIndex(feet[i]->sole_frame);
    ankle_[i] = model_.frameIndex(feet[i]->ankle_frame);
    const robot::FrameDescription& f = d.frames[static_cast<std::size_t>(ankle_[i])];
    const robot::BodyDescription& b = d.bodies[static_cast<std::size_t>(f.body)];
    foot_mass_[i] = b.mass;
    ankle_to_foot_com_[i] = Eigen::Isometry3d::Identity();
    ankle_to_foot_com_[i].translation() = f.body_to_frame.inverse() * b.com;
  }
  imu_in_base_ = model_.framePose(model_.frameIndex(config.imu_frame)).linear();
  jf_.resize(6, model_.nv());
}

std::string RobotComSource::operator()(const msg::PlantState& s, msg::ComState& out) {
  const int nj = model_.numJoints();
  if (static_cast<int>(s.q().size()) != nj || static_cast<int>(s.qd().size()) != nj)
    return "plant/state has " + std::to_string(s.q().size()) + " joint positions and " +
           std::to_string(s.qd().size()) + " velocities, the robot model " + std::to_string(nj);
  const double g = st_.gravity;
  const double dt = first_ ? 0.0 : std::max(0.0, s.time() - last_time_);
  last_time_ = s.time();

  // Orientation and angular velocity from the IMU.
  const auto& qi = s.imu_orientation();
  Eigen::Quaterniond r_imu(qi.w(), qi.x(), qi.y(), qi.z());
  if (!(r_imu.norm() > 0.5) || !std::isfinite(r_imu.norm())) return "imu_orientation is not a unit quaternion";
  r_imu.normalize();
  const Eigen::Matrix3d r_base = r_imu.toRotationMatrix() * imu_in_base_.transpose();
  const Eigen::Quaterniond qb(r_base);
  const Eigen::Vector3d w = r_imu * service::toEigen(s.imu_angular_velocity());

  // Kinematics with the base at the origin (its true orientation): soles relative to the base.
  q_.head<3>().setZero();
  q_.segment<4>(3) << qb.w(), qb.x(), qb.y(), qb.z();
  v_.head<3>() = w;
  v_.segment<3>(3).setZero();
  for (int j = 0; j < nj; ++j) {
    q_(7 + j) = s.q()[static_cast<std::size_t>(j)];
    v_(6 + j) = s.qd()[static_cast<std::size_t>(j)];
  }
  if (!q_.allFinite() || !v_.allFinite()) return "plant/state has non-finite joint or IMU values";
  model_.setState(q_, v_);
  // The CoM with the base at the origin, for below: moving the base by p and its velocity by u
  // moves the CoM by p and its velocity by u (the orientation and joints unchanged).
  const Eigen::Vector3d c_local = model_.comPosition(), cv_local = model_.comVelocity();
  Eigen::Vector3d sole[2], sole_vel[2], ankle[2], foot_com[2];
  for (int i = 0; i < 2; ++i) {
    sole[i] = model_.framePose(sole_[i]).translation();
    model_.frameJacobian(sole_[i], jf_);
    sole_vel[i] = jf_.bottomRows<3>() * v_;
    const Eigen::Isometry3d xa = model_.framePose(ankle_[i]);
    ankle[i] = xa.translation();
    foot_com[i] = xa * ankle_to_foot_com_[i].translation();
  }

  // Contacts from the ankle vertical forces.
  const msg::Wrench* wr[2] = {&s.ankle_left(), &s.ankle_right()};
  double fz[2];
  for (int i = 0; i < 2; ++i) fz[i] = wr[i]->force().z() + foot_mass_[i] * g;
  bool contact[2];
  for (int i = 0; i < 2; ++i) contact[i] = contact_[i] ? fz[i] > st_.contact_off : fz[i] > st_.contact_on;
  if (first_) {
    // Start posture convention: both soles on the floor, their mean at the origin.
    const Eigen::Vector3d mid = 0.5 * (sole[0] + sole[1]);
    for (int i = 0; i < 2; ++i) {
      anchor_[i] = sole[i] - mid;
      anchor_[i].z() = 0.0;
    }
    base_ = -mid;
    contact[0] = contact[1] = true;
  }
  // Base from the feet in contact (anchors of feet already down), weighted by their force.
  Eigen::Vector3d b = Eigen::Vector3d::Zero(), bv = Eigen::Vector3d::Zero();
  double wsum = 0;
  for (int i = 0; i < 2; ++i) {
    if (!(contact[i] && contact_[i])) continue;
    const double wi = std::max(fz[i], 1.0);
    b += wi * (anchor_[i] - sole[i]);
    bv += wi * (-sole_vel[i]);
    wsum += wi;
  }
  if (wsum > 0) {
    base_ = b / wsum;
    base_vel_ = bv / wsum;
  } else {
    base_ += dt * base_vel_;  // no anchored foot (flight or both just touching down)
  }
  // Touchdowns: anchor the new contact where the kinematics put it, on the floor.
  for (int i = 0; i < 2; ++i) {
    if (contact[i] && !contact_[i]) {
      anchor_[i] = base_ + sole[i];
      anchor_[i].z() = 0.0;
    }
    contact_[i] = contact[i];
  }

  // CoM at the full configuration (base translated to base_, moving at base_vel_).
  const Eigen::Vector3d c = base_ + c_local;
  const Eigen::Vector3d cv = base_vel_ + cv_local;
  const double m = model_.totalMass();
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2; ++i) {
    // Ground reaction on a static foot: ankle force plus the foot's weight, moment about the ankle
    // plus the weight's moment; then about the world origin.
    const Eigen::Vector3d weight(0, 0, foot_mass_[i] * g);
    const Eigen::Vector3d a = base_ + ankle[i];
    const Eigen::Vector3d fc = base_ + foot_com[i];
    const Eigen::Vector3d f = service::toEigen(wr[i]->force()) + weight;
    const Eigen::Vector3d tau = service::toEigen(wr[i]->torque()) + (fc - a).cross(weight);
    if (!contact[i]) continue;
    force += f;
    moment += tau + a.cross(f);
  }
  const Eigen::Vector3d acc = force / m - Eigen::Vector3d(0, 0, g);
  if (first_) {
    com_ = c;
    com_vel_ = cv;
    com_acc_ = acc;
  } else {
    com_ += dt * com_vel_;
    com_ += blend(dt, st_.position_filter) * (c - com_);
    com_vel_ += blend(dt, st_.velocity_filter) * (cv - com_vel_);
    com_acc_ += blend(dt, st_.acceleration_filter) * (acc - com_acc_);
  }
  first_ = false;
  out.com_position(service::vec3(com_.x(), com_.y(), com_.z()));
  out.com_velocity(service::vec3(com_vel_.x(), com_vel_.y(), com_vel_.z()));
  out.com_acceleration(service::vec3(com_acc_.x(), com_acc_.y(), com_acc_.z()));
  if (force.z() > 1.0) out.cop(service::vec3(-moment.y() / force.z(), moment.x() / force.z(), 0.0));
  else out.cop(service::vec3(com_.x(), com_.y(), 0.0));
  for (int i = 0; i < 2; ++i) touch_[i] = touch_[i] ? fz[i] > st_.touch_off : fz[i] > st_.touch_on;
  out.stance(touch_[0] && touch_[1] ? 2 : touch_[0] ? 0 : touch_[1] ? 1 : 2);
  return "";
}

}  // namespace walk::estimator
