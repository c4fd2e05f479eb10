// The record log's thread.
#include "usv_fusiond/record_task.hpp"

#include <poll.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "usv_fusiond/clock.hpp"

namespace usv_fusiond {

namespace {
constexpr std::int64_t kNsPerS = 1000000000LL;
}  // namespace

RecordTask::RecordTask(Pipeline& pipe) : pipe_(pipe) {
  timer_fd_ = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
}

RecordTask::~RecordTask() {
  close();
  if (timer_fd_ >= 0) ::close(timer_fd_);
}

bool RecordTask::open(const std::string& path, const std::string& header, std::string& error) {
  file_ = std::make_unique<RecordFile>();
  std::string why;
  if (!file_->open(path, why)) {
    error = "cannot write the record log '" + path + "': " + why;
    file_.reset();
    return false;
  }
  std::size_t b = 0;
  while (b < header.size()) {  // each header line as a comment
    const auto e = header.find('\n', b);
    file_->comment(std::string_view(header).substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  file_->flush();
  publish();
  pipe_.output.recording.store(true);
  return true;
}

void RecordTask::stop() {
  stop_.store(true, std::memory_order_release);
  pipe_.record_wake.notify();
}

void RecordTask::run() {
  if (timer_fd_ >= 0) {  // write once a second, on absolute deadlines
    itimerspec its{};
    its.it_value = to_timespec((mono_ns() / kNsPerS + 1) * kNsPerS);
    its.it_interval.tv_sec = 1;
    ::timerfd_settime(timer_fd_, TFD_TIMER_ABSTIME, &its, nullptr);
  }
  pollfd pfd[2] = {{pipe_.record_wake.fd(), POLLIN, 0}, {timer_fd_, POLLIN, 0}};
  for (;;) {
    const int rc = ::poll(pfd, timer_fd_ >= 0 ? 2 : 1, -1);
    if (rc < 0 && errno != EINTR) break;
    pipe_.record_wake.drain();
    if (timer_fd_ >= 0 && (pfd[1].revents & POLLIN)) {
      std::uint64_t expirations = 0;
      [[maybe_unused]] const ssize_t n = ::read(timer_fd_, &expirations, sizeof expirations);
    }
    drain();
    if (file_) file_->flush();
    publish();
    if (stop_.load(std::memory_order_acquire)) break;
  }
  drain();
  close();
}

void RecordTask::drain() {
  pipe_.records.consume_all([&](const LineItem& item) {
    if (file_) file_->sentence(item.t, role_name(item.source), item.sentence());
  });
}

void RecordTask::publish() {
  if (!file_) return;
  OutputStats& o = pipe_.output;
  o.records.set(file_->written());
  o.record_lost.set(file_->lost());
  o.record_buffered.set(file_->buffered());
  o.record_errors.set(file_->errors());
  const bool failed = file_->error() != 0;
  if (failed) {
    ErrorText e;
    e.set(std::strerror(file_->error()));
    o.record_error.store(e);
  }
  o.record_failed.store(failed);
}

void RecordTask::close() {
  if (!file_) return;
  file_->flush();
  // What is still buffered now is lost at close: the end line says so.
  const std::uint64_t unwritten = file_->lost() + file_->buffered();
  std::string end = "end of record: " + std::to_string(file_->written()) + " sentences";
  if (unwritten > 0) end += ", " + std::to_string(unwritten) + " lost";
  file_->comment(end);
  file_->close();
  publish();
  file_.reset();
  pipe_.output.recording.store(false);
}

}  // namespace usv_fusiond
