// No heap allocation after construction: global operator new/delete are replaced in this
// program and counted while Ukf (double and float) runs predict/update loops (filter/alloc_loops.hpp);
// test_ekf_alloc.cpp does the same for Ekf.
#include <gtest/gtest.h>

#include <vector>

#include "filter/alloc_loops.hpp"
#include "usv_fusion/filter/ukf.hpp"

namespace {
using namespace usv_fusion;
using test::allocations_in_loop;
using test::allocations_in_sigma_loop;

TEST(NoHeap, CounterWorks) {
  const long before = g_allocs.load();
  {
    std::vector<int> v(100, 1);
    EXPECT_EQ(v[99], 1);
  }
  EXPECT_EQ(g_allocs.load() - before, 1);
}

TEST(NoHeap, UkfDouble) {
  Ukf<UsvModel<double>> f;
  int ok = 0;
  EXPECT_EQ(allocations_in_loop(f, &ok), 0);
  EXPECT_EQ(ok, 2000 + 400 + 3 * 40);
  EXPECT_EQ(allocations_in_sigma_loop(f), 0);
}
TEST(NoHeap, UkfFloat) {
  Ukf<UsvModel<float>> f;
  int ok = 0;
  EXPECT_EQ(allocations_in_loop(f, &ok), 0);
  EXPECT_EQ(ok, 2000 + 400 + 3 * 40);
  EXPECT_EQ(allocations_in_sigma_loop(f), 0);
}
}  // namespace
