#pragma once
// Helpers shared by test_ukf*.cpp and test_ekf*.cpp (not a test program itself).
#include <Eigen/Cholesky>
#include <cmath>

#include "support/spd.hpp"
#include "usv_fusion/core/angles.hpp"
#include "usv_fusion/filter/status.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace usv_fusion::test {

template <typename Scalar> using M = UsvModel<Scalar>;

/// A typical converged state/covariance near the heading wrap.
template <typename Scalar> typename M<Scalar>::State sample_state(Scalar theta = Scalar(3.1)) {
  typename M<Scalar>::State x;
  x << Scalar(120), Scalar(-45), Scalar(1.5), Scalar(-0.7), theta;
  return x;
}
template <typename Scalar> typename M<Scalar>::StateCov sample_cov() {
  typename M<Scalar>::StateCov P = M<Scalar>::StateCov::Zero();
  P.diagonal() << Scalar(2.0), Scalar(3.0), Scalar(0.04), Scalar(0.05), deg2rad(Scalar(2.5)) * deg2rad(Scalar(2.5));
  P(0, 1) = P(1, 0) = Scalar(0.4);
  P(0, 2) = P(2, 0) = Scalar(0.05);
  P(1, 3) = P(3, 1) = Scalar(0.06);
  P(2, 4) = P(4, 2) = Scalar(0.002);
  return P;
}

/// P symmetric (exactly: the filters symmetrise), finite and positive definite.
template <class Mat> ::testing::AssertionResult is_spd(const Mat& P) {
  if (!P.allFinite()) return ::testing::AssertionFailure() << "non-finite P";
  if (!(P - P.transpose()).isZero(0)) return ::testing::AssertionFailure() << "P not symmetric";
  Eigen::LLT<Mat> llt(P);
  if (llt.info() != Eigen::Success) return ::testing::AssertionFailure() << "LLT failed";
  const double min_eig = min_eigenvalue_of(P);
  if (!(min_eig > 0)) return ::testing::AssertionFailure() << "min eig " << min_eig;
  return ::testing::AssertionSuccess();
}

/// A 10-minute GPS outage at 50 Hz: predict only, the boat weaving (turns, accelerations).
/// Returns the number of predicts that did not return ok; checks P after every step.
template <class Filter> int outage_run(Filter& f, double seconds, double accel_psd, double yaw_rate_psd,
                                       int* bad_P_steps) {
  using Scalar = typename Filter::Scalar;
  using Model = UsvModel<Scalar>;
  const Scalar dt = Scalar(0.02);
  const auto Q = Model::process_noise(dt, Scalar(accel_psd), Scalar(yaw_rate_psd));
  const int n = static_cast<int>(std::lround(seconds / 0.02));
  int not_ok = 0;
  *bad_P_steps = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.02;
    const typename Model::Input u{Scalar(0.2 * std::sin(0.1 * t)), Scalar(0.3 * std::sin(0.05 * t)),
                                  Scalar(0.25 * std::sin(0.02 * t))};
    if (f.predict(dt, u, Q) != FilterStatus::ok) ++not_ok;
    if (!f.state().allFinite() || !is_spd(f.covariance())) ++*bad_P_steps;
  }
  return not_ok;
}

}  // namespace usv_fusion::test
