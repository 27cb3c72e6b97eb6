#include "sim/plant/plant.hpp"

#include <chrono>
#include <ctime>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>

#include "common/robot/simbody_builder.hpp"

namespace walk::sim {

using robot::toEigen;
using robot::toVec3;

void defaultGains(double effort, double& kp, double& kd) {
  kp = 30.0 * effort;
  kd = 0.06 * kp;
}

namespace {

constexpr double kGravity = 9.81;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Discrete state read by the force element: servo references and the external push.
struct Inputs {
  SimTK::Vector q_ref, qd_ref, tau_ff;
  SimTK::Vec3 push_force{0};   // world
  SimTK::Vec3 push_station{0}; // trunk body frame
  double t_command = 0.0;       // start of the tick the references belong to
};

class PlantForces : public SimTK::Force::Custom::Implementation {
 public:
  PlantForces(const SimTK::GeneralForceSubsystem& forces, const SimTK::SimbodyMatterSubsystem& matter,
              const robot::SimbodyRobot& robot, std::vector<double> kp, std::vector<double> kd,
              std::vector<double> effort, SimTK::MobilizedBodyIndex impactor, double impactor_mass)
      : forces_(forces), matter_(matter), robot_(robot), kp_(std::move(kp)), kd_(std::move(kd)),
        effort_(std::move(effort)), impactor_(impactor), impactor_mass_(impactor_mass) {}

  void realizeTopology(SimTK::State& state) const override {
    Inputs in;
    const int n = static_cast<int>(kp_.size());
    in.q_ref.resize(n);
    in.qd_ref.resize(n);
    in.tau_ff.resize(n);
    in.q_ref = 0;
    in.qd_ref = 0;
    in.tau_ff = 0;
    index_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new SimTK::Value<Inputs>(in));
  }

  Inputs& upd(SimTK::State& s) const {
    return SimTK::Value<Inputs>::updDowncast(forces_.updDiscreteVariable(s, index_)).upd();
  }
  const Inputs& get(const SimTK::State& s) const {
    return SimTK::Value<Inputs>::downcast(forces_.getDiscreteVariable(s, index_)).get();
  }

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    const Inputs& in = get(state);
    const SimTK::Vector& q = state.getQ();
    const SimTK::Vector& u = state.getU();
    for (size_t j = 0; j < kp_.size(); ++j) {
      const int ji = static_cast<int>(j);
      const int qi = robot_.joint_q[j];
      const int ui = robot_.joint_u[j];
      // The position reference moves with the velocity reference inside the tick, as a motor
      // driver interpolating its set-points; consecutive commands then join continuously.
      const double q_ref = in.q_ref[ji] + in.qd_ref[ji] * (state.getTime() - in.t_command);
      double tau = in.tau_ff[ji] + kp_[j] * (q_ref - q[qi]) + kd_[j] * (in.qd_ref[ji] - u[ui]);
      tau = std::max(-effort_[j], std::min(effort_[j], tau));
      mobility_forces[ui] += tau;
    }
    if (in.push_force.normSqr() > 0) {
      const SimTK::MobilizedBody& trunk = matter_.getMobilizedBody(robot_.mobods[0]);
      const SimTK::Vec3 r = trunk.getBodyRotation(state) * in.push_station;
      body_forces[trunk.getMobilizedBodyIndex()] += SimTK::SpatialVec(r % in.push_force, in.push_force);
    }
    if (impactor_.isValid()) {  // hangs like a pendulum bob at the bottom of its swing
      body_forces[impactor_] += SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0, 0, impactor_mass_ * kGravity));
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  const robot::SimbodyRobot& robot_;
  std::vector<double> kp_, kd_, effort_;
  SimTK::MobilizedBodyIndex impactor_;
  double impactor_mass_;
  mutable SimTK::DiscreteVariableIndex index_;
};

}  // namespace

