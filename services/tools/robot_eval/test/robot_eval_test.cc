// The robot's verdict (walk-robot-eval, every robot test and the push sweep rely on it) on
// synthetic recordings written with the project's MCAP writer: the robot stands in its start
// posture (ground truth and encoders of every tick), and each test changes one thing a real run
// could get wrong.
//
// Independent geometry, from the URDF (sim/models/hrp2like.urdf): each sole is the bottom face of
// a 0.24 m x 0.14 m collision box centred under its sole frame; in the start posture the legs
// bend symmetrically in pitch only, the hips are at y = +-0.1 m, so the soles are centred at
// (0, +-0.1): both soles span x in [-0.12, 0.12] and y in [-0.17, 0.17]; the left one alone
// y in [0.03, 0.17], the right one y in [-0.17, -0.03]. The edge tolerance is 0.5 mm, the impact
// window a perturbation's time to time + duration + 0.05 s.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"
#include "common/mcap/mcap.hpp"
#include "services/tools/robot_eval/robot_eval.hpp"
#include "common/robot/robot_config.hpp"
#include "common/robot/robot_model.hpp"

namespace walk::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kG = 9.81;
constexpr double kFootMass = 1.3;  // [kg] the foot body below each ankle sensor (URDF l_foot, r_foot)

msg::Vec3 vec(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

// One tick of the synthetic run, before it is written; tests edit it.
struct Tick {
  msg::GroundTruth truth;
  msg::PlantState state;
  bool left_down = true, right_down = true;  // a foot's ankle sensor carries weight
  int stance = 2;                            // estimator/com_state's (Recording::com_state)
};

struct Recording {
  int ticks = 1001;  // 1 s at 1 kHz
  /// Footsteps in place (left then right) unless a test moves a target.
  msg::Vec3 left_target = vec(0, 0.1, 0), right_target = vec(0, -0.1, 0);
  std::vector<msg::Perturbation> pushes;
  std::function<void(int, Tick&)> edit;
  bool close = true;  ///< false: cut the file inside a message at `cut_fraction` of its bytes
  double cut_fraction = 0.5;
  bool com_state = false;  ///< also write estimator/com_state with each tick's stance
};

class RobotEvalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto cfg = robot::loadRobotConfig(robot::defaultRobotConfigPath());
    robot::RobotModel model(cfg);
    q_ = model.startConfiguration();
    weight_ = model.totalMass() * kG;
    joint_names_ = model.jointNames();
    // The test's geometry (header comment) is the model's start posture.
    model.setState(q_, Eigen::VectorXd::Zero(model.nv()));
    const Eigen::Vector3d l = model.framePose(model.frameIndex(cfg.left.sole_frame)).translation();
    const Eigen::Vector3d r = model.framePose(model.frameIndex(cfg.right.sole_frame)).translation();
    ASSERT_LT((l - Eigen::Vector3d(0, 0.1, 0)).norm(), 1e-9) << l.transpose();
    ASSERT_LT((r - Eigen::Vector3d(0, -0.1, 0)).norm(), 1e-9) << r.transpose();
    dir_ = fs::path(::testing::TempDir()) / ("robot_eval_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const Recording& rec) {
    const std::string path = (dir_ / (name + ".mcap")).string();
    mcap::McapWriter w;
    mcap::WriterOptions o;
    o.sync = false;
    w.open(path, o);
    const auto ch_truth = w.addChannel(0, dds::topics::kGroundTruth, "cdr");
    const auto ch_state = w.addChannel(0, dds::topics::kPlantState, "cdr");
    const auto ch_plan = w.addChannel(0, dds::topics::kFootstepPlan, "cdr");
    const auto ch_push = w.addChannel(0, dds::topics::kPerturbation, "cdr");
    const auto ch_est = w.addChannel(0, dds::topics::kComState, "cdr");
    std::uint32_t seq = 0;
    const auto put = [&](std::uint16_t ch, const std::vector<std::uint8_t>& b, int tick) {
      ASSERT_FALSE(b.empty());
      const std::uint64_t t = 1'000'000ull * static_cast<std::uint64_t>(tick);
      w.write(ch, seq++, t, t, b.data(), b.size());
    };
    put(ch_plan, dds::encodeCdr(footstepPlan(rec)), 0);
    for (const auto& p : rec.pushes) put(ch_push, dds::encodeCdr(p), 0);
    for (int k = 0; k < rec.ticks; ++k) {
      Tick t = standing(k);
      if (rec.edit) rec.edit(k, t);
      // A foot off the ground: its sensor carries the foot's own weight, hanging (fz = 0 once the
      // evaluation adds the foot's weight back); a foot down carries half of the rest.
      const double down = 0.5 * weight_ - kFootMass * kG, up = -kFootMass * kG;
      t.state.ankle_left().force().z(t.left_down ? down : up);
      t.state.ankle_right().force().z(t.right_down ? down : up);
      // Ground truth's per-sole normal force: the same split.
      t.truth.normal_force_left(t.left_down ? 0.5 * weight_ : 0.0);
      t.truth.normal_force_right(t.right_down ? 0.5 * weight_ : 0.0);
      put(ch_truth, dds::encodeCdr(t.truth), k);
      put(ch_state, dds::encodeCdr(t.state), k);
      if (rec.com_state) {
        msg::ComState c;
        c.tick(static_cast<std::uint64_t>(k));
        c.time(0.001 * k);
        c.com_position(vec(0, 0, 0.8));
        c.stance(t.stance);
        put(ch_est, dds::encodeCdr(c), k);
      }
    }
    if (rec.close) {
      w.close();
      return path;
    }
    w.flush();
    const auto size = static_cast<std::uintmax_t>(static_cast<double>(w.bytesWritten()) * rec.cut_fraction);
    w.close();
    fs::resize_file(path, size);
    return path;
  }

  Tick standing(int k) const {
    Tick t;
    const double time = 0.001 * k;
    t.truth.tick(static_cast<std::uint64_t>(k));
    t.truth.time(time);
    t.truth.base_position(vec(q_(0), q_(1), q_(2)));
    msg::Quat o;
    o.w(q_(3));
    o.x(q_(4));
    o.y(q_(5));
    o.z(q_(6));
    t.truth.base_orientation(o);
    t.truth.com_position(vec(0, 0, 0.8));
    t.truth.com_velocity(vec(0, 0, 0));
    t.truth.cop(vec(0, 0, 0));
    t.truth.normal_force(weight_);
    t.truth.fall(false);
    t.truth.trunk_tilt(0);
    t.state.tick(static_cast<std::uint64_t>(k));
    t.state.time(time);
    t.state.joint_names(joint_names_);
    std::vector<double> joints(q_.data() + 7, q_.data() + q_.size());
    t.state.q(joints);
    t.state.qd(std::vector<double>(joints.size(), 0.0));
    return t;
  }

  // Double support, a left step (0.2-0.4 s), double support, a right step (0.5-0.7 s), double
  // support to the end; bounds are the feet (what walk-planner sends).
  static msg::FootstepPlan footstepPlan(const Recording& rec) {
    msg::FootstepPlan p;
    p.plan_id(1);
    p.foot_length(0.24);
    p.foot_width(0.14);
    p.initial_left(vec(0, 0.1, 0));
    p.initial_right(vec(0, -0.1, 0));
    const auto step = [](int side, const msg::Vec3& at, double lift, double touch) {
      msg::Footstep f;
      f.side(side);
      f.position(at);
      f.liftoff_time(lift);
      f.touchdown_time(touch);
      return f;
    };
    p.footsteps({step(msg::SIDE_LEFT, rec.left_target, 0.2, 0.4), step(msg::SIDE_RIGHT, rec.right_target, 0.5, 0.7)});
    const auto phase = [](double a, double b, int stance, double y0, double y1) {
      msg::SupportPhase s;
      s.t_start(a);
      s.t_end(b);
      s.stance(stance);
      s.x_min(-0.12);
      s.x_max(0.12);
      s.y_min(y0);
      s.y_max(y1);
      return s;
    };
    p.phases({phase(0, 0.2, 2, -0.17, 0.17), phase(0.2, 0.4, 1, -0.17, -0.03), phase(0.4, 0.5, 2, -0.17, 0.17),
              phase(0.5, 0.7, 0, 0.03, 0.17), phase(0.7, 100, 2, -0.17, 0.17)});
    return p;
  }

  static msg::Perturbation push(double time, double duration) {
    msg::Perturbation p;
    p.id(1);
    p.time(time);
    p.duration(duration);
    p.body("trunk");
    p.model("impulse");
    p.direction(vec(0, 1, 0));
    return p;
  }

  Eigen::VectorXd q_;
  double weight_ = 0;
  std::vector<std::string> joint_names_;
  fs::path dir_;
};

