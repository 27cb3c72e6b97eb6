// walk-viz: the walk as a Foxglove 3D scene (viz/scene, viz/tf) at 50 Hz of plant time. See
// viz_service.hpp.
#include <CLI/CLI.hpp>

#include <cstdio>

#include <sys/resource.h>

#include "common/dds/participant.hpp"
#include "common/robot/robot_config.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"
#include "services/viz/viz_service.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "walk-viz: publishes the walk as Foxglove's SceneUpdate (viz/scene) and FrameTransforms (viz/tf): the robot's "
      "links, soles, support polygon, CoM, measured and planned CoP, CoP limits, footsteps and the push"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  std::string robot;
  app.add_option("--robot", robot,
                 "robot YAML (default: sim/models/hrp2like.yaml when the scenario's plant type is robot; without a "
                 "robot no links are drawn and the feet come from the footstep plan)")
      ->check(CLI::ExistingFile);
  walk::viz::VizSettings vs;
  int period = 20;
  app.add_option("--period-ticks", period, "plant ticks between scenes (20: 50 Hz of plant time)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  double inset = -1.0;
  app.add_option("--inset", inset, "CoP limits inside the feet [m] (default: the scenario's mpc.inset)")
      ->check(CLI::Range(0.0, 0.5));
  app.add_option("--arrow-scale", vs.scene.arrow_per_impulse, "push arrow length per impulse [m/(N s)]")
      ->check(CLI::Range(0.001, 1.0))
      ->capture_default_str();
  int nice = 19;
  app.add_option("--nice", nice,
                 "CPU priority (nice value) of walk-viz and its DDS threads: 19, the lowest, lets the control loop's "
                 "processes have the cores first; samples walk-viz misses meanwhile are dropped (BEST_EFFORT)")
      ->check(CLI::Range(0, 19))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Before any thread exists, so the DDS threads inherit it.
  if (setpriority(PRIO_PROCESS, 0, nice) != 0) std::perror("walk-viz: setpriority");
  return walk::service::runMain("walk-viz", [&] {
    walk::service::installStopHandlers();
    const auto sc = walk::service::loadScenario(common);
    vs.period_ticks = static_cast<std::uint64_t>(period);
    vs.scene.inset = inset >= 0.0 ? inset : sc.mpc.inset;
    std::optional<walk::robot::RobotConfig> rc;
    if (!robot.empty() || sc.plant.type == "robot")
      rc = walk::robot::loadRobotConfig(robot.empty() ? walk::robot::defaultRobotConfigPath() : robot);
    walk::dds::Participant participant("walk-viz", common.domain);
    walk::viz::VizService viz(participant, vs, rc);
    walk::service::ServiceLoop loop;
    loop.step = [&] { viz.step(std::chrono::milliseconds(100)); };
    loop.on_done = [&] {
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
      std::fprintf(stderr, "walk-viz: published %llu scenes, %.2f CPU s (all threads)\n",
                   static_cast<unsigned long long>(viz.published()), cpu);
    };
    walk::service::runService(viz.status(), loop);
    return 0;
  });
}
