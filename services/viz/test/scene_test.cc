// SceneBuilder against references that do not use it: the URDF text itself, the canonical feet of
// DESIGN.md, the definition of a convex hull, and the timing of a plan written by hand.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "common/robot/robot_config.hpp"
#include "common/robot/robot_model.hpp"
#include "services/viz/scene.hpp"

namespace walk::viz {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

TEST(ConvexHull, IsConvexCounterClockwiseAndContainsEveryPoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::Vector2d> pts(3 + trial);
    for (auto& p : pts) p = Eigen::Vector2d(u(rng), u(rng));
    const auto h = convexHull(pts);
    ASSERT_GE(h.size(), 3u);
    for (std::size_t i = 0; i < h.size(); ++i) {
      const auto& a = h[i];
      const auto& b = h[(i + 1) % h.size()];
      EXPECT_GT(cross(a, b, h[(i + 2) % h.size()]), 0.0) << "not strictly convex at vertex " << i;
      for (const auto& p : pts) EXPECT_GE(cross(a, b, p), -1e-12) << "a point lies outside edge " << i;
      bool is_input = false;
      for (const auto& p : pts) is_input = is_input || (p - a).norm() == 0.0;
      EXPECT_TRUE(is_input);
    }
  }
}

msg::Vec3 v3(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

TEST(PlannedSoles, FollowTheStepsOfAHandWrittenPlan) {
  msg::FootstepPlan p;
  p.foot_length(0.24);
  p.foot_width(0.14);
  p.initial_left(v3(0, 0.1, 0));
  p.initial_right(v3(0, -0.1, 0));
  msg::Footstep f;
  f.side(msg::SIDE_LEFT);
  f.position(v3(0.2, 0.1, 0));
  f.liftoff_time(2.5);
  f.touchdown_time(3.2);
  p.footsteps().push_back(f);
  auto s = plannedSoles(p, 2.0);
  EXPECT_TRUE(s[0].contact && s[1].contact);
  EXPECT_DOUBLE_EQ(s[0].centre.x(), 0.0);
  s = plannedSoles(p, 3.0);
  EXPECT_FALSE(s[0].contact);
  EXPECT_TRUE(s[1].contact);
  s = plannedSoles(p, 3.3);
  EXPECT_TRUE(s[0].contact);
  EXPECT_DOUBLE_EQ(s[0].centre.x(), 0.2);
  EXPECT_DOUBLE_EQ(s[1].centre.y(), -0.1);
}

struct Standing {
  robot::RobotConfig config = robot::loadRobotConfig(robot::defaultRobotConfigPath());
  SceneInputs in;
  Standing() {
    robot::RobotModel m(config);
    const Eigen::VectorXd q = m.startConfiguration();
    msg::GroundTruth g;
    g.tick(2500);
    g.time(2.5);
    g.base_position(v3(q(0), q(1), q(2)));
    g.base_orientation().w(q(3));
    g.base_orientation().x(q(4));
    g.base_orientation().y(q(5));
    g.base_orientation().z(q(6));
    Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv());
    m.setState(q, v);
    const Eigen::Vector3d c = m.comPosition();
    g.com_position(v3(c.x(), c.y(), c.z()));
    in.truth = g;
    msg::PlantState s;
    s.tick(2500);
    s.joint_names(m.jointNames());
    for (int j = 0; j < m.numJoints(); ++j) s.q().push_back(q(7 + j));
    in.state = s;
  }
};

const foxglove::SceneEntity& find(const foxglove::SceneUpdate& u, const std::string& id) {
  for (const auto& e : u.entities())
    if (e.id() == id) return e;
  throw std::runtime_error("no entity " + id);
}