TEST_F(RobotEvalTest, StandingWithTheCopInsideTheSolesSurvives) {
  const auto e = evaluateRobotRecording(write("standing", Recording{}));
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.reason, "");
  EXPECT_FALSE(e.truncated);
  EXPECT_EQ(e.ticks.size(), 1001u);
  // The CoP at the origin: 0.12 m from the front and back edges, 0.17 m from the sides.
  EXPECT_NEAR(e.min_support_margin, 0.12, 1e-9);
  EXPECT_EQ(e.ticks_outside_support, 0u);
  EXPECT_EQ(e.steps_planned, 2);
  EXPECT_EQ(e.steps_done, 2);
  for (const auto& t : e.ticks) ASSERT_EQ(t.feet_in_contact, 2) << t.t;
}

TEST_F(RobotEvalTest, CopOneMillimetreOutsideTheHullFailsWithTheReason) {
  // The CoP 1 mm beyond the left sole's outer side (y = 0.17) for 10 ticks.
  Recording rec;
  rec.edit = [](int k, Tick& t) {
    if (k >= 300 && k < 310) t.truth.cop().y(0.171);
  };
  const auto e = evaluateRobotRecording(write("outside-1mm", rec));
  EXPECT_FALSE(e.survived);
  EXPECT_EQ(e.ticks_outside_support, 10u);
  EXPECT_NEAR(e.min_support_margin, -0.001, 1e-9);
  EXPECT_NE(e.reason.find("CoP outside the true support on 10 ticks (by up to 0.001 m)"), std::string::npos)
      << e.reason;
  // Within the edge tolerance (0.4 mm outside: the foot rolling on its edge) it survives.
  rec.edit = [](int k, Tick& t) {
    if (k >= 300 && k < 310) t.truth.cop().y(0.1704);
  };
  const auto edge = evaluateRobotRecording(write("outside-0.4mm", rec));
  EXPECT_TRUE(edge.survived) << edge.reason;
  EXPECT_NEAR(edge.min_support_margin, -0.0004, 1e-9);
  // Behind the heel (x = -0.121), inside laterally: the hull is two-dimensional.
  rec.edit = [](int k, Tick& t) {
    if (k == 800) t.truth.cop().x(-0.121);
  };
  const auto heel = evaluateRobotRecording(write("behind-heel", rec));
  EXPECT_FALSE(heel.survived);
  EXPECT_EQ(heel.ticks_outside_support, 1u);
  EXPECT_NEAR(heel.min_support_margin, -0.001, 1e-9);
}

