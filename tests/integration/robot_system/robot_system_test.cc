// The distributed system on the Simbody robot, end to end: every process from deploy/ over DDS
// (walk-plant, walk-wbc, walk-estimator, walk-mpc, walk-planner, walk-recorder), checked through
// the recording against ground truth (walk-robot-eval's evaluation).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <csignal>
#include <fstream>
#include <map>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "tests/integration/common/harness.hpp"
#include "tests/support/test_domain.hpp"
#include "tests/integration/common/push_limits.hpp"
#include "tests/integration/robot_system/com_trajectory.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"
#include "common/mcap/mcap.hpp"
#include "services/tools/robot_eval/robot_eval.hpp"

namespace fs = std::filesystem;
using walk::testing::run;

namespace {

const std::string kSrc = WALK_SOURCE_DIR;

std::string outDir(const std::string& name) {
  const auto d = fs::path(WALK_TEST_OUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

// Runs deploy/scenarios/`scenario` through deploy/launch.sh into `out`, `args` after (hard timeout;
// launch.sh stops what it started). Without walk-viz (--viz off): it only draws the walk, and its
// reader of every state stream cost a lockstep walk 12% of its CPU time (README, "Speed"); the
// Foxglove and viz tests run it.
walk::testing::RunResult launch(const std::string& scenario, const std::string& out,
                                const std::vector<std::string>& args = {}) {
  std::vector<std::string> argv{kSrc + "/deploy/launch.sh", kSrc + "/deploy/scenarios/" + scenario, "--out", out,
                                "--viz", "off"};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, 240, out + "/launch.txt");
}

class RobotScheme : public ::testing::TestWithParam<std::string> {};

TEST_P(RobotScheme, CanonicalWalkSurvivesOnTheRobot) {
  const std::string scheme = GetParam();
  const std::string out = outDir("robot-canonical-" + scheme);
  const auto r = launch("robot-canonical-" + scheme + ".yaml", out);
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.output.find("killed by signal"), std::string::npos) << r.output;
  for (const char* p : {"walk-recorder", "walk-planner", "walk-estimator", "walk-mpc", "walk-wbc", "walk-plant"})
    EXPECT_NE(r.output.find(std::string(p) + " "), std::string::npos) << p;
  ASSERT_TRUE(fs::exists(out + "/run.mcap")) << r.output;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  std::printf("[%s] survived %d steps %d/%d, min CoP margin in the true support %.4f m, Fig. 2: max |CoP - LIPM CoP| "
              "%.4f m at t = %.3f s (RMS %.4f m)\n",
              scheme.c_str(), e.survived, e.steps_done, e.steps_planned, e.min_support_margin, e.max_cop_vs_lipm,
              e.max_cop_vs_lipm_time, e.rms_cop_vs_lipm);
  std::printf("[%s] Fig. 2 (the paper's: one motion, two models): max |CoP whole model - CoP (1)| %.4f m at t = %.3f s "
              "(RMS %.4f m, %llu ticks); lateral %.4f m at t = %.3f s, sagittal %.4f m at t = %.3f s\n",
              scheme.c_str(), e.max_model_cop_vs_lipm, e.max_model_cop_vs_lipm_time, e.rms_model_cop_vs_lipm,
              static_cast<unsigned long long>(e.model_cop_ticks), e.max_model_cop_vs_lipm_y,
              e.max_model_cop_vs_lipm_y_time, e.max_model_cop_vs_lipm_x, e.max_model_cop_vs_lipm_x_time);
  ASSERT_EQ(e.ticks.size(), 10001u);
  // This unpushed walk's capture point at 2.5 s against the physical limit gives the largest push
  // any controller could survive from it; the limits robot_push_test locks must lie below.
  walk::testing::expectLockedLimitsBelowThePhysicalLimit(
      scheme, std::string(WALK_SOURCE_DIR) + "/deploy/scenarios/robot-canonical-" + scheme + ".yaml", e, out);
  // Every tick after the start transient has the whole model's CoP of the controller's reference.
  EXPECT_GE(e.model_cop_ticks, 9900u);
  // walk-wbc's dynamics filter (on by default) corrects the CoM reference for what (1) leaves out:
  // the whole model's CoP of the motion followed against (1) of the plan. Without it (the
  // uncorrected motion to first order, same run) the swing leg gives 3.0-4.3 cm sagittally; with
  // it (README, Fig. 2): x 0.57 / 0.95 / 0.96 / 2.04 cm, y 0.50 / 1.31 / 0.45 / 0.98 cm (tracking /
  // preview / qp / adaptive: its lookahead and the feedback on what the lookahead missed;
  // adaptive, whose footsteps move, the feedback alone). Issue 12's goal, 1.5 cm on both axes,
  // for the paper's three schemes; lockstep runs are repeatable (LockstepRunsAreRepeatable), so
  // the others are the README's numbers with 3 mm of margin, not a statistical bound.
  EXPECT_GT(e.max_uncorrected_cop_vs_lipm_x, 0.025);
  const std::map<std::string, double> sagittal_max = {
      {"tracking", 0.0057}, {"preview", 0.0095}, {"qp", 0.0096}, {"adaptive", 0.0204}};
  const std::map<std::string, double> lateral_max = {
      {"tracking", 0.0050}, {"preview", 0.0131}, {"qp", 0.0045}, {"adaptive", 0.0098}};
  // Adaptive lands its feet on contact (walk-wbc --land-on-contact): the reference's foot stops
  // when the ground stops the real one, and the whole model's CoP of that tick has the impact in
  // it (README: 0.4 m for a tick); its figures are outside the touchdowns (-20 to +60 ms).
  const bool lands_on_contact = scheme == "adaptive";
  const double mx = lands_on_contact ? e.max_model_cop_vs_lipm_between_touchdowns_x : e.max_model_cop_vs_lipm_x;
  const double my = lands_on_contact ? e.max_model_cop_vs_lipm_between_touchdowns_y : e.max_model_cop_vs_lipm_y;
  std::printf("[%s] Fig. 2 outside the touchdowns: sagittal %.4f m, lateral %.4f m\n", scheme.c_str(),
              e.max_model_cop_vs_lipm_between_touchdowns_x, e.max_model_cop_vs_lipm_between_touchdowns_y);
  EXPECT_LT(mx, sagittal_max.at(scheme) + 0.003);
  EXPECT_LT(my, lateral_max.at(scheme) + 0.003);
  if (!lands_on_contact) {
    EXPECT_LE(mx, 0.015);  // the goal
    EXPECT_LE(my, 0.015);
  }
  EXPECT_LT(std::max(mx, my), lands_on_contact ? 0.03 : 0.015);
  // Fig. 2's right column: the contact-force CoP against the MPC's LIPM CoP (README: max 18.3 /
  // 8.9 / 23.2 / 5.2 cm at early touchdowns, RMS 3.0 / 1.7 / 3.2 / 1.3 cm). What the CoP inset has
  // to absorb; 1 cm and 5 mm of margin.
  const std::map<std::string, double> contact_max = {
      {"tracking", 0.183}, {"preview", 0.089}, {"qp", 0.232}, {"adaptive", 0.052}};
  const std::map<std::string, double> contact_rms = {
      {"tracking", 0.030}, {"preview", 0.017}, {"qp", 0.032}, {"adaptive", 0.013}};
  EXPECT_LT(e.max_cop_vs_lipm, contact_max.at(scheme) + 0.01);
  EXPECT_LT(e.rms_cop_vs_lipm, contact_rms.at(scheme) + 0.005);
  // Touchdowns: the estimator's stance (ankle sensors, 10 N) against the ground truth's (10 N on
  // the sole), every touchdown seen within 5 ms (README: 0-3 ms).
  EXPECT_GE(e.touchdowns.size(), 6u);
  EXPECT_EQ(e.touchdowns_missed, 0);
  EXPECT_LE(e.max_touchdown_delay, 0.005);
  // The smallest CoP margin in the true support (README: tracking 0.01 mm, preview 12.5 mm, qp
  // 9.3 mm), the tracking walk's edge contact within walk-robot-eval's 0.5 mm edge tolerance.
  const std::map<std::string, double> margin_min = {
      {"tracking", -5e-4}, {"preview", 0.010}, {"qp", 0.004}, {"adaptive", -5e-4}};
  EXPECT_GT(e.min_support_margin, margin_min.at(scheme));
  EXPECT_FALSE(e.fell);
  EXPECT_EQ(e.steps_planned, 6);
  EXPECT_EQ(e.steps_done, 6) << "final left (" << e.final_feet[0].transpose() << ") right ("
                             << e.final_feet[1].transpose() << ")";
  EXPECT_EQ(e.ticks_outside_support, 0u) << "min margin " << e.min_support_margin;
  EXPECT_LT(e.max_tilt_deg, 20.0);
  EXPECT_GT(e.min_com_height, 0.6);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/fig2.png"));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

// qp feeds back the model's CoM acceleration on the robot (scenario mpc.acceleration: auto); with
// the measured one its QP starts infeasible and the robot falls (common/lipm/mpc.hpp).
INSTANTIATE_TEST_SUITE_P(Schemes, RobotScheme, ::testing::Values("tracking", "preview", "qp", "adaptive"));

// walk-wbc's CoP tracking (scenario plant.cop_tracking: on; README, "CoP tracking"): the contact
// CoP, from the plant's contact forces, against the MPC's planned LIPM CoP on the canonical walk.
// Issue 15's goal is RMS <= 1 cm and max <= 4 cm away from the touchdowns (walk-robot-eval's
// window: 20 ms before to 60 ms after each planned touchdown). README: preview 0.55 cm RMS, 5.1 cm
// at worst (a foot down 70 ms early: above the goal), adaptive 0.59 cm and 2.7 cm (8.6 cm with the
// touchdowns: 16 ms before one, as the landed foot takes the load; 0.47 and 3.0 / 3.5 cm before its
// feet landed on contact, 2.3 cm before it ran the dynamics filter's feedback); without the
// tracking 1.7 /
// 2.5 cm RMS (RobotScheme). Lockstep runs repeat, so the
// bounds are the measured values with a stated margin.
class RobotCopTracking : public ::testing::TestWithParam<std::string> {};

TEST_P(RobotCopTracking, TheContactCopFollowsThePlannedCop) {
  const std::string scheme = GetParam();
  const std::string out = outDir("robot-cop-tracking-" + scheme);
  const auto r = launch("robot-cop-tracking-" + scheme + ".yaml", out);
  ASSERT_FALSE(r.timed_out) << r.output;
  ASSERT_TRUE(fs::exists(out + "/run.mcap")) << r.output;
  EXPECT_NE(walk::testing::readFile(out + "/logs/walk-wbc.log").find("walk-wbc: CoP tracking on"), std::string::npos);
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  std::printf("[%s, CoP tracking] |contact CoP - planned CoP| RMS %.4f m, max %.4f m at t = %.3f s, away from "
              "touchdowns %.4f m at t = %.3f s; min margin %.4f m\n",
              scheme.c_str(), e.rms_cop_vs_lipm, e.max_cop_vs_lipm, e.max_cop_vs_lipm_time,
              e.max_cop_vs_lipm_between_touchdowns, e.max_cop_vs_lipm_between_touchdowns_time, e.min_support_margin);
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_FALSE(e.fell);
  EXPECT_EQ(e.steps_done, 6);
  EXPECT_EQ(e.ticks_outside_support, 0u);
  const std::map<std::string, double> rms = {{"preview", 0.0055}, {"adaptive", 0.0059}};
  const std::map<std::string, double> away = {{"preview", 0.0509}, {"adaptive", 0.0269}};
  const std::map<std::string, double> worst = {{"preview", 0.0509}, {"adaptive", 0.0859}};
  EXPECT_LE(e.rms_cop_vs_lipm, 0.01);  // the goal
  EXPECT_LT(e.rms_cop_vs_lipm, rms.at(scheme) + 0.002);
  EXPECT_LT(e.max_cop_vs_lipm_between_touchdowns, away.at(scheme) + 0.005)
      << "at t = " << e.max_cop_vs_lipm_between_touchdowns_time;
  EXPECT_LT(e.max_cop_vs_lipm, worst.at(scheme) + 0.005) << "at t = " << e.max_cop_vs_lipm_time;
  if (scheme == "adaptive") {
    EXPECT_LE(e.max_cop_vs_lipm_between_touchdowns, 0.04);  // the goal
  }
  EXPECT_EQ(e.touchdowns_missed, 0);
  EXPECT_LE(e.max_touchdown_delay, 0.005);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Schemes, RobotCopTracking, ::testing::Values("preview", "adaptive"));

// walk-wbc --no-dynamics-filter: the reference motion is the plan's, and the whole model's CoP
// leaves (1) by the swing leg's 3.7 cm sagittally (README, Fig. 2 without the filter); the
// published "uncorrected" CoP is then the whole model's own.
TEST(RobotSystem, WithoutTheDynamicsFilterTheSwingLegMovesTheCopFromTheCartTablesOne) {
  const std::string out = outDir("robot-no-dynamics-filter");
  const auto r = launch("robot-canonical-qp.yaml", out, {"--wbc-arg=--no-dynamics-filter"});
  ASSERT_FALSE(r.timed_out) << r.output;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  std::printf("qp without the dynamics filter: Fig. 2 max x %.4f m, y %.4f m\n", e.max_model_cop_vs_lipm_x,
              e.max_model_cop_vs_lipm_y);
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.steps_done, 6);
  EXPECT_GT(e.max_model_cop_vs_lipm_x, 0.03);  // measured 3.70 cm
  EXPECT_LT(e.max_model_cop_vs_lipm_x, 0.045);
  EXPECT_DOUBLE_EQ(e.max_uncorrected_cop_vs_lipm_x, e.max_model_cop_vs_lipm_x);
}

// The estimator works from encoders, IMU and ankle sensors only; ground truth judges it.
TEST(RobotSystem, EstimatorTracksGroundTruthOnARecordedWalk) {
  const std::string out = outDir("robot-estimator");
  const auto r = launch("robot-canonical-preview.yaml", out);
  ASSERT_FALSE(r.timed_out) << r.output;
  ASSERT_TRUE(fs::exists(out + "/run.mcap")) << r.output;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  std::size_t n = 0;
  for (const auto& t : e.ticks) n += t.have_estimate ? 1 : 0;
  std::printf("estimator vs ground truth: CoM position RMS %.2f mm (max %.2f mm), velocity RMS %.2f cm/s (max %.2f cm/s) "
              "over %zu ticks\n",
              1e3 * e.rms_com_position, 1e3 * e.max_com_position, 1e2 * e.rms_com_velocity, 1e2 * e.max_com_velocity, n);
  EXPECT_GT(n, 9900u);
  EXPECT_FALSE(e.fell);
  // README: RMS 1.4 mm and 2.1 mm/s on this (lockstep, repeatable) walk; about 40% of margin.
  EXPECT_LT(e.rms_com_position, 0.0020);
  EXPECT_LT(e.rms_com_velocity, 0.0030);
}

// Hot standby on the robot: the primary MPC kills itself 50 ms after the push of the main
// scenario (deploy/scenarios/main.yaml: qp, 2% at 2.5 s), in the push recovery; the standby's plans
// take over (exclusive ownership), the robot finishes the walk, and the recording holds every plan
// tick, the primary's then the standby's.
TEST(RobotSystem, HotStandbyTakesOverDuringThePushRecovery) {
  const std::string out = outDir("robot-standby");
  const auto r = launch("main.yaml", out, {"--standby", "--mpc-die-at", "2.55"});
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_NE(r.output.find("FAILOVER: walk-mpc (pid"), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.steps_done, 6);
  // Plans in the recording: every MPC tick from 0 (the standby may be stopped before it answers
  // the last state, which no one uses); the longest wall-clock gap between new plan ticks.
  const auto f = walk::mcap::readMcap(out + "/run.mcap");
  std::map<std::uint64_t, std::uint64_t> first_seen;  // tick -> log time
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch || ch->topic != walk::dds::topics::kComPlan) continue;
    walk::msg::ComPlan p;
    if (walk::dds::decodeCdr(m.data, p)) first_seen.emplace(p.tick(), m.log_time);
  }
  ASSERT_FALSE(first_seen.empty());
  EXPECT_EQ(first_seen.begin()->first, 0u);
  EXPECT_GE(first_seen.rbegin()->first, 9995u);
  std::uint64_t gap = 0, gap_tick = 0, prev_time = 0, prev_tick = 0;
  bool first = true;
  for (const auto& [tick, t] : first_seen) {
    if (!first) {
      EXPECT_EQ(tick, prev_tick + 5) << "plan ticks missing after " << prev_tick;
      if (t > prev_time && t - prev_time > gap) {
        gap = t - prev_time;
        gap_tick = prev_tick;
      }
    }
    first = false;
    prev_tick = tick;
    prev_time = t;
  }
  // The failover proper: the primary's last plan (tick 2545) to the standby's first (2550). A
  // longer gap later is the estimator's flow-control wait (every 1000 ticks, for the recorder) on
  // the dead MPC's reader, once, until discovery drops it (README).
  ASSERT_TRUE(first_seen.count(2545) && first_seen.count(2550));
  const double failover_ms = static_cast<double>(first_seen.at(2550) - first_seen.at(2545)) / 1e6;
  std::printf("standby: %zu plan ticks recorded; failover (plan 2545 -> 2550) %.1f ms wall; longest gap between new "
              "plans %.1f ms after tick %llu\n",
              first_seen.size(), failover_ms, static_cast<double>(gap) / 1e6, static_cast<unsigned long long>(gap_tick));
  // README: 50-69 ms in lockstep (the observers' 50 ms deadline, then the standby's next repeat).
  EXPECT_GT(failover_ms, 45.0);
  EXPECT_LT(failover_ms, 150.0);
  // The walk moves on (the plant's state after the hand-over tick) only once the controller has
  // taken the standby's plan, after its readers' 100 ms deadline: the recorder had the hand-over's
  // plan well before (README: 114 ms, about 50 ms after the recording's first copy).
  std::uint64_t resumed = 0;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch || ch->topic != walk::dds::topics::kPlantState) continue;
    walk::msg::PlantState s;
    if (walk::dds::decodeCdr(m.data, s) && s.tick() == 2551) {
      resumed = m.log_time;
      break;
    }
  }
  ASSERT_GT(resumed, first_seen.at(2545));
  const double resumed_ms = static_cast<double>(resumed - first_seen.at(2545)) / 1e6;
  std::printf("standby: the walk's next state %.1f ms after plan 2545, %.1f ms after the recording's first 2550\n",
              resumed_ms, resumed_ms - failover_ms);
  EXPECT_GT(resumed_ms, 95.0);
  EXPECT_GT(resumed_ms - failover_ms, 20.0);
}

