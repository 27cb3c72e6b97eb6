#include "sim/lipm_plant/lipm_plant.hpp"

#include <cmath>
#include <iostream>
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

LipmPlant::LipmPlant(dds::Participant& participant, LipmPlantOptions options)
    : participant_(participant),
      opt_(std::move(options)),
      lipm_(opt_.scenario.mpc.lipm),
      mass_(opt_.scenario.plant.robot_mass),
      state_writer_(participant, dds::topics::kPlantState),
      truth_writer_(participant, dds::topics::kGroundTruth),
      status_(participant, "walk-lipm-plant"),
      plan_reader_(participant, dds::topics::kComPlan, 4096),
      perturbations_(participant, dds::topics::kPerturbation, 64, status_),
      status_reader_(participant, dds::topics::kStatus, 256) {
  state_msg_.joint_names({"cart_x", "cart_y"});
  state_msg_.q({0.0, 0.0});
  state_msg_.qd({0.0, 0.0});
  msg::Quat q;
  q.w(1.0);
  state_msg_.imu_orientation(q);
  status_.publish(dds::status::kStarting);
}

void LipmPlant::waitForPeers() {
  service::waitForPeers("walk-lipm-plant", status_reader_, opt_.require, opt_.startup_timeout,
                        {&state_writer_.base(), &truth_writer_.base()});
}

void LipmPlant::takePerturbations() {
  perturbations_.poll();
  report_.perturbations_refused = perturbations_.refused();
  while (auto g = perturbations_.release()) {
    const msg::Perturbation& p = *g;
    const std::string err = service::checkPerturbation(p);
    if (!err.empty()) {
      status_.publishError(dds::status::kRunning, "perturbation " + std::to_string(p.id()) + " rejected: " + err);
      std::cerr << "walk-lipm-plant: perturbation " << p.id() << " rejected: " << err << std::endl;
      continue;
    }
    if (!applied_.count(p.id())) pending_[p.id()] = p;
  }
}

