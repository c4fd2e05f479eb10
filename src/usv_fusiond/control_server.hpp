#pragma once
// The command response task (PL4): the control server on TCP. It speaks the line protocol of
// command.hpp, one reply line per command ("OK ..." or "ERR <reason>"), and delivers the stream
// lines the output task composed. All socket I/O happens on this task's io_context.
//   - several clients at once, at most max_clients; one more is told "ERR busy" and closed;
//   - each client has a bounded output buffer: a client that does not keep up is dropped and
//     counted, and never stalls the others or the pipeline;
//   - a line longer than max_line is answered "ERR too_long"; a client that sends nothing and
//     streams nothing for idle_timeout is closed;
//   - with a token, every command before a successful AUTH gets "ERR auth"; after
//     max_auth_failures failed AUTHs the client is closed. Failed AUTHs are also limited per
//     address and overall (auth_limiter.hpp): beyond that, "ERR auth_rate" without a comparison. A client not yet authenticated has
//     auth_timeout to authenticate and kMaxLinesBeforeAuth lines to do it in; at most
//     max_unauthenticated such clients at once, and a new one takes the place of the oldest, so
//     that sockets which never authenticate cannot hold the slots of those that do.
// Optionally a second, read-only port serves the fused NMEA to anything that connects, without
// commands (a chart plotter such as OpenCPN reads NMEA over TCP and sends nothing).
// No client can keep this task, the highest in priority, busy: each is read at a bounded pace
// (read_pacer.hpp: bytes and commands per second, far less before AUTH), and accepting is
// bounded per second. Its clients
// have their own limit, max_feed_clients: they never take the control port's slots.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "usv_fusiond/auth_limiter.hpp"
#include "usv_fusiond/handler_memory.hpp"
#include "usv_fusiond/pipeline.hpp"

namespace usv_fusiond {

struct ServerOptions {
  std::string token;                 // empty: no authentication
  std::size_t max_clients = 16;      // at most kMaxClients
  double idle_timeout_s = 300.0;     // no command and no stream for this long: closed
  double write_timeout_s = 10.0;     // a write that makes no progress for this long: dropped as slow
  std::size_t client_buffer = 65536; // bytes queued per client before it counts as slow
  std::size_t max_line = 256;        // longest command line
  int max_auth_failures = 3;
  double auth_timeout_s = 10.0;      // from connecting to a successful AUTH, when a token is set
  std::size_t max_unauthenticated = 4;  // control clients not yet authenticated, at once
  std::size_t max_feed_clients = 8;  // NMEA feed clients, apart from max_clients
  double feed_hz = 0.0;              // the NMEA feed port's rate (0: every state)
};

inline constexpr int kMaxLinesBeforeAuth = 16;  // a client that sends more without AUTH is closed
// Accepting, per port: at most this many a second (the rest wait in the kernel's backlog), and
// a pause after a failed accept (EMFILE: the descriptors are all in use).
inline constexpr int kMaxAcceptsPerSecond = 100;
inline constexpr std::chrono::milliseconds kAcceptErrorBackoff{100};
inline constexpr std::int64_t kAcceptWindowNs = 1000000000LL;  // the window of kMaxAcceptsPerSecond

class Session;

class ControlServer {
 public:
  ControlServer(boost::asio::io_context& io, boost::asio::ip::tcp::acceptor acceptor, Pipeline& pipe,
                ServerOptions options, std::function<std::string()> status_json, std::function<std::string()> state_json);
  ~ControlServer();

  /// Adds the read-only NMEA feed port (before start()).
  void add_nmea_feed(boost::asio::ip::tcp::acceptor acceptor);
  /// Starts accepting (call before io.run()).
  void start();
  /// From any thread: closes the acceptor and every client, then lets io.run() return.
  void stop();

 private:
  friend class Session;
  void accept(boost::asio::ip::tcp::acceptor& acceptor, bool feed);
  void accept_later(boost::asio::ip::tcp::acceptor& acceptor, bool feed, std::chrono::nanoseconds delay);
  void wait_stream();
  void drain_stream();
  void sweep();
  void release(std::size_t slot);
  /// A free slot for a new client of the control port or the feed, or kMaxClients when it must
  /// be refused; may close the oldest unauthenticated control client to make room.
  std::size_t admit(bool feed);
  void count_connected();

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::unique_ptr<boost::asio::ip::tcp::acceptor> feed_acceptor_;
  Pipeline& pipe_;
  ServerOptions opt_;
  std::function<std::string()> status_json_, state_json_;
  HandlerMemory stream_mem_;  // before stream_fd_: it outlives the descriptor's operation
  boost::asio::posix::stream_descriptor stream_fd_;
  boost::asio::steady_timer sweep_timer_, accept_timer_, feed_accept_timer_;
  struct AcceptWindow {
    std::int64_t start_ns = 0;
    int count = 0;
  };
  AcceptWindow control_window_, feed_window_;
  std::array<std::shared_ptr<Session>, kMaxClients> slots_;
  AuthLimiter auth_limiter_;
  std::uint64_t wake_value_ = 0;
  std::uint32_t generation_ = 0;
  bool stopping_ = false;
};

}  // namespace usv_fusiond