struct Plant::Impl {
  PlantConfig config;
  robot::RobotConfig robot_config;
  robot::RobotDescription d;
  robot::RobotModel model;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  robot::SimbodyRobot robot;
  PlantForces* plant_forces = nullptr;  // owned by the Force::Custom handle
  SimTK::MobilizedBodyIndex impactor;
  std::unique_ptr<SimTK::CPodesIntegrator> integ;
  std::unique_ptr<SimTK::TimeStepper> stepper;
  SimTK::ContactSurfaceIndex ground_surface;
  std::vector<int> surface_body;  // ContactSurfaceIndex -> 0 left foot, 1 right foot, 2 other robot, 3 impactor, -1 ground
  int left_body = 0, right_body = 0, trunk_body = 0;
  robot::FrameDescription trunk_frame, imu_frame;
  SimTK::Vec3 trunk_centre;  // trunk body frame
  std::vector<std::string> joint_names;
  std::vector<double> effort;
  Eigen::VectorXd hold_q;
  std::uint64_t tick = 0;
  Sensors sensors;
  GroundTruth truth;
  std::vector<PerturbationReport> perturbations;
  std::mt19937 rng;
  double wall = 0.0;
  double cpu = 0.0;
  double sim_elapsed = 0.0;
  bool fall = false;

