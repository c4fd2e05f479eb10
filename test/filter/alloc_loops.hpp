#pragma once
// The predict/update loops whose allocations test_ukf_alloc.cpp and test_ekf_alloc.cpp count, with
// operator new replaced in their program (support/alloc_counter.hpp).
#include "support/alloc_counter.hpp"
#include "usv_fusion/filter/status.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace usv_fusion::test {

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

}  // namespace usv_fusion::test