TEST_F(RobotEvalTest, FootLiftedEarlyShrinksTheSupportUnderTheCop) {
  // The plan has double support until 0.2 s; the left foot leaves the ground at 0.15 s while the
  // CoP stays between the feet: 3 cm outside the right sole (its inner edge is y = -0.03).
  Recording rec;
  rec.edit = [](int k, Tick& t) {
    if (k >= 150 && k < 200) t.left_down = false;
  };
  const auto e = evaluateRobotRecording(write("lifted-early", rec));
  EXPECT_FALSE(e.survived);
  EXPECT_EQ(e.ticks_outside_support, 50u);
  EXPECT_NEAR(e.min_support_margin, -0.03, 1e-9);
  EXPECT_NE(e.reason.find("CoP outside the true support on 50 ticks (by up to 0.03 m)"), std::string::npos)
      << e.reason;
  EXPECT_EQ(e.ticks[170].feet_in_contact, 1);
  // The same lift with the CoP over the right sole's centre: 0.07 m inside, survives.
  rec.edit = [](int k, Tick& t) {
    if (k >= 150 && k < 200) {
      t.left_down = false;
      t.truth.cop().y(-0.1);
    }
  };
  const auto ok = evaluateRobotRecording(write("lifted-over-stance", rec));
  EXPECT_TRUE(ok.survived) << ok.reason;
  EXPECT_NEAR(ok.min_support_margin, 0.07, 1e-9);
}

