// The command response task (PL4): control clients, their commands and their streams.
#include "usv_fusiond/control_server.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "usv_fusiond/clock.hpp"
#include "usv_fusiond/command.hpp"
#include "usv_fusiond/handler_memory.hpp"
#include "usv_fusiond/line_assembler.hpp"
#include "usv_fusiond/read_pacer.hpp"

namespace asio = boost::asio;
using asio::ip::tcp;

namespace usv_fusiond {

namespace {

/// Compares without an early exit, so the time taken does not reveal how much of a token matched.
bool same_token(std::string_view given, std::string_view token) {
  if (token.empty()) return false;
  unsigned diff = given.size() == token.size() ? 0u : 1u;
  for (std::size_t i = 0; i < given.size(); ++i)
    diff |= static_cast<unsigned>(static_cast<unsigned char>(given[i]) ^ static_cast<unsigned char>(token[i % token.size()]));
  return diff == 0;
}

enum class CloseReason { quit, peer, error, slow, idle, auth, auth_timeout, evicted, shutdown };

}  // namespace

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(ControlServer& server, tcp::socket socket, std::size_t slot, bool feed)
      : srv_(server),
        socket_(std::move(socket)),
        read_timer_(server.io_),
        slot_(slot),
        lines_(server.opt_.max_line),
        feed_(feed),
        pacer_(mono_ns()) {
    pending_.reserve(server.opt_.client_buffer);
    inflight_.reserve(server.opt_.client_buffer);
    connected_ns_ = last_input_ns_ = mono_ns();
    boost::system::error_code ec;
    const tcp::endpoint peer = socket_.remote_endpoint(ec);
    if (!ec) {
      const auto a = peer.address();
      const auto v6 = a.is_v4() ? asio::ip::make_address_v6(asio::ip::v4_mapped, a.to_v4()) : a.to_v6();
      const auto bytes = v6.to_bytes();
      std::copy(bytes.begin(), bytes.end(), peer_.begin());
    }
    authenticated_ = server.opt_.token.empty() || feed;
  }

  void start() {
    if (feed_) {  // the read-only NMEA port: streaming from the start; input is read and ignored
      format_ = StreamFormat::nmea;
      srv_.pipe_.subscriptions[slot_].store(pack_subscription(StreamFormat::nmea, srv_.opt_.feed_hz, ++srv_.generation_),
                                            std::memory_order_release);
    }
    read();
  }

  StreamFormat format() const { return format_; }
  bool feed() const { return feed_; }
  /// A control client that has not authenticated yet (and is not on its way out).
  bool awaiting_auth() const { return !authenticated_ && !closed_ && !quitting_; }
  std::int64_t connected_ns() const { return connected_ns_; }
  bool streaming() const { return format_ != StreamFormat::off; }
  bool closed() const { return closed_; }

  /// Queues bytes for the client; a client whose queue would exceed its bound is dropped.
  void send(std::string_view text) {
    if (closed_) return;
    if (pending_.size() + inflight_.size() + text.size() > srv_.opt_.client_buffer) {
      close(CloseReason::slow);
      return;
    }
    pending_.append(text.data(), text.size());
    flush();
  }

  void reply(std::string_view text) {
    send(text);
    send("\n");
  }

  void close(CloseReason why) {
    if (closed_) return;
    closed_ = true;
    NetStats& n = srv_.pipe_.netstats;
    switch (why) {
      case CloseReason::slow: n.dropped_slow.add(); break;
      case CloseReason::idle: n.timed_out.add(); break;
      case CloseReason::auth: n.auth_drops.add(); break;
      case CloseReason::auth_timeout: n.auth_timeouts.add(); break;
      case CloseReason::evicted: n.unauth_evicted.add(); break;
      default: n.closed.add(); break;
    }
    boost::system::error_code ec;
    socket_.shutdown(tcp::socket::shutdown_both, ec);
    socket_.close(ec);
    read_timer_.cancel();
    srv_.release(slot_);
  }

  /// Periodic check (the server's sweep).
  void check(std::int64_t now) {
    if (closed_) return;
    if (writing_ && now - write_start_ns_ > s_to_ns(srv_.opt_.write_timeout_s)) return close(CloseReason::slow);
    if (awaiting_auth() && now - connected_ns_ > s_to_ns(srv_.opt_.auth_timeout_s)) {
      reply("ERR auth_timeout");
      return finish(CloseReason::auth_timeout);
    }
    if (!streaming() && !writing_ && now - last_input_ns_ > s_to_ns(srv_.opt_.idle_timeout_s)) return close(CloseReason::idle);
  }

 private:
  void read() {
    auto self = shared_from_this();
    socket_.async_read_some(asio::buffer(rbuf_), bind_memory(read_mem_, [self](const boost::system::error_code& ec, std::size_t n) {
                              self->on_read(ec, n);
                            }));
  }

