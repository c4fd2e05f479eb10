#pragma once
// FUZZ_CHECK: an invariant of a fuzz target. A failure prints what failed and aborts, so libFuzzer
// (and the regression runner in ctest) reports it as a crash with the input that made it.
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond)                                                                    \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "FUZZ_CHECK failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)
