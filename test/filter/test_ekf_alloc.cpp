// No heap allocation after construction: Ekf (double and float) through the loops of
// filter/alloc_loops.hpp, with operator new replaced and counted in this program.
#include <gtest/gtest.h>

#include "filter/alloc_loops.hpp"
#include "usv_fusion/filter/ekf.hpp"

namespace {
using namespace usv_fusion;
using test::allocations_in_loop;

TEST(NoHeap, EkfDouble) {
  Ekf<UsvModel<double>> f;
  int ok = 0;
  EXPECT_EQ(allocations_in_loop(f, &ok), 0);
  EXPECT_EQ(ok, 2000 + 400 + 3 * 40);
}
TEST(NoHeap, EkfFloat) {
  Ekf<UsvModel<float>> f;
  int ok = 0;
  EXPECT_EQ(allocations_in_loop(f, &ok), 0);
  EXPECT_EQ(ok, 2000 + 400 + 3 * 40);
}

}  // namespace
