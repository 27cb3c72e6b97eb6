#include "services/state_estimator/estimator.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "common/dds/topics.hpp"
#include "common/service/convert.hpp"
#include "common/service/validate.hpp"
#include "common/service/matching.hpp"

namespace walk::estimator {

using service::vec3;

bool copFromWrenches(const msg::Wrench& left, const msg::Vec3& pl, const msg::Wrench& right, const msg::Vec3& pr,
                     double& cop_x, double& cop_y, double& fz) {
  auto moment = [](const msg::Wrench& w, const msg::Vec3& p, double& mx, double& my) {
    const auto& F = w.force();
    mx += w.torque().x() + (p.y() * F.z() - p.z() * F.y());
    my += w.torque().y() + (p.z() * F.x() - p.x() * F.z());
  };
  double mx = 0, my = 0;
  moment(left, pl, mx, my);
  moment(right, pr, mx, my);
  fz = left.force().z() + right.force().z();
  if (!(fz > 1.0) || !std::isfinite(mx) || !std::isfinite(my)) return false;
  cop_x = -my / fz;
  cop_y = mx / fz;
  return true;
}

std::string cartComSource(const msg::PlantState& s, msg::ComState& out, double com_height) {
  if (s.q().size() < 2 || s.qd().size() < 2) return "plant/state has fewer than 2 cart joints";
  out.com_position(vec3(s.q()[0], s.q()[1], com_height));
  out.com_velocity(vec3(s.qd()[0], s.qd()[1], 0.0));
  out.com_acceleration(vec3(s.imu_linear_acceleration().x(), s.imu_linear_acceleration().y(), 0.0));
  return "";
}

Estimator::Estimator(dds::Participant& participant, const scenario::Scenario& sc, ComSource robot_source)
    : sc_(sc),
      robot_source_(std::move(robot_source)),
      state_reader_(participant, dds::topics::kPlantState, 4096),
      plan_reader_(participant, dds::topics::kFootstepPlan, 16),
      com_writer_(participant, dds::topics::kComState),
      status_(participant, "walk-estimator") {}

bool Estimator::waitForPeers(std::chrono::milliseconds timeout) {
  return state_reader_.waitForWriters(1, timeout) && com_writer_.waitForMatched(1, timeout);
}

bool Estimator::step(std::chrono::milliseconds timeout) {
  msg::FootstepPlan plan;
  while (plan_reader_.take(plan)) {
    try {
      schedule_ = service::toSchedule(plan);
      have_plan_ = true;
    } catch (const std::invalid_argument& e) {
      status_.publishError(dds::status::kDegraded, std::string("footstep plan rejected: ") + e.what());
    }
  }
  msg::PlantState s;
  if (!state_reader_.waitForSample(s, timeout)) return false;
  const auto t0 = std::chrono::steady_clock::now();
  msg::ComState out;
  out.tick(s.tick());
  out.time(s.time());
  const bool cart = s.joint_names().size() == 2 && s.joint_names()[0] == "cart_x";
  std::string err;
  if (cart) err = cartComSource(s, out, sc_.mpc.lipm.com_height);
  else if (robot_source_) err = robot_source_(s, out);
  else err = "plant/state is not the reduced plant's and no robot model is loaded";
  bool contact = true;
  if (cart) {
    double zx = 0, zy = 0, fz = 0;
    contact = copFromWrenches(s.ankle_left(), s.ankle_left_position(), s.ankle_right(), s.ankle_right_position(),
                              zx, zy, fz);
    out.cop(vec3(zx, zy, 0.0));
    out.stance(have_plan_ ? static_cast<int32_t>(schedule_.phases()[static_cast<std::size_t>(
                                schedule_.phaseAt(s.time()))].stance)
                          : 2);
  }
  out.quality(err.empty() ? (contact ? 1.0 : 0.5) : 0.0);
  if (err.empty()) err = service::checkComState(out);
  if (!err.empty()) {
    // Still answer the tick (quality 0): in lockstep every tick must flow on, and the MPC rejects
    // an invalid state itself.
    ++rejected_;
    out.quality(0.0);
    if (rejected_ == 1 || rejected_ % 1000 == 0)
      status_.publishError(dds::status::kDegraded, "tick " + std::to_string(s.tick()) + ": " + err);
  }
  if (published_ == 0) service::requireMatchedReaders("walk-estimator", com_writer_.base(), std::chrono::milliseconds(3000));
  if (corrupt_at_ >= 0.0 && std::fabs(s.time() - corrupt_at_) < 0.5e-3) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.com_position(vec3(nan, nan, out.com_position().z()));
    out.quality(1.0);
  }
  com_writer_.write(out);
  ++published_;
  // Bound how far any reader (the recorder) can fall behind: see walk-lipm-plant.
  flow_.afterWrite(com_writer_.base(), published_);
  if (published_ % 200 == 1) {
    status_.publish(dds::status::kRunning, s.tick(), s.time(),
                    std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  return true;
}

}  // namespace walk::estimator