TEST(SceneBuilder, StandingRobotHasEveryVisualBoxAndBothFeetAsSupport) {
  Standing st;
  SceneBuilder b(SceneSettings{}, st.config);
  const auto u = b.scene(st.in, toTime(1.0));
  // One cube per <visual> box of the URDF text (links without a visual fall back to collision).
  std::ifstream f(st.config.urdf_path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const std::regex visual("<visual>[\\s\\S]*?</visual>");
  std::size_t boxes = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), visual); it != std::sregex_iterator(); ++it)
    if (it->str().find("<box") != std::string::npos) ++boxes;
  ASSERT_GT(boxes, 10u);
  const auto& robot = find(u, "robot");
  EXPECT_EQ(robot.cubes().size(), boxes);
  // Every link is above the ground, the lowest cube faces touch it (soles at z = 0).
  double lowest = 1e9;
  for (const auto& c : robot.cubes()) {
    const auto& o = c.pose().orientation();
    const Eigen::Matrix3d r = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()).toRotationMatrix();
    const Eigen::Vector3d half(0.5 * c.size().x(), 0.5 * c.size().y(), 0.5 * c.size().z());
    const double extent = (r.cwiseAbs() * half).z();
    lowest = std::min(lowest, c.pose().position().z() - extent);
  }
  EXPECT_NEAR(lowest, 0.0, 1e-6);
  // Both soles in contact; DESIGN.md's feet: 0.24 x 0.14 m centred at y = +-0.10 m, so the
  // support polygon is the 0.24 x 0.34 m rectangle around them.
  const auto soles = b.soles(st.in);
  ASSERT_EQ(soles.size(), 2u);
  EXPECT_TRUE(soles[0].contact && soles[1].contact);
  EXPECT_NEAR(soles[0].centre.y(), 0.10, 1e-3);
  EXPECT_NEAR(soles[1].centre.y(), -0.10, 1e-3);
  const auto& support = find(u, "support_polygon");
  ASSERT_EQ(support.triangles().size(), 1u);
  double area = 0.0;
  const auto& pts = support.triangles()[0].points();
  for (std::size_t i = 0; i + 2 < pts.size(); i += 3) {
    const Eigen::Vector2d a(pts[i].x(), pts[i].y()), bb(pts[i + 1].x(), pts[i + 1].y()), c(pts[i + 2].x(), pts[i + 2].y());
    area += 0.5 * cross(a, bb, c);
  }
  EXPECT_NEAR(area, 0.24 * 0.34, 1e-3);
  // The CoM and its ground projection.
  const auto& com = find(u, "com");
  ASSERT_GE(com.spheres().size(), 2u);
  EXPECT_NEAR(com.spheres()[0].pose().position().z(), 0.80, 0.01);
  EXPECT_NEAR(com.spheres()[1].pose().position().z(), 0.0, 0.01);
  EXPECT_DOUBLE_EQ(com.spheres()[1].pose().position().x(), com.spheres()[0].pose().position().x());
  // The same entities every time, so a viewer replaces each in place.
  std::vector<std::string> ids;
  for (const auto& e : u.entities()) ids.push_back(e.id());
  EXPECT_EQ(ids, (std::vector<std::string>{"robot", "soles", "support_polygon", "com", "cop", "cop_limits",
                                           "footsteps", "push", "status"}));
}

TEST(SceneBuilder, PushArrowEndsAtTheTrunkAndLastsTheImpact) {
  Standing st;
  SceneSettings settings;
  SceneBuilder b(settings, st.config);
  msg::Perturbation p;
  p.body("trunk");
  p.point(v3(0, 0, 0));
  p.direction(v3(0, 1, 0));
  p.impulse(3.6);
  p.duration(0.03);
  st.in.push = p;
  st.in.push_time = 2.49;
  auto arrows = find(b.scene(st.in, toTime(0)), "push").arrows();
  ASSERT_EQ(arrows.size(), 1u);
  const auto& a = arrows[0];
  const double len = a.shaft_length() + a.head_length();
  EXPECT_NEAR(len, 0.05 * 3.6, 1e-12);
  const auto& o = a.pose().orientation();
  const Eigen::Vector3d dir = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(dir.y(), 1.0, 1e-12);
  const Eigen::Vector3d tip = Eigen::Vector3d(a.pose().position().x(), a.pose().position().y(), a.pose().position().z()) +
                              len * dir;
  robot::RobotModel m(st.config);
  const Eigen::VectorXd q = m.startConfiguration();
  m.setState(q, Eigen::VectorXd::Zero(m.nv()));
  const Eigen::Vector3d trunk = m.framePose(m.frameIndex(st.config.trunk_frame)).translation();
  EXPECT_NEAR((tip - trunk).norm(), 0.0, 1e-9);
  st.in.truth->time(2.49 + 0.031);
  EXPECT_TRUE(find(b.scene(st.in, toTime(0)), "push").arrows().empty());
  st.in.truth->time(2.48);
  EXPECT_TRUE(find(b.scene(st.in, toTime(0)), "push").arrows().empty());
}

}  // namespace
}  // namespace walk::viz
