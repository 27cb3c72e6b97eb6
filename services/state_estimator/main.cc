// walk-estimator: CoM state from the plant's sensors. See estimator.hpp.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "common/dds/participant.hpp"
#include "common/robot/robot_config.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"
#include "services/state_estimator/estimator.hpp"
#include "services/state_estimator/robot_source.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-estimator: CoM state and measured CoP from joint encoders, IMU and ankle wrenches"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  std::string robot;
  walk::estimator::RobotSourceSettings rs;
  app.add_option("--robot", robot,
                 "robot YAML for the multibody plant (default: sim/models/hrp2like.yaml when the scenario's plant "
                 "type is robot)")
      ->check(CLI::ExistingFile);
  app.add_option("--velocity-filter", rs.velocity_filter, "CoM velocity low-pass time constant [s]")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--acceleration-filter", rs.acceleration_filter, "CoM acceleration low-pass time constant [s]")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--contact-on", rs.contact_on,
                 "touchdown: a foot is in contact once its ankle sensor's vertical force (plus the foot's weight) "
                 "exceeds this [N]")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--contact-off", rs.contact_off, "lift-off: a foot in contact leaves it below this [N] (< --contact-on)")
      ->check(CLI::Range(0.5, 10000.0))
      ->capture_default_str();
  bool realtime = false;
  app.add_flag("--realtime", realtime,
               "the plant runs by the wall clock: no flow-control waits for slow readers (in lockstep, every 1000 "
               "states, up to 0.5 s until every reader has acknowledged)");
  double corrupt_at = -1.0;
  app.add_option("--corrupt-at", corrupt_at,
                 "fault injection for tests: the CoM state at this plant time [s] goes out with a NaN position "
                 "(default: never)");
  CLI11_PARSE(app, argc, argv);
  if (!(rs.contact_off < rs.contact_on)) {
    std::fprintf(stderr, "walk-estimator: --contact-off (%g N) must be below --contact-on (%g N)\n", rs.contact_off, rs.contact_on);
    return 2;
  }
  return walk::service::runMain("walk-estimator", [&] {
    walk::service::installStopHandlers();
    walk::service::applyRealtimeOptions("walk-estimator", common);
    const auto sc = walk::service::loadScenario(common);
    walk::estimator::ComSource source;
    if (!robot.empty() || sc.plant.type == "robot") {
      auto src = std::make_shared<walk::estimator::RobotComSource>(
          walk::robot::loadRobotConfig(robot.empty() ? walk::robot::defaultRobotConfigPath() : robot), rs);
      source = [src](const walk::msg::PlantState& s, walk::msg::ComState& out) { return (*src)(s, out); };
    }
    walk::dds::Participant participant("walk-estimator", common.domain);
    walk::estimator::Estimator est(participant, sc, source);
    est.setFlowControl(!realtime);
    est.setCorruptAt(corrupt_at);
    walk::service::ServiceLoop loop;
    loop.wait_for_peers = [&] {
      return est.waitForPeers(std::chrono::milliseconds(static_cast<long>(common.startup_timeout * 1000)));
    };
    loop.missing_peers = "no plant/state writer or estimator/com_state reader within the startup timeout";
    loop.step = [&] { est.step(std::chrono::milliseconds(100)); };
    loop.on_done = [&] {
      std::fprintf(stderr, "walk-estimator: published %llu com states\n", static_cast<unsigned long long>(est.published()));
    };
    walk::service::runService(est.status(), loop);
    return 0;
  });
}
