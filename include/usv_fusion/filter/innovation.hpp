#pragma once
// The part of a measurement update that Ukf and Ekf share (eqs. 20, 22-23): the innovation
// y - mu, its covariance S factored, the NIS and the gate. Each filter then forms its own gain
// and covariance update (UKF: eq. 24; EKF: Joseph form).
#include <Eigen/Cholesky>
#include <cmath>

#include "usv_fusion/filter/checks.hpp"
#include "usv_fusion/filter/status.hpp"

namespace usv_fusion::detail {

/// Fills res.S, res.innovation and res.nis and factors S into llt. Returns true when the update
/// may go on; otherwise res.status says why (non-finite, S not PD, or NIS above gate_nis).
template <class Meas, class Res>
bool gate_innovation(const typename Meas::Vector& z, const typename Meas::Vector& mu, typename Meas::Cov& S,
                     typename Meas::Scalar gate_nis, Res& res, Eigen::LLT<typename Meas::Cov>& llt) {
  symmetrise(S);
  res.S = S;
  res.innovation = Meas::residual(z, mu);  // y - mu (eq. 23)
  if (!S.allFinite() || !res.innovation.allFinite()) {
    res.status = FilterStatus::fault_non_finite;
    return false;
  }
  llt.compute(S);
  if (llt.info() != Eigen::Success) {
    res.status = FilterStatus::fault_not_pd;
    return false;
  }
  res.nis = res.innovation.dot(llt.solve(res.innovation));
  if (!std::isfinite(res.nis)) {
    res.status = FilterStatus::fault_non_finite;
    return false;
  }
  if (res.nis > gate_nis) {
    res.status = FilterStatus::rejected;
    return false;
  }
  return true;
}

/// X = S^-1 B from S's factor (L L' = S), by forward and back substitution over B's rows: for the
/// small fixed sizes of a measurement, where Eigen's LLT::solve of a matrix takes its blocked
/// dynamic-size path.
template <class Cov, class B>
Eigen::Matrix<typename B::Scalar, B::RowsAtCompileTime, B::ColsAtCompileTime> solve_factored(const Eigen::LLT<Cov>& llt,
                                                                                           const B& b) {
  constexpr int M = Cov::RowsAtCompileTime;
  static_assert(M == B::RowsAtCompileTime, "solve_factored: B needs S's rows");
  const Cov& L = llt.matrixLLT();  // L in the lower triangle
  Eigen::Matrix<typename B::Scalar, B::RowsAtCompileTime, B::ColsAtCompileTime> x = b;
  for (int r = 0; r < M; ++r) {  // L y = b
    for (int c = 0; c < r; ++c) x.row(r) -= L(r, c) * x.row(c);
    x.row(r) /= L(r, r);
  }
  for (int r = M - 1; r >= 0; --r) {  // L' x = y
    for (int c = r + 1; c < M; ++c) x.row(r) -= L(c, r) * x.row(c);
    x.row(r) /= L(r, r);
  }
  return x;
}

/// The inputs every update checks first: z, R finite and the gate a number.
template <class Vec, class Mat, class Scalar> bool update_inputs_finite(const Vec& z, const Mat& R, Scalar gate_nis) {
  return z.allFinite() && R.allFinite() && !std::isnan(gate_nis);
}

}  // namespace usv_fusion::detail
