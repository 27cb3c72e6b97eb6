// walk-plant: the Simbody robot of the distributed system (lockstep master). See plant_service.hpp.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "common/lipm/plant_period.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/status_publisher.hpp"
#include "sim/plant/plant_service.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-plant: the Simbody robot (contact, joint servos, sensors, ground truth) at 1 kHz, lockstep master"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  bool realtime = false;
  std::string require = "walk-estimator,walk-mpc,walk-planner,walk-wbc";
  std::string robot;
  double command_timeout = 10.0, imu_noise = 0.0;
  unsigned seed = 1;
  app.add_flag("--realtime", realtime, "pace by the wall clock and count missed deadlines (default: lockstep)");
  app.add_option("--require", require, "comma-separated services that must be ready before tick 0 ('' for none)");
  app.add_option("--robot", robot, "robot YAML (default: sim/models/hrp2like.yaml)")->check(CLI::ExistingFile);
  double stop_after_fall = 0.5;
  app.add_option("--stop-after-fall", stop_after_fall,
                 "seconds after the fall flag rises when the run ends (0: run to the scenario's end)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--command-timeout", command_timeout, "lockstep: seconds to wait for one joint command before failing")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--imu-noise", imu_noise,
                 "IMU noise scale: 1 = 1 mrad orientation, 2 mrad/s gyro, 0.02 m/s^2 accelerometer (default 0)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--seed", seed, "noise seed");
  double accuracy = 1e-2;
  app.add_option("--accuracy", accuracy, "integrator (CPodes) relative accuracy (default 1e-2)")
      ->check(CLI::Range(1e-6, 0.1));
  double drop_commands = 0.0, hold_extrapolate = 0.02;
  app.add_option("--drop-commands", drop_commands,
                 "fault injection: treat this fraction of the joint commands (drawn from --seed) as lost, as a missed "
                 "real-time deadline is (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--hold-extrapolate", hold_extrapolate,
                 "a lost command: the servo reference goes on at its last velocity for this many seconds, then stops "
                 "(0: stop at once)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  bool pace = false;
  app.add_flag("--pace", pace,
               "lockstep: no faster than the wall clock (tick k not before k ms after the start); answers are "
               "still awaited, so nothing is a missed deadline (deploy/soak.sh)");
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain("walk-plant", [&] {
    walk::service::installStopHandlers();
    walk::service::applyRealtimeOptions("walk-plant", common);
    walk::sim::PlantServiceOptions o;
    o.scenario = walk::service::loadScenario(common);
    o.robot_config = robot;
    o.realtime = realtime || o.scenario.plant.mode == "realtime";
    o.startup_timeout = common.startup_timeout;
    o.command_timeout = command_timeout;
    o.pace = pace;
    o.stop_after_fall = stop_after_fall;
    o.imu_noise = imu_noise;
    o.seed = seed;
    o.accuracy = accuracy;
    o.verbose = common.verbose;
    o.drop_commands = drop_commands;
    o.hold_extrapolate = hold_extrapolate;
    o.require = walk::service::splitList(require);
    walk::dds::Participant participant("walk-plant", common.domain);
    walk::sim::PlantService plant(participant, o);
    walk::service::publishFailure(
        plant.status(),
        [&] {
          const auto r = plant.run();
          for (const auto& p : plant.plant().perturbations())
            if (p.started)
              std::printf("walk-plant: perturbation at t=%.3f s transferred (%.2f, %.2f, %.2f) N s\n", p.request.time,
                          p.impulse.x(), p.impulse.y(), p.impulse.z());
          std::printf(
              "walk-plant: %llu ticks in %.3f s wall, real-time factor %.2f, %llu missed deadlines, "
              "%llu perturbations applied, %llu commands dropped; plant alone %.2f x real time (%.3f CPU s per simulated s)%s\n",
              static_cast<unsigned long long>(r.ticks), r.wall_s, r.real_time_factor,
              static_cast<unsigned long long>(r.missed_deadlines),
              static_cast<unsigned long long>(r.perturbations_applied),
              static_cast<unsigned long long>(r.dropped_commands), r.plant_real_time_factor, r.plant_cpu_per_sim_s,
              r.fell ? "; FALL" : "");
          if (r.perturbations_refused > 0)
            std::printf("%s: %s\n", "walk-plant",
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