// Lockstep makes a run a function of its inputs: two runs give the same CoM trajectory. The
// second runs walk-wbc without its pipeline (every command computed after its state arrived),
// which must not change a thing either.
TEST(RobotSystem, LockstepRunsAreRepeatable) {
  std::vector<std::map<std::uint64_t, Eigen::Vector3d>> runs(2);
  for (int i = 0; i < 2; ++i) {
    const std::string out = outDir("robot-repeat-" + std::to_string(i));
    const auto r = i == 0 ? launch("robot-canonical-tracking.yaml", out)
                          : launch("robot-canonical-tracking.yaml", out, {"--wbc-arg=--no-pipeline"});
    if (i == 1) {
      const std::string wbc = walk::testing::readFile(out + "/logs/walk-wbc.log");
      EXPECT_NE(wbc.find("(0 computed ahead"), std::string::npos) << wbc;
    } else {
      const std::string wbc = walk::testing::readFile(out + "/logs/walk-wbc.log");
      EXPECT_NE(wbc.find("(10000 computed ahead, 0 of those undone;"), std::string::npos) << wbc;
    }
    ASSERT_FALSE(r.timed_out) << r.output;
    runs[static_cast<std::size_t>(i)] = walk::testing::groundTruthCom(out + "/run.mcap");
  }
  ASSERT_EQ(runs[0].size(), 10001u);
  const auto d = walk::testing::compareCom(runs[0], runs[1]);
  EXPECT_EQ(d.only_one, 0u);
  std::printf("largest CoM difference between the two runs: %.3g m\n", d.largest);
  EXPECT_LE(d.largest, 1e-9);
}

