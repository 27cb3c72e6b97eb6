#pragma once
// One conversion per message type between the topics' types (idl/walk_types.idl) and the LIPM
// core's (common/lipm). Loop-safe unless said otherwise.

#include <Eigen/Core>
#include <cstdint>

#include "common/lipm/lipm_model.hpp"
#include "common/lipm/support.hpp"
#include "walk_types.h"

namespace walk::service {

/// SupportSchedule <-> FootstepPlan (setup-time: they allocate). toSchedule throws
/// std::invalid_argument with the reason if the plan is invalid (phases out of order, inverted
/// bounds, NaN).
msg::FootstepPlan toPlanMsg(const lipm::SupportSchedule& s, const lipm::WalkParams& w, std::uint32_t plan_id,
                            std::uint64_t tick);
lipm::SupportSchedule toSchedule(const msg::FootstepPlan& p);
/// One footstep, message <-> LIPM core (no validation; toSchedule validates).
msg::Footstep toFootstepMsg(const lipm::Footstep& f);
lipm::Footstep toLipmFootstep(const msg::Footstep& f);

/// WalkCommand <-> WalkParams (the fields a command does not carry come from `base`).
lipm::WalkParams toWalkParams(const msg::WalkCommand& c, const lipm::WalkParams& base);
msg::WalkCommand toWalkCommand(const lipm::WalkParams& w, std::uint32_t id);

/// The CoM's state per horizontal axis as the LIPM core takes it: (position, velocity,
/// acceleration) along x and along y.
struct AxisStates {
  lipm::State x = lipm::State::Zero();
  lipm::State y = lipm::State::Zero();
};
/// The estimator's CoM state.
AxisStates toLipmStates(const msg::ComState& s);
/// The plant's ground truth (it carries no acceleration: 0).
AxisStates toLipmStates(const msg::GroundTruth& g);
/// One sample of an MPC plan's horizon.
AxisStates toLipmStates(const msg::HorizonSample& h);

msg::Vec3 vec3(double x, double y, double z);
Eigen::Vector3d toEigen(const msg::Vec3& v);

}  // namespace walk::service
