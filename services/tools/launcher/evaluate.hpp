#pragma once
// Evaluation of a recorded run (MCAP): per-topic completeness and the survival criteria of
// DESIGN.md, from ground truth and the footstep plan in force at each tick.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/lipm/simulate.hpp"
#include "services/tools/recording/recording.hpp"

namespace walk::launcher {

struct TopicCount {
  std::uint64_t count = 0;
  std::uint64_t first_tick = 0, last_tick = 0;
  std::uint64_t distinct_ticks = 0;
  std::uint64_t missing_ticks = 0;  ///< between first and last, at the topic's period
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;   ///< samples whose tick is before the one recorded just before
  /// The longest wall-clock wait [ns of log time] from one tick's first sample to the next tick's
  /// (for mpc/com_plan with a hot standby: the failover), and the tick before it.
  std::uint64_t max_gap_ns = 0, max_gap_after_tick = 0;
  std::map<std::uint64_t, std::uint64_t> first_seen_ns;  ///< tick -> log time of its first sample
  /// The longest wall-clock wait [ns] from one tick's first sample to the next tick's, over the
  /// ticks from `tick` - `window` to `tick` + `window` (e.g. around the moment an MPC was killed).
  std::uint64_t longestWaitNear(std::uint64_t tick, std::uint64_t window) const;
};

/// From the plant's state of a tick to the answer the plant waits for (wbc/joint_command on the
/// robot, mpc/com_plan on the reduced plant), by source timestamps [ms].
struct CommandLatency {
  std::string topic;
  std::uint64_t count = 0;  ///< ticks with both samples
  double median_ms = 0, p99_ms = 0, max_ms = 0;
  std::uint64_t over_1ms = 0;  ///< answers later than one plant period
};

struct Evaluation {
  std::string file;
  bool truncated = false;
  std::map<std::string, std::uint64_t> messages;  ///< per topic, every topic in the file
  std::map<std::string, TopicCount> ticks;        ///< per tick-carrying topic of ours
  std::vector<lipm::TickRecord> samples;          ///< ground truth, one per plant tick
  /// The adaptive scheme: the samples' bounds are the adapted footsteps' (the last plan's); these
  /// are the walk's true bounds at the same samples, before adaptation (empty otherwise).
  std::vector<lipm::Box> walk_bounds;
  lipm::RunSummary summary;                       ///< CoP margins over every plant tick
  bool fell = false;
  double max_tilt_deg = 0;
  double min_com_height = 1e9;
  double impact_start = -1, impact_end = -1;      ///< window excluded from the CoP check
  double min_margin_true_outside_impact = 1e9;
  int relaxed_plans = 0, failed_plans = 0;
  bool survived = false;
  std::string reason;                             ///< why not, if not
  /// On the robot the run's verdict is the robot evaluation's (CoP in the soles in contact, steps,
  /// falls: services/tools/robot_eval/robot_eval.hpp), set by walk-launch: then `verdict_by` names it and this
  /// evaluation's own check (CoP in the planned support boxes) is kept as plan_check_*.
  std::string verdict_by;
  bool plan_check_survived = false;
  std::string plan_check_reason;
  double failover_ms = -1;                        ///< set by walk-launch --standby --mpc-die-at
  CommandLatency command_latency;
  std::string toJson() const;
};

/// Reads `path` and evaluates it. `inset` is the scheme's CoP inset [m]; `impact_window` [s]
/// after each perturbation is excluded from the true-support check (the impact itself).
/// Throws std::runtime_error if the file cannot be read.
Evaluation evaluateRecording(const std::string& path, double inset, double impact_window = 0.05);
/// The same over several files of one run (a recorder restarted after a crash), in order.
Evaluation evaluateRecordings(const std::vector<std::string>& paths, double inset, double impact_window = 0.05);
/// The same on a recording already read (services/tools/recording).
Evaluation evaluate(const recording::Recording& rec, double inset, double impact_window = 0.05);

/// Writes the paper-style figure of a run: CoM thick, CoP thin, limits dashed, lateral and
/// sagittal, with the MPC's planned CoP when present.
void plotEvaluation(const Evaluation& e, const std::string& png, const std::string& title, double inset);

}  // namespace walk::launcher
