#pragma once
// ControlGate: admission of samples on a control topic (walk/command, injector/perturbation), whose
// writers speak a few times per walk. A writer that floods such a topic (a broken tool, a foreign
// participant) must not drive the walk: a sample is applied only once it has settled (`settle_s`
// after its arrival) with no flood on the topic (more than `max_per_window` arrivals within
// `window_s`; a flood lasts until `window_s` after its last excess arrival). Samples that arrive
// during a flood, and those held when one begins, are refused and counted; legitimate samples close
// together (two pushes 10 ms apart) are all applied, in order, each `settle_s` late.
//
// Times are wall-clock seconds (a flood is a wall-clock rate; in lockstep the simulated clock may
// stand still): DDS's reception timestamps (system clock), so a sample that arrived before the
// loop first looked has settled already. Allocation-free after construction; one thread.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>


namespace walk::service {

struct ControlGateSettings {
  int max_per_window = 10;  ///< arrivals tolerated within window_s; more is a flood (at most 63)
  double window_s = 1.0;
  double settle_s = 0.05;  ///< a sample is applied this long after its arrival if nothing follows
};

/// Counts of a gate, for logs and system/status.
struct ControlGateCounts {
  std::uint64_t arrived = 0;
  std::uint64_t applied = 0;
  std::uint64_t refused = 0;  ///< arrived during a flood, or held when a flood began
  std::uint64_t floods = 0;   ///< floods begun
};

/// Rate and settle bookkeeping without the samples (unit-tested alone).
class ControlRate {
 public:
  explicit ControlRate(ControlGateSettings s = {});
  /// An arrival at `now`; true if the topic is flooded now (this arrival included).
  bool arrive(double now);
  bool flooded(double now) const { return now < flood_until_; }
  const ControlGateSettings& settings() const { return s_; }
  std::uint64_t floods() const { return floods_; }

 private:
  static constexpr int kRing = 64;
  ControlGateSettings s_;
  std::array<double, kRing> times_{};
  int next_ = 0;
  int count_ = 0;
  double flood_until_ = -1e300;
  std::uint64_t floods_ = 0;
};

/// Holds up to max_per_window samples of T (default-constructible) until they settle.
template <class T>
class ControlGate {
 public:
  explicit ControlGate(ControlGateSettings s = {}) : rate_(s) {}

  /// A sample that arrived at `now`.
  void offer(T sample, double now) {
    ++counts_.arrived;
    if (rate_.arrive(now) || held_ == kHold) {
      counts_.refused += held_ + 1;  // a flood takes what it overtook with it
      held_ = 0;
      return;
    }
    auto& slot = ring_[(first_ + held_) % kHold];
    slot.sample = std::move(sample);
    slot.at = now;
    ++held_;
  }

  /// The oldest held sample once it settled and no flood is on; nullopt otherwise. Call until
  /// nullopt to take every settled one.
  std::optional<T> release(double now) {
    if (held_ == 0) return std::nullopt;
    if (rate_.flooded(now)) {
      counts_.refused += held_;
      held_ = 0;
      return std::nullopt;
    }
    auto& slot = ring_[first_];
    if (now - slot.at < rate_.settings().settle_s) return std::nullopt;
    std::optional<T> out(std::move(slot.sample));
    first_ = (first_ + 1) % kHold;
    --held_;
    ++counts_.applied;
    return out;
  }

  /// Seconds until the oldest held sample may be released (0 if none is held or it may be now).
  double untilRelease(double now) const {
    if (held_ == 0) return 0.0;
    const double left = ring_[first_].at + rate_.settings().settle_s - now;
    return left > 0 ? left : 0.0;
  }
  bool holding() const { return held_ > 0; }

  ControlGateCounts counts() const {
    ControlGateCounts c = counts_;
    c.floods = rate_.floods();
    return c;
  }

 private:
  static constexpr int kHold = 64;
  struct Slot {
    T sample{};
    double at = 0;
  };
  ControlRate rate_;
  std::array<Slot, kHold> ring_{};
  int first_ = 0;
  int held_ = 0;
  ControlGateCounts counts_;
};

/// Whether a refused count is news for system/status: the first refusal, then every 1000th (a
/// flood must not flood system/status too). Updates `reported`.
bool floodNews(std::uint64_t refused, std::uint64_t& reported);
/// "N <topic> samples refused (a flood: more than M a second)".
std::string floodMessage(std::uint64_t refused, const char* topic, const ControlGateSettings& s = {});

/// The gates' clock: the system clock in seconds, as DDS's reception timestamps.
double gateClock();
/// A sample's arrival on the gates' clock: its reception timestamp, or now if it has none.
double arrivalTime(std::int64_t reception_time_ns);

}  // namespace walk::service