  void on_read(const boost::system::error_code& ec, std::size_t n) {
    if (closed_) return;
    const std::int64_t start = mono_ns();
    if (ec) return close(ec == asio::error::eof ? CloseReason::peer : CloseReason::error);
    pacer_.read(n, pace(), start);
    if (!feed_)
      lines_.feed(std::string_view(rbuf_.data(), n), [this](std::string_view line, bool too_long) {
        if (!closed_ && !quitting_) handle(line, too_long);
      });
    srv_.pipe_.tasks[kTaskCommand].record(start, start, mono_ns());
    if (!closed_ && !quitting_) read_when_paced();
  }

  const PaceLimits& pace() const { return authenticated_ && !feed_ ? kAuthenticatedPace : kUnauthenticatedPace; }

  /// Reads again at once, or once the client is within its pace (its bytes wait in the socket).
  void read_when_paced() {
    const std::int64_t wait = pacer_.wait_ns(pace(), mono_ns());
    if (wait <= 0) return read();
    srv_.pipe_.netstats.reads_paced.add();
    read_timer_.expires_after(std::chrono::nanoseconds(wait));
    auto self = shared_from_this();
    read_timer_.async_wait(bind_memory(timer_mem_, [self](const boost::system::error_code& ec) {
      if (!ec && !self->closed_ && !self->quitting_) self->read();
    }));
  }

  void handle(std::string_view line, bool too_long) {
    NetStats& n = srv_.pipe_.netstats;
    if (!authenticated_ && ++lines_before_auth_ > kMaxLinesBeforeAuth) {
      reply("ERR auth_limit");
      return finish(CloseReason::auth_timeout);
    }
    if (too_long) {
      last_input_ns_ = mono_ns();
      n.commands.add();
      n.errors.add();
      n.too_long.add();
      return reply("ERR too_long");
    }
    Command c;
    const CommandError e = parse_command(line, c);
    if (e == CommandError::empty) return;  // a blank line is not a command, and does not count as activity
    last_input_ns_ = mono_ns();
    pacer_.command(last_input_ns_);
    n.commands.add();
    if (!authenticated_ && (e != CommandError::none || c.verb != Verb::auth)) {
      // Before AUTH nothing but a well-formed AUTH is looked at.
      n.errors.add();
      return reply("ERR auth");
    }
    if (e != CommandError::none) {
      n.errors.add();
      std::string r = "ERR ";
      r += to_string(e);
      return reply(r);
    }
    Pipeline& p = srv_.pipe_;
    switch (c.verb) {
      case Verb::auth: {
        if (srv_.opt_.token.empty()) return reply("OK no token required");
        const std::int64_t now = mono_ns();
        if (!srv_.auth_limiter_.allowed(peer_, now)) {
          // Too many failures lately, from this address or from all: the token is not looked at.
          n.errors.add();
          n.auth_rate_limited.add();
          reply("ERR auth_rate");
          return finish(CloseReason::auth);
        }
        if (same_token(c.token, srv_.opt_.token)) {
          authenticated_ = true;
          return reply("OK authenticated");
        }
        srv_.auth_limiter_.failed(peer_, now);
        n.errors.add();
        n.auth_failures.add();
        authenticated_ = false;
        reply("ERR auth");
        if (++auth_failures_ >= srv_.opt_.max_auth_failures) finish(CloseReason::auth);
        return;
      }
      case Verb::start:
        if (!p.acquiring.exchange(true)) {
          p.starts.fetch_add(1);
          return reply("OK started");
        }
        return reply("OK already started");
      case Verb::stop:
        if (p.acquiring.exchange(false)) {
          p.stops.fetch_add(1);
          return reply("OK stopped");
        }
        return reply("OK already stopped");
      case Verb::status: return reply_json(srv_.status_json_);
      case Verb::get: return reply_json(srv_.state_json_);
      case Verb::stream: {
        format_ = c.format;
        p.subscriptions[slot_].store(pack_subscription(c.format, c.hz, ++srv_.generation_), std::memory_order_release);
        char r[64];
        if (c.format == StreamFormat::off) std::snprintf(r, sizeof r, "OK stream off");
        else if (c.hz > 0) std::snprintf(r, sizeof r, "OK stream %s %g", to_string(c.format), c.hz);
        else std::snprintf(r, sizeof r, "OK stream %s", to_string(c.format));
        return reply(r);
      }
      case Verb::quit:
        reply("OK bye");
        return finish(CloseReason::quit);
    }
  }

  /// "OK <json>"; a reply that cannot be composed is an error for this client, never a crash.
  void reply_json(const std::function<std::string()>& compose) {
    std::string text;
    try {
      text = "OK " + compose();
    } catch (const std::exception&) {
      srv_.pipe_.netstats.errors.add();
      srv_.pipe_.netstats.internal_errors.add();
      return reply("ERR internal");
    }
    reply(text);
  }