// The largest plant time [s] of walk-launch's progress lines ("walk-launch: t =   2.1 / 10.0 s") in
// `path`, -1 if none.
double launchProgress(const std::string& path) {
  const std::string text = walk::testing::readFile(path);
  const std::string key = "walk-launch: t = ";
  double t = -1;
  for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + 1))
    t = std::max(t, std::stod(text.substr(at + key.size())));
  return t;
}

bool waitForProgress(const std::string& path, double t, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (launchProgress(path) >= t) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Lockstep ignores the wall clock: the MPC stopped (SIGSTOP) for 3 s in the middle of the walk,
// then resumed, is waited for (the plant waits too), and the run gives the same CoM trajectory as
// an undisturbed one. (A dead MPC is told by its writer's lost liveliness: MpcLoss.)
TEST(RobotSystem, LockstepWaitsForAStoppedMpc) {
  const std::string scenario = kSrc + "/deploy/scenarios/robot-canonical-tracking.yaml";
  const std::string base = outDir("robot-mpc-stopped-0");
  const auto r0 = launch("robot-canonical-tracking.yaml", base);
  ASSERT_FALSE(r0.timed_out) << r0.output;
  ASSERT_EQ(r0.exit_code, 0) << r0.output;
  const std::string out = outDir("robot-mpc-stopped-1");
  auto proc = walk::testing::start({kSrc + "/deploy/launch.sh", scenario, "--out", out, "--viz", "off"},
                                   out + "/launch.txt");
  const int mpc = walk::testing::waitForPid(out + "/pids.txt", "walk-mpc", 60);
  ASSERT_GT(mpc, 0) << walk::testing::readFile(out + "/launch.txt");
  // Once the walk is under way (the launcher's progress line for 2 s of plant time).
  ASSERT_TRUE(waitForProgress(out + "/launch.txt", 2.0, 180)) << walk::testing::readFile(out + "/launch.txt");
  const double at_stop = launchProgress(out + "/launch.txt");
  ASSERT_EQ(kill(mpc, SIGSTOP), 0);
  const auto stopped_at = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the stall itself
  const std::string stat = walk::testing::readFile("/proc/" + std::to_string(mpc) + "/stat");
  const double during = launchProgress(out + "/launch.txt");
  ASSERT_EQ(kill(mpc, SIGCONT), 0);
  const double stopped_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped_at).count();
  const auto r = proc.wait(240);
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The MPC was stopped ("T"), and the walk did not go on without it (lockstep runs at about 1.3x
  // real time: 3 s of wall time would have been 4 s of walk; one progress line may have been on
  // its way).
  ASSERT_NE(stat.find(") T "), std::string::npos) << stat;
  EXPECT_LT(during, at_stop + 1.5) << "progress " << at_stop << " s at the stop, " << during << " s 3 s later";
  const std::string wbc = walk::testing::readFile(out + "/logs/walk-wbc.log");
  EXPECT_EQ(wbc.find("FALLBACK"), std::string::npos) << wbc;
  const auto d = walk::testing::compareCom(walk::testing::groundTruthCom(base + "/run.mcap"),
                                           walk::testing::groundTruthCom(out + "/run.mcap"));
  std::printf("MPC stopped %.2f s: largest CoM difference to the undisturbed run %.3g m (tick %llu), %zu ticks\n",
              stopped_s, d.largest, static_cast<unsigned long long>(d.at_tick), d.common);
  EXPECT_EQ(d.common, 10001u);
  EXPECT_EQ(d.only_one, 0u);
  EXPECT_LE(d.largest, 1e-9);
}

// No standby: the MPC dies mid-walk (walk-launch --mpc-die-at: it SIGKILLs itself at that plant
// time, so the moment is the same every run), in single support (3.6 s, the second step in the
// air) and in the last single support (6.55 s). The whole-body controller notices at the next MPC
// tick (in plant time; in wall time once the MPC's writer has lost its liveliness), keeps the step
// in the air, cancels the others, plays what remains of the last horizon and brings the robot to
// rest in double support; walk-wbc says degraded.
class MpcLoss : public ::testing::TestWithParam<double> {};

TEST_P(MpcLoss, WithoutStandbyTheControllerBringsTheRobotToRest) {
  const double die_at = GetParam();
  const std::string out = outDir("robot-mpc-lost-" + std::to_string(static_cast<int>(die_at * 1000)));
  const auto r = launch("robot-canonical-preview.yaml", out, {"--mpc-die-at", std::to_string(die_at)});
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_NE(r.output.find("DEGRADED: walk-mpc"), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string wbc_log = walk::testing::readFile(out + "/logs/walk-wbc.log");
  const auto at = wbc_log.find("FALLBACK at t = ");
  ASSERT_NE(at, std::string::npos) << wbc_log;
  const double t_fallback = std::stod(wbc_log.substr(at + 16));
  // Lockstep: no wall-clock deadline; the dead MPC's writer loses its liveliness after its lease
  // (deploy/qos/walk_qos.xml: 5 s, asserted every 0.5 s), so 4.5-5 s after the kill (README:
  // 4.99-5.01 s); the upper bound leaves a loaded machine 1.5 s.
  const auto lost = wbc_log.find("writer lost, after ");
  ASSERT_NE(lost, std::string::npos) << wbc_log;
  const double waited = std::stod(wbc_log.substr(lost + 19));
  std::printf("MPC dead at t = %.3f s: walk-wbc told it after %.2f s of wall time\n", die_at, waited);
  EXPECT_GT(waited, 4.4);
  EXPECT_LT(waited, 6.5);
  // The recording: the last plan, and walk-wbc's degraded status with the reason.
  const auto f = walk::mcap::readMcap(out + "/run.mcap");
  double last_plan = -1;
  bool degraded = false;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch) continue;
    if (ch->topic == walk::dds::topics::kComPlan) {
      walk::msg::ComPlan p;
      ASSERT_TRUE(walk::dds::decodeCdr(m.data, p));
      last_plan = std::max(last_plan, p.time());
    } else if (ch->topic == walk::dds::topics::kStatus) {
      walk::msg::ServiceStatus st;
      ASSERT_TRUE(walk::dds::decodeCdr(m.data, st));
      degraded = degraded || (st.who() == "walk-wbc" && st.state() == "degraded" &&
                              st.last_error().find("no com_plan for tick") != std::string::npos);
    }
  }
  EXPECT_TRUE(degraded) << "walk-wbc never said degraded with the reason";
  EXPECT_NEAR(last_plan, die_at - 0.005, 1e-6) << "the MPC did not die at " << die_at << " s";
  // The MPC tick after the last plan is where the controller notices: one control period.
  EXPECT_NEAR(t_fallback - last_plan, 0.005, 1e-6) << "last plan at " << last_plan << " s, fallback at " << t_fallback;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap", "", 0.05, 0.05, 5e-4, true);
  std::printf("MPC dead at t = %.3f s: last plan %.3f s, fallback %.3f s; %d of %d steps, fell %d, min CoP margin "
              "%.4f m, CoM speed at the end %.4f m/s, feet (%.3f, %.3f) (%.3f, %.3f)\n",
              die_at, last_plan, t_fallback, e.steps_done, e.steps_planned, e.fell, e.min_support_margin,
              e.final_com_speed, e.final_feet[0].x(), e.final_feet[0].y(), e.final_feet[1].x(), e.final_feet[1].y());
  EXPECT_FALSE(e.fell);
  EXPECT_EQ(e.ticks_outside_support, 0u) << "min margin " << e.min_support_margin;
  // README (lockstep, repeatable): CoP margin 12.5 mm, CoM speed at the end 0.01 cm/s (3.6 s) and
  // 1.56 cm/s (6.55 s); 2.5 mm and 4 mm/s of margin.
  EXPECT_GT(e.min_support_margin, 0.010);
  EXPECT_LT(e.final_com_speed, 0.02);
  ASSERT_FALSE(e.ticks.empty());
  EXPECT_EQ(e.ticks.back().feet_in_contact, 2) << "not in double support at the end";
  EXPECT_TRUE(e.survived) << e.reason;
}

