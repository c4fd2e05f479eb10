// nmea_dump [--lenient] [FILE]
// Reads raw NMEA or a timestamped sensor log ("<t> <source> <sentence>", recognised per line)
// from FILE (or standard input when FILE is absent or "-") and prints one JSON object per
// non-empty, non-comment line:
//   line, ok, error (when not ok), t + source (timestamped lines), talker + type (whenever the
//   address can be read, also beside a checksum or field error), and the decoded fields of GGA
//   RMC VTG GLL GSA GST HDT HDM HDG VNYMR VNIMU (absent values are null; informative_dropped and
//   unknown_trailing when non-zero). Errors are the tokens of nmea::to_string(Error) and
//   to_string(LogError): e.g. not_nmea for a line that is neither a sentence nor a log line.
// Exit status:
//   0  the input was read to its end and all output was written;
//   1  I/O error: FILE cannot be opened or read, or standard output cannot be written or
//      closed (the path and the reason are printed on standard error);
//   2  usage error (unknown option, more than one FILE).
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include <usv_fusion/replay/log.hpp>
#include <usv_fusion/nmea/messages.hpp>
#include <usv_fusion/program/guarded_main.hpp>

using namespace usv_fusion;
using namespace usv_fusion::nmea;

namespace {

class Json {
 public:
  void begin() { s_ += '{'; first_ = true; }
  void end() { s_ += "}\n"; }
  std::string& text() { return s_; }
  void key(std::string_view k) {
    if (!first_) s_ += ',';
    first_ = false;
    str(k);
    s_ += ':';
  }
  void str(std::string_view v) {
    s_ += '"';
    for (char c : v) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') { s_ += '\\'; s_ += c; }
      else if (u < 0x20 || u > 0x7E) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", u); s_ += b; }
      else s_ += c;
    }
    s_ += '"';
  }
  void num(double v) {
    char b[32];
    auto r = std::to_chars(b, b + sizeof b, v);  // shortest round-trip form, locale-free
    s_.append(b, r.ptr);
  }
  void kv(std::string_view k, std::string_view v) { key(k); str(v); }
  void kv(std::string_view k, bool v) { key(k); s_ += v ? "true" : "false"; }
  void kv(std::string_view k, double v) { key(k); num(v); }
  void kv(std::string_view k, const std::optional<double>& v) { key(k); if (v) num(*v); else s_ += "null"; }
  void kv(std::string_view k, const std::optional<int>& v) { key(k); if (v) s_ += std::to_string(*v); else s_ += "null"; }
  void kv_char(std::string_view k, char c) { key(k); if (c) str(std::string_view(&c, 1)); else s_ += "null"; }
  void kv_count(std::string_view k, int n) { if (n) { key(k); s_ += std::to_string(n); } }
  void kv(std::string_view k, const Eigen::Vector3d& v) {
    key(k);
    s_ += '[';
    num(v.x()); s_ += ','; num(v.y()); s_ += ','; num(v.z());
    s_ += ']';
  }

 private:
  std::string s_;
  bool first_ = true;
};

struct Fill {
  Json& j;
  void operator()(const std::monostate&) const {}
  void operator()(const GgaMessage& m) const {
    j.kv("utc_s", m.utc_s); j.kv("lat", m.lat_deg); j.kv("lon", m.lon_deg);
    j.kv("fix_quality", m.fix_quality); j.kv("num_sats", m.num_sats); j.kv("hdop", m.hdop);
    j.kv("alt_m", m.alt_m);
    j.kv_count("informative_dropped", m.informative_dropped);
  }
  void operator()(const RmcMessage& m) const {
    j.kv("utc_s", m.utc_s); j.kv_char("status", m.status); j.kv("lat", m.lat_deg);
    j.kv("lon", m.lon_deg); j.kv("sog_mps", m.sog_mps); j.kv("cog_deg", m.cog_deg);
    j.kv("mag_var_deg", m.mag_var_deg); j.kv_char("mode", m.mode); j.kv_char("nav_status", m.nav_status);
    j.kv_count("informative_dropped", m.informative_dropped);
  }
  void operator()(const VtgMessage& m) const {
    j.kv("cog_true_deg", m.cog_true_deg); j.kv("cog_mag_deg", m.cog_mag_deg); j.kv("sog_mps", m.sog_mps);
    j.kv_char("mode", m.mode);
    j.kv_count("informative_dropped", m.informative_dropped);
  }
  void operator()(const GllMessage& m) const {
    j.kv("lat", m.lat_deg); j.kv("lon", m.lon_deg); j.kv("utc_s", m.utc_s); j.kv_char("status", m.status);
    j.kv_char("mode", m.mode);
    j.kv_count("informative_dropped", m.informative_dropped);
  }
  void operator()(const GsaMessage& m) const {
    j.kv("fix_type", m.fix_type); j.kv("pdop", m.pdop); j.kv("hdop", m.hdop); j.kv("vdop", m.vdop);
    j.kv("system_id", m.system_id);
    j.kv_count("unknown_trailing", m.unknown_trailing);
    j.kv_count("informative_dropped", m.informative_dropped);
  }
  void operator()(const GstMessage& m) const {
    j.kv("std_lat_m", m.std_lat_m); j.kv("std_lon_m", m.std_lon_m); j.kv("std_alt_m", m.std_alt_m);
  }
  void operator()(const HdtMessage& m) const { j.kv("heading_true_deg", m.heading_true_deg); }
  void operator()(const HdmMessage& m) const { j.kv("heading_mag_deg", m.heading_mag_deg); }
  void operator()(const HdgMessage& m) const {
    j.kv("heading_mag_deg", m.heading_mag_deg); j.kv("deviation_deg", m.deviation_deg);
    j.kv("variation_deg", m.variation_deg);
    if (auto t = m.heading_true_deg()) j.kv("heading_true_deg", *t);
  }
  void operator()(const VnymrMessage& m) const {
    j.kv("yaw_deg", m.yaw_deg); j.kv("pitch_deg", m.pitch_deg); j.kv("roll_deg", m.roll_deg);
    j.kv("mag_gauss", m.mag_gauss); j.kv("accel_mps2", m.accel_mps2); j.kv("gyro_rps", m.gyro_rps);
  }
  void operator()(const VnimuMessage& m) const {
    j.kv("mag_gauss", m.mag_gauss); j.kv("accel_mps2", m.accel_mps2); j.kv("gyro_rps", m.gyro_rps);
    j.kv("temp_c", m.temp_c); j.kv("pressure_kpa", m.pressure_kpa);
  }
};

