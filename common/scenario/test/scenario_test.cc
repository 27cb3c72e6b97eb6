#include <gtest/gtest.h>

#include <filesystem>

#include "common/scenario/scenario.hpp"

namespace walk::scenario {
namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "t.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, EmptyGivesCanonicalQp) {
  const Scenario s = parseScenario("");
  EXPECT_EQ(s.mpc.scheme, lipm::Scheme::Qp);
  EXPECT_EQ(s.walk.steps, 6);
  EXPECT_DOUBLE_EQ(s.walk.start_time, 2.5);
  EXPECT_DOUBLE_EQ(s.push.push.fraction, 0.0);
}

TEST(Scenario, ReadsEverySection) {
  const Scenario s = parseScenario(R"(
name: x
duration: 8
mpc: {scheme: preview, T: 0.005, N: 300, rq: 1.0e-6, dt: 0.005, inset: 0.0}
lipm: {gravity: 9.8, com_height: 0.75}
walk: {steps: 4, step_length: 0, first_stance: left, end_time: 8}
push: {fraction: 0.2, time: 2.5, direction: -1, model: impactor}
plant: {type: robot, mode: realtime}
)");
  EXPECT_EQ(s.mpc.scheme, lipm::Scheme::Preview);
  EXPECT_EQ(s.mpc.N, 300);
  EXPECT_DOUBLE_EQ(s.mpc.lipm.com_height, 0.75);
  EXPECT_EQ(s.walk.first_stance, lipm::Stance::Left);
  EXPECT_EQ(s.push.push.direction, -1);
  EXPECT_EQ(s.push.model, "impactor");
  EXPECT_EQ(s.plant.type, "robot");
}