INSTANTIATE_TEST_SUITE_P(RobotSystem, MpcLoss, ::testing::Values(3.6, 6.55));

// Lost joint commands in lockstep (walk-plant --drop-commands: 20% of them, drawn from the seed, so
// the run is repeatable): the servos go on along the last reference's velocity for 20 ms, the
// robot walks the pushed main scenario to the end. The same losses with the reference braked at
// once (--hold-extrapolate=0: the damping term's velocity reference steps to zero, a torque step of
// kd x qd_ref on every joint) shake the feet against the ground until the robot falls, which is
// what a real-time run on a busy machine did before (README, "Real time"). The 20% is also the
// bound of the real-time tests' missed deadlines: what this test shows the controller absorbs.
TEST(RobotSystem, LostCommandsAreBridgedByTheLastReferencesVelocity) {
  struct Case { const char* name; const char* hold; bool survives; };
  for (const Case& c : {Case{"extrapolated", "0.02", true}, Case{"braked", "0", false}}) {
    const std::string out = outDir(std::string("robot-drop-") + c.name);
    const auto r = launch("main.yaml", out,
                          {"--plant-arg=--drop-commands=0.2", std::string("--plant-arg=--hold-extrapolate=") + c.hold});
    ASSERT_FALSE(r.timed_out) << r.output;
    const std::string plant = walk::testing::readFile(out + "/logs/walk-plant.log");
    ASSERT_NE(plant.find(" commands dropped"), std::string::npos) << plant;
    const auto dropped = walk::testing::numberAfter(plant, "commands dropped");
    const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
    std::printf("20%% of the commands lost, reference %s: %llu dropped over %zu ticks, survived %d, %d of %d steps, "
                "fell %d\n",
                c.name, static_cast<unsigned long long>(dropped), e.ticks.size(), e.survived, e.steps_done,
                e.steps_planned, e.fell);
    // Binomial(ticks, 0.2): mean 20%, 3 sigma is 1.2% of 10 000 ticks.
    const double expected = 0.2 * static_cast<double>(e.ticks.size());
    EXPECT_NEAR(static_cast<double>(dropped), expected, 3.0 * std::sqrt(expected * 0.8) + 1.0) << plant;
    if (c.survives) {
      EXPECT_EQ(r.exit_code, 0) << r.output;
      EXPECT_TRUE(e.survived) << e.reason;
      EXPECT_EQ(e.steps_done, 6);
    } else {
      EXPECT_EQ(r.exit_code, 4) << r.output;
      EXPECT_FALSE(e.survived);
    }
  }
}

