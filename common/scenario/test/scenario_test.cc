#include <gtest/gtest.h>

#include <filesystem>

#include "scenario/scenario.hpp"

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

TEST(Scenario, AccelerationFeedbackAutoIsModelForQpOnTheRobotOnly) {
  EXPECT_TRUE(parseScenario("mpc: {scheme: qp}\nplant: {type: robot}\n").mpc.model_acceleration);
  EXPECT_FALSE(parseScenario("mpc: {scheme: qp}\nplant: {type: lipm}\n").mpc.model_acceleration);
  EXPECT_FALSE(parseScenario("mpc: {scheme: preview}\nplant: {type: robot}\n").mpc.model_acceleration);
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

TEST(Scenario, ShippedScenariosAllLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(WALK_SCENARIO_DIR)) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(loadScenarioFile(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GT(n, 0);
}

}  // namespace
}  // namespace walk::scenario
