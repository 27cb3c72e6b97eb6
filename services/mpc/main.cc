// walk-mpc: the tracking, preview, qp or adaptive scheme as a service. See mpc_service.hpp.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

#include "common/dds/participant.hpp"
#include "common/service/lifecycle.hpp"
#include "common/service/process.hpp"
#include "services/mpc/mpc_service.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-mpc: Wieber 2006 MPC (tracking | preview | qp) every control period"};
  walk::service::CommonOptions common;
  walk::service::addCommonOptions(app, common);
  std::string scheme;
  std::string name = "walk-mpc";
  int strength = 100;
  std::optional<int> N;
  std::optional<double> T;
  double die_at = -1.0;
  app.add_option("--die-at", die_at,
                 "fault injection for tests: SIGKILL itself at this plant time [s] (default: never)");
  double corrupt_at = -1.0;
  app.add_option("--corrupt-at", corrupt_at,
                 "fault injection for tests: the plan at this plant time [s] goes out with a NaN jerk and horizon "
                 "(default: never)");
  app.add_option("--scheme", scheme, "override the scenario's scheme")->check(CLI::IsMember({"tracking", "preview", "qp", "adaptive"}));
  app.add_option("--T", T, "override the horizon interval [s]");
  app.add_option("--N", N, "override the horizon length");
  app.add_option("--name", name, "service name on system/status");
  app.add_option("--strength", strength, "ownership strength of mpc/com_plan (a hot standby runs lower)")
      ->check(CLI::Range(0, 1000000));
  std::string sensed = "auto";
  app.add_option("--sensed-touchdown", sensed,
                 "adaptive scheme: land the swing foot when the estimator sees both feet down (after half the "
                 "single support), not only at the planned time; auto: on when the scenario's plant is the robot")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  bool realtime = false;
  app.add_flag("--realtime", realtime,
               "the plant runs by the wall clock: no flow-control waits for slow readers (in lockstep, every 200 "
               "plans, up to 0.5 s until every reader has acknowledged)");
  CLI11_PARSE(app, argc, argv);
  return walk::service::runMain(name, [&] {
    walk::service::installStopHandlers();
    walk::service::applyRealtimeOptions(name, common);
    auto sc = walk::service::loadScenario(common);
    if (!scheme.empty()) walk::scenario::switchScheme(sc, walk::lipm::parseScheme(scheme));
    if (T) sc.mpc.T = *T;
    if (N) sc.mpc.N = *N;
    sc.validate();
    walk::dds::Participant participant(name, common.domain);
    walk::mpc::MpcService svc(participant, sc, name, strength);
    svc.setDieAt(die_at);
    svc.setCorruptAt(corrupt_at);
    svc.setFlowControl(!realtime);
    svc.setSensedTouchdown(sensed == "on" || (sensed == "auto" && sc.plant.type == "robot"));
    walk::service::ServiceLoop loop;
    loop.wait_for_peers = [&] {
      return svc.waitForPeers(std::chrono::milliseconds(static_cast<long>(common.startup_timeout * 1000)));
    };
    loop.missing_peers = "no estimator/com_state writer, mpc/com_plan reader or footstep plan within the startup timeout";
    loop.step = [&] { svc.step(std::chrono::milliseconds(20)); };
    loop.on_done = [&] {
      std::fprintf(stderr,
                   "%s: published %llu plans and %llu repeats; %llu malformed com_state samples refused; %d early "
                   "touchdowns sensed\n",
                   name.c_str(), static_cast<unsigned long long>(svc.plansPublished()),
                   static_cast<unsigned long long>(svc.plansRepeated()),
                   static_cast<unsigned long long>(svc.malformedStates()), svc.earlyTouchdowns());
    };
    walk::service::runService(svc.status(), loop);
    return 0;
  });
}