// A bad plan on the wire (fault injection: walk-mpc --corrupt-at, a NaN jerk and horizon in the plan
// of the MPC tick at 3.0 s, in the first single support): walk-wbc rejects it, says why on
// system/status (degraded), walks on with the last valid plan, and the recording keeps the bad
// plan as it arrived.
TEST(RobotSystem, BadPlanOnTheWireIsRejectedAndTheWalkGoesOn) {
  const std::string out = outDir("robot-bad-plan");
  const auto r = launch("robot-canonical-qp.yaml", out, {"--mpc-arg=--corrupt-at=3.0"});
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto f = walk::mcap::readMcap(out + "/run.mcap");
  bool bad_recorded = false, said = false;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch) continue;
    if (ch->topic == walk::dds::topics::kComPlan) {
      walk::msg::ComPlan p;
      ASSERT_TRUE(walk::dds::decodeCdr(m.data, p));
      if (p.tick() == 3000) bad_recorded = std::isnan(p.jerk().y());
    } else if (ch->topic == walk::dds::topics::kStatus) {
      walk::msg::ServiceStatus st;
      ASSERT_TRUE(walk::dds::decodeCdr(m.data, st));
      said = said || (st.who() == "walk-wbc" && st.state() == "degraded" &&
                      st.last_error() == "com_plan tick 3000 rejected: com_plan.jerk is not finite; the last valid "
                                         "plan goes on");
    }
  }
  EXPECT_TRUE(bad_recorded) << "the recording does not hold the bad plan of tick 3000";
  EXPECT_TRUE(said) << "walk-wbc did not say degraded with the reason";
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.steps_done, 6);
}

