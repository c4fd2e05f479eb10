// Ukf<UsvModel<float>>: the typed suite of filter/ukf_typed_suite.hpp in float.
#include "filter/ukf_typed_suite.hpp"

namespace {
INSTANTIATE_TYPED_TEST_SUITE_P(Float, UkfTyped, float);
}  // namespace
