#pragma once
// Real-time scheduling where permitted: SCHED_FIFO per task thread, memory locked (mlockall).
// Where the system refuses (EPERM: no CAP_SYS_NICE and RLIMIT_RTPRIO too low; no CAP_IPC_LOCK
// and RLIMIT_MEMLOCK too low), the caller prints a warning and runs with normal scheduling.
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace usv_fusiond {

struct SchedOutcome {
  bool realtime = false;
  int priority = 0;
  int error = 0;  // errno of the refusal
};

/// Puts `thread` under SCHED_FIFO at `priority`; on refusal leaves it as it is.
inline SchedOutcome make_fifo(pthread_t thread, int priority) {
  SchedOutcome o;
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(thread, SCHED_FIFO, &p);
  if (rc == 0) {
    o.realtime = true;
    o.priority = priority;
  } else {
    o.error = rc;
  }
  return o;
}

/// mlockall(MCL_CURRENT | MCL_FUTURE): 0, or the errno of the refusal.
inline int lock_memory() { return ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : errno; }

/// A task thread with a small, explicit stack (so locked memory stays small).
class TaskThread {
 public:
  TaskThread() = default;
  TaskThread(const TaskThread&) = delete;
  TaskThread& operator=(const TaskThread&) = delete;
  ~TaskThread() { join(); }

  void start(const char* name, std::function<void()> body, std::size_t stack_bytes = std::size_t{512} * 1024) {
    body_ = std::make_unique<std::function<void()>>(std::move(body));
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, stack_bytes);
    const int rc = pthread_create(&thread_, &attr, &TaskThread::trampoline, body_.get());
    pthread_attr_destroy(&attr);
    if (rc != 0) throw std::runtime_error(std::string("pthread_create: ") + std::strerror(rc));
    started_ = true;
    pthread_setname_np(thread_, name);
  }

  void join() {
    if (started_) {
      pthread_join(thread_, nullptr);
      started_ = false;
    }
  }

  pthread_t handle() const { return thread_; }
  bool started() const { return started_; }

 private:
  static void* trampoline(void* arg) {
    (*static_cast<std::function<void()>*>(arg))();
    return nullptr;
  }
  pthread_t thread_{};
  bool started_ = false;
  std::unique_ptr<std::function<void()>> body_;
};

}  // namespace usv_fusiond