void LipmPlant::applyPerturbations(std::uint64_t k) {
  const double t = static_cast<double>(k) * kPlantPeriod;
  for (auto it = pending_.begin(); it != pending_.end();) {
    const auto& p = it->second;
    if (p.time() <= t + 1e-9) {
      // Both perturbation models reduce, on the LIPM, to the momentum M v given to the CoM.
      const double dv = p.impulse() / mass_;
      x_(1) += dv * p.direction().x();
      y_(1) += dv * p.direction().y();
      applied_.insert(p.id());
      ++report_.perturbations_applied;
      if (opt_.verbose)
        std::cerr << "walk-lipm-plant: perturbation " << p.id() << " applied at t=" << t << " s, dv=" << dv
                  << " m/s" << std::endl;
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

void LipmPlant::publishTick(std::uint64_t k) {
  const double t = static_cast<double>(k) * kPlantPeriod;
  const double g = lipm_.gravity;
  const double zx = lipm::cop(lipm_, x_), zy = lipm::cop(lipm_, y_);
  state_msg_.tick(k);
  state_msg_.time(t);
  state_msg_.q()[0] = x_(0);
  state_msg_.q()[1] = y_(0);
  state_msg_.qd()[0] = x_(1);
  state_msg_.qd()[1] = y_(1);
  state_msg_.imu_linear_acceleration(vec3(x_(2), y_(2), g));
  // Ground reaction m (xdd, ydd, g) acting at the CoP, measured by a sensor at the origin.
  msg::Wrench w;
  const double Fx = mass_ * x_(2), Fy = mass_ * y_(2), Fz = mass_ * g;
  w.force(vec3(Fx, Fy, Fz));
  w.torque(vec3(zy * Fz, -zx * Fz, zx * Fy - zy * Fx));
  state_msg_.ankle_left(w);
  state_msg_.ankle_right(msg::Wrench{});
  state_writer_.write(state_msg_);

  msg::GroundTruth gt;
  gt.tick(k);
  gt.time(t);
  gt.base_position(vec3(x_(0), y_(0), lipm_.com_height));
  msg::Quat q;
  q.w(1.0);
  gt.base_orientation(q);
  gt.base_linear_velocity(vec3(x_(1), y_(1), 0));
  gt.com_position(vec3(x_(0), y_(0), lipm_.com_height));
  gt.com_velocity(vec3(x_(1), y_(1), 0));
  gt.cop(vec3(zx, zy, 0));
  gt.normal_force(Fz);
  gt.fall(false);
  gt.trunk_tilt(0.0);
  truth_writer_.write(gt);
}

LipmPlantReport LipmPlant::run() {
  waitForPeers();
  const int per = service::ticksPerControl(opt_.scenario.mpc.control_period);
  const auto K = static_cast<std::uint64_t>(std::llround(opt_.scenario.duration / kPlantPeriod));
  status_.publish(dds::status::kRunning);
  const auto wall0 = steady_clock::now();
  auto next_status = wall0;
  msg::ComPlan plan;
  std::uint64_t k = 0;
  for (; k <= K && !service::stopRequested(); ++k) {
    takePerturbations();
    applyPerturbations(k);
    publishTick(k);
    // Lockstep: every 1000 ticks, wait until every reader (the recorder too) has acknowledged,
    // so that no reader falls further behind than the writers' history: nothing is lost.
    if (!opt_.realtime && k % 1000 == 999) {
      state_writer_.waitForAcknowledgments(std::chrono::milliseconds(2000));
      truth_writer_.waitForAcknowledgments(std::chrono::milliseconds(2000));
    }
    if (k == K) break;
    if (k % static_cast<std::uint64_t>(per) == 0) {
      bool got = false;
      const auto tick_deadline = wall0 + microseconds(static_cast<std::int64_t>((k + 1) * 1000));
      const auto lock_deadline = steady_clock::now() + duration<double>(opt_.plan_timeout);
      while (!got) {
        if (opt_.realtime) {
          const auto left = tick_deadline - steady_clock::now();
          if (left <= nanoseconds(0) || !plan_reader_.waitForSample(plan, left)) break;
        } else {
          if (!plan_reader_.waitForSample(plan, milliseconds(100))) {
            if (service::stopRequested()) break;
            if (steady_clock::now() > lock_deadline)
              throw std::runtime_error("no plan for tick " + std::to_string(k) + " from walk-mpc within " +
                                       std::to_string(opt_.plan_timeout) + " s");
            continue;
          }
        }
        if (plan.tick() == k) got = true;
        // Plans for older ticks (late in real time) are dropped.
      }
      if (got) {
        if (service::checkComPlan(plan).empty()) {
          jerk_x_ = plan.jerk().x();
          jerk_y_ = plan.jerk().y();
        } else {
          status_.publishError(dds::status::kDegraded, "plan for tick " + std::to_string(k) +
                                                           " rejected: " + service::checkComPlan(plan) +
                                                           "; holding the previous jerk");
        }
      } else if (opt_.realtime) {
        ++report_.missed_deadlines;
      }
    }
    x_ = lipm::integrate(x_, jerk_x_, kPlantPeriod);
    y_ = lipm::integrate(y_, jerk_y_, kPlantPeriod);
    if (opt_.realtime || opt_.pace)
      std::this_thread::sleep_until(wall0 + microseconds(static_cast<std::int64_t>((k + 1) * 1000)));
    if (steady_clock::now() >= next_status) {
      status_.publish(dds::status::kRunning, k, static_cast<double>(k) * kPlantPeriod);
      next_status += milliseconds(200);
      if (opt_.verbose)
        std::cerr << "walk-lipm-plant: t=" << static_cast<double>(k) * kPlantPeriod << " s" << std::endl;
    }
  }
  report_.ticks = k;
  report_.wall_s = duration<double>(steady_clock::now() - wall0).count();
  report_.real_time_factor = report_.wall_s > 0 ? static_cast<double>(k) * kPlantPeriod / report_.wall_s : 0;
  return report_;
}

}  // namespace walk::sim
