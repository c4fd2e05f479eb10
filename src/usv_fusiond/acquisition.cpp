// The data acquisition task (PL3): byte sources (serial / pseudo-terminal, NMEA over TCP, a
// timestamped log at real time or faster) -> LineFramer -> receive-time stamp -> lines queue.
#include "usv_fusiond/acquisition.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/steady_timer.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <fstream>

#include "usv_fusion/nmea/framer.hpp"
#include "usv_fusion/replay/log.hpp"
#include "usv_fusiond/clock.hpp"
#include "usv_fusiond/device_lock.hpp"

namespace asio = boost::asio;

namespace usv_fusiond {

namespace {

asio::steady_timer::time_point steady_at(std::int64_t mono_ns) {
  // std::chrono::steady_clock is CLOCK_MONOTONIC on Linux: the same time base as mono_ns().
  return asio::steady_timer::time_point(std::chrono::nanoseconds(mono_ns));
}

}  // namespace

/// One sensor's path from bytes to queued lines, and its counters.
class DeviceChannel {
 public:
  DeviceChannel(Pipeline& pipe, Role role) : pipe_(pipe), role_(role), stats_(pipe.devices[role]) {
    stats_.configured.store(true);
  }

  bool acquiring() const { return pipe_.acquiring.load(std::memory_order_acquire); }

  /// Bytes read at stamp_ns (taken after the read returned, i.e. after their last byte).
  void on_bytes(const char* data, std::size_t n, std::int64_t stamp_ns) {
    const double t = stamp_seconds(stamp_ns);
    const bool running = acquiring();
    framer_.push(std::string_view(data, n));
    std::string_view s;
    bool queued = false;
    std::uint64_t lines = 0, fwd = 0, disc = 0, ovf = 0;
    while (framer_.next(s)) {
      ++lines;
      if (!running) {
        ++disc;
        continue;
      }
      item_.t = t;
      item_.stamp_ns = stamp_ns;
      item_.source = role_;
      item_.len = static_cast<std::uint16_t>(std::min(s.size(), sizeof item_.text));
      std::memcpy(item_.text, s.data(), item_.len);
      if (pipe_.lines.push(item_)) {
        ++fwd;
        queued = true;
      } else {
        ++ovf;
      }
    }
    if (queued) pipe_.fusion_wake.notify();
    stats_.bytes.add(n);
    if (lines) {
      stats_.lines.add(lines);
      stats_.forwarded.add(fwd);
      stats_.discarded_stopped.add(disc);
      stats_.overflow.add(ovf);
      stats_.last_line_ns.store(stamp_ns, std::memory_order_relaxed);
    }
    const auto& fc = framer_.counters();
    stats_.framing.set(fc.framing);
    stats_.too_long.set(fc.too_long);
    stats_.non_printable.set(fc.non_printable);
    stats_.cut_off.set(fc.cut_off);
    pipe_.tasks[kTaskAcquisition].record(stamp_ns, stamp_ns, mono_ns());
  }

  void on_open() {
    const std::int64_t now = mono_ns();
    if (stats_.opens.get() > 0) {  // a reconnect: the gap since the device went away
      const std::int64_t gap = now - stats_.down_since_ns.load(std::memory_order_relaxed);
      stats_.last_gap_ns.store(gap, std::memory_order_relaxed);
      stats_.gap_total_ns.store(stats_.gap_total_ns.load(std::memory_order_relaxed) + gap, std::memory_order_relaxed);
    }
    stats_.opens.add();
    stats_.connected.store(true, std::memory_order_release);
  }

  void on_open_failed(const std::string& why) {
    stats_.open_failures.add();
    set_error(why);
  }
  void on_in_use() { stats_.in_use_refusals.add(); }
  void on_device_changed() { stats_.device_changes.add(); }