// Physics is the referee of the robot's push limits (README, "Pushes on the robot"): with its
// footsteps fixed, no controller can bring back a LIPM whose capture point the push sends beyond
// [xi_min, xi_max] (walk-lipm --viability, an LP over every admissible CoP trajectory). The robot's
// own limit toward +y follows from its capture point at the push, measured on ground truth of an
// unpushed walk: f = omega (xi_max - xi) / sqrt(2 g h) (the push's CoM speed change is its
// impulse over the mass, wherever it hits the trunk). The tracking walk survives the sweep's 6.5%
// and falls at 1.3 times its physical limit (a multibody robot's angular momentum can add a little
// to the LIPM's limit, not 30%).
TEST(RobotSystem, PushLimitsAgreeWithThePhysicalLimit) {
  const std::string out = outDir("robot-physical-limit");
  const auto via = run({std::string(WALK_BIN_DIR) + "/walk-lipm", "--viability", "--json"}, 120, out + "/viability.json");
  ASSERT_EQ(via.exit_code, 0) << via.output;
  const auto js = nlohmann::json::parse(walk::testing::readFile(out + "/viability.json"));
  double xi_max = NAN;
  for (const auto& c : js.at("intervals"))
    if (c.at("class") == "fixed" && c.at("cop") == "soles") xi_max = c.at("y").at("max").get<double>();
  ASSERT_TRUE(std::isfinite(xi_max)) << js.dump().substr(0, 400);
  const double omega = js.at("omega").get<double>();
  const double unit = js.at("unit_speed").get<double>();
  const auto pushed = [&](double fraction, const std::string& name) {
    std::ofstream f(out + "/" + name + ".yaml");
    f << walk::testing::readFile(kSrc + "/deploy/scenarios/robot-canonical-tracking.yaml")
      << "push: {fraction: " << fraction << ", time: 2.5, direction: 1, model: impulse, drop_height: 0.5, "
      << "duration: 0.01}\n";
    f.close();
    const auto r = run({kSrc + "/deploy/launch.sh", out + "/" + name + ".yaml", "--out", out + "/" + name, "--viz", "off"}, 240,
                       out + "/" + name + ".txt");
    // A fall is a verdict (exit 4), a failed run is not: a run that did not complete cannot stand
    // for a fall.
    EXPECT_FALSE(r.timed_out) << r.output;
    const auto e = walk::sim::evaluateRobotRecording(out + "/" + name + "/run.mcap");
    EXPECT_EQ(r.exit_code, e.survived ? 0 : 4) << r.output;
    EXPECT_FALSE(e.truncated) << name;
    return e;
  };
  const auto at_sweep = pushed(0.065, "sweep-limit");
  EXPECT_TRUE(at_sweep.survived) << at_sweep.reason;
  // The robot's capture point at 2.5 s, unpushed: the state of tick 2500, which the plant publishes
  // before the step that applies the push (a lockstep run is repeatable to the bit:
  // LockstepRunsAreRepeatable; the walk before the push does not know of it).
  ASSERT_GT(at_sweep.ticks.size(), 2500u);
  const auto& t = at_sweep.ticks[2500];
  ASSERT_NEAR(t.t, 2.5, 1e-9);
  const double xi = t.com.y() + t.com_vel.y() / omega;
  const double limit = omega * (xi_max - xi) / unit;
  std::printf("robot (tracking) capture point at 2.5 s %.4f m, xi_max %.4f m: physical limit toward +y %.2f%% of its "
              "mass (walk-sweep: 6.5%%)\n", xi, xi_max, 100 * limit);
  EXPECT_GT(limit, 0.065) << "the sweep's limit beats physics";
  const auto beyond = pushed(1.3 * limit, "beyond");
  EXPECT_FALSE(beyond.survived) << "survived " << 130 * limit << "% toward +y, 1.3 times the physical limit";
}

