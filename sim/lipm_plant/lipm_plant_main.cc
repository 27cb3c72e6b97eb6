// walk-lipm-plant: the reduced (cart-table) plant of the distributed system. See lipm_plant.hpp.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "common/lipm/plant_period.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/status_publisher.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"
#include "sim/lipm_plant/lipm_plant.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-lipm-plant: the reduced plant (cart-table model at 1 kHz, lockstep master)"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  bool realtime = false;
  std::string require = "walk-estimator,walk-mpc,walk-planner";
  double plan_timeout = 10.0;
  app.add_flag("--realtime", realtime, "pace by the wall clock and count missed deadlines (default: lockstep)");
  app.add_option("--require", require, "comma-separated services that must be ready before tick 0 ('' for none)");
  app.add_option("--plan-timeout", plan_timeout, "lockstep: seconds to wait for one plan before failing")
      ->check(CLI::Range(0.01, 3600.0));
  bool pace = false;
  app.add_flag("--pace", pace,
               "lockstep: no faster than the wall clock (tick k not before k ms after the start); answers are "
               "still awaited, so nothing is a missed deadline (deploy/soak.sh)");
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain("walk-lipm-plant", [&] {
    walk::service::installStopHandlers();
    walk::service::applyRealtimeOptions("walk-lipm-plant", common);
    walk::sim::LipmPlantOptions o;
    o.scenario = walk::service::loadScenario(common);
    o.realtime = realtime || o.scenario.plant.mode == "realtime";
    o.startup_timeout = common.startup_timeout;
    o.plan_timeout = plan_timeout;
    o.pace = pace;
    o.verbose = common.verbose;
    o.require = walk::service::splitList(require);
    walk::dds::Participant participant("walk-lipm-plant", common.domain);
    walk::sim::LipmPlant plant(participant, o);
    walk::service::publishFailure(
        plant.status(),
        [&] {
          const auto r = plant.run();
          std::printf(
              "walk-lipm-plant: %llu ticks in %.3f s wall, real-time factor %.2f, %llu missed deadlines, "
              "%llu perturbations applied, %llu states published\n",
              static_cast<unsigned long long>(r.ticks), r.wall_s, r.real_time_factor,
              static_cast<unsigned long long>(r.missed_deadlines),
              static_cast<unsigned long long>(r.perturbations_applied), static_cast<unsigned long long>(r.ticks + 1));
          if (r.perturbations_refused > 0)
            std::printf("%s: %s\n", "walk-lipm-plant",
                        walk::service::floodMessage(r.perturbations_refused, walk::dds::topics::kPerturbation).c_str());
          std::fflush(stdout);
          plant.status().publish(walk::dds::status::kDone, r.ticks, static_cast<double>(r.ticks) * walk::kPlantPeriod);
          walk::service::armExitWatchdog(5.0, 0);
          plant.status().writer().waitForAcknowledgments(std::chrono::milliseconds(500));
        },
        std::chrono::milliseconds(500));
    return 0;
  });
}