TEST_F(RobotEvalTest, FallFlagTiltAndLowCoMEachFail) {
  Recording rec;
  rec.edit = [](int k, Tick& t) { t.truth.fall(k == 900); };
  const auto fall = evaluateRobotRecording(write("fall", rec));
  EXPECT_FALSE(fall.survived);
  EXPECT_TRUE(fall.fell);
  EXPECT_EQ(fall.reason, "fall flag raised");
  rec.edit = [](int k, Tick& t) {
    if (k == 900) t.truth.trunk_tilt(20.5 * M_PI / 180);
  };
  const auto tilt = evaluateRobotRecording(write("tilt", rec));
  EXPECT_FALSE(tilt.survived);
  EXPECT_FALSE(tilt.fell);
  EXPECT_NEAR(tilt.max_tilt_deg, 20.5, 1e-9);
  EXPECT_EQ(tilt.reason.rfind("trunk tilt 20.5 deg >= 20", 0), 0u) << tilt.reason;
  rec.edit = [](int k, Tick& t) {
    if (k == 900) t.truth.com_position().z(0.59);
  };
  const auto low = evaluateRobotRecording(write("low", rec));
  EXPECT_FALSE(low.survived);
  EXPECT_EQ(low.reason.rfind("CoM height 0.59 m <= 0.6", 0), 0u) << low.reason;
}

TEST_F(RobotEvalTest, MissingStepFailsUnlessTheWalkWasCutShortAndEndsAtRest) {
  // The right foot's step was planned 0.2 m forward but the foot never moved (3 cm is the limit).
  Recording rec;
  rec.right_target = vec(0.2, -0.1, 0);
  const auto e = evaluateRobotRecording(write("missing-step", rec));
  EXPECT_FALSE(e.survived);
  EXPECT_EQ(e.steps_planned, 2);
  EXPECT_EQ(e.steps_done, 1);
  EXPECT_EQ(e.reason, "1 of 2 steps done");
  // A target 2.9 cm away counts as reached.
  rec.right_target = vec(0.029, -0.1, 0);
  EXPECT_TRUE(evaluateRobotRecording(write("near-step", rec)).survived);
  // Cut short on purpose (the MPC died): the steps are not required, being at rest is.
  rec.right_target = vec(0.2, -0.1, 0);
  const auto cut = evaluateRobotRecording(write("cut-short", rec), "", 0.05, 0.05, 5e-4, true);
  EXPECT_TRUE(cut.survived) << cut.reason;
  rec.edit = [](int k, Tick& t) {
    if (k == 1000) t.truth.com_velocity(vec(0.06, 0.08, 0));
  };
  const auto moving = evaluateRobotRecording(write("cut-short-moving", rec), "", 0.05, 0.05, 5e-4, true);
  EXPECT_FALSE(moving.survived);
  EXPECT_NEAR(moving.final_com_speed, 0.1, 1e-12);
  EXPECT_EQ(moving.reason.rfind("not at rest at the end (CoM speed 0.1 m/s)", 0), 0u) << moving.reason;
}

TEST_F(RobotEvalTest, CopOutsideOnlyInsideTheImpactWindowSurvives) {
  // A push at 0.5 s lasting 10 ms: the window is [0.5, 0.56] s. The CoP 2 cm beyond the left
  // sole inside it is the impact, not a verdict.
  Recording rec;
  rec.pushes = {push(0.5, 0.01)};
  rec.edit = [](int k, Tick& t) {
    if (k >= 500 && k <= 555) t.truth.cop().y(0.19);
  };
  const auto e = evaluateRobotRecording(write("in-window", rec));
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.ticks_outside_support, 0u);
  EXPECT_NEAR(e.min_support_margin, 0.12, 1e-9);
  EXPECT_TRUE(e.ticks[530].in_impact);
  EXPECT_FALSE(e.ticks[570].in_impact);
  // The same excursion 10 ms after the window fails.
  rec.edit = [](int k, Tick& t) {
    if (k >= 570 && k < 575) t.truth.cop().y(0.19);
  };
  const auto after = evaluateRobotRecording(write("after-window", rec));
  EXPECT_FALSE(after.survived);
  EXPECT_EQ(after.ticks_outside_support, 5u);
  EXPECT_NEAR(after.min_support_margin, -0.02, 1e-9);
  // A wider window (walk-robot-eval --impact-window 0.1) covers it.
  EXPECT_TRUE(evaluateRobotRecording(write("after-window", rec), "", 0.1).survived);
}

