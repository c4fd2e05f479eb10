// The typed suite of filter/perf_equivalence_suite.hpp on the 10-state model (UsvGpsErrorModel).
#include "filter/perf_equivalence_suite.hpp"

namespace {
INSTANTIATE_TYPED_TEST_SUITE_P(GpsError, PerfEquivalence, Gm);
}  // namespace
