#include "common/robot/robot_model.hpp"

#include <sstream>

#include "common/robot/simbody_builder.hpp"

namespace walk::robot {

struct RobotModel::Impl {
  RobotDescription d;
  RobotConfig config;
  bool has_config = false;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimbodyRobot robot;
  SimTK::State state;
  std::vector<std::string> joint_names;
  Eigen::VectorXd q, v;
  double mass = 0.0;
  // Scratch, sized once.
  SimTK::Array_<SimTK::MobilizedBodyIndex> com_bodies;
  SimTK::Array_<SimTK::Vec3> com_stations;
  mutable SimTK::Matrix jac;
  mutable SimTK::Matrix com_jac;
  mutable SimTK::Vector_<SimTK::SpatialVec> body_forces;
  mutable SimTK::Vector udot, residual, mobility_zero;
  mutable Eigen::VectorXd scratch_tau;

  explicit Impl(const RobotDescription& desc) : d(desc) {
    robot = addRobot(d, matter);
    system.realizeTopology();
    state = system.getDefaultState();
    fillIndices(matter, state, robot);
    const int nj = d.numJoints();
    if (state.getNU() != 6 + nj || state.getNQ() != 7 + nj)
      throw ModelError("robot '" + d.name + "': unexpected Simbody coordinate count");
    for (int j = 0; j < nj; ++j) {
      if (static_cast<int>(robot.joint_u[static_cast<size_t>(j)]) != 6 + j ||
          static_cast<int>(robot.joint_q[static_cast<size_t>(j)]) != 7 + j)
        throw ModelError("robot '" + d.name + "': unexpected Simbody coordinate order");
      joint_names.push_back(d.bodies[static_cast<size_t>(j) + 1].joint);
    }
    for (size_t k = 0; k < d.bodies.size(); ++k) {
      com_bodies.push_back(robot.mobods[k]);
      com_stations.push_back(toVec3(d.bodies[k].com));
    }
    mass = d.totalMass();
    q = Eigen::VectorXd::Zero(7 + nj);
    q(3) = 1.0;
    v = Eigen::VectorXd::Zero(6 + nj);
    body_forces.resize(matter.getNumBodies());
    udot.resize(6 + nj);
    residual.resize(6 + nj);
    mobility_zero.resize(6 + nj);
    mobility_zero = 0.0;
    push();
  }

  void push() {
    SimTK::Vector& sq = state.updQ();
    const Eigen::Quaterniond quat = Eigen::Quaterniond(q(3), q(4), q(5), q(6)).normalized();
    sq[0] = quat.w();
    sq[1] = quat.x();
    sq[2] = quat.y();
    sq[3] = quat.z();
    for (int k = 0; k < 3; ++k) sq[4 + k] = q(k);
    for (int k = 7; k < q.size(); ++k) sq[k] = q(k);
    SimTK::Vector& su = state.updU();
    for (int k = 0; k < v.size(); ++k) su[k] = v(k);
    system.realize(state, SimTK::Stage::Velocity);
  }

  const SimTK::MobilizedBody& mobod(int body) const {
    return matter.getMobilizedBody(robot.mobods[static_cast<size_t>(body)]);
  }
  const FrameDescription& frame(int f) const {
    if (f < 0 || f >= static_cast<int>(d.frames.size())) {
      std::ostringstream os;
      os << "frame index " << f << " out of range [0, " << d.frames.size() << ")";
      throw ModelError(os.str());
    }
    return d.frames[static_cast<size_t>(f)];
  }
};

RobotModel::RobotModel(const RobotDescription& description)
    : impl_(std::make_unique<Impl>(description)) {}

RobotModel::RobotModel(const RobotConfig& config)
    : impl_(std::make_unique<Impl>(loadUrdfFile(config.urdf_path))) {
  impl_->config = config;
  impl_->has_config = true;
  for (const auto& kv : config.start_posture) impl_->d.jointIndex(kv.first);
  for (const auto& f : {config.left.sole_frame, config.left.ankle_frame, config.right.sole_frame,
                        config.right.ankle_frame, config.trunk_frame, config.imu_frame})
    impl_->d.frameIndex(f);
}

RobotModel::~RobotModel() = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;

const RobotDescription& RobotModel::description() const { return impl_->d; }
int RobotModel::nq() const { return static_cast<int>(impl_->q.size()); }
int RobotModel::nv() const { return static_cast<int>(impl_->v.size()); }
int RobotModel::numJoints() const { return impl_->d.numJoints(); }
const std::vector<std::string>& RobotModel::jointNames() const { return impl_->joint_names; }
double RobotModel::totalMass() const { return impl_->mass; }
int RobotModel::frameIndex(const std::string& name) const { return impl_->d.frameIndex(name); }

void RobotModel::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  if (q.size() != nq() || v.size() != nv()) {
    std::ostringstream os;
    os << "RobotModel::setState: expected q of size " << nq() << " and v of size " << nv()
       << ", got " << q.size() << " and " << v.size();
    throw ModelError(os.str());
  }
  impl_->q = q;
  impl_->v = v;
  impl_->q.segment<4>(3).normalize();
  impl_->push();
}

