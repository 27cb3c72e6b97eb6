// walk-injector: the scenario's perturbation, on schedule. See injector.hpp.
#include <CLI/CLI.hpp>

#include "common/dds/participant.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"
#include "services/perturbation_injector/injector.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-injector: publishes the scenario's push (mass M = fraction x robot mass, 0.5 m fall)"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain("walk-injector", [&] {
    walk::service::installStopHandlers();
    const auto sc = walk::service::loadScenario(common);
    walk::dds::Participant participant("walk-injector", common.domain);
    walk::injector::Injector inj(participant, sc);
    walk::service::ServiceLoop loop;
    loop.wait_for_peers = [&] {
      return inj.publishScheduled(std::chrono::milliseconds(static_cast<long>(common.startup_timeout * 1000)));
    };
    loop.missing_peers = "no reader of injector/perturbation (the plant) acknowledged the push";
    loop.step = [&] { inj.step(std::chrono::milliseconds(100)); };
    walk::service::runService(inj.status(), loop);
    return 0;
  });
}
