// Ekf<UsvModel<float>>: the typed suite of filter/ekf_typed_suite.hpp in float.
#include "filter/ekf_typed_suite.hpp"

namespace {
INSTANTIATE_TYPED_TEST_SUITE_P(Float, EkfTyped, float);
}  // namespace