  /// Stops reading and streaming, and closes once everything queued has been written.
  void finish(CloseReason why) {
    quitting_ = true;
    finish_reason_ = why;
    format_ = StreamFormat::off;
    srv_.pipe_.subscriptions[slot_].store(0, std::memory_order_release);
    if (!writing_ && pending_.empty()) close(why);
  }

  void flush() {
    if (closed_ || writing_ || pending_.empty()) return;
    inflight_.swap(pending_);
    writing_ = true;
    write_start_ns_ = mono_ns();
    auto self = shared_from_this();
    asio::async_write(socket_, asio::buffer(inflight_), bind_memory(write_mem_, [self](const boost::system::error_code& ec, std::size_t n) {
                        self->on_written(ec, n);
                      }));
  }

  void on_written(const boost::system::error_code& ec, std::size_t n) {
    writing_ = false;
    if (closed_) return;
    if (ec) return close(CloseReason::error);
    srv_.pipe_.netstats.bytes_sent.add(n);
    inflight_.clear();
    if (quitting_ && pending_.empty()) return close(finish_reason_);
    flush();
  }

  ControlServer& srv_;
  HandlerMemory read_mem_, write_mem_, timer_mem_;  // declared before the socket: they outlive its operations
  tcp::socket socket_;
  asio::steady_timer read_timer_;
  std::size_t slot_;
  LineAssembler lines_;
  std::array<char, 1024> rbuf_{};
  std::string pending_, inflight_;
  bool writing_ = false, closed_ = false, quitting_ = false, authenticated_ = false;
  CloseReason finish_reason_ = CloseReason::quit;
  int auth_failures_ = 0, lines_before_auth_ = 0;
  AddressKey peer_{};
  bool feed_ = false;
  ReadPacer pacer_;
  StreamFormat format_ = StreamFormat::off;
  std::int64_t connected_ns_ = 0, last_input_ns_ = 0, write_start_ns_ = 0;
};

ControlServer::ControlServer(asio::io_context& io, tcp::acceptor acceptor, Pipeline& pipe, ServerOptions options,
                             std::function<std::string()> status_json, std::function<std::string()> state_json)
    : io_(io),
      acceptor_(std::move(acceptor)),
      pipe_(pipe),
      opt_(std::move(options)),
      status_json_(std::move(status_json)),
      state_json_(std::move(state_json)),
      stream_fd_(io, ::dup(pipe.net_wake.fd())),
      sweep_timer_(io),
      accept_timer_(io),
      feed_accept_timer_(io) {
  if (opt_.max_clients > kMaxClients) opt_.max_clients = kMaxClients;
  if (opt_.max_clients < 1) opt_.max_clients = 1;
  opt_.max_feed_clients = std::min(opt_.max_feed_clients, kMaxClients - opt_.max_clients);
  opt_.max_unauthenticated = std::clamp<std::size_t>(opt_.max_unauthenticated, 1, opt_.max_clients);
}

ControlServer::~ControlServer() = default;

void ControlServer::add_nmea_feed(tcp::acceptor acceptor) {
  feed_acceptor_ = std::make_unique<tcp::acceptor>(std::move(acceptor));
}

void ControlServer::start() {
  accept(acceptor_, false);
  if (feed_acceptor_) accept(*feed_acceptor_, true);
  wait_stream();
  sweep_timer_.expires_after(std::chrono::milliseconds(250));
  sweep_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) sweep();
  });
}

void ControlServer::stop() {
  asio::post(io_, [this] {
    stopping_ = true;
    boost::system::error_code ec;
    acceptor_.close(ec);
    if (feed_acceptor_) feed_acceptor_->close(ec);
    stream_fd_.close(ec);
    sweep_timer_.cancel();
    accept_timer_.cancel();
    feed_accept_timer_.cancel();
    for (auto& s : slots_)
      if (s) {
        auto keep = s;
        keep->close(CloseReason::shutdown);
      }
    io_.stop();
  });
}

