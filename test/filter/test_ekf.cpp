// Ekf<UsvModel<Scalar>>: same API as Ukf; equal to the UKF where both are exact (linear
// motion, linear measurements); SPD through a 10-minute outage; gate and faults.
#include "filter/ekf_typed_suite.hpp"

namespace {
INSTANTIATE_TYPED_TEST_SUITE_P(Double, EkfTyped, double);
}  // namespace
