// Data management (PL2), output control (PL1) and status display (PL0).
#include "usv_fusiond/tasks.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "usv_fusiond/clock.hpp"

namespace usv_fusiond {

// ---- data management ---------------------------------------------------------------------

FusionTask::FusionTask(Pipeline& pipe, const usv_fusion::EngineConfig& config, double rate_hz, bool record,
                       usv_fusion::nmea::DecodeOptions options)
    : pipe_(pipe), engine_(config), replay_(engine_, rate_hz, options), record_(record) {}

void FusionTask::stop() {
  stop_.store(true, std::memory_order_release);
  pipe_.fusion_wake.notify();
}

void FusionTask::run() {
  pollfd pfd{pipe_.fusion_wake.fd(), POLLIN, 0};
  publish();
  for (;;) {
    const int rc = ::poll(&pfd, 1, -1);
    if (rc < 0 && errno != EINTR) break;
    pipe_.fusion_wake.drain();
    drain();
    if (stop_.load(std::memory_order_acquire)) {
      drain();
      break;
    }
  }
  publish();
}

void FusionTask::drain() {
  const std::int64_t start = mono_ns();
  std::int64_t release = -1;
  pushed_ = false;
  auto on_state = [this](const usv_fusion::NavState& s) {
    last_state_ = s;
    snap_.have_state = true;
    StateItem si;
    si.state = s;
    si.produced_ns = mono_ns();
    if (pipe_.states.push(si)) {
      ++snap_.states_queued;
      pushed_ = true;
    } else {
      ++snap_.state_overflows;
    }
  };
  auto on_sample = [this](const usv_fusion::SensorSample& s) {
    // The fix quality shown: GGA's (it carries satellites and HDOP); another sentence's only
    // while no GGA has come for 3 s.
    if (const auto* f = std::get_if<usv_fusion::GpsFix>(&s)) {
      const bool gga = f->origin == usv_fusion::Origin::gga;
      if (!gga && f->t - last_gga_t_ < 3.0) return;
      if (gga) last_gga_t_ = f->t;
      snap_.fix.t = f->t;
      snap_.fix.quality = f->quality ? static_cast<int>(*f->quality) : -1;
      snap_.fix.sats = f->num_sats.value_or(-1);
      snap_.fix.hdop = f->hdop.value_or(-1.0);
      snap_.fix.has_position = f->has_position();
    }
  };
  pipe_.lines.consume_all([&](const LineItem& item) {
    if (release < 0) release = item.stamp_ns;
    const std::uint64_t rejected_before = record_ ? replay_.decoder().counters().rejected_total() : 0;
    replay_.feed(item.t, item.sentence(), on_state, on_sample);
    ++snap_.lines;
    if (record_ && replay_.decoder().counters().rejected_total() != rejected_before &&
        !record_rejected_allowed(item.stamp_ns)) {
      ++snap_.record_junk_dropped;
    } else if (record_) {
      if (pipe_.records.push(item)) {
        ++snap_.records_queued;
      } else {
        ++snap_.record_overflows;
      }
    }
  });
  if (release < 0) return;
  // The output task is woken for states at once; the record's thread for a quarter-full queue,
  // else its 1 s timer takes the lines (one wake-up per line would cost more than all the rest).
  if (pushed_) pipe_.output_wake.notify();
  const std::size_t records_pending = Pipeline::kRecordCapacity - pipe_.records.write_available();
  if (records_pending >= kRecordWakeThreshold) pipe_.record_wake.notify();
  publish();
  pipe_.tasks[kTaskFusion].record(release, start, mono_ns());
}

bool FusionTask::record_rejected_allowed(std::int64_t stamp_ns) {
  if (stamp_ns - rejected_window_ns_ >= kRecordRejectedWindowNs) {
    rejected_window_ns_ = stamp_ns;
    rejected_in_window_ = 0;
  }
  return ++rejected_in_window_ <= kRecordRejectedPerSecond;
}

void FusionTask::publish() {
  if (snap_.have_state) snap_.state = to_snapshot(last_state_);
  snap_.decoder = replay_.decoder().counters();
  snap_.engine = engine_.counters();
  snap_.replay = replay_.counters();
  snap_.initialised = engine_.initialised();
  snap_.engine_time = engine_.time();
  pipe_.fusion.store(snap_);
}

// ---- output control ----------------------------------------------------------------------

OutputTask::OutputTask(Pipeline& pipe) : pipe_(pipe) {
  for (auto& k : last_k_) k = std::numeric_limits<std::int64_t>::min();
}

void OutputTask::stop() {
  stop_.store(true, std::memory_order_release);
  pipe_.output_wake.notify();
}

void OutputTask::run() {
  pollfd pfd{pipe_.output_wake.fd(), POLLIN, 0};
  for (;;) {
    const int rc = ::poll(&pfd, 1, -1);
    if (rc < 0 && errno != EINTR) break;
    const std::int64_t start = mono_ns();
    release_ = -1;
    pipe_.output_wake.drain();
    drain_states();
    if (release_ >= 0) pipe_.tasks[kTaskOutput].record(release_, start, mono_ns());
    if (stop_.load(std::memory_order_acquire)) {
      drain_states();
      break;
    }
  }
}

void OutputTask::drain_states() {
  using usv_fusion::output::utc_from_unix;
  bool pushed = false;
  const double real_minus_mono = ns_to_s(real_ns() - mono_ns());
  pipe_.states.consume_all([&](const StateItem& si) {
    if (release_ < 0) release_ = si.produced_ns;
    pipe_.output.states.add();
    const usv_fusion::NavState& s = si.state;
    std::uint64_t json_mask = 0, nmea_mask = 0;
    for (std::size_t i = 0; i < kMaxClients; ++i) {
      const std::uint64_t sub = pipe_.subscriptions[i].load(std::memory_order_acquire);
      if (sub == 0) continue;
      const std::uint32_t gen = subscription_generation(sub);
      if (gen != gen_[i]) {
        gen_[i] = gen;
        last_k_[i] = std::numeric_limits<std::int64_t>::min();
      }
      const double hz = subscription_hz(sub);
      bool send = true;
      if (hz > 0.0) {  // the first state of each 1/hz interval
        const std::int64_t k = usv_fusion::TimeGrid(hz).interval(s.t);
        send = k != last_k_[i];
        if (send) last_k_[i] = k;
      }
      if (!send) continue;
      if (subscription_format(sub) == StreamFormat::json) json_mask |= 1ull << i;
      else if (subscription_format(sub) == StreamFormat::nmea) nmea_mask |= 1ull << i;
    }
    if (json_mask) {
      const std::string_view j = json_.write(s);
      item_.mask = json_mask;
      item_.format = StreamFormat::json;
      const std::size_t n = std::min(j.size(), sizeof item_.text - 1);
      std::memcpy(item_.text, j.data(), n);
      item_.text[n] = '\n';
      item_.len = static_cast<std::uint16_t>(n + 1);
      if (pipe_.net.push(item_)) {
        pushed = true;
        pipe_.output.json_lines.add();
      } else {
        pipe_.output.net_overflows.add();
      }
    }
    if (nmea_mask) {
      const std::string_view block = nmea_.compose(s, utc_from_unix(s.t + real_minus_mono));
      if (!block.empty() && block.size() <= sizeof item_.text) {
        item_.mask = nmea_mask;
        item_.format = StreamFormat::nmea;
        std::memcpy(item_.text, block.data(), block.size());
        item_.len = static_cast<std::uint16_t>(block.size());
        if (pipe_.net.push(item_)) {
          pushed = true;
          pipe_.output.nmea_blocks.add();
        } else {
          pipe_.output.net_overflows.add();
        }
      }
    }
  });
  if (pushed) pipe_.net_wake.notify();
}

// ---- status display ----------------------------------------------------------------------

StatusTask::StatusTask(Pipeline& pipe, const DaemonInfo& info, bool draw, double period_s)
    : pipe_(pipe), info_(info), draw_(draw), period_ns_(static_cast<std::int64_t>(period_s * 1e9)) {}

void StatusTask::update_rates(std::int64_t now) {
  const int slot = ticks_ % kWindow;
  const int oldest = (ticks_ + 1) % kWindow;  // the sample kWindow-1 periods ago, once the window is full
  t_hist_[slot] = now;
  for (int r = 0; r < kNumRoles; ++r) n_hist_[r][slot] = pipe_.devices[static_cast<std::size_t>(r)].lines.get();
  ++ticks_;
  const int from = ticks_ >= kWindow ? oldest : 0;
  const double dt = ns_to_s(now - t_hist_[from]);
  for (int r = 0; r < kNumRoles; ++r) {
    const double rate = dt > 0 ? static_cast<double>(n_hist_[r][slot] - n_hist_[r][from]) / dt : 0.0;
    pipe_.devices[static_cast<std::size_t>(r)].rate_hz.store(rate, std::memory_order_relaxed);
  }
}

void StatusTask::report_record() {
  const OutputStats& o = pipe_.output;
  const bool failing = o.record_failed.load();
  if (failing == record_failing_) return;
  record_failing_ = failing;
  const std::int64_t now = mono_ns();
  if (failing) {
    record_failing_since_ = now;
    std::fprintf(stderr, "usv_fusiond: record: cannot write '%s': %s; retrying every second (%llu sentences lost so far)\n",
                 info_.record_path.c_str(), o.record_error.load().text, static_cast<unsigned long long>(o.record_lost.get()));
  } else {
    std::fprintf(stderr, "usv_fusiond: record: writing again after %.1f s (%llu sentences lost so far)\n",
                 ns_to_s(now - record_failing_since_), static_cast<unsigned long long>(o.record_lost.get()));
  }
}

void StatusTask::run() {
  const std::string enter = "\x1b[?1049h\x1b[?25l", leave = "\x1b[?25h\x1b[?1049l";
  if (draw_) [[maybe_unused]] auto n = ::write(1, enter.data(), enter.size());
  std::int64_t next = mono_ns();
  while (!stop_.load(std::memory_order_acquire)) {
    sleep_until_ns(next);  // absolute deadline (vTaskDelayUntil)
    const std::int64_t start = mono_ns();
    if (start - next > period_ns_) {  // woke more than a period late: count the releases missed
      const std::int64_t missed = (start - next) / period_ns_;
      pipe_.tasks[kTaskStatus].skipped(static_cast<std::uint64_t>(missed));
      next += missed * period_ns_;
    }
    update_rates(start);
    report_record();
    if (draw_) {
      const StatusData s = gather_status(pipe_, info_);
      std::string frame = "\x1b[H";
      const std::string screen = render_status_screen(s, 110);
      std::size_t b = 0;
      while (b < screen.size()) {
        const auto e = screen.find('\n', b);
        frame.append(screen, b, e - b);
        frame += "\x1b[K\n";
        b = e + 1;
      }
      frame += "\x1b[J";
      [[maybe_unused]] auto n = ::write(1, frame.data(), frame.size());
    }
    pipe_.tasks[kTaskStatus].record(next, start, mono_ns());
    next += period_ns_;
  }
  if (draw_) [[maybe_unused]] auto n = ::write(1, leave.data(), leave.size());
}

}  // namespace usv_fusiond