  /// The device went away (EOF, EIO, reset): a partial line is dropped and counted.
  void on_close(const std::string& why) {
    if (!stats_.connected.load(std::memory_order_relaxed)) return;
    framer_.finish_each([this](std::string_view) { stats_.partial_at_disconnect.add(); });
    framer_.reset();
    stats_.disconnects.add();
    stats_.down_since_ns.store(mono_ns(), std::memory_order_relaxed);
    stats_.connected.store(false, std::memory_order_release);
    set_error(why);
  }

  void on_finished() {
    framer_.finish_each([this](std::string_view) { stats_.partial_at_disconnect.add(); });
    framer_.reset();
    stats_.finished.store(true, std::memory_order_release);
    stats_.connected.store(false, std::memory_order_release);
  }

  void set_error(const std::string& why) {
    ErrorText e;
    e.set(why);
    stats_.last_error.store(e);
  }

  DeviceStats& stats() { return stats_; }
  Role role() const { return role_; }

 private:
  Pipeline& pipe_;
  Role role_;
  DeviceStats& stats_;
  usv_fusion::nmea::LineFramer framer_;
  LineItem item_;
};

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual void start() = 0;
  virtual void stop() = 0;
};

namespace {

/// Retry timing after a failure, doubling up to the policy's maximum.
class Backoff {
 public:
  explicit Backoff(ReconnectPolicy p) : p_(p), next_s_(p.initial_s) {}
  std::chrono::nanoseconds next() {
    const double s = next_s_;
    next_s_ = std::min(next_s_ * 2.0, p_.max_s);
    return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9));
  }
  void reset() { next_s_ = p_.initial_s; }

 private:
  ReconnectPolicy p_;
  double next_s_;
};

/// What a serial and a TCP source share: the read loop on an asio stream, and on a failure or a
/// lost connection the close, the counting (DeviceChannel) and the retry after a backoff.
/// Derived provides open() (which ends in opened() or failed()) and closed_text(ec).
template <class Derived, class Stream> class ReconnectingSource : public ByteSource {
 public:
  ReconnectingSource(asio::io_context& io, DeviceChannel& ch, ReconnectPolicy p)
      : ch_(ch), stream_(io), timer_(io), backoff_(p) {}

  void start() override { self().open(); }
  void stop() override {
    stopping_ = true;
    timer_.cancel();
    self().cancel_pending();
    close_stream();
  }

 protected:
  void opened() {
    backoff_.reset();
    ch_.on_open();
    read();
  }
  void failed(const std::string& why) {
    close_stream();
    ch_.on_open_failed(why);
    retry();
  }
  void cancel_pending() {}
  void before_close() {}
  void close_stream() {
    if (stream_.is_open()) self().before_close();
    boost::system::error_code ignored;
    stream_.close(ignored);
  }

  DeviceChannel& ch_;
  Stream stream_;
  bool stopping_ = false;

 private:
  Derived& self() { return static_cast<Derived&>(*this); }

  void read() {
    stream_.async_read_some(asio::buffer(buf_), [this](const boost::system::error_code& ec, std::size_t n) {
      const std::int64_t stamp = mono_ns();
      if (n > 0) ch_.on_bytes(buf_.data(), n, stamp);
      if (stopping_) return;
      if (ec) {
        close_stream();
        ch_.on_close(self().closed_text(ec));
        retry();
        return;
      }
      read();
    });
  }

  void retry() {
    timer_.expires_after(backoff_.next());
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) self().open();  // open() itself returns when stopping
    });
  }

  asio::steady_timer timer_;
  Backoff backoff_;
  std::array<char, 4096> buf_{};
};

/// A serial device or pseudo-terminal, raw 8N1 at the configured rate, held exclusively
/// (device_lock.hpp). Reopened (same path, so a udev or emulator symlink may point elsewhere by
/// then) after EOF/EIO, with a backoff; a reopen that finds another device there is counted.
class SerialSource final : public ReconnectingSource<SerialSource, asio::serial_port> {
 public:
  SerialSource(asio::io_context& io, const DeviceSpec& spec, DeviceChannel& ch, ReconnectPolicy p)
      : ReconnectingSource(io, ch, p), spec_(spec) {}

