#include <random>

#include <gtest/gtest.h>

#include "common/robot/robot_config.hpp"
#include "common/robot/robot_model.hpp"

namespace walk::robot {
namespace {

// q advanced by v over dt: base position by the linear part, orientation by the world-frame
// angular velocity (left-multiplied rotation), joints linearly.
Eigen::VectorXd advance(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double dt) {
  Eigen::VectorXd out = q;
  out.head<3>() += dt * v.segment<3>(3);
  const Eigen::Vector3d w = v.head<3>();
  const Eigen::Quaterniond dq(Eigen::AngleAxisd(w.norm() * dt, w.normalized()));
  const Eigen::Quaterniond qb(q(3), q(4), q(5), q(6));
  const Eigen::Quaterniond qn = (dq * qb).normalized();
  out.segment<4>(3) << qn.w(), qn.x(), qn.y(), qn.z();
  out.tail(q.size() - 7) += dt * v.tail(v.size() - 6);
  return out;
}

class RobotModelTest : public ::testing::Test {
 protected:
  RobotModelTest() : model_(loadRobotConfig(defaultRobotConfigPath())) {
    std::mt19937 gen(42);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    q_ = model_.startConfiguration();
    const Eigen::Quaterniond qb = Eigen::Quaterniond(1.0, u(gen), u(gen), u(gen)).normalized();
    q_.segment<4>(3) << qb.w(), qb.x(), qb.y(), qb.z();
    for (int k = 7; k < model_.nq(); ++k) q_(k) += u(gen);
    v_.resize(model_.nv());
    for (int k = 0; k < model_.nv(); ++k) v_(k) = 2.0 * u(gen);
    model_.setState(q_, v_);
  }
  RobotModel model_;
  Eigen::VectorXd q_, v_;
};

TEST_F(RobotModelTest, CoMJacobianMatchesFiniteDifferences) {
  Eigen::Matrix<double, 3, Eigen::Dynamic> j;
  model_.comJacobian(j);
  EXPECT_TRUE((j * v_).isApprox(model_.comVelocity(), 1e-10));
  const double h = 1e-6;
  const Eigen::Vector3d c0 = model_.comPosition();
  model_.setState(advance(q_, v_, h), v_);
  const Eigen::Vector3d cp = model_.comPosition();
  model_.setState(advance(q_, v_, -h), v_);
  const Eigen::Vector3d cm = model_.comPosition();
  EXPECT_LT(((cp - cm) / (2 * h) - j * v_).norm(), 1e-7);
  // Column by column for the joints.
  for (int k = 6; k < model_.nv(); ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(model_.nv());
    e(k) = 1.0;
    model_.setState(advance(q_, e, h), v_);
    const Eigen::Vector3d a = model_.comPosition();
    EXPECT_LT(((a - c0) / h - j.col(k)).norm(), 1e-5) << "column " << k;
  }
}

TEST_F(RobotModelTest, FrameJacobianMatchesFiniteDifferences) {
  const int f = model_.frameIndex("l_sole");
  Eigen::Matrix<double, 6, Eigen::Dynamic> j;
  model_.frameJacobian(f, j);
  const double h = 1e-6;
  const Eigen::Isometry3d x0 = model_.framePose(f);
  model_.setState(advance(q_, v_, h), v_);
  const Eigen::Isometry3d x1 = model_.framePose(f);
  const Eigen::AngleAxisd daa(x1.linear() * x0.linear().transpose());
  const Eigen::Vector3d w = daa.angle() * daa.axis() / h;
  const Eigen::Vector3d lin = (x1.translation() - x0.translation()) / h;
  const Eigen::Matrix<double, 6, 1> jv = j * v_;
  EXPECT_LT((w - jv.head<3>()).norm(), 1e-4);
  EXPECT_LT((lin - jv.tail<3>()).norm(), 1e-4);
}

TEST_F(RobotModelTest, InverseDynamicsIsMassMatrixTimesAccelerationPlusBias) {
  Eigen::MatrixXd m;
  model_.massMatrix(m);
  EXPECT_TRUE(m.isApprox(m.transpose(), 1e-12));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff(), 0.0);
  EXPECT_NEAR(m(3, 3), model_.totalMass(), 1e-9);
  std::mt19937 gen(7);
  std::normal_distribution<double> n;
  Eigen::VectorXd vd(model_.nv());
  for (int k = 0; k < vd.size(); ++k) vd(k) = n(gen);
  Eigen::VectorXd t1, t0;
  model_.inverseDynamics(vd, {}, t1);
  model_.inverseDynamics(Eigen::VectorXd::Zero(model_.nv()), {}, t0);
  EXPECT_LT((t1 - t0 - m * vd).norm(), 1e-9 * (m * vd).norm());
}

TEST(RobotModelStatic, StandingWrenchesBalanceGravity) {
  RobotModel model(loadRobotConfig(defaultRobotConfigPath()));
  model.setState(model.startConfiguration(), Eigen::VectorXd::Zero(model.nv()));
  const double mg = model.totalMass() * 9.81;
  Eigen::VectorXd tau;
  model.inverseDynamics(Eigen::VectorXd::Zero(model.nv()), {}, tau);
  // Hanging free: the base must supply m g upward and the moment of gravity about its origin.
  EXPECT_NEAR(tau(5), mg, 1e-9 * mg);
  EXPECT_NEAR(tau(3), 0.0, 1e-9);
  // Each sole carries half the weight, at the point under the CoM: no residual on the base.
  const Eigen::Vector3d c = model.comPosition();
  std::vector<FrameWrench> w;
  for (const char* s : {"l_sole", "r_sole"}) {
    FrameWrench fw;
    fw.frame = model.frameIndex(s);
    fw.force = Eigen::Vector3d(0, 0, 0.5 * mg);
    const Eigen::Vector3d p = model.framePose(fw.frame).translation();
    const Eigen::Vector3d arm(c.x() - p.x(), c.y() - p.y(), 0.0);
    fw.torque = arm.cross(fw.force);
    w.push_back(fw);
  }
  model.inverseDynamics(Eigen::VectorXd::Zero(model.nv()), w, tau);
  EXPECT_LT(tau.head<6>().norm(), 1e-8 * mg) << tau.head<6>().transpose();
  // Knees must hold the bent posture: non-zero torque of the gravity sign.
  EXPECT_GT(std::abs(tau(6 + model.description().jointIndex("l_knee"))), 5.0);
}

// Independent references for the whole-body CoP: at rest it is under the CoM whatever the
// posture (the contacts carry the weight only); a rigid translation with acceleration a puts it
// where the cart-table model does, c - (c_z - z0) a_xy / (g + a_z).
TEST_F(RobotModelTest, WholeBodyCopAtRestIsUnderTheCoM) {
  model_.setState(q_, Eigen::VectorXd::Zero(model_.nv()));
  const Eigen::Vector3d c = model_.comPosition();
  for (double z0 : {0.0, -0.3, 0.2}) {
    const RobotModel::Cop p = model_.wholeBodyCop(Eigen::VectorXd::Zero(model_.nv()), z0);
    EXPECT_NEAR(p.whole.x(), c.x(), 1e-9);
    EXPECT_NEAR(p.whole.y(), c.y(), 1e-9);
    EXPECT_DOUBLE_EQ(p.whole.z(), z0);
    EXPECT_LT((p.lipm - p.whole).norm(), 1e-9);
  }
}

TEST_F(RobotModelTest, WholeBodyCopOfARigidTranslationIsTheCartTableCop) {
  model_.setState(q_, Eigen::VectorXd::Zero(model_.nv()));
  const Eigen::Vector3d c = model_.comPosition();
  const Eigen::Vector3d a(0.7, -1.3, 0.4);
  Eigen::VectorXd vd = Eigen::VectorXd::Zero(model_.nv());
  vd.segment<3>(3) = a;
  const double z0 = -0.05;
  const RobotModel::Cop p = model_.wholeBodyCop(vd, z0);
  EXPECT_NEAR(p.whole.x(), c.x() - (c.z() - z0) * a.x() / (9.81 + a.z()), 1e-9);
  EXPECT_NEAR(p.whole.y(), c.y() - (c.z() - z0) * a.y() / (9.81 + a.z()), 1e-9);
  // (1) has g where the whole model has g + a_z; without vertical acceleration they agree.
  EXPECT_NEAR(p.lipm.x(), c.x() - (c.z() - z0) * a.x() / 9.81, 1e-9);
  vd(5) = 0.0;
  const RobotModel::Cop flat = model_.wholeBodyCop(vd, z0);
  EXPECT_LT((flat.lipm - flat.whole).norm(), 1e-9);
}

TEST_F(RobotModelTest, WholeBodyCopNeedsAnUpwardForce) {
  model_.setState(q_, Eigen::VectorXd::Zero(model_.nv()));
  Eigen::VectorXd vd = Eigen::VectorXd::Zero(model_.nv());
  vd(5) = -9.81;  // free fall: no contact force at all
  EXPECT_THROW(model_.wholeBodyCop(vd, 0.0), ModelError);
}

}  // namespace
}  // namespace walk::robot
