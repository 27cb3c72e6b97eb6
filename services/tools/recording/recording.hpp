#pragma once
// One reader of walk recordings for the offline analysers (walk-launch's evaluation,
// walk-robot-eval, walk-report): reads one or several MCAP files of one run (a recorder
// restarted after a crash leaves several, in order), renames rosbag2-profile topics to the plain
// ones, decodes every sample of our topics once, and builds the per-tick table each analyser
// used to build on its own: tick -> that tick's first sample on each per-tick topic.
// Setup/offline only (allocates freely).

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/mcap/mcap.hpp"
#include "common/dds/types.hpp"

namespace walk::recording {

/// One decoded sample: the message, the recorder's log time and the writer's source timestamp
/// [ns since the epoch], and its position in the run's recorded order (over all files).
template <class T>
struct Sample {
  std::size_t seq = 0;
  std::uint64_t log_ns = 0;
  std::uint64_t publish_ns = 0;
  T msg;
};

/// What a topic holds, in the files' order.
struct TopicInfo {
  std::string topic;
  std::string type;  ///< the schema name, else the channel's dds.type_name metadata
  std::uint64_t count = 0;
  std::uint64_t first_ns = 0, last_ns = 0;  ///< min / max log time
  /// Messages on one of our topics that did not decode as the topic's type (wrong type name,
  /// malformed CDR); they are counted here and nowhere else.
  std::uint64_t undecodable = 0;
};

/// Indices into the streams of one tick's first sample, or kNone.
struct TickRow {
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t truth = kNone, state = kNone, estimate = kNone, plan = kNone, command = kNone, diagnostics = kNone;
};

struct Recording {
  std::vector<std::string> files;
  bool truncated = false;   ///< some file ends inside a record or before its footer
  std::string truncation;   ///< why, per truncated file
  std::vector<std::string> warnings;
  /// The raw messages of every file, channels renumbered to be unique over the files (for
  /// exports that walk every topic, such as walk-report --csv).
  mcap::McapFile raw;
  std::map<std::string, TopicInfo> topics;  ///< every topic of the files

  // Our topics' samples, decoded, in recorded order.
  std::vector<Sample<msg::GroundTruth>> truth;          ///< plant/ground_truth
  std::vector<Sample<msg::PlantState>> states;          ///< plant/state
  std::vector<Sample<msg::ComState>> estimates;         ///< estimator/com_state
  std::vector<Sample<msg::ComPlan>> plans;              ///< mpc/com_plan
  std::vector<Sample<msg::JointCommand>> commands;      ///< wbc/joint_command
  std::vector<Sample<msg::WbcDiagnostics>> diagnostics; ///< wbc/diagnostics
  std::vector<Sample<msg::FootstepPlan>> footstep_plans;  ///< planner/footstep_plan
  std::vector<Sample<msg::Perturbation>> perturbations;   ///< injector/perturbation

  /// tick -> the first sample of that tick on each per-tick topic.
  std::map<std::uint64_t, TickRow> ticks;

  /// The tick's row, or nullptr.
  const TickRow* row(std::uint64_t tick) const;
  /// The ground truth of a tick (its first sample), or nullptr; likewise for the other topics.
  const msg::GroundTruth* truthAt(std::uint64_t tick) const;
  const msg::PlantState* stateAt(std::uint64_t tick) const;
  const msg::ComPlan* planOfTick(std::uint64_t tick) const;
  /// The CoM plan in force at `tick`: the first sample of the last tick at or before it with a
  /// plan that has a horizon, at most `max_age` ticks old; nullptr if none.
  const Sample<msg::ComPlan>* planInForce(std::uint64_t tick, std::uint64_t max_age) const;
  /// The last footstep plan recorded before recorded position `seq`, or nullptr.
  const Sample<msg::FootstepPlan>* footstepPlanBefore(std::size_t seq) const;
};

/// A file that is not a readable MCAP recording (its message names the file).
class ReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the files of one run, in order. Throws ReadError naming the file if one is not a
/// readable MCAP recording (a truncated tail is not an error: `truncated` says so).
Recording read(const std::vector<std::string>& paths);
Recording read(const std::string& path);
/// The same from files already in memory (tests, tools that read from elsewhere), in order.
Recording fromFiles(std::vector<mcap::McapFile> files, const std::vector<std::string>& names);

}  // namespace walk::recording
