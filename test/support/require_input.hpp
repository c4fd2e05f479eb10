#pragma once
// Inputs a test needs but the checkout may lack (../shared/data/nmea/, a built example program):
// without them the test SKIPS, saying what is missing and why; with the environment variable
// USV_FUSION_REQUIRE_ALL=1 (CI sets it in .ci/run) it FAILS with the same reason, so CI never
// passes by skipping. Use at the top of a TEST body:
//     USV_FUSION_REQUIRE_INPUT(fs::is_directory(dir), "real NMEA captures not found at " << dir);
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace usv_fusion::test {

/// True when USV_FUSION_REQUIRE_ALL is set to 1: a missing input is then a failure.
inline bool require_all_inputs() {
  const char* v = std::getenv("USV_FUSION_REQUIRE_ALL");
  return v != nullptr && std::strcmp(v, "1") == 0;
}

}  // namespace usv_fusion::test

/// Skip (or, under USV_FUSION_REQUIRE_ALL=1, fail) the current test unless `present`; `reason` is
/// streamed into the message (e.g. "nmea_dump not built at " << path).
// NOLINTBEGIN(bugprone-macro-parentheses): `reason` is a stream expression ("text" << value)
#define USV_FUSION_REQUIRE_INPUT(present, reason)                                                        \
  do {                                                                                                   \
    if (!(present)) {                                                                                    \
      if (::usv_fusion::test::require_all_inputs())                                                      \
        GTEST_FAIL() << "missing test input (USV_FUSION_REQUIRE_ALL=1, so this fails): " << reason;      \
      GTEST_SKIP() << "missing test input, skipping: " << reason                                         \
                   << " (set USV_FUSION_REQUIRE_ALL=1 to make this a failure)";                          \
    }                                                                                                    \
  } while (0)
// NOLINTEND(bugprone-macro-parentheses)