const Eigen::VectorXd& RobotModel::q() const { return impl_->q; }
const Eigen::VectorXd& RobotModel::v() const { return impl_->v; }

Eigen::Vector3d RobotModel::comPosition() const {
  return toEigen(impl_->matter.calcSystemMassCenterLocationInGround(impl_->state));
}

Eigen::Vector3d RobotModel::comVelocity() const {
  return toEigen(impl_->matter.calcSystemMassCenterVelocityInGround(impl_->state));
}

void RobotModel::comJacobian(Eigen::Matrix<double, 3, Eigen::Dynamic>& j) const {
  Impl& m = *impl_;
  m.matter.calcStationJacobian(m.state, m.com_bodies, m.com_stations, m.com_jac);
  j.setZero(3, nv());
  for (size_t k = 0; k < m.d.bodies.size(); ++k) {
    const double w = m.d.bodies[k].mass / m.mass;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < nv(); ++c) j(r, c) += w * m.com_jac(3 * static_cast<int>(k) + r, c);
  }
}

Eigen::Isometry3d RobotModel::framePose(int frame) const {
  const FrameDescription& f = impl_->frame(frame);
  const SimTK::Transform x_gb = impl_->mobod(f.body).getBodyTransform(impl_->state);
  return toEigen(x_gb) * f.body_to_frame;
}

void RobotModel::frameJacobian(int frame, Eigen::Matrix<double, 6, Eigen::Dynamic>& j) const {
  Impl& m = *impl_;
  const FrameDescription& f = m.frame(frame);
  m.matter.calcFrameJacobian(m.state, m.robot.mobods[static_cast<size_t>(f.body)],
                             toVec3(f.body_to_frame.translation()), m.jac);
  j.resize(6, nv());
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < nv(); ++c) j(r, c) = m.jac(r, c);
}

Eigen::Matrix<double, 6, 1> RobotModel::frameBias(int frame) const {
  const Impl& m = *impl_;
  const FrameDescription& f = m.frame(frame);
  const SimTK::SpatialVec b = m.matter.calcBiasForFrameJacobian(
      m.state, m.robot.mobods[static_cast<size_t>(f.body)], toVec3(f.body_to_frame.translation()));
  Eigen::Matrix<double, 6, 1> out;
  out << toEigen(b[0]), toEigen(b[1]);
  return out;
}

void RobotModel::massMatrix(Eigen::MatrixXd& mm) const {
  Impl& m = *impl_;
  m.system.realize(m.state, SimTK::Stage::Position);
  m.matter.calcM(m.state, m.jac);
  mm.resize(nv(), nv());
  for (int r = 0; r < nv(); ++r)
    for (int c = 0; c < nv(); ++c) mm(r, c) = m.jac(r, c);
}

void RobotModel::inverseDynamics(const Eigen::VectorXd& vd, const std::vector<FrameWrench>& wrenches,
                                 Eigen::VectorXd& tau) const {
  Impl& m = *impl_;
  if (vd.size() != nv()) {
    std::ostringstream os;
    os << "RobotModel::inverseDynamics: expected vd of size " << nv() << ", got " << vd.size();
    throw ModelError(os.str());
  }
  m.body_forces = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
  const SimTK::Vec3 g(0, 0, -9.81);
  for (size_t k = 0; k < m.d.bodies.size(); ++k) {
    const SimTK::MobilizedBody& b = m.mobod(static_cast<int>(k));
    const SimTK::Vec3 f = m.d.bodies[k].mass * g;
    const SimTK::Vec3 r = b.getBodyRotation(m.state) * toVec3(m.d.bodies[k].com);
    m.body_forces[b.getMobilizedBodyIndex()] += SimTK::SpatialVec(r % f, f);
  }
  for (const FrameWrench& w : wrenches) {
    const FrameDescription& fd = m.frame(w.frame);
    const SimTK::MobilizedBody& b = m.mobod(fd.body);
    const SimTK::Vec3 r = b.getBodyRotation(m.state) * toVec3(fd.body_to_frame.translation());
    const SimTK::Vec3 f = toVec3(w.force);
    m.body_forces[b.getMobilizedBodyIndex()] += SimTK::SpatialVec(toVec3(w.torque) + r % f, f);
  }
  for (int k = 0; k < nv(); ++k) m.udot[k] = vd(k);
  m.matter.calcResidualForceIgnoringConstraints(m.state, m.mobility_zero, m.body_forces, m.udot,
                                                m.residual);
  tau.resize(nv());
  for (int k = 0; k < nv(); ++k) tau(k) = m.residual[k];
}

