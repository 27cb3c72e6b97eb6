#pragma once
// The ground-truth CoM trajectory of a robot run's recording, and the comparison of two runs
// (lockstep runs are compared tick by tick: LockstepRunsAreRepeatable, walk-compare-com).
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "common/dds/topics.hpp"
#include "common/dds/types.hpp"
#include "common/mcap/mcap.hpp"

namespace walk::testing {

/// tick -> ground-truth CoM [m] of every plant/ground_truth sample in the recording `mcap`. Throws
/// std::runtime_error on a sample that does not decode.
inline std::map<std::uint64_t, Eigen::Vector3d> groundTruthCom(const std::string& mcap) {
  std::map<std::uint64_t, Eigen::Vector3d> out;
  const auto f = walk::mcap::readMcap(mcap);
  for (const auto& m : f.messages) {
    const auto* ch = f.channel(m.channel_id);
    if (!ch || ch->topic != walk::dds::topics::kGroundTruth) continue;
    walk::msg::GroundTruth g;
    if (!walk::dds::decodeCdr(m.data, g)) throw std::runtime_error(mcap + ": a ground_truth sample does not decode");
    out[g.tick()] = Eigen::Vector3d(g.com_position().x(), g.com_position().y(), g.com_position().z());
  }
  return out;
}

struct ComDifference {
  double largest = 0.0;          ///< [m] largest |a - b| over the axes and the common ticks
  std::uint64_t at_tick = 0;     ///< where
  std::size_t common = 0;        ///< ticks in both
  std::size_t only_one = 0;      ///< ticks in one run only
  std::uint64_t first_above = 0; ///< the first common tick whose difference exceeds `above`
  bool any_above = false;
};

/// Tick by tick over the ticks of both; `above` [m] sets first_above.
inline ComDifference compareCom(const std::map<std::uint64_t, Eigen::Vector3d>& a,
                                const std::map<std::uint64_t, Eigen::Vector3d>& b, double above = 0.0) {
  ComDifference d;
  for (const auto& [k, ca] : a) {
    const auto it = b.find(k);
    if (it == b.end()) {
      ++d.only_one;
      continue;
    }
    ++d.common;
    const double e = (ca - it->second).cwiseAbs().maxCoeff();
    if (e > above && !d.any_above) {
      d.any_above = true;
      d.first_above = k;
    }
    if (e > d.largest) {
      d.largest = e;
      d.at_tick = k;
    }
  }
  for (const auto& kv : b)
    if (!a.count(kv.first)) ++d.only_one;
  return d;
}

}  // namespace walk::testing
