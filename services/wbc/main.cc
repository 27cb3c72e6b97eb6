// walk-wbc: the whole-body controller service. See wbc_service.hpp.
#include <CLI/CLI.hpp>

#include "common/dds/participant.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"
#include "services/wbc/wbc_service.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-wbc: tracks the MPC's CoM plan and the footstep plan with whole-body IK and inverse dynamics"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  walk::wbc::WbcServiceOptions o;
  app.add_option("--robot", o.robot_config, "robot YAML (default: sim/models/hrp2like.yaml)")->check(CLI::ExistingFile);
  app.add_flag("--stabilizer", o.settings.stabilizer,
               "add the CoM stabilizer (gain x (reference - measured CoM)) on top of tracking (default off)");
  app.add_option("--stabilizer-gain", o.settings.stabilizer_gain, "stabilizer gain (default 1)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--reference-blend", o.reference_blend,
                 "on each plan the CoM reference restarts from (1 - b) x its own state + b x the plan's horizon[0] "
                 "(default 0: the plans' jerks drive the controller's own cart-table state)")
      ->check(CLI::Range(0.0, 1.0));
  double velocity_blend = -1.0;
  app.add_option("--reference-velocity-blend", velocity_blend,
                 "on each plan the CoM reference's velocity moves by b x its difference from the plan's horizon[0] "
                 "(the measured velocity), so that the reference takes a push's velocity instead of the servos "
                 "fighting it (default -1, auto: 0.05 for the adaptive scheme untracked, 0 otherwise)")
      ->check(CLI::Range(-1.0, 1.0));
  std::string land = "auto";
  app.add_option("--land-on-contact", land,
                 "a swing foot past half its swing that carries more than --touchdown-force lands where it is, then, "
                 "instead of pressing on to the planned foothold and time (auto: on for the adaptive scheme, whose MPC "
                 "takes the touchdown the estimator senses; off for the paper's fixed-timing schemes)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--touchdown-force", o.touchdown_force,
                 "[N] vertical load (ankle sensor plus the foot's weight) of a sensed touchdown (the estimator's)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--touchdown-settle", o.touchdown_settle,
                 "[s] a foot landed on contact: 0, its target stops where it is; > 0, it comes to rest within that "
                 "time in x, y and yaw (some v t / 2 further)")
      ->check(CLI::Range(0.0, 0.2))
      ->capture_default_str();
  app.add_option("--touchdown-settle-z", o.touchdown_settle_z, "[s] the same for its height")
      ->check(CLI::Range(0.0, 0.2))
      ->capture_default_str();
  app.add_option("--plan-timeout", o.plan_timeout,
                 "seconds to wait for the first MPC plan (and, with the stabilizer, for a CoM state) before failing")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  app.add_option("--plan-deadline", o.plan_deadline,
                 "seconds (wall) an MPC tick's plan may take once walking; past it the controller plays the rest of "
                 "the last horizon and brings the robot to rest in double support (status degraded). 0: no wall-clock "
                 "limit (lockstep): the plan is waited for until walk-mpc's writer is lost (DDS liveliness)")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  app.add_option("--rest-omega", o.rest_omega, "natural frequency [rad/s] of the CoM motion to rest in the fallback")
      ->check(CLI::Range(0.5, 10.0))
      ->capture_default_str();
  std::string wrenches = "planned";
  app.add_option("--wrenches", wrenches,
                 "contact wrenches of the feed-forward inverse dynamics: planned (the cart-table ZMP's force split "
                 "over the feet in contact) or measured (the ankle sensors of the state answered)")
      ->check(CLI::IsMember({"planned", "measured"}))
      ->capture_default_str();
  app.add_option("--plan-wait", o.plan_wait,
                 "real time: seconds an MPC tick waits for its plan before its command goes out with the plan in "
                 "force (the late plan is taken as soon as it comes; the fallback only after --plan-deadline); < 0: "
                 "wait for it (lockstep)")
      ->capture_default_str();
  std::string cop_tracking = "scenario";
  app.add_option("--cop-tracking", cop_tracking,
                 "CoP tracking: ankle admittance, foot force-difference and early-touchdown control from the ankle "
                 "sensors make the contact CoP follow the MPC's planned CoP; scenario: the scenario's "
                 "plant.cop_tracking (off by default; README, \"CoP tracking\")")
      ->check(CLI::IsMember({"scenario", "on", "off"}))
      ->capture_default_str();
  app.add_option("--cop-ankle-gain", o.settings.cop.ankle_gain,
                 "CoP tracking: foot rotation rate per metre of CoP error at full load [rad/(s m)]")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--cop-ankle-leak", o.settings.cop.ankle_leak, "CoP tracking: foot rotation leak time constant [s]")
      ->check(CLI::Range(0.001, 100.0))
      ->capture_default_str();
  app.add_option("--cop-force-gain", o.settings.cop.force_gain,
                 "CoP tracking: foot height-difference rate per newton of force-difference error [m/(s N)]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--cop-force-leak", o.settings.cop.force_leak, "CoP tracking: foot height-difference leak time constant [s]")
      ->check(CLI::Range(0.001, 100.0))
      ->capture_default_str();
  app.add_option("--cop-com-leak", o.settings.cop.com_leak, "CoP tracking: CoM offset leak time constant [s]")
      ->check(CLI::Range(0.001, 1e6))
      ->capture_default_str();
  app.add_option("--cop-max-com-offset", o.settings.cop.max_com_offset, "CoP tracking: largest CoM offset [m]")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  app.add_option("--cop-touch-gain", o.settings.cop.touch_gain,
                 "CoP tracking: a foot down before its planned touchdown rises at this rate per newton it carries "
                 "[m/(s N)]; 0: off")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--cop-touch-leak", o.settings.cop.touch_leak,
                 "CoP tracking: after the planned touchdown, the time constant that hands the load over [s]")
      ->check(CLI::Range(0.001, 100.0))
      ->capture_default_str();
  bool no_dynamics_filter = false;
  app.add_flag("--no-dynamics-filter", no_dynamics_filter,
               "leave out the dynamics filter (default on: the whole model's CoP error of the planned motion, "
               "evaluated --dynamics-filter-preview ahead, corrects the CoM reference by preview control)");
  bool dynamics_filter = false;
  app.add_flag("--dynamics-filter", dynamics_filter,
               "the dynamics filter on even where --no-dynamics-filter is also given (walk-launch --realtime gives it)");
  app.add_option("--dynamics-filter-preview", o.settings.dynamics_filter.preview,
                 "dynamics filter: how far ahead the planned motion is evaluated [s] (a multiple of 5 ms)")
      ->check(CLI::Range(0.005, 1.5))
      ->capture_default_str();
  app.add_option("--dynamics-filter-feedback", o.settings.dynamics_filter.residual_gain,
                 "gain of the dynamics filter's feedback on the CoP difference its correction left (0 off)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--dynamics-filter-feedback-time", o.settings.dynamics_filter.residual_time,
                 "[s] how fast that feedback's share fades over the preview window (0: 0.05 s with the lookahead, "
                 "0.02 s without it, the adaptive scheme)")
      ->check(CLI::Range(0.0, 2.0));
  app.add_option("--dynamics-filter-rq", o.settings.dynamics_filter.r_over_q,
                 "dynamics filter: R/Q of its preview controller")
      ->check(CLI::Range(1e-12, 1.0))
      ->capture_default_str();
  bool no_pipeline = false;
  app.add_flag("--no-pipeline", no_pipeline,
               "compute each command only once its tick's state has arrived (default: between MPC ticks, the next "
               "command is computed while the plant steps; it does not depend on the state)");
  CLI11_PARSE(app, argc, argv);
  o.pipeline = !no_pipeline;
  o.settings.dynamics_filter.enabled = dynamics_filter || !no_dynamics_filter;
  o.settings.measured_wrenches = wrenches == "measured";
  return walk::service::runMain("walk-wbc", [&] {
    walk::service::installStopHandlers();
    walk::service::applyRealtimeOptions("walk-wbc", common);
    o.scenario = walk::service::loadScenario(common);
    o.cop_tracking = cop_tracking == "scenario" ? walk::scenario::copTracking(o.scenario.plant)
                                                : cop_tracking == "on";
    o.land_on_contact = land == "on" || (land == "auto" && o.scenario.mpc.scheme == walk::lipm::Scheme::Adaptive);
    o.reference_velocity_blend =
        velocity_blend >= 0.0 ? velocity_blend
                              : walk::wbc::autoVelocityBlend(o.scenario.mpc.scheme, o.cop_tracking);
    std::fprintf(stderr,
                 "walk-wbc: CoP tracking %s (--cop-tracking %s, plant.cop_tracking %s, scheme %s), reference "
                 "velocity blend %g, land on contact %s\n",
                 o.cop_tracking ? "on" : "off", cop_tracking.c_str(), o.scenario.plant.cop_tracking.c_str(),
                 walk::lipm::to_string(o.scenario.mpc.scheme), o.reference_velocity_blend,
                 o.land_on_contact ? "on" : "off");
    walk::dds::Participant participant("walk-wbc", common.domain);
    walk::wbc::WbcService wbc(participant, o);
    walk::service::ServiceLoop loop;
    loop.wait_for_peers = [&] {
      return wbc.waitForPeers(std::chrono::milliseconds(static_cast<long>(common.startup_timeout * 1000)));
    };
    loop.missing_peers = "no plant/state writer, wbc/joint_command reader or footstep plan within the startup timeout";
    loop.step = [&] { wbc.step(std::chrono::milliseconds(100)); };
    loop.on_done = [&] {
      std::fprintf(stderr,
                   "walk-wbc: published %llu commands (%llu computed ahead, %llu of those undone; %llu late plans; "
                   "%llu plans moved the footsteps, %llu feet landed on contact before their time); whole-body step "
                   "median %.1f us\n",
                   static_cast<unsigned long long>(wbc.published()), static_cast<unsigned long long>(wbc.aheadUsed()),
                   static_cast<unsigned long long>(wbc.aheadUndone()), static_cast<unsigned long long>(wbc.latePlans()),
                   static_cast<unsigned long long>(wbc.adaptedPlans()),
                   static_cast<unsigned long long>(wbc.earlyLandings()), wbc.medianComputeUs());
    };
    walk::service::runService(wbc.status(), loop);
    return 0;
  });
}