RobotModel::Cop RobotModel::wholeBodyCop(const Eigen::VectorXd& vd, double ground_z) const {
  Cop out;
  if (!wholeBodyCop(vd, ground_z, out)) {
    std::ostringstream os;
    os << "wholeBodyCop: the motion needs a vertical contact force of " << impl_->scratch_tau(5)
       << " N, less than 1% of the weight (no meaningful CoP)";
    throw ModelError(os.str());
  }
  return out;
}

bool RobotModel::wholeBodyCop(const Eigen::VectorXd& vd, double ground_z, Cop& out) const {
  // With no contact wrench, the residual on the Free base mobilizer is the wrench the contacts
  // must supply: [moment about the base origin; force], ground axes (Simbody's Free mobilizer
  // with identity frames, whose generalized speeds are the angular and linear velocity in ground).
  constexpr double g = 9.81;
  inverseDynamics(vd, {}, impl_->scratch_tau);
  const Eigen::Vector3d moment = impl_->scratch_tau.segment<3>(0);
  const Eigen::Vector3d force = impl_->scratch_tau.segment<3>(3);
  if (!(force.z() > 0.01 * impl_->mass * g)) return false;
  // Moment about p on the plane: M_p = M_o + (o - p) x F; its x and y components vanish at
  //   p_x = o_x - (M_o,y + (o_z - p_z) F_x) / F_z,  p_y = o_y + (M_o,x - (o_z - p_z) F_y) / F_z.
  const Eigen::Vector3d o = impl_->q.head<3>();
  const double h = o.z() - ground_z;
  out.whole = Eigen::Vector3d(o.x() - (moment.y() + h * force.x()) / force.z(),
                              o.y() + (moment.x() - h * force.y()) / force.z(), ground_z);
  // (1) on the same motion: Newton for the whole system gives its CoM acceleration, F / m - g.
  const Eigen::Vector3d c = comPosition();
  const Eigen::Vector3d cdd = force / impl_->mass - Eigen::Vector3d(0, 0, g);
  const double hc = c.z() - ground_z;
  out.lipm = Eigen::Vector3d(c.x() - hc / g * cdd.x(), c.y() - hc / g * cdd.y(), ground_z);
  return true;
}

const RobotConfig& RobotModel::config() const {
  if (!impl_->has_config) throw ModelError("RobotModel was built without a RobotConfig");
  return impl_->config;
}

Eigen::VectorXd RobotModel::standingConfiguration(const Eigen::VectorXd& joints) const {
  const RobotConfig& c = config();
  if (joints.size() != numJoints()) {
    std::ostringstream os;
    os << "standingConfiguration: expected " << numJoints() << " joint angles, got " << joints.size();
    throw ModelError(os.str());
  }
  Impl& m = *impl_;
  const Eigen::VectorXd q_saved = m.q, v_saved = m.v;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq());
  q(3) = 1.0;
  q.tail(numJoints()) = joints;
  m.q = q;
  m.v.setZero();
  m.push();
  const Eigen::Vector3d mid = 0.5 * (framePose(frameIndex(c.left.sole_frame)).translation() +
                                     framePose(frameIndex(c.right.sole_frame)).translation());
  q.head<3>() = -mid;
  m.q = q_saved;
  m.v = v_saved;
  m.push();
  return q;
}

Eigen::VectorXd RobotModel::startConfiguration() const {
  const RobotConfig& c = config();
  Eigen::VectorXd joints = Eigen::VectorXd::Zero(numJoints());
  for (const auto& kv : c.start_posture) joints(impl_->d.jointIndex(kv.first)) = kv.second;
  return standingConfiguration(joints);
}

}  // namespace walk::robot
