#pragma once
// walk-report: what a recording holds (counts, rates, pipeline latency), CSV/JSON/PNG exports.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "services/tools/recording/recording.hpp"

namespace walk::report {

/// A topic's counts as the recording reader found them (topic, type, count, first/last log time,
/// undecodable messages), with its span and rate.
struct TopicStats : recording::TopicInfo {
  double span_s = 0.0;    ///< last - first log time [s]
  double rate_hz = 0.0;   ///< (count - 1) / (last - first); 0 with fewer than 2 messages
};

/// Latency from the plant/state of tick k (its log time) to the first message of `topic` that
/// answers tick k (its log time) [us].
struct LatencyStats {
  std::string topic;
  std::size_t n = 0;
  double median_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

struct Report {
  std::string file;
  bool truncated = false;
  std::string truncation;
  std::vector<TopicStats> topics;
  std::vector<LatencyStats> latency;
};

/// Builds the report of a read recording (one file, or the files of one run). Offline only.
Report analyze(const recording::Recording& rec);
/// Quantile q in [0, 1] of `v` by linear interpolation between order statistics (v is sorted).
double quantile(std::vector<double> v, double q);
nlohmann::json toJson(const Report& r);
/// Human-readable table.
std::string toText(const Report& r);
/// One CSV per topic of a known type: log_time_ns, publish_time_ns, then every field (flattened,
/// union over the messages; missing cells empty). Returns the files written.
std::vector<std::string> writeCsv(const recording::Recording& rec, const std::string& dir);

/// Time series for the CoM/CoP figure: CoM y (estimator/com_state, else plant/ground_truth),
/// CoP y (ground truth, else the estimator's), CoP y bounds from the latest footstep plan.
struct LateralSeries {
  std::vector<double> t_com, com_y;
  std::vector<double> t_cop, cop_y;
  std::vector<double> t_bounds, y_min, y_max;
  std::string com_source, cop_source;
};
LateralSeries lateralSeries(const recording::Recording& rec);

}  // namespace walk::report