void ControlServer::accept(tcp::acceptor& acceptor, bool feed) {
  acceptor.async_accept([this, &acceptor, feed](const boost::system::error_code& ec, tcp::socket socket) {
    if (stopping_) return;
    if (ec) {  // EMFILE and the like: at once again would spin at the highest priority
      pipe_.netstats.accept_errors.add();
      return accept_later(acceptor, feed, kAcceptErrorBackoff);
    }
    {
      const std::int64_t start = mono_ns();
      const std::size_t slot = admit(feed);
      boost::system::error_code ignored;
      if (slot == kMaxClients) {
        if (feed) {
          pipe_.netstats.feed_rejected.add();
        } else {
          pipe_.netstats.rejected_busy.add();
          socket.non_blocking(true, ignored);
          socket.write_some(asio::buffer("ERR busy\n", 9), ignored);
        }
        socket.shutdown(tcp::socket::shutdown_both, ignored);
        socket.close(ignored);
      } else {
        socket.set_option(tcp::no_delay(true), ignored);
        socket.set_option(asio::socket_base::send_buffer_size(static_cast<int>(opt_.client_buffer)), ignored);
        auto s = std::make_shared<Session>(*this, std::move(socket), slot, feed);
        slots_[slot] = s;
        (feed ? pipe_.netstats.feed_accepted : pipe_.netstats.accepted).add();
        count_connected();
        s->start();
      }
      pipe_.tasks[kTaskCommand].record(start, start, mono_ns());
    }
    AcceptWindow& w = feed ? feed_window_ : control_window_;
    const std::int64_t now = mono_ns();
    if (now - w.start_ns >= kAcceptWindowNs) {
      w.start_ns = now;
      w.count = 0;
    }
    if (++w.count >= kMaxAcceptsPerSecond) {  // the rest wait in the kernel's backlog
      pipe_.netstats.accepts_paced.add();
      return accept_later(acceptor, feed, std::chrono::nanoseconds(w.start_ns + kAcceptWindowNs - now));
    }
    accept(acceptor, feed);
  });
}

void ControlServer::accept_later(tcp::acceptor& acceptor, bool feed, std::chrono::nanoseconds delay) {
  asio::steady_timer& t = feed ? feed_accept_timer_ : accept_timer_;
  t.expires_after(delay);
  t.async_wait([this, &acceptor, feed](const boost::system::error_code& ec) {
    if (!ec && !stopping_) accept(acceptor, feed);
  });
}

std::size_t ControlServer::admit(bool feed) {
  std::size_t used = 0, unauthenticated = 0, free_slot = kMaxClients, oldest = kMaxClients;
  for (std::size_t i = 0; i < kMaxClients; ++i) {
    const auto& s = slots_[i];
    if (!s) {
      if (free_slot == kMaxClients) free_slot = i;
      continue;
    }
    if (s->feed() != feed) continue;
    ++used;
    if (s->awaiting_auth()) {
      ++unauthenticated;
      if (oldest == kMaxClients || s->connected_ns() < slots_[oldest]->connected_ns()) oldest = i;
    }
  }
  if (feed) return used < opt_.max_feed_clients ? free_slot : kMaxClients;
  // A newcomer must authenticate too: it may take the place of the oldest that has not.
  const bool full = used >= opt_.max_clients || free_slot == kMaxClients;
  if ((full || unauthenticated >= opt_.max_unauthenticated) && oldest != kMaxClients) {
    auto keep = slots_[oldest];
    keep->close(CloseReason::evicted);
    return oldest;
  }
  return full ? kMaxClients : free_slot;
}

void ControlServer::count_connected() {
  int control = 0, feed = 0;
  for (const auto& s : slots_)
    if (s) ++(s->feed() ? feed : control);
  pipe_.netstats.connected.store(control);
  pipe_.netstats.feed_connected.store(feed);
}

void ControlServer::release(std::size_t slot) {
  pipe_.subscriptions[slot].store(0, std::memory_order_release);
  if (slots_[slot]) {
    // Keep the session alive until its handlers have run: they hold their own reference.
    slots_[slot].reset();
  }
  count_connected();
}

void ControlServer::wait_stream() {
  stream_fd_.async_read_some(asio::buffer(&wake_value_, sizeof wake_value_),
                             bind_memory(stream_mem_, [this](const boost::system::error_code& ec, std::size_t) {
                               if (ec || stopping_) return;
                               drain_stream();
                               wait_stream();
                             }));
}

void ControlServer::drain_stream() {
  const std::int64_t start = mono_ns();
  bool any = false;
  pipe_.net.consume_all([&](const NetItem& item) {
    any = true;
    std::uint64_t mask = item.mask;
    while (mask) {
      const int i = __builtin_ctzll(mask);
      mask &= mask - 1;
      const auto& s = slots_[static_cast<std::size_t>(i)];
      if (s && !s->closed() && s->format() == item.format) {
        auto keep = s;  // send() may drop the client and release its slot
        keep->send(item.view());
        pipe_.netstats.stream_lines.add();
      }
    }
  });
  if (any) pipe_.tasks[kTaskCommand].record(start, start, mono_ns());
}

void ControlServer::sweep() {
  const std::int64_t now = mono_ns();
  for (auto& s : slots_)
    if (s) {
      auto keep = s;
      keep->check(now);
    }
  // Absolute deadlines: the next sweep is 250 ms after the previous deadline, not after now.
  sweep_timer_.expires_at(sweep_timer_.expiry() + std::chrono::milliseconds(250));
  sweep_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !stopping_) sweep();
  });
}

}  // namespace usv_fusiond