  void open() {
    if (stopping_) return;
    boost::system::error_code ec;
    std::string why;
    OpenRefusal refusal = OpenRefusal::none;
    DeviceIdentity id;
    const int fd = open_device_exclusive(spec_.path, why, refusal, id);
    if (fd < 0) {
      if (refusal == OpenRefusal::in_use) ch_.on_in_use();
      return failed("open " + spec_.path + ": " + why);
    }
    stream_.assign(fd, ec);
    if (ec) {
      release_device_exclusive(fd);
      ::close(fd);
    }
    if (!ec) stream_.set_option(asio::serial_port_base::baud_rate(spec_.baud), ec);
    if (!ec) stream_.set_option(asio::serial_port_base::character_size(8), ec);
    if (!ec) stream_.set_option(asio::serial_port_base::parity(asio::serial_port_base::parity::none), ec);
    if (!ec) stream_.set_option(asio::serial_port_base::stop_bits(asio::serial_port_base::stop_bits::one), ec);
    if (!ec) stream_.set_option(asio::serial_port_base::flow_control(asio::serial_port_base::flow_control::none), ec);
    if (ec) return failed("open " + spec_.path + ": " + ec.message());
    if (id.known) {
      if (identity_.known && !identity_.same_as(id)) ch_.on_device_changed();
      identity_ = id;
    }
    opened();
  }
  void before_close() { release_device_exclusive(stream_.native_handle()); }
  std::string closed_text(const boost::system::error_code& ec) const {
    return spec_.path + ": " + (ec == asio::error::eof ? std::string("end of file") : ec.message());
  }

 private:
  DeviceSpec spec_;
  DeviceIdentity identity_;  // the device last opened at this path
};

/// NMEA over TCP: a client of a gpsd-style or multiplexer feed; reconnects with a backoff.
class TcpSource final : public ReconnectingSource<TcpSource, asio::ip::tcp::socket> {
 public:
  TcpSource(asio::io_context& io, const DeviceSpec& spec, DeviceChannel& ch, ReconnectPolicy p)
      : ReconnectingSource(io, ch, p), spec_(spec), resolver_(io) {}

  void open() {
    if (stopping_) return;
    resolver_.async_resolve(spec_.endpoint.host, std::to_string(spec_.endpoint.port),
                            [this](const boost::system::error_code& ec, const asio::ip::tcp::resolver::results_type& results) {
                              if (stopping_) return;
                              if (ec) return failed("resolve " + name() + ": " + ec.message());
                              asio::async_connect(stream_, results,
                                                  [this](const boost::system::error_code& ec2, const asio::ip::tcp::endpoint&) {
                                                    if (stopping_) return;
                                                    if (ec2) return failed("connect " + name() + ": " + ec2.message());
                                                    boost::system::error_code ignored;
                                                    stream_.set_option(asio::socket_base::keep_alive(true), ignored);
                                                    opened();
                                                  });
                            });
  }
  void cancel_pending() { resolver_.cancel(); }
  std::string closed_text(const boost::system::error_code& ec) const {
    return name() + ": " + (ec == asio::error::eof ? std::string("closed by peer") : ec.message());
  }

 private:
  std::string name() const { return "tcp:" + spec_.endpoint.host + ":" + std::to_string(spec_.endpoint.port); }

  DeviceSpec spec_;
  asio::ip::tcp::resolver resolver_;
};

/// A timestamped log (log.hpp) played as this sensor's device: the lines whose source token is
/// the sensor's role, at their recorded spacing divided by the speed, from the first START.
/// Each line is delivered as its bytes with CR LF, through the same framer as a device's.
class LogSource final : public ByteSource {
 public:
  LogSource(asio::io_context& io, const DeviceSpec& spec, DeviceChannel& ch, Pipeline& pipe)
      : spec_(spec), ch_(ch), pipe_(pipe), timer_(io), in_(spec.path, std::ios::binary), reader_(in_) {}

