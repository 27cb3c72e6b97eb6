#include "common/service/control_gate.hpp"

#include <algorithm>
#include <chrono>

namespace walk::service {

ControlRate::ControlRate(ControlGateSettings s) : s_(s) {
  s_.max_per_window = std::clamp(s_.max_per_window, 1, kRing - 1);
}

bool ControlRate::arrive(double now) {
  times_[next_] = now;
  next_ = (next_ + 1) % kRing;
  count_ = std::min(count_ + 1, kRing);
  // Arrivals within the window, newest first; the ring holds more than max_per_window of them.
  int within = 0;
  for (int i = 1; i <= count_; ++i) {
    const double t = times_[(next_ - i + kRing) % kRing];
    if (now - t >= s_.window_s) break;
    ++within;
  }
  if (within > s_.max_per_window) {
    if (!flooded(now)) ++floods_;
    flood_until_ = now + s_.window_s;
  }
  return flooded(now);
}

bool floodNews(std::uint64_t refused, std::uint64_t& reported) {
  const bool news = refused > reported && (reported == 0 || refused / 1000 > reported / 1000);
  reported = std::max(reported, refused);
  return news;
}

std::string floodMessage(std::uint64_t refused, const char* topic, const ControlGateSettings& s) {
  return std::to_string(refused) + " " + topic + " samples refused (a flood: more than " +
         std::to_string(s.max_per_window) + " within " + std::to_string(s.window_s).substr(0, 4) + " s)";
}

double gateClock() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double arrivalTime(std::int64_t reception_time_ns) {
  return reception_time_ns > 0 ? 1e-9 * static_cast<double>(reception_time_ns) : gateClock();
}

}  // namespace walk::service