  explicit Impl(const PlantConfig& c)
      : config(c),
        robot_config(robot::loadRobotConfig(c.robot_config)),
        d(robot::loadUrdfFile(robot_config.urdf_path)),
        model(robot_config),
        rng(c.seed) {
    const int nj = d.numJoints();
    std::vector<double> kp = c.kp, kd = c.kd;
    if (!kp.empty() && static_cast<int>(kp.size()) != nj)
      throw std::invalid_argument("PlantConfig::kp: expected " + std::to_string(nj) + " gains, got " +
                                  std::to_string(kp.size()));
    if (!kd.empty() && static_cast<int>(kd.size()) != nj)
      throw std::invalid_argument("PlantConfig::kd: expected " + std::to_string(nj) + " gains, got " +
                                  std::to_string(kd.size()));
    for (int j = 0; j < nj; ++j) {
      const robot::BodyDescription& b = d.bodies[static_cast<size_t>(j) + 1];
      effort.push_back(b.limits.effort > 0 ? b.limits.effort : 1e9);
      joint_names.push_back(b.joint);
      double p, dd;
      defaultGains(effort.back(), p, dd);
      if (c.kp.empty()) kp.push_back(p);
      if (c.kd.empty()) kd.push_back(dd);
    }
    robot = robot::addRobot(d, matter);
    SimTK::Force::Gravity(forces, matter, SimTK::Vec3(0, 0, -kGravity));

    // Ground: a half-space whose normal (-x in its own frame) is world +z.
    const SimTK::ContactMaterial ground_mat(c.contact_stiffness, c.contact_dissipation,
                                            c.static_friction, c.dynamic_friction);
    matter.updGround().updBody().addContactSurface(
        SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis)),
        SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), ground_mat));

    const SimTK::ContactCliqueId clique = SimTK::ContactSurface::createNewContactClique();
    const SimTK::ContactMaterial mat(c.contact_stiffness, c.contact_dissipation, c.static_friction,
                                     c.dynamic_friction);
    for (const robot::FootConfig* f : {&robot_config.left, &robot_config.right}) {
      const robot::CollisionBox& box = d.collisionBox(f->link);
      const double hx = 0.5 * box.size.x(), hy = 0.5 * box.size.y(), hz = 0.5 * box.size.z();
      std::vector<Eigen::Vector2d> corners = {{hx, hy}, {hx, -hy}, {-hx, hy}, {-hx, -hy}};
      if (c.sole_edge_midpoints) {
        corners.insert(corners.end(), {{hx, 0}, {-hx, 0}, {0, hy}, {0, -hy}});
      }
      SimTK::MobilizedBody& mb = matter.updMobilizedBody(robot.mobods[static_cast<size_t>(box.body)]);
      for (const Eigen::Vector2d& k : corners) {
        const Eigen::Vector3d centre = box.body_to_box * Eigen::Vector3d(k.x(), k.y(), -hz + c.sphere_radius);
        mb.updBody().addContactSurface(
            SimTK::Transform(toVec3(centre)),
            SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(c.sphere_radius), mat).joinClique(clique));
      }
      (f == &robot_config.left ? left_body : right_body) = box.body;
    }
    trunk_frame = d.frames[static_cast<size_t>(d.frameIndex(robot_config.trunk_frame))];
    imu_frame = d.frames[static_cast<size_t>(d.frameIndex(robot_config.imu_frame))];
    trunk_body = trunk_frame.body;
    trunk_centre = toVec3(trunkCentreInBody());

    if (c.impactor_mass > 0) {
      // The trunk gets a sphere as its side surface; the impactor is a free sphere.
      const double r_trunk = trunkHalfWidth();
      // Trunk and impactor: little dissipation (Hunt-Crossley at 3 m/s with the sole value
      // would glue the bodies together).
      const SimTK::ContactMaterial impact_mat(c.contact_stiffness, c.impact_dissipation,
                                              c.static_friction, c.dynamic_friction);
      matter.updMobilizedBody(robot.mobods[static_cast<size_t>(trunk_body)])
          .updBody()
          .addContactSurface(SimTK::Transform(trunk_centre),
                             SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(r_trunk), impact_mat).joinClique(clique));
      const double ri = c.impactor_radius, mi = c.impactor_mass;
      SimTK::Body::Rigid ib(SimTK::MassProperties(mi, SimTK::Vec3(0), SimTK::UnitInertia::sphere(ri)));
      ib.addContactSurface(SimTK::Transform(),
                           SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(ri), impact_mat));
      SimTK::MobilizedBody::Free imp(matter.Ground(), SimTK::Transform(), ib, SimTK::Transform());
      impactor = imp.getMobilizedBodyIndex();
    }

    auto* impl = new PlantForces(forces, matter, robot, kp, kd, effort, impactor, c.impactor_mass);
    plant_forces = impl;
    SimTK::Force::Custom(forces, impl);
    contact.setTransitionVelocity(c.transition_velocity);
    system.realizeTopology();
    robot::fillIndices(matter, system.getDefaultState(), robot);

    surface_body.assign(static_cast<size_t>(tracker.getNumSurfaces()), 2);
    for (int s = 0; s < tracker.getNumSurfaces(); ++s) {
      const SimTK::MobilizedBodyIndex mbi = tracker.getMobilizedBody(SimTK::ContactSurfaceIndex(s)).getMobilizedBodyIndex();
      int kind = 2;
      if (mbi == SimTK::GroundIndex) kind = -1;
      else if (impactor.isValid() && mbi == impactor) kind = 3;
      else if (mbi == robot.mobods[static_cast<size_t>(left_body)]) kind = 0;
      else if (mbi == robot.mobods[static_cast<size_t>(right_body)]) kind = 1;
      surface_body[static_cast<size_t>(s)] = kind;
    }
    resetTo(model.startConfiguration());
  }

  // Trunk box of hrp2like (centre in the trunk frame, half width): where pushes and the
  // impactor hit, at mid-height on the side.
  Eigen::Vector3d trunkCentreInBody() const {
    return trunk_frame.body_to_frame * Eigen::Vector3d(-0.04, 0.0, 0.17);
  }
  static double trunkHalfWidth() { return 0.16; }

  SimTK::State& state() { return stepper->updIntegrator().updAdvancedState(); }
  const SimTK::State& cstate() const { return integ->getState(); }

  void resetTo(const Eigen::VectorXd& q) {
    SimTK::State s = system.getDefaultState();
    SimTK::Vector& sq = s.updQ();
    const int root = robot.root_q;
    Eigen::Quaterniond quat(q(3), q(4), q(5), q(6));
    quat.normalize();
    sq[root + 0] = quat.w();
    sq[root + 1] = quat.x();
    sq[root + 2] = quat.y();
    sq[root + 3] = quat.z();
    for (int k = 0; k < 3; ++k) sq[root + 4 + k] = q(k);
    for (size_t j = 0; j < robot.joint_q.size(); ++j) sq[robot.joint_q[j]] = q(7 + static_cast<int>(j));
    s.updU() = 0;
    if (impactor.isValid()) parkImpactor(s);
    Inputs& in = plant_forces->upd(s);
    for (int j = 0; j < d.numJoints(); ++j) in.q_ref[j] = q(7 + j);
    in.qd_ref = 0;
    in.tau_ff = 0;
    hold_q = q.tail(d.numJoints());
    stepper.reset();
    integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
    integ->setAccuracy(config.accuracy);
    // Stop exactly at each tick: with interpolation CPodes steps past the tick with the old
    // commands and hands back an interpolated state, so new commands would arrive late.
    integ->setAllowInterpolation(false);
    stepper = std::make_unique<SimTK::TimeStepper>(system, *integ);
    stepper->initialize(s);
    tick = 0;
    fall = false;
    wall = 0.0;
    cpu = 0.0;
    sim_elapsed = 0.0;
    for (auto& p : perturbations) {
      p.started = p.finished = false;
      p.impulse.setZero();
    }
    measure();
  }

  void parkImpactor(SimTK::State& s) const {
    const SimTK::MobilizedBody& m = matter.getMobilizedBody(impactor);
    m.setQToFitTransform(s, SimTK::Transform(SimTK::Vec3(0, 50.0, 5.0)));
    m.setUToFitVelocity(s, SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  }

  void applyPerturbations(SimTK::State& s, double t0) {
    Inputs& in = plant_forces->upd(s);
    in.push_force = SimTK::Vec3(0);
    const double dt = config.dt;
    for (PerturbationReport& p : perturbations) {
      const Perturbation& r = p.request;
      const Eigen::Vector3d& u = r.direction;  // unit, horizontal (schedulePerturbation)
      if (r.model == PerturbationModel::Impulse) {
        const double overlap = std::min(t0 + dt, r.time + r.duration) - std::max(t0, r.time);
        if (overlap > 1e-12) {
          // Force over this tick scaled by the fraction of the tick inside the push window.
          const double f = r.mass * r.speed / r.duration * (overlap / dt);
          in.push_force += SimTK::Vec3(u.x() * f, u.y() * f, 0);
          Eigen::Vector3d pt = r.point;
          if (std::isnan(pt.x())) {
            // On the trunk sphere, where the push line through its centre enters.
            pt = Eigen::Vector3d(-0.04 - u.x() * trunkHalfWidth(), -u.y() * trunkHalfWidth(), 0.17);
          }
          in.push_station = toVec3(trunk_frame.body_to_frame * pt);
          p.started = true;
          p.impulse += Eigen::Vector3d(u.x() * f * dt, u.y() * f * dt, 0);
        } else if (p.started) {
          p.finished = true;
        }
      } else if (!p.started && t0 + 1e-9 >= r.time - 0.05) {
        // Launch 50 ms before the nominal contact at trunk mid-height, from the side the push
        // comes from (-u: -y for a push toward +y, behind the trunk for +x), moving along u.
        const SimTK::MobilizedBody& trunk = matter.getMobilizedBody(robot.mobods[static_cast<size_t>(trunk_body)]);
        system.realize(s, SimTK::Stage::Position);
        const SimTK::Vec3 c = trunk.findStationLocationInGround(s, trunk_centre);
        const double gap = trunkHalfWidth() + config.impactor_radius + r.speed * 0.05;
        const SimTK::MobilizedBody& m = matter.getMobilizedBody(impactor);
        m.setQToFitTransform(s, SimTK::Transform(c + SimTK::Vec3(-u.x() * gap, -u.y() * gap, 0)));
        m.setUToFitVelocity(s, SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(u.x() * r.speed, u.y() * r.speed, 0)));
        p.started = true;
        launch_velocity_ = Eigen::Vector3d(u.x() * r.speed, u.y() * r.speed, 0);
        // q and u changed: CPodes must restart from this state (its history is stale).
        integ->reinitialize(SimTK::Stage::Position, false);
      }
    }
  }

  void step(const JointCommand& cmd) {
    const int nj = d.numJoints();
    const auto t_start = std::chrono::steady_clock::now();
    const double cpu_start = threadCpuSeconds();
    SimTK::State& s = state();
    Inputs& in = plant_forces->upd(s);
    if (cmd.hold) {
      for (int j = 0; j < nj; ++j) in.q_ref[j] = hold_q(j);
      in.qd_ref = 0;
      in.tau_ff = 0;
    } else {
      if (static_cast<int>(cmd.q_ref.size()) != nj || static_cast<int>(cmd.qd_ref.size()) != nj ||
          static_cast<int>(cmd.tau_ff.size()) != nj) {
        std::ostringstream os;
        os << "Plant::step: expected q_ref, qd_ref, tau_ff of size " << nj << ", got "
           << cmd.q_ref.size() << ", " << cmd.qd_ref.size() << ", " << cmd.tau_ff.size();
        throw std::invalid_argument(os.str());
      }
      for (int j = 0; j < nj; ++j) {
        in.q_ref[j] = cmd.q_ref[static_cast<size_t>(j)];
        in.qd_ref[j] = cmd.qd_ref[static_cast<size_t>(j)];
        in.tau_ff[j] = cmd.tau_ff[static_cast<size_t>(j)];
      }
    }
    const double t0 = s.getTime();
    in.t_command = t0;
    applyPerturbations(s, t0);
    // After a reinitialize the first stepTo returns at once (start of a continuous interval).
    for (int tries = 0; tries < 3 && integ->getTime() < t0 + config.dt - 1e-12; ++tries)
      stepper->stepTo(t0 + config.dt);
    if (integ->getTime() < t0 + config.dt - 1e-12)
      throw std::runtime_error("Plant::step: the integrator did not reach t = " + std::to_string(t0 + config.dt));
    ++tick;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    wall += elapsed;
    cpu += threadCpuSeconds() - cpu_start;
    sim_elapsed += config.dt;
    measure();
  }

  Eigen::Vector3d launch_velocity_ = Eigen::Vector3d::Zero();

  void measure() {
    const SimTK::State& s = cstate();
    system.realize(s, SimTK::Stage::Acceleration);
    const int nj = d.numJoints();
    const SimTK::Vector& q = s.getQ();
    const SimTK::Vector& u = s.getU();
    sensors.tick = truth.tick = tick;
    sensors.time = truth.time = s.getTime();
    sensors.q.resize(nj);
    sensors.qd.resize(nj);
    for (int j = 0; j < nj; ++j) {
      sensors.q(j) = q[robot.joint_q[static_cast<size_t>(j)]];
      sensors.qd(j) = u[robot.joint_u[static_cast<size_t>(j)]];
    }
    // IMU on its frame.
    const SimTK::MobilizedBody& ib = matter.getMobilizedBody(robot.mobods[static_cast<size_t>(imu_frame.body)]);
    const Eigen::Isometry3d x_gb = toEigen(ib.getBodyTransform(s));
    const Eigen::Matrix3d r_gi = x_gb.linear() * imu_frame.body_to_frame.linear();
    const Eigen::Vector3d w_g = toEigen(ib.getBodyAngularVelocity(s));
    const Eigen::Vector3d a_g =
        toEigen(ib.findStationAccelerationInGround(s, toVec3(imu_frame.body_to_frame.translation())));
    Eigen::Quaterniond qi(r_gi);
    Eigen::Vector3d w_i = r_gi.transpose() * w_g;
    Eigen::Vector3d f_i = r_gi.transpose() * (a_g + Eigen::Vector3d(0, 0, kGravity));
    if (config.imu_orientation_noise > 0 || config.imu_gyro_noise > 0 || config.imu_accel_noise > 0) {
      std::normal_distribution<double> n(0.0, 1.0);
      const Eigen::Vector3d e(n(rng), n(rng), n(rng));
      const Eigen::Vector3d theta = config.imu_orientation_noise * e;
      if (theta.norm() > 0) qi = Eigen::Quaterniond(Eigen::AngleAxisd(theta.norm(), theta.normalized())) * qi;
      w_i += config.imu_gyro_noise * Eigen::Vector3d(n(rng), n(rng), n(rng));
      f_i += config.imu_accel_noise * Eigen::Vector3d(n(rng), n(rng), n(rng));
    }
    sensors.imu_orientation = qi.normalized();
    sensors.imu_angular_velocity = w_i;
    sensors.imu_linear_acceleration = f_i;
    for (int side = 0; side < 2; ++side) {
      const int body = side == 0 ? left_body : right_body;
      const SimTK::MobilizedBody& fb = matter.getMobilizedBody(robot.mobods[static_cast<size_t>(body)]);
      const SimTK::SpatialVec reaction = fb.findMobilizerReactionOnBodyAtMInGround(s);
      Wrench& w = side == 0 ? sensors.ankle_left : sensors.ankle_right;
      w.torque = -toEigen(reaction[0]);
      w.force = -toEigen(reaction[1]);
    }
    // Ground truth.
    const SimTK::MobilizedBody& root = matter.getMobilizedBody(robot.mobods[0]);
    const SimTK::Transform x_root = root.getBodyTransform(s);
    const SimTK::Quaternion rq = x_root.R().convertRotationToQuaternion();
    truth.q.resize(7 + nj);
    truth.v.resize(6 + nj);
    truth.q.head<3>() = toEigen(x_root.p());
    truth.q.segment<4>(3) << rq[0], rq[1], rq[2], rq[3];
    truth.q.tail(nj) = sensors.q;
    truth.v.head<3>() = toEigen(root.getBodyAngularVelocity(s));
    truth.v.segment<3>(3) = toEigen(root.getBodyOriginVelocity(s));
    truth.v.tail(nj) = sensors.qd;
    truth.com_position = robotCom(s);
    truth.com_velocity = robotMomentumOf(s) / d.totalMass();
    // CoP from the ground contact forces.
    double fz = 0, mx = 0, my = 0, fl = 0, fr = 0;
    bool other_contact = false;
    const SimTK::ContactSnapshot& snap = tracker.getActiveContacts(s);
    const int nc = contact.getNumContactForces(s);
    Eigen::Vector3d imp_force = Eigen::Vector3d::Zero();
    for (int k = 0; k < nc; ++k) {
      const SimTK::ContactForce& cf = contact.getContactForce(s, k);
      const SimTK::Contact& ct = snap.getContactById(cf.getContactId());
      if (ct.isEmpty()) continue;
      const int k1 = surface_body[static_cast<size_t>(static_cast<int>(ct.getSurface1()))];
      const int k2 = surface_body[static_cast<size_t>(static_cast<int>(ct.getSurface2()))];
      // Force and torque on the non-ground (or robot) surface at the contact point.
      Eigen::Vector3d f2 = toEigen(cf.getForceOnSurface2()[1]);
      Eigen::Vector3d t2 = toEigen(cf.getForceOnSurface2()[0]);
      int robot_kind;
      if (k1 == -1 || k2 == -1) {
        robot_kind = k1 == -1 ? k2 : k1;
        if (k2 == -1) {
          f2 = -f2;
          t2 = -t2;
        }
        if (robot_kind == 3) continue;  // impactor on the ground
        if (robot_kind == 2) other_contact = true;
        const Eigen::Vector3d p = toEigen(cf.getContactPoint());
        fz += f2.z();
        mx += p.y() * f2.z() - p.z() * f2.y() + t2.x();
        my += p.x() * f2.z() - p.z() * f2.x() - t2.y();
        if (robot_kind == 0) fl += f2.z();
        if (robot_kind == 1) fr += f2.z();
      }
    }
    (void)imp_force;
    truth.normal_force = fz;
    truth.normal_force_left = fl;
    truth.normal_force_right = fr;
    truth.cop = fz > 1e-6 ? Eigen::Vector3d(my / fz, mx / fz, 0.0) : Eigen::Vector3d::Zero();
    const Eigen::Matrix3d r_gt = toEigen(x_root.R()) * trunk_frame.body_to_frame.linear();
    truth.trunk_tilt = std::acos(std::max(-1.0, std::min(1.0, r_gt(2, 2))));
    if (truth.com_position.z() < 0.5 || truth.trunk_tilt > SimTK::Pi / 4 || other_contact) fall = true;
    truth.fall = fall;
    // Impactor impulse: change of its momentum since launch.
    if (impactor.isValid()) {
      for (PerturbationReport& p : perturbations) {
        if (p.request.model != PerturbationModel::Impactor || !p.started) continue;
        const Eigen::Vector3d v = toEigen(matter.getMobilizedBody(impactor).getBodyOriginVelocity(s));
        p.impulse = config.impactor_mass * (launch_velocity_ - v);
        if (s.getTime() > p.request.time + 0.3) p.finished = true;
      }
    }
  }

  Eigen::Vector3d robotCom(const SimTK::State& s) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < d.bodies.size(); ++k) {
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(robot.mobods[k]);
      sum += d.bodies[k].mass * toEigen(b.findStationLocationInGround(s, toVec3(d.bodies[k].com)));
    }
    return sum / d.totalMass();
  }
  Eigen::Vector3d robotMomentumOf(const SimTK::State& s) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < d.bodies.size(); ++k) {
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(robot.mobods[k]);
      sum += d.bodies[k].mass * toEigen(b.findStationVelocityInGround(s, toVec3(d.bodies[k].com)));
    }
    return sum;
  }
};

