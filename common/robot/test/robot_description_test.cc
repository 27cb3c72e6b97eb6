#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "common/robot/robot_config.hpp"
#include "common/robot/robot_description.hpp"
#include "common/robot/robot_model.hpp"

namespace walk::robot {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string singleBody(const std::string& inertial) {
  return "<robot name='one'><link name='base'>" + inertial + "</link></robot>";
}

std::string expectError(const std::string& xml) {
  try {
    parseUrdf(xml, "test.urdf");
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError";
  return "";
}

TEST(RobotDescription, Hrp2likeMassJointsAndLimitsMatchTheFile) {
  const RobotConfig c = loadRobotConfig(defaultRobotConfigPath());
  const RobotDescription d = loadUrdfFile(c.urdf_path);
  const std::string text = readText(c.urdf_path);
  // Independent reading of the file: sum every <mass value="...">.
  double mass = 0.0;
  const std::regex mass_re("<mass value=\"([0-9.eE+-]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), mass_re); it != std::sregex_iterator(); ++it)
    mass += std::stod((*it)[1]);
  EXPECT_NEAR(d.totalMass(), mass, 1e-9);
  EXPECT_NEAR(d.totalMass(), 58.0, 1.0);
  EXPECT_EQ(d.numJoints(), 12);
  // Knee limits from the text.
  const std::regex knee_re(
      "<joint name=\"l_knee\"[^]*?<limit lower=\"([^\"]+)\" upper=\"([^\"]+)\" effort=\"([^\"]+)\" "
      "velocity=\"([^\"]+)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, knee_re));
  const JointLimits& k = d.bodies[static_cast<size_t>(d.jointIndex("l_knee")) + 1].limits;
  EXPECT_DOUBLE_EQ(k.lower, std::stod(m[1]));
  EXPECT_DOUBLE_EQ(k.upper, std::stod(m[2]));
  EXPECT_DOUBLE_EQ(k.effort, std::stod(m[3]));
  EXPECT_DOUBLE_EQ(k.velocity, std::stod(m[4]));
  for (int j = 0; j < d.numJoints(); ++j) {
    const JointLimits& l = d.bodies[static_cast<size_t>(j) + 1].limits;
    EXPECT_LT(l.lower, l.upper) << d.bodies[static_cast<size_t>(j) + 1].joint;
    EXPECT_GT(l.effort, 0.0);
    EXPECT_GT(l.velocity, 0.0);
  }
  // Welded links (torso, head, arms, imu, soles) are merged: 1 root + 12 leg bodies.
  EXPECT_EQ(d.bodies.size(), 13u);
  EXPECT_EQ(d.frames.size(), 20u);
}

TEST(RobotDescription, StartPostureCoMAndSoles) {
  const RobotConfig c = loadRobotConfig(defaultRobotConfigPath());
  RobotModel model(c);
  const Eigen::VectorXd q = model.startConfiguration();
  model.setState(q, Eigen::VectorXd::Zero(model.nv()));
  const Eigen::Vector3d com = model.comPosition();
  EXPECT_NEAR(com.z(), 0.80, 0.005);
  EXPECT_NEAR(com.x(), 0.0, 0.01);
  EXPECT_NEAR(com.y(), 0.0, 1e-9);
  for (const FootConfig* f : {&c.left, &c.right}) {
    const double side = f == &c.left ? 1.0 : -1.0;
    const Eigen::Isometry3d sole = model.framePose(model.frameIndex(f->sole_frame));
    EXPECT_NEAR(sole.translation().y(), side * 0.10, 1e-9);
    EXPECT_NEAR(sole.translation().z(), 0.0, 1e-9);
    EXPECT_NEAR(sole.translation().x(), 0.0, 1e-9);
    EXPECT_TRUE(sole.linear().isIdentity(1e-9));
    const CollisionBox& box = model.description().collisionBox(f->link);
    EXPECT_NEAR(box.size.x(), 0.24, 1e-12);
    EXPECT_NEAR(box.size.y(), 0.14, 1e-12);
    // The box's bottom face lies on the sole frame, centred on it.
    const FrameDescription& sf = model.description().frames[static_cast<size_t>(model.frameIndex(f->sole_frame))];
    ASSERT_EQ(sf.body, box.body);
    const Eigen::Vector3d bottom = box.body_to_box * Eigen::Vector3d(0, 0, -0.5 * box.size.z());
    EXPECT_TRUE(bottom.isApprox(sf.body_to_frame.translation(), 1e-12));
    // The ankle is 0.105 m above the sole.
    const Eigen::Isometry3d ankle = model.framePose(model.frameIndex(f->ankle_frame));
    EXPECT_NEAR(ankle.translation().z(), 0.105, 1e-9);
  }
}

TEST(RobotDescription, WeldedLinksMergeMassAndFrames) {
  const std::string xml = R"(<robot name='two'>
    <link name='a'><inertial><origin xyz='0 0 0'/><mass value='2'/>
      <inertia ixx='0.1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial></link>
    <link name='b'><inertial><origin xyz='0 0 0'/><mass value='1'/>
      <inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>
    <link name='tip'/>
    <joint name='w' type='fixed'><parent link='a'/><child link='b'/><origin xyz='0 0 0.3'/></joint>
    <joint name='w2' type='fixed'><parent link='b'/><child link='tip'/><origin xyz='0.1 0 0'/></joint>
    </robot>)";
  const RobotDescription d = parseUrdf(xml, "two.urdf");
  ASSERT_EQ(d.bodies.size(), 1u);
  EXPECT_DOUBLE_EQ(d.bodies[0].mass, 3.0);
  EXPECT_NEAR(d.bodies[0].com.z(), 0.1, 1e-12);
  // Parallel axis by hand: about the merged CoM at z = 0.1.
  EXPECT_NEAR(d.bodies[0].inertia_com(0, 0), 0.1 + 2 * 0.01 + 0.01 + 1 * 0.04, 1e-12);
  EXPECT_NEAR(d.bodies[0].inertia_com(2, 2), 0.11, 1e-12);
  const FrameDescription& tip = d.frames[static_cast<size_t>(d.frameIndex("tip"))];
  EXPECT_TRUE(tip.body_to_frame.translation().isApprox(Eigen::Vector3d(0.1, 0, 0.3)));
}

TEST(RobotDescription, OffsetRotatedInertiaIsReexpressedAboutTheBodyOrigin) {
  // One body: mass 3 kg, CoM at c, principal inertia diag(0.02, 0.05, 0.06) in a frame rotated
  // by rpy (0.3, -0.5, 0.7) (URDF: R = Rz(y) Ry(p) Rx(r)).
  const std::string xml = singleBody(
      "<inertial><origin xyz='0.1 -0.2 0.3' rpy='0.3 -0.5 0.7'/><mass value='3'/>"
      "<inertia ixx='0.02' ixy='0' ixz='0' iyy='0.05' iyz='0' izz='0.06'/></inertial>");
  RobotModel model(parseUrdf(xml, "one.urdf"));
  Eigen::MatrixXd mm;
  model.massMatrix(mm);  // base at the origin, identity orientation
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Vector3d c(0.1, -0.2, 0.3);
  const double m = 3.0;
  const Eigen::Matrix3d i_com = r * Eigen::Vector3d(0.02, 0.05, 0.06).asDiagonal() * r.transpose();
  const Eigen::Matrix3d i_origin = i_com + m * (c.dot(c) * Eigen::Matrix3d::Identity() - c * c.transpose());
  Eigen::Matrix3d cx;
  cx << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  // Spatial inertia for u = [w; v_origin]: [[I_o, m [c]x], [-m [c]x, m 1]].
  EXPECT_TRUE((mm.block<3, 3>(0, 0).isApprox(i_origin, 1e-12))) << mm.block<3, 3>(0, 0) << "\n" << i_origin;
  EXPECT_TRUE((mm.block<3, 3>(0, 3).isApprox(m * cx, 1e-12))) << mm.block<3, 3>(0, 3);
  EXPECT_TRUE((mm.block<3, 3>(3, 3).isApprox(m * Eigen::Matrix3d::Identity(), 1e-12)));
  EXPECT_TRUE(model.comPosition().isApprox(c, 1e-12));
}

TEST(RobotDescription, ErrorsNameTheFileOrLink) {
  try {
    loadUrdfFile("/nonexistent/robot.urdf");
    ADD_FAILURE();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
  EXPECT_NE(expectError("<robot name='x'><link name='a'></robot").find("parse error"),
            std::string::npos);
  const std::string neg = expectError(singleBody(
      "<inertial><mass value='-1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial>"));
  EXPECT_NE(neg.find("'base'"), std::string::npos) << neg;
  EXPECT_NE(neg.find("-1"), std::string::npos) << neg;
  const std::string tri = expectError(
      "<robot name='t'><link name='root'><inertial><mass value='1'/>"
      "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>"
      "<link name='bad_shin'><inertial><mass value='1'/>"
      "<inertia ixx='0.1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.5'/></inertial></link>"
      "<joint name='j' type='revolute'><parent link='root'/><child link='bad_shin'/>"
      "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>");
  EXPECT_NE(tri.find("'bad_shin'"), std::string::npos) << tri;
  EXPECT_NE(tri.find("triangle"), std::string::npos) << tri;
  const std::string massless = expectError(
      "<robot name='t'><link name='root'><inertial><mass value='1'/>"
      "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>"
      "<link name='ghost'/>"
      "<joint name='j' type='revolute'><parent link='root'/><child link='ghost'/>"
      "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>");
  EXPECT_NE(massless.find("'ghost'"), std::string::npos) << massless;
}

}  // namespace
}  // namespace walk::robot
