// walk-planner: footstep plans from walk commands. See planner.hpp.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "common/dds/participant.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"
#include "services/footstep_planner/planner.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-planner: footsteps, support phases and CoP bounds from walk commands"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  bool no_initial = false;
  app.add_flag("--no-initial-plan", no_initial, "wait for a walk command instead of publishing the scenario's walk");
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain("walk-planner", [&] {
    walk::service::installStopHandlers();
    const auto sc = walk::service::loadScenario(common);
    walk::dds::Participant participant("walk-planner", common.domain);
    walk::planner::Planner planner(participant, sc);
    walk::service::ServiceLoop loop;
    loop.wait_for_peers = [&] {
      if (!no_initial) planner.publishInitial();
      return true;
    };
    loop.step = [&] { planner.step(std::chrono::milliseconds(100)); };
    walk::service::runService(planner.status(), loop);
    const auto c = planner.commandCounts();
    if (c.arrived > 0 || c.refused > 0)
      std::printf("walk-planner: %llu walk commands arrived, %llu applied, %llu refused in %llu floods\n",
                  static_cast<unsigned long long>(c.arrived), static_cast<unsigned long long>(c.applied),
                  static_cast<unsigned long long>(c.refused), static_cast<unsigned long long>(c.floods));
    return 0;
  });
}