constexpr int kExitOk = 0, kExitIo = 1, kExitUsage = 2;

const char kUsage[] = "usage: nmea_dump [--lenient] [FILE]\n";

int usage() {
  std::fputs(kUsage, stderr);
  return kExitUsage;
}

/// Standard output through write(2): every write is checked, and the errno of a failure kept.
class Output {
 public:
  /// Writes all of `s`; false (and error() set) when the descriptor refuses it.
  bool write(std::string_view s) {
    while (!s.empty() && !err_) {
      const ssize_t n = ::write(STDOUT_FILENO, s.data(), s.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        err_ = std::error_code(errno, std::generic_category());
      } else {
        s.remove_prefix(static_cast<std::size_t>(n));
      }
    }
    return !err_;
  }
  /// Closes standard output (a full disk or a network file system reports here too).
  bool close() {
    if (!err_ && ::close(STDOUT_FILENO) != 0 && errno != EINTR) err_ = std::error_code(errno, std::generic_category());
    return !err_;
  }
  const std::error_code& error() const { return err_; }

 private:
  std::error_code err_;
};

int write_error(const Output& out) {
  std::fprintf(stderr, "nmea_dump: error writing standard output: %s\n", out.error().message().c_str());
  return kExitIo;
}

}  // namespace

static int program_main(int argc, char** argv) {
  bool lenient = false;
  const char* path = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--lenient") == 0) {
      lenient = true;
    } else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      Output out;
      return out.write(kUsage) && out.close() ? kExitOk : write_error(out);
    } else if (!path && !(argv[i][0] == '-' && argv[i][1] != '\0')) {
      path = argv[i];
    } else {
      return usage();  // an unknown option, or a second path
    }
  }
  if (path && std::strcmp(path, "-") == 0) path = nullptr;
  const std::string name = path ? path : "standard input";
  std::ifstream file;
  if (path) {
    errno = 0;
    file.open(path, std::ios::binary);
    if (!file) {
      std::fprintf(stderr, "nmea_dump: cannot open %s: %s\n", path, std::strerror(errno ? errno : ENOENT));
      return kExitIo;
    }
  }
  std::ios::sync_with_stdio(false);
  std::istream& in = file.is_open() ? static_cast<std::istream&>(file) : std::cin;

  LogReader reader(in);
  LogLine line;
  Json j;
  Message msg;
  Output out;
  constexpr std::size_t kFlushBytes = 1 << 16;
  while (reader.next(line)) {
    j.begin();
    j.key("line");
    j.num(static_cast<double>(line.line_no));
    if (line.t) {
      j.kv("t", *line.t);
      j.kv("source", line.source);
    }
    Sentence s;
    if (line.error != LogError::none) {
      j.kv("ok", false);
      j.kv("error", std::string_view(to_string(line.error)));
    } else if (const Error err = parse_sentence(line.sentence, s, lenient); err != Error::none) {
      j.kv("ok", false);
      j.kv("error", std::string_view(to_string(err)));
      if (peek_address(line.sentence, s)) {
        j.kv("talker", s.talker);
        j.kv("type", s.type);
      }
    } else {
      const Error perr = parse_message(s, msg);
      j.kv("ok", perr == Error::none);
      if (perr != Error::none) j.kv("error", std::string_view(to_string(perr)));
      j.kv("talker", s.talker);
      j.kv("type", s.type);
      if (perr == Error::none) std::visit(Fill{j}, msg);
    }
    j.end();
    // Flush when the buffer is large or no more input is waiting (a live pipe shows each line).
    if (j.text().size() >= kFlushBytes || in.rdbuf()->in_avail() <= 0) {
      if (!out.write(j.text())) return write_error(out);
      j.text().clear();
    }
  }
  if (!out.write(j.text()) || !out.close()) return write_error(out);
  if (reader.read_error()) {
    std::fprintf(stderr, "nmea_dump: cannot read %s: %s\n", name.c_str(), reader.read_error().message().c_str());
    return kExitIo;
  }
  if (in.bad()) {
    std::fprintf(stderr, "nmea_dump: cannot read %s\n", name.c_str());
    return kExitIo;
  }
  return kExitOk;
}

int main(int argc, char** argv) { return usv_fusion::program::guarded_main("nmea_dump", argc, argv, program_main); }
