#pragma once
// Single-writer snapshot publication without locks (a sequence lock): the writer never waits;
// a reader retries while a write is in progress. The payload is copied through relaxed atomic
// words, so concurrent access is well defined.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <type_traits>

namespace usv_fusiond {

template <class T> class SeqLock {
  static_assert(std::is_trivially_copyable_v<T>, "SeqLock payload must be trivially copyable");
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  SeqLock() {
    for (auto& w : words_) w.store(0, std::memory_order_relaxed);
  }

  /// Writer side (one thread only).
  void store(const T& v) {
    std::uint64_t tmp[kWords] = {};
    std::memcpy(tmp, &v, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(tmp[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Any thread.
  T load() const {
    std::uint64_t tmp[kWords];
    for (int tries = 1;; ++tries) {
      // A reader of higher priority must not spin on a preempted writer: back off now and then.
      if (tries % 64 == 0) {
        const timespec pause{0, 50000};
        nanosleep(&pause, nullptr);
      }
      const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
      if (s1 & 1) continue;
      for (std::size_t i = 0; i < kWords; ++i) tmp[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s1) break;
    }
    T v;
    std::memcpy(&v, tmp, sizeof(T));
    return v;
  }

  std::uint64_t version() const { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_;
};

}  // namespace usv_fusiond
