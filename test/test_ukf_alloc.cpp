// No heap allocation after construction: global operator new/delete are replaced in this
// program and counted while Ukf and Ekf (double and float) run predict/update loops.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "usv_fusion/filter/ekf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_model.hpp"
#include "usv_fusion/filter/ukf.hpp"

namespace {
std::atomic<long> g_allocs{0};
}

// The replacements pair malloc/aligned_alloc with free, which GCC cannot see through.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  ++g_allocs;
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {
using namespace usv_fusion;

template <class Filter> long allocations_in_loop(Filter& f, int* ok_steps) {
  using S = typename Filter::Scalar;
  using Model = UsvModel<S>;
  typename Model::State x;
  x << 1, 2, 1, 0, S(3.1);
  typename Model::StateCov P = Model::StateCov::Identity();
  f.reset(x, P);
  const auto Q = Model::process_noise(S(0.02), S(0.05), S(1e-4));
  *ok_steps = 0;
  const long before = g_allocs.load();
  for (int k = 0; k < 2000; ++k) {
    const typename Model::Input u{S(0.1), S(0.05), S(0)};
    *ok_steps += f.predict(S(0.02), u, Q) == FilterStatus::ok;
    if (k % 5 == 0)
      *ok_steps += f.template update<CompassYaw<S>>(CompassYaw<S>::Vector::Constant(S(3.1)),
                                                    CompassYaw<S>::Cov::Constant(S(0.001)), S(20)).ok();
    if (k % 50 == 0) {
      *ok_steps += f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(S(1), S(2)),
                                                     GpsPosition<S>::Cov::Identity() * S(4)).ok();
      *ok_steps += f.template update<GpsPositionYaw<S>>(typename GpsPositionYaw<S>::Vector(S(1), S(2), S(3.1)),
                                                        GpsPositionYaw<S>::Cov::Identity() * S(0.5)).ok();
      *ok_steps += f.template update<GpsVelocityEnu<S>>(typename GpsVelocityEnu<S>::Vector(S(1), S(0)),
                                                        GpsVelocityEnu<S>::Cov::Identity() * S(0.1)).ok();
    }
    // faults and rejections must not allocate either
    f.template update<GpsPosition<S>>(typename GpsPosition<S>::Vector(S(1e4), S(2)),
                                      GpsPosition<S>::Cov::Identity(), S(10));
    f.predict(S(-1), u, Q);
  }
  return g_allocs.load() - before;
}

template <class Filter> long allocations_in_sigma_loop(Filter& f) {
  using S = typename Filter::Scalar;
  const long before = g_allocs.load();
  for (int k = 0; k < 500; ++k)
    f.template update_sigma<GpsPositionYaw<S>>(typename GpsPositionYaw<S>::Vector(S(1), S(2), S(3.1)),
                                               GpsPositionYaw<S>::Cov::Identity() * S(0.5));
  return g_allocs.load() - before;
}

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
