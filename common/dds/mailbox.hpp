#pragma once
// A bounded, thread-safe queue plus a latest-value slot: what a DDS listener hands samples to.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace walk::dds {

/// Producer: push() (the DDS listener thread). Consumer: take(), waitForSample(), latest().
/// When full, push() drops the oldest queued sample and counts it in dropped().
template <class T>
class Mailbox {
 public:
  explicit Mailbox(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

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
    }
    cv_.notify_all();
  }

  /// Pops the oldest sample; false if none. Non-blocking.
  bool take(T& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return false;
    out = std::move(queue_.front());
    queue_.pop_front();
    return true;
  }

  /// Pops the oldest sample, waiting up to `timeout` for one; false on timeout.
  template <class Rep, class Period>
  bool waitForSample(T& out, std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return false;
    out = std::move(queue_.front());
    queue_.pop_front();
    return true;
  }

  /// Waits up to `timeout` until a sample is queued (does not pop it).
  template <class Rep, class Period>
  bool waitFor(std::chrono::duration<Rep, Period> timeout) {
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

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  std::optional<T> latest_;
  std::uint64_t received_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace walk::dds
