#pragma once
// The launch topology as data: which processes a scenario's run starts, with which arguments and
// environment, in which role, and what the launcher does when one of them dies. Pure functions of
// the scenario and the options: no process is started, no file is touched (walk-launch --describe
// prints the result; topology_test checks it).

#include <map>
#include <string>
#include <vector>

#include "common/scenario/scenario.hpp"
#include "services/tools/launcher/launcher.hpp"

namespace walk::launcher {

/// What walk-launch's command line decides about the processes (the rest of its options are about
/// the run itself: output folder, timeout, evaluation).
struct LaunchOptions {
  std::string bin;            ///< folder of the walk-* executables
  std::string scenario_path;  ///< absolute path of the scenario YAML
  std::string mcap;           ///< the recorder's output file
  int domain = 0;
  bool realtime = false;
  bool record = true;
  bool standby = false;
  std::string viz = "auto";      ///< on, off, auto (on for robot runs)
  int rt_priority = -1;          ///< SCHED_FIFO priority of the chain; -1: the default of the plant type
  int spin_us = -1;              ///< readers' polling [us]; -1: the default of the plant type and policy
  double owned_deadline_ms = -1; ///< mpc/com_plan's DDS deadline; -1: 20 in real time, else the QoS file's
  double mpc_die_at = -1;        ///< fault injection: the primary MPC kills itself at this plant time
  bool ros2 = false;             ///< ROS 2 names on the wire
  std::string security_dir;      ///< DDS Security folder of every process (--secure); "": the environment's
  int foxglove_port = -1;        ///< walk-foxglove-bridge on this TCP port (0: any free one); -1: no bridge
  std::string foxglove_address = "127.0.0.1";  ///< the bridge's listening address (loopback by default)
  std::vector<std::string> plant_args, wbc_args, mpc_args, estimator_args, bridge_args;  ///< extra arguments
  std::vector<std::string> recorder_args;  ///< extra arguments of walk-recorder, kept on a restart
};

struct Topology {
  std::vector<ProcessSpec> processes;  ///< in start order; the plant last
  std::string require;                 ///< the services the plant waits for before tick 0
  std::string expect;                  ///< the streams the recorder must subscribe to before it is ready
  std::map<std::string, std::string> env;  ///< the children's environment (WALK_*), "" = unset
  int rt_priority = 0;                 ///< resolved
  int spin_us = 0;                     ///< resolved
  bool robot = false;
  const ProcessSpec& plant() const { return processes.back(); }
};

/// The processes of one run. Throws std::invalid_argument on options that cannot go together
/// (a FIFO priority below 11, --ros2 with a standby).
Topology makeTopology(const scenario::Scenario& sc, const LaunchOptions& o);

/// The line scripts parse (plant=EXE push=0|1 duration=S ticks=N require=LIST expect=LIST), then
/// one line per process: "process NAME ROLE ARGV..." and one per variable: "env NAME=VALUE".
std::string describe(const scenario::Scenario& sc, const Topology& t);

/// What the launcher does when a child exits during the run.
enum class OnDeath {
  Finish,    ///< the plant ended cleanly: the run is over
  Restart,   ///< start it again (the recorder, on a new file, from now on: --live)
  Degrade,   ///< go on without it (its last samples stay in force, or the controller rests)
  FailOver,  ///< go on: its partner takes over (a hot-standby MPC pair)
  FailRun,   ///< stop everything, exit 3
};
const char* toString(OnDeath d);

/// The supervision table (README, "Reliability"):
///
///   role        clean exit     any other death
///   plant       Finish         FailRun
///   recorder    Restart        Restart        FailRun if it lived less than kRestartMinLife:
///                                             a recorder that cannot start (a bad argument, a
///                                             folder it cannot write) fails the same way again
///   planner     Degrade        Degrade        its footstep plan is TRANSIENT_LOCAL, in force
///   injector    Degrade        Degrade        its push request likewise
///   mpc         FailOver if the other MPC lives, else Degrade on the robot (the controller
///               brings it to rest), else FailRun
///   bridge      Degrade        Degrade        walk-foxglove-bridge only reads: the walk goes on
///   others      FailRun        FailRun
///
/// `run_failing`: the run is already failing (then nothing is restarted or degraded). `lived_s`:
/// how long the process ran [s].
OnDeath onDeath(Role role, bool clean_exit, bool partner_alive, bool robot, bool run_failing, double lived_s);

/// Under SCHED_FIFO, how far below the plant's priority the processes outside the 1 kHz chain run
/// (walk-planner, walk-injector, walk-viz, and walk-launch itself with what it starts that takes
/// no priority of its own, the Foxglove bridge).
inline constexpr int kBelowChain = 20;

/// A recorder that dies sooner after its start is not restarted [s].
inline constexpr double kRestartMinLife = 1.0;

}  // namespace walk::launcher
