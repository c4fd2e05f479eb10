#pragma once
// Small numeric helpers shared by Ukf and Ekf (internal).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <type_traits>

#include "usv_fusion/filter/status.hpp"

namespace usv_fusion::detail {

/// (A + A') / 2, in place.
template <class Mat> inline void symmetrise(Mat& A) {
  for (int r = 0; r < A.rows(); ++r)
    for (int c = r + 1; c < A.cols(); ++c) {
      const auto m = (A(r, c) + A(c, r)) / 2;
      A(r, c) = m;
      A(c, r) = m;
    }
}

/// Lower Cholesky factor of a finite SPD matrix; false when A is non-finite or not PD.
/// (Eigen's LLT lets NaN pivots through, hence the finiteness check first.)
template <class Mat> inline bool cholesky_lower(const Mat& A, Mat& L) {
  if (!A.allFinite()) return false;
  Eigen::LLT<Mat> llt(A);
  if (llt.info() != Eigen::Success) return false;
  L = llt.matrixL();
  return L.allFinite() && (L.diagonal().array() > 0).all();
}

/// The check before a filter takes (x, P): P is symmetrised in place; fault_non_finite when x or P
/// holds NaN/inf, fault_not_pd when P is not positive definite, else ok with L its lower factor.
template <class Vec, class Mat> inline FilterStatus check_state(const Vec& x, Mat& P, Mat& L) {
  symmetrise(P);
  if (!x.allFinite() || !P.allFinite()) return FilterStatus::fault_non_finite;
  return cholesky_lower(P, L) ? FilterStatus::ok : FilterStatus::fault_not_pd;
}

/// Meas::kLinear == true when the model declares it (then Meas::H() exists).
template <class Meas, class = void> struct is_linear_measurement : std::false_type {};
template <class Meas>
struct is_linear_measurement<Meas, std::enable_if_t<Meas::kLinear>> : std::true_type {};

}  // namespace usv_fusion::detail
