#pragma once
// Wakes a consumer task when its queue has data: an eventfd. notify() never blocks (the counter
// saturates only after 2^64 - 2 unconsumed notifications).
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <cstring>

namespace usv_fusiond {

class Wakeup {
 public:
  Wakeup() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
    if (fd_ < 0) throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
  }
  ~Wakeup() { ::close(fd_); }
  Wakeup(const Wakeup&) = delete;
  Wakeup& operator=(const Wakeup&) = delete;

  void notify() {  // NOLINT(readability-make-member-function-const): writes to the eventfd
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(fd_, &one, sizeof one);
  }
  /// Clears pending notifications (call before draining the queue).
  void drain() {  // NOLINT(readability-make-member-function-const): reads the eventfd
    std::uint64_t v;
    [[maybe_unused]] const ssize_t n = ::read(fd_, &v, sizeof v);
  }
  int fd() const { return fd_; }

 private:
  int fd_;
};

}  // namespace usv_fusiond
