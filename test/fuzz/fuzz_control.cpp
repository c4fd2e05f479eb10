// Fuzz target: the daemon's control protocol parser (src/usv_fusiond/command.hpp), behind the
// line assembler the control server uses (src/usv_fusiond/line_assembler.hpp). Input: bytes from
// a client connection. Invariants checked (a failure aborts):
//   - every line is at most the assembler's bound, or reported too long;
//   - parse_command() either fails with a reason, or gives a command whose fields are in range:
//     STREAM's rate finite and in [0, kMaxStreamHz], AUTH's token a non-empty view into the line
//     without blanks; any other verb carries no token;
//   - parsing is deterministic (the same line parses the same way twice).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "usv_fusiond/command.hpp"
#include "usv_fusiond/line_assembler.hpp"

#include "fuzz_check.hpp"

using namespace usv_fusiond;

namespace {
constexpr std::size_t kMaxLine = 256;

void check_line(std::string_view line) {
  Command c;
  const CommandError e = parse_command(line, c);
  FUZZ_CHECK(to_string(e) != nullptr);
  Command again;
  FUZZ_CHECK(parse_command(line, again) == e);
  if (e != CommandError::none) return;
  FUZZ_CHECK(again.verb == c.verb && again.format == c.format && again.hz == c.hz && again.token == c.token);
  FUZZ_CHECK(std::isfinite(c.hz) && c.hz >= 0.0 && c.hz <= kMaxStreamHz);
  if (c.verb == Verb::auth) {
    FUZZ_CHECK(!c.token.empty());
    FUZZ_CHECK(c.token.data() >= line.data() && c.token.data() + c.token.size() <= line.data() + line.size());
    for (char ch : c.token) FUZZ_CHECK(!is_space(ch));
  } else {
    FUZZ_CHECK(c.token.empty());
  }
  if (c.verb != Verb::stream) FUZZ_CHECK(c.hz == 0.0 && c.format == StreamFormat::off);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  LineAssembler lines(kMaxLine);
  // Two deliveries: all at once, and split in two at a point chosen by the first byte.
  const std::size_t cut = size ? data[0] % (size + 1) : 0;
  std::size_t n_lines = 0;
  auto on_line = [&](std::string_view line, bool too_long) {
    ++n_lines;
    if (too_long) {
      FUZZ_CHECK(line.empty());
      return;
    }
    FUZZ_CHECK(line.size() <= kMaxLine);
    check_line(line);
  };
  lines.feed(bytes.substr(0, cut), on_line);
  lines.feed(bytes.substr(cut), on_line);
  FUZZ_CHECK(lines.pending() <= kMaxLine);
  check_line(bytes);  // the parser alone, on the whole input as one line
  (void)n_lines;
  return 0;
}
