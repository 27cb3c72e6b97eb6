#pragma once
// A bounded, thread-safe queue plus a latest-value slot: what a DDS listener hands samples to.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <algorithm>

namespace walk::dds {

/// Producer: push() (the DDS listener thread). Consumer: take(), waitForSample(), latest().
/// When full, push() drops the oldest queued sample and counts it in dropped().
template <class T>
class Mailbox {
 public:
  /// Setup-only. `spin_us`: how long waitForSample polls before it sleeps (readers pass their
  /// participant's ParticipantOptions::spin_us).
  explicit Mailbox(std::size_t capacity, long spin_us = 0)
      : capacity_(capacity == 0 ? 1 : capacity), spin_us_(spin_us < 0 ? 0 : spin_us) {}

  void push(T&& sample) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = sample;
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(sample));
      ++received_;
      size_.store(queue_.size(), std::memory_order_release);
    }
    cv_.notify_all();
  }

  /// Pops the oldest sample; false if none. Non-blocking.
  bool take(T& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return false;
    out = std::move(queue_.front());
    queue_.pop_front();
    size_.store(queue_.size(), std::memory_order_release);
    return true;
  }

  /// Pops the oldest sample, waiting up to `timeout` for one; false on timeout.
  template <class Rep, class Period>
  bool waitForSample(T& out, std::chrono::duration<Rep, Period> timeout) {
    spin(timeout);
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return false;
    out = std::move(queue_.front());
    queue_.pop_front();
    size_.store(queue_.size(), std::memory_order_release);
    return true;
  }

  /// Waits up to `timeout` until a sample is queued (does not pop it).
  template <class Rep, class Period>
  bool waitFor(std::chrono::duration<Rep, Period> timeout) {
    spin(timeout);
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); });
  }

  /// The last sample received (queued or already taken), if any.
  std::optional<T> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }

  std::size_t pending() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }
  std::uint64_t received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }
  std::size_t capacity() const { return capacity_; }
  long spinMicroseconds() const { return spin_us_; }

 private:
  // Spin-then-block (spin_us_, default 0): poll, yielding the CPU, before sleeping.
  template <class Rep, class Period>
  void spin(std::chrono::duration<Rep, Period> timeout) const {
    const long spin_us = spin_us_;
    if (spin_us <= 0) return;
    const auto until = std::chrono::steady_clock::now() +
                       std::min<std::chrono::steady_clock::duration>(
                           std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout),
                           std::chrono::microseconds(spin_us));
    while (size_.load(std::memory_order_acquire) == 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::yield();
  }

  const std::size_t capacity_;
  const long spin_us_;
  std::atomic<std::size_t> size_{0};
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  std::optional<T> latest_;
  std::uint64_t received_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace walk::dds