TEST_F(RobotEvalTest, TruncatedFileGetsADefinedVerdictAndGarbageAClearError) {
  // A killed recorder: the file ends inside a message, half way through the run. What is there
  // is evaluated (and looks like standing), but the run was not seen to its end: no survival.
  Recording rec;
  rec.close = false;
  const auto e = evaluateRobotRecording(write("truncated", rec));
  EXPECT_TRUE(e.truncated);
  EXPECT_FALSE(e.survived);
  EXPECT_GT(e.ticks.size(), 100u);
  EXPECT_LT(e.ticks.size(), 1001u);
  // The reason names the truncated file (a run may have several) and where it ends.
  EXPECT_EQ(e.reason.rfind("recording truncated (" + (dir_ / "truncated.mcap").string() + ": file ends inside a", 0), 0u)
      << e.reason;
  EXPECT_NE(e.reason.find("judged up to t = "), std::string::npos) << e.reason;
  EXPECT_NE(e.toJson().find("\"truncated\":true"), std::string::npos);
  // Not MCAP at all: an error that names the file.
  const std::string junk = (dir_ / "junk.mcap").string();
  {
    std::ofstream f(junk);
    f << "not a recording\n";
  }
  try {
    evaluateRobotRecording(junk);
    FAIL() << "no error for " << junk;
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(junk + ": not a readable MCAP recording"), std::string::npos) << err.what();
  }
  // Cut inside the first records: no ground truth left.
  rec.cut_fraction = 0.0005;
  try {
    evaluateRobotRecording(write("cut-early", rec));
    FAIL() << "no error for a recording without ground truth";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("no plant/ground_truth samples"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace walk::sim

namespace walk::sim {
namespace {

// Touchdowns: the left foot is off the ground (ground truth) from 0.2 to 0.4 s and the estimator
// sees it land 3 ms late; the right foot is off from 0.5 to 0.7 s and the estimator never sees it
// land (its stance stays "left").
TEST_F(RobotEvalTest, TouchdownDetectionDelaysAndMissedTouchdowns) {
  Recording rec;
  rec.com_state = true;
  rec.edit = [](int k, Tick& t) {
    t.left_down = !(k >= 200 && k < 400);
    t.right_down = !(k >= 500 && k < 700);
    const bool left_seen = !(k >= 201 && k < 403), right_seen = k < 501;
    t.stance = left_seen && right_seen ? 2 : left_seen ? 0 : 1;
  };
  const auto e = evaluateRobotRecording(write("touchdowns", rec));
  ASSERT_EQ(e.touchdowns.size(), 2u);
  const auto& l = e.touchdowns[0].foot == 0 ? e.touchdowns[0] : e.touchdowns[1];
  const auto& r = e.touchdowns[0].foot == 0 ? e.touchdowns[1] : e.touchdowns[0];
  EXPECT_NEAR(l.truth, 0.400, 1e-9);
  EXPECT_NEAR(l.detected, 0.403, 1e-9);
  EXPECT_NEAR(l.delay, 0.003, 1e-9);
  EXPECT_NEAR(r.truth, 0.700, 1e-9);
  EXPECT_LT(r.detected, 0.0);
  EXPECT_EQ(e.touchdowns_missed, 1);
  EXPECT_NEAR(e.max_touchdown_delay, 0.003, 1e-9);
  EXPECT_NE(e.toJson().find("\"touchdowns_missed\":1"), std::string::npos) << e.toJson();
}

}  // namespace
}  // namespace walk::sim