// Real time with every process: the plant paced by the wall clock, late commands missed and
// counted; the qp walk completes on this 2-core machine (README, speed). Missed deadlines depend
// on the machine (measured 1-80 of 10 000 on this one idle, 625 and 1193 beside one CPU hog); the
// bound is the 20% that LostCommandsAreBridgedByTheLastReferencesVelocity shows the controller
// absorbs.
TEST(RobotSystem, RealTimeCanonicalWalkSurvives) {
  const std::string out = outDir("robot-realtime-qp");
  const auto r = launch("robot-canonical-qp.yaml", out, {"--realtime"});
  ASSERT_FALSE(r.timed_out) << r.output;
  const std::string plant = walk::testing::readFile(out + "/logs/walk-plant.log");
  ASSERT_NE(plant.find(" missed deadlines"), std::string::npos) << plant;
  const auto missed = walk::testing::numberAfter(plant, "missed deadlines");
  std::printf("real time, qp: %llu of 10000 ticks missed their command\n", static_cast<unsigned long long>(missed));
  EXPECT_LT(missed, 2000u);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.steps_done, 6);
}

// Real time, hot standby, the primary SIGKILLed at the push's very moment (2.5 s): the plant runs
// on during the hand-over and the controller plays the last plan's horizon meanwhile, so the push
// recovery starts as late as the failover. With mpc/com_plan's 20 ms real-time deadline
// (walk-launch --plan-owner-deadline) the robot survives; with the QoS file's 50 ms it fell 2 of 3
// times (README, "Hot standby").
// Disabled: on this machine the robot falls in 5 of 6 runs (also at the code of 2026-12-17, 3 of
// 3): after the kill the plant falls behind the clock by up to 0.8 s (500-850 missed deadlines)
// while the primary's endpoints are still matched; the failover itself takes 20-25 ms. README,
// "Known problems". Run it with --gtest_also_run_disabled_tests.
TEST(RobotSystem, DISABLED_RealTimeHotStandbyTakesOverAtThePush) {
  const std::string out = outDir("robot-rt-standby");
  const auto r = launch("main.yaml", out, {"--realtime", "--standby", "--mpc-die-at", "2.5"});
  ASSERT_FALSE(r.timed_out) << r.output;
  EXPECT_NE(r.output.find("FAILOVER: walk-mpc (pid"), std::string::npos) << r.output;
  const std::string summary = walk::testing::readFile(out + "/summary.json");
  ASSERT_NE(summary.find("\"failover_ms\":"), std::string::npos) << summary;
  const double failover_ms = std::stod(summary.substr(summary.find("\"failover_ms\":") + 14));
  std::printf("real time, standby: failover %.1f ms of wall time\n", failover_ms);
  EXPECT_GT(failover_ms, 5.0);    // at least one plan period without a plan
  EXPECT_LT(failover_ms, 100.0);  // measured 20-50 ms (deploy/failover-sweep.sh --realtime)
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.steps_done, 6);
}

// Real time without any controller: every joint command is lost, the servos hold their last
// reference (the start posture) and every tick is counted as a missed deadline; the robot stands.
TEST(RobotSystem, RealTimeLostCommandsHoldTheLastReferenceAndAreCounted) {
  const std::string out = outDir("robot-rt-hold");
  {
    std::ofstream f(out + "/scenario.yaml");
    f << "name: rt-hold\nduration: 2\nplant: {type: robot}\nmpc: {scheme: tracking}\n";
  }
  const std::string domain = std::to_string(walk::testing::uniqueTestDomainId());
  auto rec = walk::testing::start({std::string(WALK_BIN_DIR) + "/walk-recorder", "--domain", domain, "--out",
                                   out + "/run.mcap", "--expect", "plant/state,plant/ground_truth"},
                                  out + "/recorder.txt");
  const auto plant = walk::testing::run({std::string(WALK_BIN_DIR) + "/walk-plant", "--scenario", out + "/scenario.yaml",
                                         "--realtime", "--require", "walk-recorder", "--domain", domain},
                                        60, out + "/plant.txt");
  kill(rec.pid, SIGTERM);
  const auto rr = rec.wait(20);
  ASSERT_FALSE(plant.timed_out) << plant.output;
  EXPECT_EQ(plant.exit_code, 0) << plant.output;
  ASSERT_NE(plant.output.find(" missed deadlines"), std::string::npos) << plant.output;
  EXPECT_EQ(walk::testing::numberAfter(plant.output, "missed deadlines"), 2000u) << plant.output;
  const auto f = walk::mcap::readMcap(out + "/run.mcap");
  int n = 0;
  double zmin = 1e9, zmax = -1e9, xy = 0;
  bool fell = false;
  walk::msg::GroundTruth first;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch || ch->topic != walk::dds::topics::kGroundTruth) continue;
    walk::msg::GroundTruth g;
    ASSERT_TRUE(walk::dds::decodeCdr(m.data, g));
    if (n++ == 0) first = g;
    fell = fell || g.fall();
    zmin = std::min(zmin, g.com_position().z());
    zmax = std::max(zmax, g.com_position().z());
    xy = std::max(xy, std::hypot(g.com_position().x() - first.com_position().x(),
                                 g.com_position().y() - first.com_position().y()));
  }
  std::printf("2 s with no controller in real time: %d ground-truth samples, CoM z in [%.4f, %.4f] m, CoM drift %.2g m\n",
              n, zmin, zmax, xy);
  EXPECT_EQ(n, 2001) << rr.output;
  EXPECT_FALSE(fell);
  EXPECT_LT(zmax - zmin, 0.01);
  EXPECT_LT(xy, 0.005);
}

}  // namespace

