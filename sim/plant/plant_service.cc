#include "sim/plant/plant_service.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/lipm/plant_period.hpp"
#include "common/dds/topics.hpp"
#include "common/service/process.hpp"
#include "common/service/convert.hpp"
#include "common/service/validate.hpp"
#include "common/service/matching.hpp"

namespace walk::sim {

using namespace std::chrono;
using service::vec3;

namespace {

msg::Vec3 toMsg(const Eigen::Vector3d& v) { return vec3(v.x(), v.y(), v.z()); }

msg::Wrench toMsg(const Wrench& w) {
  msg::Wrench m;
  m.force(toMsg(w.force));
  m.torque(toMsg(w.torque));
  return m;
}

}  // namespace

PlantConfig plantConfigFor(const scenario::Scenario& sc, const std::string& robot_config, double imu_noise,
                           std::uint32_t seed, double accuracy) {
  PlantConfig c;
  c.accuracy = accuracy;
  if (!robot_config.empty()) c.robot_config = robot_config;
  if (sc.push.push.fraction > 0 && sc.push.model == "impactor")
    c.impactor_mass = sc.push.push.fraction * sc.plant.robot_mass;
  c.imu_orientation_noise = 1e-3 * imu_noise;
  c.imu_gyro_noise = 2e-3 * imu_noise;
  c.imu_accel_noise = 2e-2 * imu_noise;
  c.seed = seed;
  return c;
}

PlantService::PlantService(dds::Participant& participant, PlantServiceOptions options)
    : opt_(std::move(options)),
      plant_(plantConfigFor(opt_.scenario, opt_.robot_config, opt_.imu_noise, opt_.seed, opt_.accuracy)),
      kin_(robot::loadRobotConfig(plant_.config().robot_config)),
      state_writer_(participant, dds::topics::kPlantState),
      truth_writer_(participant, dds::topics::kGroundTruth),
      status_(participant, "walk-plant"),
      command_reader_(participant, dds::topics::kJointCommand, 4096),
      perturbations_(participant, dds::topics::kPerturbation, 64, status_),
      status_reader_(participant, dds::topics::kStatus, 256) {
  plant_.resetToStart();
  const robot::RobotConfig& rc = kin_.config();
  ankle_frame_[0] = kin_.frameIndex(rc.left.ankle_frame);
  ankle_frame_[1] = kin_.frameIndex(rc.right.ankle_frame);
  const int nj = plant_.numJoints();
  q_kin_ = Eigen::VectorXd::Zero(7 + nj);
  q_kin_(3) = 1.0;
  v_kin_ = Eigen::VectorXd::Zero(6 + nj);
  state_msg_.joint_names(plant_.jointNames());
  state_msg_.q().resize(static_cast<std::size_t>(nj));
  state_msg_.qd().resize(static_cast<std::size_t>(nj));
  cmd_.hold = true;
  drop_state_ = 0x5eed0000ull + opt_.seed;
  if (!(opt_.drop_commands >= 0.0 && opt_.drop_commands <= 1.0))
    throw std::invalid_argument("drop_commands must be in [0, 1], got " + std::to_string(opt_.drop_commands));
  if (!(opt_.hold_extrapolate >= 0.0 && opt_.hold_extrapolate <= 1.0))
    throw std::invalid_argument("hold_extrapolate must be in [0, 1] s, got " + std::to_string(opt_.hold_extrapolate));
  status_.publish(dds::status::kStarting);
}

void PlantService::waitForPeers() {
  service::waitForPeers("walk-plant", status_reader_, opt_.require, opt_.startup_timeout,
                        {&state_writer_.base(), &truth_writer_.base()});
  // Our writers reaching every reader does not mean every other writer of the pipeline (the
  // controller's command writer to us) has matched its readers; give it time before tick 0.
  if (!opt_.require.empty()) std::this_thread::sleep_for(milliseconds(300));
}

void PlantService::takePerturbations() {
  perturbations_.poll();
  report_.perturbations_refused = perturbations_.refused();
  while (auto g = perturbations_.release()) {
    const msg::Perturbation& p = *g;
    if (seen_perturbations_.count(p.id())) continue;
    std::string err = service::checkPerturbation(p);
    Perturbation r;
    if (err.empty()) {
      r.model = p.model() == "impactor" ? PerturbationModel::Impactor : PerturbationModel::Impulse;
      r.mass = p.mass();
      if (!(r.mass > 0)) err = "mass must be > 0 kg on the robot";
    }
    if (err.empty()) {
      // Any horizontal unit direction; schedulePerturbation refuses others, naming the value.
      r.direction = Eigen::Vector3d(p.direction().x(), p.direction().y(), p.direction().z());
      r.speed = p.impulse() / r.mass;
      r.time = std::max(p.time(), plant_.time());
      r.duration = std::max(p.duration(), plant_.config().dt);
      const auto& pt = p.point();
      if (pt.x() != 0 || pt.y() != 0 || pt.z() != 0) r.point = Eigen::Vector3d(pt.x(), pt.y(), pt.z());
    }
    if (err.empty()) {
      try {
        plant_.schedulePerturbation(r);
      } catch (const std::invalid_argument& e) {
        err = e.what();
      }
    }
    seen_perturbations_.insert(p.id());
    if (!err.empty()) {
      status_.publishError(dds::status::kRunning, "perturbation " + std::to_string(p.id()) + " rejected: " + err);
      std::cerr << "walk-plant: perturbation " << p.id() << " rejected: " << err << std::endl;
    } else if (opt_.verbose) {
      std::cerr << "walk-plant: perturbation " << p.id() << " (" << p.model() << ", " << r.mass << " kg, "
                << r.speed << " m/s toward (" << r.direction.x() << ", " << r.direction.y() << ", "
                << r.direction.z() << ")) scheduled at t=" << r.time << " s" << std::endl;
    }
  }
}

void PlantService::publishTick() {
  const Sensors& s = plant_.sensors();
  const GroundTruth& g = plant_.groundTruth();
  const int nj = plant_.numJoints();
  state_msg_.tick(s.tick);
  state_msg_.time(s.time);
  for (int j = 0; j < nj; ++j) {
    state_msg_.q()[static_cast<std::size_t>(j)] = s.q(j);
    state_msg_.qd()[static_cast<std::size_t>(j)] = s.qd(j);
  }
  msg::Quat qi;
  qi.w(s.imu_orientation.w());
  qi.x(s.imu_orientation.x());
  qi.y(s.imu_orientation.y());
  qi.z(s.imu_orientation.z());
  state_msg_.imu_orientation(qi);
  state_msg_.imu_angular_velocity(toMsg(s.imu_angular_velocity));
  state_msg_.imu_linear_acceleration(toMsg(s.imu_linear_acceleration));
  state_msg_.ankle_left(toMsg(s.ankle_left));
  state_msg_.ankle_right(toMsg(s.ankle_right));
  // Encoder kinematics with the base at the origin, unrotated: positions in the base frame.
  q_kin_.tail(nj) = s.q;
  kin_.setState(q_kin_, v_kin_);
  state_msg_.ankle_left_position(toMsg(kin_.framePose(ankle_frame_[0]).translation()));
  state_msg_.ankle_right_position(toMsg(kin_.framePose(ankle_frame_[1]).translation()));
  state_writer_.write(state_msg_);

  truth_msg_.tick(g.tick);
  truth_msg_.time(g.time);
  truth_msg_.base_position(vec3(g.q(0), g.q(1), g.q(2)));
  msg::Quat qb;
  qb.w(g.q(3));
  qb.x(g.q(4));
  qb.y(g.q(5));
  qb.z(g.q(6));
  truth_msg_.base_orientation(qb);
  truth_msg_.base_angular_velocity(vec3(g.v(0), g.v(1), g.v(2)));
  truth_msg_.base_linear_velocity(vec3(g.v(3), g.v(4), g.v(5)));
  truth_msg_.com_position(toMsg(g.com_position));
  truth_msg_.com_velocity(toMsg(g.com_velocity));
  truth_msg_.cop(toMsg(g.cop));
  truth_msg_.normal_force(g.normal_force);
  truth_msg_.normal_force_left(g.normal_force_left);
  truth_msg_.normal_force_right(g.normal_force_right);
  truth_msg_.fall(g.fall);
  truth_msg_.trunk_tilt(g.trunk_tilt);
  truth_writer_.write(truth_msg_);
}

void PlantService::checkJointNames(const msg::JointCommand& c) {
  if (c.joint_names().empty()) return;
  names_checked_ = true;
  if (c.joint_names() == plant_.jointNames()) return;
  std::ostringstream os;
  os << "the joint command's joint_names (" << c.joint_names().size() << ":";
  for (const auto& n : c.joint_names()) os << ' ' << n;
  os << ") are not the plant's joint order (" << plant_.jointNames().size() << ":";
  for (const auto& n : plant_.jointNames()) os << ' ' << n;
  os << ")";
  throw std::runtime_error(os.str());
}

std::string PlantService::acceptCommand(const msg::JointCommand& c) {
  const auto nj = static_cast<std::size_t>(plant_.numJoints());
  if (c.hold()) {
    cmd_.hold = true;
    return "";
  }
  if (c.q_ref().size() != nj || c.qd_ref().size() != nj || c.tau_ff().size() != nj) {
    std::ostringstream os;
    os << "expected q_ref, qd_ref, tau_ff of " << nj << " joints, got " << c.q_ref().size() << ", "
       << c.qd_ref().size() << ", " << c.tau_ff().size();
    return os.str();
  }
  for (std::size_t j = 0; j < nj; ++j) {
    if (!std::isfinite(c.q_ref()[j]) || !std::isfinite(c.qd_ref()[j]) || !std::isfinite(c.tau_ff()[j]))
      return "non-finite reference for joint " + plant_.jointNames()[j];
  }
  cmd_.hold = false;
  held_for_ = 0.0;
  cmd_.q_ref = c.q_ref();
  cmd_.qd_ref = c.qd_ref();
  cmd_.tau_ff = c.tau_ff();
  return "";
}

void PlantService::holdLastReference() {
  if (cmd_.hold) return;
  const double dt = plant_.config().dt;
  // The servo reference goes on along its last velocity for hold_extrapolate seconds (a lost
  // command in the middle of a swing must not brake the joints: a step of the damping term's
  // velocity reference is a torque step of kd x qd_ref, which shakes the feet against the
  // ground), then stops where it got to.
  const bool extrapolate = held_for_ + 0.5 * dt < opt_.hold_extrapolate;
  for (std::size_t j = 0; j < cmd_.q_ref.size(); ++j) {
    cmd_.q_ref[j] += cmd_.qd_ref[j] * dt;
    if (!extrapolate) cmd_.qd_ref[j] = 0.0;
  }
  held_for_ += dt;
}

bool PlantService::dropThisCommand() {
  if (opt_.drop_commands <= 0.0) return false;
  // splitmix64: a fixed sequence per seed, so a lockstep run with lost commands is repeatable.
  drop_state_ += 0x9e3779b97f4a7c15ull;
  std::uint64_t z = drop_state_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53 < opt_.drop_commands;
}

PlantServiceReport PlantService::run() {
  waitForPeers();
  const auto K = static_cast<std::uint64_t>(std::llround(opt_.scenario.duration / kPlantPeriod));
  status_.publish(dds::status::kRunning);
  const auto wall0 = steady_clock::now();
  auto next_status = wall0;
  msg::JointCommand c;
  std::uint64_t k = 0;
  std::int64_t fall_tick = -1;
  for (; k <= K && !service::stopRequested(); ++k) {
    takePerturbations();
    publishTick();
    if (k == K) break;
    bool got = false;
    const auto tick_deadline = wall0 + microseconds(static_cast<std::int64_t>((k + 1) * 1000));
    // A tick that starts late (the plant or the machine fell behind the clock) still gives the
    // controller its minimum answer time, so the loop does not run open while it catches up.
    const auto command_deadline = std::max(tick_deadline, steady_clock::now() + microseconds(600));
    const auto lock_deadline = steady_clock::now() + duration<double>(opt_.command_timeout);
    while (!got) {
      if (opt_.realtime) {
        const auto left = command_deadline - steady_clock::now();
        if (left <= nanoseconds(0) || !command_reader_.waitForSample(c, left)) break;
      } else if (!command_reader_.waitForSample(c, milliseconds(100))) {
        if (service::stopRequested()) break;
        if (steady_clock::now() > lock_deadline)
          throw std::runtime_error("no joint command for tick " + std::to_string(k) + " from walk-wbc within " +
                                   std::to_string(opt_.command_timeout) + " s");
        continue;
      }
      if (!names_checked_) checkJointNames(c);
      if (c.tick() == k) got = true;  // commands for older ticks (late in real time) are dropped
    }
    if (got && dropThisCommand()) {
      got = false;
      ++report_.dropped_commands;
    }
    if (got) {
      const std::string err = acceptCommand(c);
      if (!err.empty()) {
        ++report_.rejected_commands;
        holdLastReference();
        status_.publishError(dds::status::kDegraded,
                             "joint command for tick " + std::to_string(k) + " rejected: " + err + "; holding");
      }
    } else {
      if (opt_.realtime) ++report_.missed_deadlines;
      holdLastReference();
    }
    plant_.step(cmd_);
    if (plant_.groundTruth().fall && fall_tick < 0) {
      fall_tick = static_cast<std::int64_t>(k);
      std::cerr << "walk-plant: FALL at t = " << plant_.time() << " s"
                << (opt_.stop_after_fall > 0 ? "; the run ends " + std::to_string(opt_.stop_after_fall) + " s later" : "")
                << std::endl;
      status_.publishError(dds::status::kDegraded, "fall at t = " + std::to_string(plant_.time()) + " s");
    }
    if (fall_tick >= 0 && opt_.stop_after_fall > 0 &&
        static_cast<double>(static_cast<std::int64_t>(k) - fall_tick) * kPlantPeriod >= opt_.stop_after_fall) {
      ++k;
      publishTick();  // the last state, so every tick stepped is published
      break;
    }
    if (opt_.realtime || opt_.pace) std::this_thread::sleep_until(tick_deadline);
    if (steady_clock::now() >= next_status) {
      status_.publish(dds::status::kRunning, k, plant_.time());
      next_status += milliseconds(200);
      if (opt_.verbose) {
        const GroundTruth& g = plant_.groundTruth();
        std::cerr << "walk-plant: t=" << plant_.time() << " s com (" << g.com_position.x() << ", "
                  << g.com_position.y() << ", " << g.com_position.z() << ") cop (" << g.cop.x() << ", " << g.cop.y()
                  << ") tilt " << g.trunk_tilt << (g.fall ? " FALL" : "") << std::endl;
      }
    }
  }
  report_.ticks = k;
  report_.wall_s = duration<double>(steady_clock::now() - wall0).count();
  report_.real_time_factor = report_.wall_s > 0 ? static_cast<double>(k) * kPlantPeriod / report_.wall_s : 0;
  report_.plant_real_time_factor = plant_.realTimeFactor();
  report_.plant_cpu_per_sim_s = plant_.cpuTimePerSimSecond();
  report_.fell = plant_.groundTruth().fall;
  for (const auto& p : plant_.perturbations())
    if (p.started) ++report_.perturbations_applied;
  return report_;
}

}  // namespace walk::sim
