#pragma once
// A callback queue that runs each subscription callback at once, in the thread that received the
// message (roscpp's network thread), instead of handing it to the spinner thread. At 1 kHz that
// hand-off (a condition variable and a mutex both threads fight over) costs more CPU than the
// fusion itself and adds a thread wake-up to every message's latency. The callbacks then run in
// one thread, in arrival order; `mutex` serialises them with the node's timer callbacks. It is
// recursive: a message the node publishes to its own inline subscription is delivered by roscpp
// inside the publish call, i.e. inside a callback that already holds it.
#include <ros/callback_queue_interface.h>

#include <cstdint>
#include <mutex>

namespace usv_fusion_ros {

class InlineCallbackQueue : public ros::CallbackQueueInterface {
 public:
  explicit InlineCallbackQueue(std::recursive_mutex& mutex) : mutex_(mutex) {}

  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t /*owner_id*/) override {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    // TryAgain means the callback is running in another thread; with one network thread it is not.
    for (int attempt = 0; attempt < kAttempts; ++attempt)
      if (callback->call() != ros::CallbackInterface::TryAgain) return;
    ++not_run_;
  }
  void removeByID(uint64_t /*owner_id*/) override {}

  /// Callbacks that could not be run (counted, reported in diagnostics; expected 0).
  std::uint64_t not_run() const { return not_run_; }

 private:
  static constexpr int kAttempts = 3;
  std::recursive_mutex& mutex_;
  std::uint64_t not_run_ = 0;
};

}  // namespace usv_fusion_ros
