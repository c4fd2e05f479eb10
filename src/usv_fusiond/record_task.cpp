// The record log's thread.
#include "usv_fusiond/record_task.hpp"

#include <poll.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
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

bool RecordTask::open(const std::string& path, const std::string& header, std::uint64_t max_bytes,
                      std::string& error) {
  path_ = path;
  header_ = header;
  max_bytes_ = max_bytes;
  file_ = std::make_unique<RecordFile>();
  std::string why;
  if (!file_->open(path, why)) {
    error = "cannot write the record log '" + path + "': " + why;
    file_.reset();
    return false;
  }
  write_header(*file_, part_);
  file_->flush();
  publish();
  pipe_.output.recording.store(true);
  return true;
}

void RecordTask::write_header(RecordFile& f, int part) {
  std::size_t b = 0;
  while (b < header_.size()) {  // each header line as a comment
    const auto e = header_.find('\n', b);
    f.comment(std::string_view(header_).substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  if (part > 1) f.comment("part " + std::to_string(part) + " of the record (rotated at " + std::to_string(max_bytes_) + " bytes)");
}

std::string RecordTask::end_line(const RecordFile& f) const {
  // What is still buffered now is lost at close: the end line says so.
  const std::uint64_t unwritten = f.lost() + f.buffered();
  std::string end = "end of record: " + std::to_string(f.written()) + " sentences";
  if (unwritten > 0) end += ", " + std::to_string(unwritten) + " lost";
  return end;
}

void RecordTask::maybe_rotate() {
  // Only between whole flushes: every line taken so far is in the file being ended.
  if (!file_ || max_bytes_ == 0 || file_->bytes() < max_bytes_ || file_->buffered() > 0 || file_->error() != 0) return;
  auto numbered = [&](int k) { return path_ + "." + std::to_string(k); };
  // The current file goes to PATH.1 first (its descriptor stays valid), so that a new PATH can
  // be created; if that fails the current file (now PATH.1) goes on and rotation is tried later.
  if (::unlink(numbered(kKeptFiles).c_str()) == 0) pipe_.output.record_files_removed.add();  // the oldest, by design
  for (int k = kKeptFiles - 1; k >= 1; --k) ::rename(numbered(k).c_str(), numbered(k + 1).c_str());
  if (::rename(path_.c_str(), numbered(1).c_str()) != 0) {
    pipe_.output.record_rotation_failures.add();
    return;
  }
  auto next = std::make_unique<RecordFile>();
  std::string why;
  if (!next->open(path_, why)) {
    pipe_.output.record_rotation_failures.add();
    ::rename(numbered(1).c_str(), path_.c_str());
    return;
  }
  file_->comment(end_line(*file_) + "; continued in " + path_);
  file_->close();
  done_written_ += file_->written();
  done_lost_ += file_->lost();
  done_errors_ += file_->errors();
  file_ = std::move(next);
  write_header(*file_, ++part_);
  file_->flush();
  pipe_.output.record_rotations.add();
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
    maybe_rotate();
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
  o.records.set(done_written_ + file_->written());
  o.record_lost.set(done_lost_ + file_->lost());
  o.record_buffered.set(file_->buffered());
  o.record_errors.set(done_errors_ + file_->errors());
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
  file_->comment(end_line(*file_));
  file_->close();
  publish();
  file_.reset();
  pipe_.output.recording.store(false);
}

}  // namespace usv_fusiond
