#pragma once
// Command lines of the programs (CLI11): parse errors mapped onto program/exit_codes.hpp instead of
// CLI11's own codes (105-114), and a number check whose message prints its bounds readably.
// Include only where CLI11 is available (the programs).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "usv_fusion/program/exit_codes.hpp"

namespace usv_fusion::program {

/// Parses the command line. nullopt: carry on; otherwise the exit status: kExitOk after --help
/// (printed), kExitUsage after a usage error (CLI11's message on standard error).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

/// "%g" of v: the shortest readable form (1000, 0.001, 1e+09).
inline std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

/// A CLI11 check: a finite number in [lo, hi]. Its message: "1e9 is outside [0.001, 1000] Hz".
inline CLI::Validator number_in(double lo, double hi, const std::string& unit) {
  const std::string range = "[" + short_number(lo) + ", " + short_number(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return "'" + s + "' is not a number";
        if (!(v >= lo && v <= hi)) return s + " is outside " + range;
        return {};
      },
      "in " + range);
}

}  // namespace usv_fusion::program
