#include "common/robot/simbody_builder.hpp"

namespace walk::robot {

SimTK::MassProperties massProperties(const BodyDescription& b) {
  SimTK::Mat33 i;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) i(r, c) = 0.5 * (b.inertia_com(r, c) + b.inertia_com(c, r));
  const SimTK::Vec3 com = toVec3(b.com);
  const SimTK::Inertia about_com(i);
  return SimTK::MassProperties(b.mass, com, about_com.shiftFromMassCenter(com, b.mass));
}

SimbodyRobot addRobot(const RobotDescription& d, SimTK::SimbodyMatterSubsystem& matter) {
  SimbodyRobot r;
  r.mobods.reserve(d.bodies.size());
  for (size_t k = 0; k < d.bodies.size(); ++k) {
    const BodyDescription& b = d.bodies[k];
    SimTK::Body::Rigid body(massProperties(b));
    if (b.parent < 0) {
      SimTK::MobilizedBody::Free root(matter.Ground(), SimTK::Transform(), body, SimTK::Transform());
      r.mobods.push_back(root.getMobilizedBodyIndex());
      continue;
    }
    SimTK::MobilizedBody& parent = matter.updMobilizedBody(r.mobods[static_cast<size_t>(b.parent)]);
    const SimTK::Vec3 axis = toVec3(b.axis);
    if (b.type == JointType::Prismatic) {
      // Slider moves along x of its F/M frames: align x with the joint axis.
      const SimTK::Transform x_bm(SimTK::Rotation(SimTK::UnitVec3(axis), SimTK::XAxis));
      SimTK::MobilizedBody::Slider m(parent, toTransform(b.parent_to_joint) * x_bm, body, x_bm);
      r.mobods.push_back(m.getMobilizedBodyIndex());
    } else {
      // Pin turns about z of its F/M frames: align z with the joint axis.
      const SimTK::Transform x_bm(SimTK::Rotation(SimTK::UnitVec3(axis), SimTK::ZAxis));
      SimTK::MobilizedBody::Pin m(parent, toTransform(b.parent_to_joint) * x_bm, body, x_bm);
      r.mobods.push_back(m.getMobilizedBodyIndex());
    }
  }
  return r;
}

void fillIndices(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state,
                 SimbodyRobot& robot) {
  robot.joint_q.clear();
  robot.joint_u.clear();
  for (size_t k = 0; k < robot.mobods.size(); ++k) {
    const SimTK::MobilizedBody& m = matter.getMobilizedBody(robot.mobods[k]);
    if (k == 0) {
      robot.root_q = m.getFirstQIndex(state);
      robot.root_u = m.getFirstUIndex(state);
    } else {
      robot.joint_q.push_back(m.getFirstQIndex(state));
      robot.joint_u.push_back(m.getFirstUIndex(state));
    }
  }
}

}  // namespace walk::robot
