#pragma once
// ReplayPipeline: a second thread prepares items (for Replay: reads and decodes log lines) ahead
// of the calling thread, which consumes them in their order (for Replay: the engine and the
// output). Items pass in chunks of kChunk through kChunks buffers, so the threads meet once per
// chunk and nothing is allocated after the start. The consumer sees the items one thread would
// have produced, in the same order, so all it computes is the same.
//   - An exception in the consumer stops the producer; run() joins it and rethrows.
//   - An exception in the producer: the items it finished are consumed, then run() rethrows it.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace usv_fusion {

template <class T, std::size_t kChunk = 256, std::size_t kChunks = 4> class ReplayPipeline {
  static_assert(kChunk > 0 && kChunks >= 2);

 public:
  ReplayPipeline() : items_(kChunk * kChunks), counts_(kChunks, 0) {}

  /// produce(put) runs on a second thread: each put() returns the next item to fill (the one
  /// before is then complete). consume(const T&) runs on this thread, on every complete item in
  /// order. Returns when both have finished.
  template <class Produce, class Consume> void run(Produce&& produce, Consume&& consume) {
    std::thread producer([this, &produce] { produce_all(produce); });
    try {
      consume_all(consume);
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(m_);
        stop_ = true;
      }
      cv_.notify_all();
      producer.join();
      throw;
    }
    producer.join();
    if (producer_error_) std::rethrow_exception(producer_error_);
  }

 private:
  struct Stopped {};  // put() after the consumer stopped: unwinds the producer

  template <class Produce> void produce_all(Produce& produce) {
    T* chunk = nullptr;
    std::size_t n = 0;      // complete items in chunk
    bool pending = false;   // chunk[n] was handed out and is being filled
    auto put = [&]() -> T& {
      if (pending) ++n;
      pending = false;
      if (chunk && n == kChunk) {
        hand_over(n, false);
        chunk = nullptr;
      }
      if (!chunk) {
        chunk = acquire();
        n = 0;
        if (!chunk) throw Stopped{};
      }
      pending = true;
      return chunk[n];
    };
    try {
      produce(put);
      if (pending) ++n;
    } catch (const Stopped&) {
      return;
    } catch (...) {
      producer_error_ = std::current_exception();  // read by run() after join()
    }
    hand_over(chunk ? n : 0, true);
  }

  /// The next free chunk, or nullptr once the consumer has stopped.
  T* acquire() {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return stop_ || filled_ - consumed_ < kChunks; });
    if (stop_) return nullptr;
    return &items_[(filled_ % kChunks) * kChunk];
  }

  /// The acquired chunk with its n items to the consumer (n == 0: nothing, its slot stays free),
  /// and whether it is the last.
  void hand_over(std::size_t n, bool last) {
    {
      std::lock_guard<std::mutex> lock(m_);
      if (n > 0) {
        counts_[filled_ % kChunks] = n;
        ++filled_;
      }
      done_ = last;
    }
    cv_.notify_all();
  }

  template <class Consume> void consume_all(Consume& consume) {
    for (;;) {
      std::size_t slot, n;
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [this] { return consumed_ < filled_ || done_; });
        if (consumed_ == filled_) return;  // done_, and every chunk consumed
        slot = consumed_ % kChunks;
        n = counts_[slot];
      }
      const T* chunk = &items_[slot * kChunk];
      for (std::size_t i = 0; i < n; ++i) consume(chunk[i]);
      {
        std::lock_guard<std::mutex> lock(m_);
        ++consumed_;
      }
      cv_.notify_all();
    }
  }

  std::vector<T> items_;
  std::vector<std::size_t> counts_;  // items in each chunk handed over
  std::mutex m_;
  std::condition_variable cv_;
  std::size_t filled_ = 0, consumed_ = 0;  // chunks handed over / consumed (guarded by m_)
  bool done_ = false, stop_ = false;       // guarded by m_
  std::exception_ptr producer_error_;
};

}  // namespace usv_fusion
