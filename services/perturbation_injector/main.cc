// walk-injector: the scenario's perturbation, on schedule. See injector.hpp.
#include <CLI/CLI.hpp>

#include "dds/participant.hpp"
#include "service/service.hpp"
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
    if (!inj.publishScheduled(std::chrono::milliseconds(static_cast<long>(common.startup_timeout * 1000)))) {
      inj.status().publishError(walk::dds::status::kFailed, "no reader of injector/perturbation acknowledged the push");
      throw std::runtime_error("no reader of injector/perturbation (the plant) acknowledged the push");
    }
    inj.status().publish(walk::dds::status::kReady);
    while (!walk::service::stopRequested()) inj.step(std::chrono::milliseconds(100));
    inj.status().publish(walk::dds::status::kDone);
    inj.status().writer().waitForAcknowledgments(std::chrono::milliseconds(300));
    return 0;
  });
}
