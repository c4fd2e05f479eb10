// STATUS (JSON) and the status screen, from the pipeline's counters and snapshots.
#include "usv_fusiond/status.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "usv_fusion/nmea/messages.hpp"
#include "usv_fusion/output/json_line.hpp"
#include "usv_fusiond/clock.hpp"
#include "usv_fusiond/utf8_text.hpp"

namespace usv_fusiond {

StatusData gather_status(const Pipeline& p, const DaemonInfo& info) {
  StatusData s;
  const std::int64_t now = mono_ns();
  s.now_s = ns_to_s(now);
  s.uptime_s = ns_to_s(now - info.start_ns);
  s.acquiring = p.acquiring.load();
  s.starts = p.starts.load();
  s.stops = p.stops.load();
  for (int r = 0; r < kNumRoles; ++r) {
    if (!info.configured[static_cast<std::size_t>(r)]) continue;
    const DeviceStats& d = p.devices[static_cast<std::size_t>(r)];
    DeviceStatus o;
    o.role = role_name(r);
    o.spec = info.device_text[static_cast<std::size_t>(r)];
    o.kind = to_string(info.device_kind[static_cast<std::size_t>(r)]);
    o.connected = d.connected.load();
    o.finished = d.finished.load();
    o.bytes = d.bytes.get();
    o.lines = d.lines.get();
    o.forwarded = d.forwarded.get();
    o.discarded_stopped = d.discarded_stopped.get();
    o.overflow = d.overflow.get();
    o.framing = d.framing.get();
    o.too_long = d.too_long.get();
    o.non_printable = d.non_printable.get();
    o.cut_off = d.cut_off.get();
    o.partial_at_disconnect = d.partial_at_disconnect.get();
    o.log_malformed = d.log_malformed.get();
    o.log_untimed = d.log_untimed.get();
    o.opens = d.opens.get();
    o.reconnects = d.reconnects();
    o.open_failures = d.open_failures.get();
    o.in_use_refusals = d.in_use_refusals.get();
    o.device_changes = d.device_changes.get();
    o.disconnects = d.disconnects.get();
    o.rate_hz = d.rate_hz.load();
    o.gap_total_s = ns_to_s(d.gap_total_ns.load());
    o.last_gap_s = ns_to_s(d.last_gap_ns.load());
    const std::int64_t last = d.last_line_ns.load();
    o.age_s = last > 0 ? ns_to_s(now - last) : -1.0;
    if (!o.connected && o.opens > 0 && !o.finished) o.down_s = ns_to_s(now - d.down_since_ns.load());
    o.last_error = escape_invalid_utf8(d.last_error.load().text);  // a path, perhaps cut mid-character
    s.devices.push_back(std::move(o));
  }
  s.fusion = p.fusion.load();
  s.out_states = p.output.states.get();
  s.out_json = p.output.json_lines.get();
  s.out_nmea = p.output.nmea_blocks.get();
  s.out_net_overflows = p.output.net_overflows.get();
  s.records = p.output.records.get();
  s.record_errors = p.output.record_errors.get();
  s.recording = p.output.recording.load();
  s.record_failed = p.output.record_failed.load();
  s.records_lost = p.output.record_lost.get();
  s.record_buffered = p.output.record_buffered.get();
  s.record_rotations = p.output.record_rotations.get();
  s.record_rotation_failures = p.output.record_rotation_failures.get();
  s.record_files_removed = p.output.record_files_removed.get();
  if (s.record_failed) s.record_error = p.output.record_error.load().text;
  const NetStats& n = p.netstats;
  s.clients = n.connected.load();
  s.accepted = n.accepted.get();
  s.rejected_busy = n.rejected_busy.get();
  s.dropped_slow = n.dropped_slow.get();
  s.timed_out = n.timed_out.get();
  s.auth_failures = n.auth_failures.get();
  s.auth_drops = n.auth_drops.get();
  s.commands = n.commands.get();
  s.command_errors = n.errors.get();
  s.too_long = n.too_long.get();
  s.stream_lines = n.stream_lines.get();
  s.bytes_sent = n.bytes_sent.get();
  s.closed = n.closed.get();
  s.internal_errors = n.internal_errors.get();
  s.auth_timeouts = n.auth_timeouts.get();
  s.unauth_evicted = n.unauth_evicted.get();
  s.auth_rate_limited = n.auth_rate_limited.get();
  s.reads_paced = n.reads_paced.get();
  s.accepts_paced = n.accepts_paced.get();
  s.accept_errors = n.accept_errors.get();
  s.feed_clients = n.feed_connected.load();
  s.feed_accepted = n.feed_accepted.get();
  s.feed_rejected = n.feed_rejected.get();
  for (int i = 0; i < kNumTasks; ++i) s.tasks[static_cast<std::size_t>(i)] = p.tasks[i].view();
  s.info = info;
  return s;
}

namespace {

using nlohmann::json;

double round_to(double v, double step) { return std::round(v / step) * step; }

json engine_json(const usv_fusion::EngineCounters& c) {
  json j{{"samples", c.samples()}};
  for (const usv_fusion::CounterInfo& k : usv_fusion::kOutcomes) j[k.name] = c.*k.field;
  for (const usv_fusion::CounterInfo& k : usv_fusion::kEvents) j[k.name] = c.*k.field;
  return j;
}

json decoder_json(const usv_fusion::nmea::DecodeCounters& c) {
  json acc = json::object(), rej = json::object();
  for (std::size_t i = 0; i < usv_fusion::nmea::kNumSentenceTypes; ++i)
    acc[usv_fusion::nmea::to_string(static_cast<usv_fusion::nmea::SentenceType>(i))] = c.accepted[i];
  for (std::size_t i = 1; i < usv_fusion::nmea::kNumErrors; ++i)
    rej[usv_fusion::nmea::to_string(static_cast<usv_fusion::nmea::Error>(i))] = c.rejected[i];
  return json{{"accepted", acc},
              {"rejected", rej},
              {"accepted_total", c.accepted_total()},
              {"rejected_total", c.rejected_total()},
              {"samples", c.samples},
              {"no_sample", c.no_sample},
              {"informative_dropped", c.informative_dropped},
              {"gsa_unknown_trailing", c.gsa_unknown_trailing}};
}

}  // namespace

std::string state_json(const FusionSnapshot& f, double now_s) {
  usv_fusion::NavState s;
  if (f.have_state) {
    s = from_snapshot(f.state);
  } else {
    s.t = now_s;
  }
  usv_fusion::output::NavJsonWriter w;
  return std::string(w.write(s));
}

std::string status_json(const StatusData& s) {
  json devices = json::array();
  for (const auto& d : s.devices) {
    devices.push_back(json{{"role", d.role},
                           {"spec", d.spec},
                           {"kind", d.kind},
                           {"connected", d.connected},
                           {"finished", d.finished},
                           {"bytes", d.bytes},
                           {"lines", d.lines},
                           {"forwarded", d.forwarded},
                           {"discarded_stopped", d.discarded_stopped},
                           {"queue_overflows", d.overflow},
                           {"framing_errors",
                            json{{"framing", d.framing},
                                 {"too_long", d.too_long},
                                 {"non_printable", d.non_printable},
                                 {"cut_off", d.cut_off},
                                 {"partial_at_disconnect", d.partial_at_disconnect}}},
                           {"log_malformed", d.log_malformed},
                           {"log_untimed", d.log_untimed},
                           {"opens", d.opens},
                           {"reconnects", d.reconnects},
                           {"open_failures", d.open_failures},
                           {"in_use_refusals", d.in_use_refusals},
                           {"device_changes", d.device_changes},
                           {"disconnects", d.disconnects},
                           {"rate_hz", round_to(d.rate_hz, 0.01)},
                           {"gap_total_s", round_to(d.gap_total_s, 1e-4)},
                           {"last_gap_s", round_to(d.last_gap_s, 1e-4)},
                           {"age_s", round_to(d.age_s, 1e-4)},
                           {"down_s", round_to(d.down_s, 1e-3)},
                           {"last_error", d.last_error}});
  }
  json tasks = json::array();
  for (const auto& t : s.tasks) {
    tasks.push_back(json{{"name", t.name},
                         {"pl", t.priority_level},
                         {"policy", t.realtime ? "SCHED_FIFO" : "SCHED_OTHER"},
                         {"sched_priority", t.sched_priority},
                         {"period_s", t.period_s},
                         {"deadline_s", t.deadline_s},
                         {"activations", t.activations},
                         {"mean_period_s", round_to(t.mean_period_s, 1e-6)},
                         {"exec_last_us", round_to(t.exec_last_s * 1e6, 0.1)},
                         {"exec_mean_us", round_to(t.exec_mean_s * 1e6, 0.1)},
                         {"exec_max_us", round_to(t.exec_max_s * 1e6, 0.1)},
                         {"response_max_us", round_to(t.response_max_s * 1e6, 0.1)},
                         {"deadline_misses", t.deadline_misses},
                         {"skipped_periods", t.skipped_periods}});
  }
  const FusionSnapshot& f = s.fusion;
  json fix = json{{"t", f.fix.t}, {"has_position", f.fix.has_position}};
  fix["quality"] = f.fix.quality >= 0 ? json(f.fix.quality) : json(nullptr);
  fix["sats"] = f.fix.sats >= 0 ? json(f.fix.sats) : json(nullptr);
  fix["hdop"] = f.fix.hdop >= 0 ? json(f.fix.hdop) : json(nullptr);
  json j{{"version", s.info.version},
         {"time", round_to(s.now_s, 1e-6)},
         {"uptime_s", round_to(s.uptime_s, 1e-3)},
         {"acquiring", s.acquiring},
         {"starts", s.starts},
         {"stops", s.stops},
         {"listen", s.info.listen},
         {"nmea_listen", s.info.nmea_listen},
         {"auth_required", s.info.auth_required},
         {"memory_locked", s.info.memory_locked},
         {"memory_note", s.info.memory_note},
         {"output_rate_hz", s.info.output_rate_hz},
         {"devices", devices},
         {"fusion",
          json{{"lines", f.lines},
               {"initialised", f.initialised},
               {"engine_time", f.engine_time},
               {"states_queued", f.states_queued},
               {"state_overflows", f.state_overflows},
               {"records_queued", f.records_queued},
               {"record_overflows", f.record_overflows},
               {"record_junk_dropped", f.record_junk_dropped},
               {"replay",
                json{{"lines", f.replay.lines},
                     {"rejected", f.replay.rejected},
                     {"unused", f.replay.unused},
                     {"samples", f.replay.samples},
                     {"outputs", f.replay.outputs}}},
               {"decoder", decoder_json(f.decoder)},
               {"engine", engine_json(f.engine)},
               {"fix", fix}}},
         {"output",
          json{{"states", s.out_states},
               {"json_lines", s.out_json},
               {"nmea_blocks", s.out_nmea},
               {"net_overflows", s.out_net_overflows},
               {"recording", s.recording},
               {"record_path", s.info.record_path},
               {"records", s.records},
               {"records_lost", s.records_lost},
               {"record_buffered", s.record_buffered},
               {"record_errors", s.record_errors},
               {"record_rotations", s.record_rotations},
               {"record_rotation_failures", s.record_rotation_failures},
               {"record_files_removed", s.record_files_removed},
               {"record_failed", s.record_failed},
               {"record_error", s.record_error}}},
         {"clients",
          json{{"connected", s.clients},
               {"accepted", s.accepted},
               {"rejected_busy", s.rejected_busy},
               {"dropped_slow", s.dropped_slow},
               {"timed_out", s.timed_out},
               {"auth_failures", s.auth_failures},
               {"auth_drops", s.auth_drops},
               {"auth_timeouts", s.auth_timeouts},
               {"unauthenticated_evicted", s.unauth_evicted},
               {"auth_rate_limited", s.auth_rate_limited},
               {"reads_paced", s.reads_paced},
               {"accepts_paced", s.accepts_paced},
               {"accept_errors", s.accept_errors},
               {"closed", s.closed},
               {"internal_errors", s.internal_errors},
               {"commands", s.commands},
               {"errors", s.command_errors},
               {"too_long", s.too_long},
               {"stream_lines", s.stream_lines},
               {"bytes_sent", s.bytes_sent}}},
         {"feed",
          json{{"connected", s.feed_clients}, {"accepted", s.feed_accepted}, {"rejected_busy", s.feed_rejected}}},
         {"tasks", tasks}};
  json state = json::parse(state_json(f, s.now_s), nullptr, /*allow_exceptions=*/false);
  j["state"] = state.is_discarded() ? json(nullptr) : std::move(state);
  // Every text was made UTF-8 where it was gathered; should one slip through, it is replaced
  // (U+FFFD) rather than thrown.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

namespace {

void line(std::string& out, int width, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
void line(std::string& out, int width, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  std::size_t len = n > 0 ? static_cast<std::size_t>(n) : 0;
  if (len > sizeof buf - 1) len = sizeof buf - 1;
  if (width > 0 && len > static_cast<std::size_t>(width)) len = static_cast<std::size_t>(width);
  out.append(buf, len);
  out.push_back('\n');
}

std::string flags_text(std::uint32_t f) {
  using namespace usv_fusion;
  if (!(f & kNavInitialised)) return (f & kNavFault) ? "FAULT" : "not initialised";
  std::string s;
  s += (f & kNavGpsAided) ? "GPS " : "";
  s += (f & kNavCompassAided) ? "COMPASS " : "";
  s += (f & kNavImuOk) ? "IMU " : "";
  s += (f & kNavDeadReckoning) ? "DEAD-RECKONING " : "";
  s += (f & kNavFault) ? "FAULT " : "";
  s += (f & kNavStale) ? "STALE " : "";
  if (!s.empty()) s.pop_back();
  return s;
}

const char* quality_text(int q) {
  switch (q) {
    case 0: return "invalid";
    case 1: return "GPS";
    case 2: return "DGPS";
    case 3: return "PPS";
    case 4: return "RTK fixed";
    case 5: return "RTK float";
    case 6: return "estimated";
    case 7: return "manual";
    case 8: return "simulation";
    default: return "-";
  }
}

}  // namespace

std::string render_status_screen(const StatusData& s, int width) {
  std::string out;
  const int up = static_cast<int>(s.uptime_s);
  line(out, width, "usv_fusiond %s  up %d:%02d:%02d  %s  control %s%s%s  %s", s.info.version.c_str(), up / 3600,
       (up / 60) % 60, up % 60, s.acquiring ? "ACQUIRING" : "STOPPED (send START)", s.info.listen.c_str(),
       s.info.nmea_listen.empty() ? "" : "  NMEA ", s.info.nmea_listen.c_str(), s.recording ? "recording" : "not recording");
  line(out, width, "%s", "");
  line(out, width, "%-8s %-26s %-5s %8s %10s %7s %8s %8s %6s %7s %7s", "sensor", "device", "link", "lines/s", "lines",
       "errors", "stopped", "overflow", "age s", "replugs", "gap s");
  for (const auto& d : s.devices) {
    const char* link = d.finished ? "end" : (d.connected ? "up" : "DOWN");
    std::string spec = d.spec.size() > 26 ? "..." + d.spec.substr(d.spec.size() - 23) : d.spec;
    char age[16];
    if (d.age_s < 0) std::snprintf(age, sizeof age, "-");
    else std::snprintf(age, sizeof age, "%.2f", d.age_s);
    line(out, width, "%-8s %-26s %-5s %8.1f %10llu %7llu %8llu %8llu %6s %7llu %7.2f", d.role.c_str(), spec.c_str(), link,
         d.rate_hz, static_cast<unsigned long long>(d.lines),
         static_cast<unsigned long long>(d.framing + d.too_long + d.non_printable + d.cut_off + d.partial_at_disconnect),
         static_cast<unsigned long long>(d.discarded_stopped), static_cast<unsigned long long>(d.overflow), age,
         static_cast<unsigned long long>(d.reconnects), d.gap_total_s);
    if (!d.connected && !d.finished && !d.last_error.empty())
      line(out, width, "         ! %s (down %.1f s)", d.last_error.c_str(), d.down_s);
  }
  const FusionSnapshot& f = s.fusion;
  line(out, width, "%s", "");
  if (f.fix.quality >= 0 || f.fix.t >= 0) {
    char sats[16] = "-", hdop[16] = "-";
    if (f.fix.sats >= 0) std::snprintf(sats, sizeof sats, "%d", f.fix.sats);
    if (f.fix.hdop >= 0) std::snprintf(hdop, sizeof hdop, "%.1f", f.fix.hdop);
    line(out, width, "GPS fix  quality %s (%d)   satellites %s   HDOP %s   %s   age %.1f s", quality_text(f.fix.quality),
         f.fix.quality, sats, hdop, f.fix.has_position ? "position" : "NO POSITION", s.now_s - f.fix.t);
  } else {
    line(out, width, "GPS fix  none received");
  }
  if (f.have_state && (f.state.flags & usv_fusion::kNavInitialised)) {
    const NavSnapshot& st = f.state;
    const double lat = std::abs(st.lat_deg), lon = std::abs(st.lon_deg);
    line(out, width, "Position %2d %07.4f' %c  %3d %07.4f' %c   (%.7f, %.7f)", static_cast<int>(lat),
         (lat - std::floor(lat)) * 60.0, st.lat_deg < 0 ? 'S' : 'N', static_cast<int>(lon), (lon - std::floor(lon)) * 60.0,
         st.lon_deg < 0 ? 'W' : 'E', st.lat_deg, st.lon_deg);
    const double sog = std::hypot(st.ve_mps, st.vn_mps);
    const double cog = std::fmod(std::atan2(st.ve_mps, st.vn_mps) * 180.0 / M_PI + 360.0, 360.0);
    line(out, width, "Heading  %6.2f deg true   speed %.2f m/s (%.2f kn)   course %.1f deg   ENU %.1f E %.1f N m",
         st.heading_deg, sog, sog * 3600.0 / 1852.0, cog, st.east_m, st.north_m);
    line(out, width, "1-sigma  east %.2f m  north %.2f m  ve %.3f  vn %.3f m/s  heading %.2f deg   corr(e,n) %+.2f",
         st.std_east_m, st.std_north_m, st.std_ve_mps, st.std_vn_mps, st.std_heading_deg,
         (st.std_east_m > 0 && st.std_north_m > 0) ? st.covariance(usv_fusion::NavLayout::PX, usv_fusion::NavLayout::PY) / (st.std_east_m * st.std_north_m) : 0.0);
    line(out, width, "State    %s   t %.2f s (%.2f s ago)", flags_text(st.flags).c_str(), st.t, s.now_s - st.t);
  } else {
    line(out, width, "Position -   (fusion not initialised: waiting for a GPS fix and a heading)");
  }
  const auto& e = f.engine;
  line(out, width, "Engine   used imu %llu gps %llu vel %llu compass %llu   gated %llu   init %llu   faults %llu",
       static_cast<unsigned long long>(e.imu_used), static_cast<unsigned long long>(e.gps_used),
       static_cast<unsigned long long>(e.velocity_used), static_cast<unsigned long long>(e.compass_used),
       static_cast<unsigned long long>(e.gps_gated + e.velocity_gated + e.compass_gated),
       static_cast<unsigned long long>(e.initialisations), static_cast<unsigned long long>(e.filter_faults));
  line(out, width, "Decoder  accepted %llu   rejected %llu   queue drops: lines %llu states %llu records %llu stream %llu",
       static_cast<unsigned long long>(f.decoder.accepted_total()), static_cast<unsigned long long>(f.decoder.rejected_total()),
       [&] {
         unsigned long long n = 0;
         for (const auto& d : s.devices) n += d.overflow;
         return n;
       }(),
       static_cast<unsigned long long>(f.state_overflows), static_cast<unsigned long long>(f.record_overflows),
       static_cast<unsigned long long>(s.out_net_overflows));
  line(out, width, "Clients  %d connected   accepted %llu   busy %llu   slow dropped %llu   idle %llu   auth failed %llu limited %llu",
       s.clients, static_cast<unsigned long long>(s.accepted), static_cast<unsigned long long>(s.rejected_busy),
       static_cast<unsigned long long>(s.dropped_slow), static_cast<unsigned long long>(s.timed_out),
       static_cast<unsigned long long>(s.auth_failures), static_cast<unsigned long long>(s.auth_rate_limited));
  line(out, width, "%s", "");
  line(out, width, "%-12s %2s %-13s %9s %10s %9s %9s %9s %6s", "task", "PL", "policy", "period", "runs", "exec avg",
       "exec max", "resp max", "misses");
  for (const auto& t : s.tasks) {
    char pol[20], per[16];
    if (t.realtime) std::snprintf(pol, sizeof pol, "FIFO %d", t.sched_priority);
    else std::snprintf(pol, sizeof pol, "normal");
    if (t.period_s > 0) std::snprintf(per, sizeof per, "%.0f ms", t.period_s * 1e3);
    else if (t.activations > 1) std::snprintf(per, sizeof per, "~%.1f ms", t.mean_period_s * 1e3);
    else std::snprintf(per, sizeof per, "event");
    line(out, width, "%-12s %2d %-13s %9s %10llu %7.1f us %7.1f us %7.1f us %6llu", t.name, t.priority_level, pol, per,
         static_cast<unsigned long long>(t.activations), t.exec_mean_s * 1e6, t.exec_max_s * 1e6, t.response_max_s * 1e6,
         static_cast<unsigned long long>(t.deadline_misses));
  }
  if (!s.info.memory_locked) line(out, width, "memory not locked: %s", s.info.memory_note.c_str());
  if (s.record_failed)
    line(out, width, "RECORD NOT WRITTEN: %s (retrying; %llu sentences waiting, %llu lost)", s.record_error.c_str(),
         static_cast<unsigned long long>(s.record_buffered), static_cast<unsigned long long>(s.records_lost));
  return out;
}

}  // namespace usv_fusiond