// The fourth scheme on the robot: the adapted footsteps and timing go on the wire (every plan
// carries the walk as adapted), walk-wbc re-targets the swing feet in flight and lands them when
// and where the plan says, the estimator sees every touchdown from the ankle sensors within 5 ms
// of the ground truth, and the walk survives a 3% push toward +y (README, "The fourth scheme on
// the robot").
TEST(RobotSystem, AdaptiveLandsTheFeetWhenAndWhereItsPlanSays) {
  const std::string out = outDir("robot-adaptive-push");
  const auto r = launch("robot-adaptive-push.yaml", out);
  ASSERT_FALSE(r.timed_out) << r.output;
  ASSERT_TRUE(fs::exists(out + "/run.mcap")) << r.output;
  const auto e = walk::sim::evaluateRobotRecording(out + "/run.mcap");
  EXPECT_TRUE(e.survived) << e.reason;
  EXPECT_EQ(e.steps_done, 6) << "final left (" << e.final_feet[0].transpose() << ") right ("
                             << e.final_feet[1].transpose() << ")";
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The walk's nominal touchdowns (canonical walk: 3.2, 4.0, ..., 7.2 s) and the last plan's.
  const auto f = walk::mcap::readMcap(out + "/run.mcap");
  walk::msg::ComPlan last;
  std::size_t plans = 0, with_steps = 0;
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch || ch->topic != walk::dds::topics::kComPlan) continue;
    walk::msg::ComPlan p;
    ASSERT_TRUE(walk::dds::decodeCdr(m.data, p));
    ++plans;
    if (p.footsteps().size() == 6u) ++with_steps;
    if (p.tick() >= last.tick()) last = p;
  }
  ASSERT_GT(plans, 1900u);
  EXPECT_EQ(with_steps, plans) << "every plan carries the adapted walk";
  ASSERT_EQ(last.footsteps().size(), 6u);
  double moved = 0;
  for (std::size_t i = 0; i < 6; ++i)
    moved = std::max(moved, std::fabs(last.footsteps()[i].touchdown_time() - (3.2 + 0.8 * static_cast<double>(i))));
  std::printf("adaptive: the largest change of a touchdown time %.3f s\n", moved);
  EXPECT_GE(moved, 0.05 - 1e-9) << "the push changed no step time";
  // Every ground-truth touchdown is one of the adapted ones: the feet land early (the stance leg
  // gives under load; 47-108 ms before the plan's time when the plan did not know), and the MPC
  // ends the single support at the touchdown the estimator senses (walk-mpc --sensed-touchdown,
  // on the robot by default), its next 5 ms tick. Without that the worst was 0.108 s.
  // A foot stopped at its first 10 N may bounce (touching down again within 30 ms): at most once
  // (none since its height comes to rest within 10 ms, walk-wbc --touchdown-settle-z).
  ASSERT_GE(e.touchdowns.size(), 6u);
  ASSERT_LE(e.touchdowns.size(), 7u) << "more than one bounce";
  double worst = 0.0;
  const auto fromPlan = [&](const walk::sim::RobotEvaluation::Touchdown& td) {
    double best = 1e9;
    for (const auto& s : last.footsteps())
      if (s.side() == (td.foot == 0 ? walk::msg::SIDE_LEFT : walk::msg::SIDE_RIGHT))
        best = std::min(best, std::fabs(s.touchdown_time() - td.truth));
    return best;
  };
  for (const auto& td : e.touchdowns) {
    // Of a bounce's two touchdowns the MPC took one (the estimator saw the foot leave between).
    double best = fromPlan(td);
    for (const auto& o : e.touchdowns)
      if (o.foot == td.foot && o.truth != td.truth && std::fabs(o.truth - td.truth) < 0.03)
        best = std::min(best, fromPlan(o));
    worst = std::max(worst, best);
    EXPECT_LT(best, 0.012) << "touchdown of foot " << td.foot << " at " << td.truth << " s";
  }
  std::printf("adaptive: ground-truth touchdowns within %.3f s of the plan's\n", worst);
  // Both sides counted the early landings (their logs).
  std::ifstream mlog(out + "/logs/walk-mpc.log");
  const std::string mpc_log((std::istreambuf_iterator<char>(mlog)), std::istreambuf_iterator<char>());
  ASSERT_NE(mpc_log.find(" early touchdowns sensed"), std::string::npos) << mpc_log;
  EXPECT_GE(walk::testing::numberAfter(mpc_log, "early touchdowns sensed"), 3u) << mpc_log;
  EXPECT_EQ(e.touchdowns_missed, 0);
  EXPECT_LE(e.max_touchdown_delay, 0.005);
  // walk-wbc moved the footsteps in flight (its log).
  std::ifstream wlog(out + "/logs/walk-wbc.log");
  const std::string log((std::istreambuf_iterator<char>(wlog)), std::istreambuf_iterator<char>());
  const auto at = log.find(" plans moved the footsteps");
  ASSERT_NE(at, std::string::npos) << log;
  const auto from = log.rfind(' ', at - 1);
  EXPECT_GT(std::stoul(log.substr(from + 1, at - from - 1)), 100u) << log;
  ASSERT_NE(log.find(" feet landed on contact"), std::string::npos) << log;
  EXPECT_GE(walk::testing::numberAfter(log, "feet landed on contact"), 3u) << log;
}