TEST(Scenario, ErrorsNameFieldAndValue) {
  EXPECT_NE(errorOf("mpc: {schem: qp}").find("mpc.schem: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("mpc: {scheme: fast}").find("unknown scheme 'fast'"), std::string::npos);
  EXPECT_NE(errorOf("walk: {steps: many}").find("walk.steps: cannot read"), std::string::npos);
  EXPECT_NE(errorOf("push: {fraction: -0.5}").find("push.fraction = -0.5"), std::string::npos);
  EXPECT_NE(errorOf("mpc: {scheme: qp, T: 0.0123}").find("whole multiple"), std::string::npos);
  EXPECT_NE(errorOf("walk: [1, 2").find("YAML error"), std::string::npos);
  EXPECT_NE(errorOf("- a\n- b").find("expected a mapping"), std::string::npos);
  EXPECT_NE(errorOf("duration: .nan").find("duration"), std::string::npos);
  EXPECT_THROW(loadScenarioFile("/nonexistent/x.yaml"), ScenarioError);
}

TEST(Scenario, DurationUpToTwoHours) {
  // A soak (deploy/soak.sh) runs for up to an hour of plant time.
  EXPECT_DOUBLE_EQ(parseScenario("duration: 1800").duration, 1800.0);
  EXPECT_DOUBLE_EQ(parseScenario("duration: 7200").duration, 7200.0);
  EXPECT_NE(errorOf("duration: 7200.5").find("duration = 7200.5"), std::string::npos) << errorOf("duration: 7200.5");
  EXPECT_NE(errorOf("duration: 7200.5").find("(0, 7200] s"), std::string::npos) << errorOf("duration: 7200.5");
  EXPECT_NE(errorOf("duration: 0").find("duration"), std::string::npos);
}

TEST(Scenario, ComplexKeysAreAScenarioError) {
  // Found by the scenario fuzz target: a YAML complex key ("? ") made yaml-cpp throw its own
  // conversion error out of the loader.
  EXPECT_NE(errorOf("? name: x\n").find("t.yaml: (top level): expected plain key names, got a mapping"),
            std::string::npos)
      << errorOf("? name: x\n");
  EXPECT_NE(errorOf("walk: {[1, 2]: 3}").find("walk: expected plain key names, got a sequence"), std::string::npos)
      << errorOf("walk: {[1, 2]: 3}");
}

TEST(Scenario, YamlRoundTrip) {
  Scenario a = parseScenario("mpc: {scheme: preview}\npush: {fraction: 0.123, direction: -1, model: impactor}\n"
                             "walk: {step_length: 0.15, first_stance: left}\nplant: {type: robot}\n");
  const Scenario b = parseScenario(toYaml(a));
  EXPECT_EQ(b.mpc.scheme, lipm::Scheme::Preview);
  EXPECT_EQ(b.mpc.N, a.mpc.N);
  EXPECT_DOUBLE_EQ(b.push.push.fraction, 0.123);
  EXPECT_EQ(b.push.push.direction, -1);
  EXPECT_EQ(b.push.model, "impactor");
  EXPECT_DOUBLE_EQ(b.walk.step_length, 0.15);
  EXPECT_EQ(b.walk.first_stance, lipm::Stance::Left);
  EXPECT_EQ(b.plant.type, "robot");
}

TEST(Scenario, PushDirectionTakesFourDirectionsAndTheOldLateralNumbers) {
  struct Case {
    const char* text;
    lipm::Axis axis;
    int direction;
  };
  for (const Case& c : {Case{"+y", lipm::Axis::Y, 1}, Case{"-y", lipm::Axis::Y, -1}, Case{"+x", lipm::Axis::X, 1},
                        Case{"-x", lipm::Axis::X, -1}, Case{"1", lipm::Axis::Y, 1}, Case{"-1", lipm::Axis::Y, -1}}) {
    const Scenario s = parseScenario(std::string("push: {fraction: 0.1, direction: ") + c.text + "}\n");
    EXPECT_EQ(s.push.push.axis, c.axis) << c.text;
    EXPECT_EQ(s.push.push.direction, c.direction) << c.text;
    const Scenario b = parseScenario(toYaml(s));
    EXPECT_EQ(b.push.push.axis, c.axis) << c.text;
    EXPECT_EQ(b.push.push.direction, c.direction) << c.text;
  }
  const std::string e = errorOf("push: {direction: up}");
  EXPECT_NE(e.find("push.direction"), std::string::npos) << e;
  EXPECT_NE(e.find("'up'"), std::string::npos) << e;
  EXPECT_NE(errorOf("push: {direction: 2}").find("push.direction"), std::string::npos);
}

TEST(Scenario, KinematicLimitsAreReadAndTheWalkMustKeepToThem) {
  const Scenario s = parseScenario(
      "limits: {lateral_min: 0.15, lateral_max: 0.35, step_forward: 0.25, step_backward: 0.2, single_support_min: 0.4, "
      "single_support_max: 0.9, single_support_step: 0.1, double_support: 0.1}\n");
  EXPECT_DOUBLE_EQ(s.limits.lateral_min, 0.15);
  EXPECT_DOUBLE_EQ(s.limits.lateral_max, 0.35);
  EXPECT_DOUBLE_EQ(s.limits.step_forward, 0.25);
  EXPECT_DOUBLE_EQ(s.limits.step_backward, 0.2);
  EXPECT_DOUBLE_EQ(s.limits.single_support_min, 0.4);
  EXPECT_DOUBLE_EQ(s.limits.single_support_max, 0.9);
  EXPECT_DOUBLE_EQ(s.limits.single_support_step, 0.1);
  const Scenario b = parseScenario(toYaml(s));
  EXPECT_DOUBLE_EQ(b.limits.lateral_min, 0.15);
  EXPECT_DOUBLE_EQ(b.limits.single_support_step, 0.1);
  // Defaults: DESIGN.md's.
  const Scenario d = parseScenario("");
  EXPECT_DOUBLE_EQ(d.limits.lateral_min, 0.12);
  EXPECT_DOUBLE_EQ(d.limits.lateral_max, 0.40);
  EXPECT_DOUBLE_EQ(d.limits.step_forward, 0.30);
  EXPECT_DOUBLE_EQ(d.limits.single_support_max, 1.0);
  // Limits that contradict each other or that the walk itself breaks name the key.
  EXPECT_NE(errorOf("limits: {lateral_min: 0.5}").find("t.yaml: limits.lateral_min = 0.5 m is above limits.lateral_max"),
            std::string::npos)
      << errorOf("limits: {lateral_min: 0.5}");
  EXPECT_NE(errorOf("limits: {lateral_max: 0.15}").find("limits.lateral_max = 0.15"), std::string::npos);
  EXPECT_NE(errorOf("limits: {step_forward: 0.1}").find("limits.step_forward = 0.1"), std::string::npos);
  EXPECT_NE(errorOf("limits: {single_support_min: 0.8}").find("limits.single_support_min = 0.8"), std::string::npos);
  EXPECT_NE(errorOf("limits: {double_support: 0.3}").find("limits.double_support = 0.3"), std::string::npos);
  EXPECT_NE(errorOf("limits: {lateral_min: .nan}").find("limits.lateral_min"), std::string::npos);
  EXPECT_NE(errorOf("limits: {reach: 1}").find("limits.reach: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("walk: {step_width: 0.5}").find("limits.lateral_max"), std::string::npos);
  EXPECT_EQ(errorOf("walk: {step_width: 0.5}\nlimits: {lateral_max: 0.5}"), "");
}

TEST(Scenario, AccelerationFeedbackAutoIsModelOnTheRobotWhereThePlanIsTracked) {
  EXPECT_TRUE(parseScenario("mpc: {scheme: qp}\nplant: {type: robot}\n").mpc.model_acceleration);
  EXPECT_FALSE(parseScenario("mpc: {scheme: qp}\nplant: {type: lipm}\n").mpc.model_acceleration);
  EXPECT_TRUE(parseScenario("mpc: {scheme: adaptive}\nplant: {type: robot}\n").mpc.model_acceleration);
  EXPECT_FALSE(parseScenario("mpc: {scheme: tracking}\nplant: {type: robot}\n").mpc.model_acceleration);
  // Preview: the model's where walk-wbc tracks its CoP, the measured one else.
  EXPECT_FALSE(parseScenario("mpc: {scheme: preview}\nplant: {type: robot}\n").mpc.model_acceleration);
  EXPECT_TRUE(parseScenario("mpc: {scheme: preview}\nplant: {type: robot, cop_tracking: on}\n").mpc.model_acceleration);
  EXPECT_FALSE(parseScenario("mpc: {scheme: preview}\nplant: {type: lipm, cop_tracking: on}\n").mpc.model_acceleration);
  EXPECT_FALSE(parseScenario("mpc: {scheme: qp, acceleration: measured}\nplant: {type: robot}\n").mpc.model_acceleration);
  EXPECT_TRUE(parseScenario("mpc: {scheme: preview, acceleration: model}\n").mpc.model_acceleration);
  // toYaml writes the resolved choice, which reads back the same.
  const auto a = parseScenario("mpc: {scheme: qp}\nplant: {type: robot}\n");
  EXPECT_TRUE(parseScenario(toYaml(a)).mpc.model_acceleration);
  try {
    parseScenario("mpc: {acceleration: guessed}\n", "x.yaml");
    FAIL() << "accepted acceleration: guessed";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.acceleration"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("guessed"), std::string::npos) << e.what();
  }
}

TEST(Scenario, CopTrackingIsOffUnlessAskedForOnTheRobot) {
  const auto on = [](const std::string& text) { return copTracking(parseScenario(text).plant); };
  EXPECT_FALSE(on("mpc: {scheme: preview}\nplant: {type: robot}\n"));
  EXPECT_FALSE(on("mpc: {scheme: adaptive}\nplant: {type: robot}\n"));
  EXPECT_TRUE(on("mpc: {scheme: adaptive}\nplant: {type: robot, cop_tracking: on}\n"));
  EXPECT_FALSE(on("mpc: {scheme: adaptive}\nplant: {type: robot, cop_tracking: off}\n"));
  EXPECT_FALSE(on("mpc: {scheme: adaptive}\nplant: {type: lipm, cop_tracking: on}\n"));  // no robot
  // toYaml keeps the key, so a switched scheme resolves the acceleration anew.
  Scenario s = parseScenario("mpc: {scheme: qp}\nplant: {type: robot, cop_tracking: on}\n");
  switchScheme(s, lipm::Scheme::Preview);
  const Scenario back = parseScenario(toYaml(s));
  EXPECT_EQ(back.plant.cop_tracking, "on");
  EXPECT_TRUE(copTracking(back.plant));
  EXPECT_TRUE(back.mpc.model_acceleration);
  try {
    parseScenario("plant: {type: robot, cop_tracking: maybe}\n", "x.yaml");
    FAIL() << "accepted cop_tracking: maybe";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.cop_tracking"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("maybe"), std::string::npos) << e.what();
  }
}

TEST(Scenario, ShippedScenariosAllLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(WALK_SCENARIO_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(loadScenarioFile(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GT(n, 0);
}

TEST(Scenario, SwitchingTheSchemeKeepsTheModelInsetPeriodAndLimits) {
  Scenario s = parseScenario(
      "mpc: {scheme: preview, inset: 0.03, dt: 0.01}\nplant: {type: robot}\n"
      "limits: {lateral_max: 0.35, step_forward: 0.25}\n");
  s.mpc.lipm.com_height = 0.75;
  switchScheme(s, lipm::Scheme::Qp);
  const lipm::MpcParams qp = lipm::MpcParams::defaults(lipm::Scheme::Qp);
  EXPECT_EQ(s.mpc.scheme, lipm::Scheme::Qp);
  EXPECT_EQ(s.mpc.N, qp.N);  // the new scheme's own horizon
  EXPECT_DOUBLE_EQ(s.mpc.T, qp.T);
  EXPECT_DOUBLE_EQ(s.mpc.inset, 0.03);
  EXPECT_DOUBLE_EQ(s.mpc.control_period, 0.01);
  EXPECT_DOUBLE_EQ(s.mpc.lipm.com_height, 0.75);
  EXPECT_DOUBLE_EQ(s.lipmRun().mpc.limits.lateral_max, 0.35);
  EXPECT_DOUBLE_EQ(s.lipmRun().mpc.limits.step_forward, 0.25);
  EXPECT_TRUE(s.mpc.model_acceleration);  // auto: the model's for qp on the robot
  switchScheme(s, lipm::Scheme::Preview);
  EXPECT_FALSE(s.mpc.model_acceleration);  // and the measured one for preview
  EXPECT_DOUBLE_EQ(s.lipmRun().mpc.limits.lateral_max, 0.35);
}

}  // namespace
}  // namespace walk::scenario
