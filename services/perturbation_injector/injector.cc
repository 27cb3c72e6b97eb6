#include "services/perturbation_injector/injector.hpp"

#include <cmath>

#include "common/dds/topics.hpp"
#include "common/service/convert.hpp"

namespace walk::injector {

using service::vec3;

msg::Perturbation makePerturbation(std::uint32_t id, const scenario::PushSpec& push, double robot_mass,
                                   double gravity) {
  msg::Perturbation p;
  p.id(id);
  p.time(push.push.time);
  p.body("trunk");
  p.point(vec3(0, 0, 0));
  const double d = static_cast<double>(push.push.direction);
  p.direction(push.push.axis == lipm::Axis::X ? vec3(d, 0, 0) : vec3(0, d, 0));
  p.model(push.model);
  p.mass_fraction(push.push.fraction);
  p.mass(push.push.fraction * robot_mass);
  p.drop_height(push.push.drop_height);
  p.impulse(p.mass() * std::sqrt(2.0 * gravity * push.push.drop_height));
  p.duration(push.duration);
  return p;
}

Injector::Injector(dds::Participant& participant, const scenario::Scenario& sc)
    : sc_(sc),
      state_reader_(participant, dds::topics::kPlantState, 8),
      writer_(participant, dds::topics::kPerturbation),
      status_(participant, "walk-injector") {}

bool Injector::publishScheduled(std::chrono::milliseconds timeout) {
  if (sc_.push.push.fraction <= 0.0) return true;
  if (!writer_.waitForMatched(1, timeout)) return false;
  writer_.write(makePerturbation(1, sc_.push, sc_.plant.robot_mass, sc_.mpc.lipm.gravity));
  return writer_.waitForAcknowledgments(timeout);
}

bool Injector::step(std::chrono::milliseconds timeout) {
  if (state_reader_.waitFor(timeout)) {
    msg::PlantState s;
    while (state_reader_.take(s)) {
      if (!reported_ && sc_.push.push.fraction > 0 && s.time() >= sc_.push.push.time) {
        reported_ = true;
        status_.publish(dds::status::kRunning, s.tick(), s.time());
      }
    }
  }
  return reported_;
}

}  // namespace walk::injector