  void start() override {
    if (!in_) {
      ch_.on_open_failed("cannot read " + spec_.path);
      ch_.on_finished();
      return;
    }
    ch_.on_open();
    wait_for_start();
  }
  void stop() override {
    stopping_ = true;
    timer_.cancel();
  }

 private:
  void wait_for_start() {
    if (stopping_) return;
    if (pipe_.acquiring.load(std::memory_order_acquire)) {
      base_ns_ = mono_ns();
      next();
      return;
    }
    timer_.expires_after(std::chrono::milliseconds(20));
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) wait_for_start();
    });
  }

  /// Reads up to this sensor's next line; false at the end of the log.
  bool read_next() {
    usv_fusion::LogLine line;
    while (reader_.next(line)) {
      if (!line.ok()) {
        ch_.stats().log_malformed.add();
        continue;
      }
      if (!line.t) {
        ch_.stats().log_untimed.add();
        continue;
      }
      if (!have_t0_) {  // the log's time origin: its first timestamp, whatever the source
        t0_ = *line.t;
        have_t0_ = true;
      }
      if (line.source != role_name(ch_.role())) continue;
      pending_.assign(line.sentence.data(), line.sentence.size());
      pending_ += "\r\n";
      pending_t_ = *line.t;
      return true;
    }
    return false;
  }

  void next() {
    for (int burst = 0; burst < 512; ++burst) {
      if (stopping_) return;
      if (!read_next()) {
        ch_.on_finished();
        return;
      }
      const auto due = base_ns_ + static_cast<std::int64_t>(std::max(0.0, pending_t_ - t0_) / spec_.speed * 1e9);
      if (due > mono_ns()) {
        timer_.expires_at(steady_at(due));
        timer_.async_wait([this](const boost::system::error_code& ec) {
          if (ec) return;
          deliver();
          next();
        });
        return;
      }
      deliver();  // behind schedule: catch up without waiting
    }
    asio::post(timer_.get_executor(), [this] { next(); });  // let other sources run between bursts
  }

  void deliver() { ch_.on_bytes(pending_.data(), pending_.size(), mono_ns()); }

  DeviceSpec spec_;
  DeviceChannel& ch_;
  Pipeline& pipe_;
  asio::steady_timer timer_;
  std::ifstream in_;
  usv_fusion::LogReader reader_;
  bool stopping_ = false;
  bool have_t0_ = false;
  double t0_ = 0.0, pending_t_ = 0.0;
  std::int64_t base_ns_ = 0;
  std::string pending_;
};

}  // namespace

struct ChannelHolder : ByteSource {
  // Keeps a channel alive beside its source (the source refers to it).
  std::unique_ptr<DeviceChannel> channel;
  std::unique_ptr<ByteSource> source;
  void start() override { source->start(); }
  void stop() override { source->stop(); }
};

Acquisition::Acquisition(Pipeline& pipe, const std::vector<DeviceConfig>& devices, ReconnectPolicy policy) : pipe_(pipe) {
  for (const auto& d : devices) {
    auto h = std::make_unique<ChannelHolder>();
    h->channel = std::make_unique<DeviceChannel>(pipe_, d.role);
    switch (d.spec.kind) {
      case SourceKind::serial: h->source = std::make_unique<SerialSource>(io_, d.spec, *h->channel, policy); break;
      case SourceKind::tcp: h->source = std::make_unique<TcpSource>(io_, d.spec, *h->channel, policy); break;
      case SourceKind::log: h->source = std::make_unique<LogSource>(io_, d.spec, *h->channel, pipe_); break;
    }
    sources_.push_back(std::move(h));
  }
}

Acquisition::~Acquisition() = default;

void Acquisition::run() {
  auto guard = asio::make_work_guard(io_);
  for (auto& s : sources_) s->start();
  io_.run();
}

void Acquisition::stop() {
  asio::post(io_, [this] {
    for (auto& s : sources_) s->stop();
    io_.stop();
  });
}

}  // namespace usv_fusiond