Plant::Plant(const PlantConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Plant::~Plant() = default;

void Plant::reset(const Eigen::VectorXd& q) {
  const int n = 7 + impl_->d.numJoints();
  if (q.size() != n) {
    throw std::invalid_argument("Plant::reset: expected q of size " + std::to_string(n) + ", got " +
                                std::to_string(q.size()));
  }
  impl_->resetTo(q);
}
void Plant::resetToStart() { impl_->resetTo(impl_->model.startConfiguration()); }
void Plant::step(const JointCommand& command) { impl_->step(command); }

void Plant::schedulePerturbation(const Perturbation& p) {
  const Eigen::Vector3d& d = p.direction;
  if (!d.allFinite() || std::abs(d.z()) > 1e-6 || std::abs(d.norm() - 1.0) > 1e-6) {
    std::ostringstream os;
    os << std::setprecision(9) << "Perturbation::direction = (" << d.x() << ", " << d.y() << ", " << d.z()
       << "): expected a horizontal unit vector (|z| <= 1e-6, |d| = 1 within 1e-6), norm " << d.norm();
    throw std::invalid_argument(os.str());
  }
  if (!(p.mass > 0)) throw std::invalid_argument("Perturbation::mass: expected > 0 kg");
  if (p.model == PerturbationModel::Impulse && !(p.duration >= impl_->config.dt))
    throw std::invalid_argument("Perturbation::duration: expected >= dt");
  if (p.model == PerturbationModel::Impactor) {
    if (!impl_->impactor.isValid())
      throw std::invalid_argument("impactor perturbation: construct the Plant with PlantConfig::impactor_mass > 0");
    if (std::abs(p.mass - impl_->config.impactor_mass) > 1e-9) {
      std::ostringstream os;
      os << "impactor perturbation: mass " << p.mass << " kg differs from PlantConfig::impactor_mass "
         << impl_->config.impactor_mass << " kg (fixed at construction)";
      throw std::invalid_argument(os.str());
    }
  }
  PerturbationReport r;
  r.request = p;
  r.request.direction = Eigen::Vector3d(d.x(), d.y(), 0.0).normalized();
  impl_->perturbations.push_back(r);
}

const std::vector<PerturbationReport>& Plant::perturbations() const { return impl_->perturbations; }
const Sensors& Plant::sensors() const { return impl_->sensors; }
const GroundTruth& Plant::groundTruth() const { return impl_->truth; }
const std::vector<std::string>& Plant::jointNames() const { return impl_->joint_names; }
int Plant::numJoints() const { return impl_->d.numJoints(); }
const robot::RobotModel& Plant::model() const { return impl_->model; }
const PlantConfig& Plant::config() const { return impl_->config; }
Eigen::Vector3d Plant::systemCom() const {
  if (impl_->impactor.isValid()) return impl_->robotCom(impl_->cstate());
  return toEigen(impl_->matter.calcSystemMassCenterLocationInGround(impl_->cstate()));
}
Eigen::Vector3d Plant::robotMomentum() const { return impl_->robotMomentumOf(impl_->cstate()); }
Eigen::Vector3d Plant::impactorPosition() const {
  if (!impl_->impactor.isValid()) return Eigen::Vector3d::Zero();
  return toEigen(impl_->matter.getMobilizedBody(impl_->impactor).getBodyOriginLocation(impl_->cstate()));
}
Eigen::Vector3d Plant::impactorVelocity() const {
  if (!impl_->impactor.isValid()) return Eigen::Vector3d::Zero();
  return toEigen(impl_->matter.getMobilizedBody(impl_->impactor).getBodyOriginVelocity(impl_->cstate()));
}
double Plant::time() const { return impl_->cstate().getTime(); }
std::uint64_t Plant::tick() const { return impl_->tick; }
double Plant::wallTimePerSimSecond() const {
  return impl_->sim_elapsed > 0 ? impl_->wall / impl_->sim_elapsed : 0.0;
}
double Plant::cpuTimePerSimSecond() const {
  return impl_->sim_elapsed > 0 ? impl_->cpu / impl_->sim_elapsed : 0.0;
}
long Plant::integratorSteps() const { return impl_->integ->getNumStepsTaken(); }
long Plant::integratorErrorTestFailures() const { return impl_->integ->getNumErrorTestFailures(); }
double Plant::realTimeFactor() const { return impl_->wall > 0 ? impl_->sim_elapsed / impl_->wall : 0.0; }

}  // namespace walk::sim
