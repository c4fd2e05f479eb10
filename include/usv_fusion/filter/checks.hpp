#pragma once
// Small numeric helpers shared by Ukf and Ekf (internal).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "usv_fusion/filter/status.hpp"

namespace usv_fusion::detail {

/// dst = src for a fixed-size matrix, as one memcpy: Eigen's fully unrolled assignment of a 10 x 10
/// moves one 2-double packet at a time without AVX, several times memcpy's cost (BENCHMARKS.md),
/// and the filter copies P and its factor at every commit and snapshot.
template <class Mat> inline void copy_matrix(Mat& dst, const Mat& src) {
  static_assert(Mat::SizeAtCompileTime > 0 && std::is_trivially_copyable_v<typename Mat::Scalar>);
  if (&dst != &src) std::memcpy(dst.data(), src.data(), sizeof(typename Mat::Scalar) * Mat::SizeAtCompileTime);
}

/// (A + A') / 2, in place.
template <class Mat> inline void symmetrise(Mat& A) {
  for (int r = 0; r < A.rows(); ++r)
    for (int c = r + 1; c < A.cols(); ++c) {
      const auto m = (A(r, c) + A(c, r)) / 2;
      A(r, c) = m;
      A(c, r) = m;
    }
}

/// Lower Cholesky factor of a finite SPD matrix (its lower triangle is read); false when A is
/// non-finite or not PD. Fixed size, no Eigen LLT (whose 10x10 runs through dynamic-size kernels,
/// and lets NaN pivots through): every pivot must be in (0, inf), which a NaN or inf anywhere in
/// the lower triangle cannot pass (it reaches the pivot of its row), so this is also the finiteness
/// check (test_perf_equivalence.cpp). Left-looking, column by column.
template <class Mat> inline bool cholesky_lower(const Mat& A, Mat& L) {
  using Scalar = typename Mat::Scalar;
  constexpr int N = Mat::RowsAtCompileTime;
  static_assert(N > 0 && N == Mat::ColsAtCompileTime, "cholesky_lower: a fixed-size square matrix");
  L.setZero();
#pragma GCC unroll 16
  for (int j = 0; j < N; ++j) {  // unrolled: the inner trip counts become constants
    Scalar d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > Scalar(0) && d < std::numeric_limits<Scalar>::infinity())) return false;
    const Scalar ljj = std::sqrt(d);
    L(j, j) = ljj;
    for (int i = j + 1; i < N; ++i) {
      Scalar s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / ljj;
    }
  }
  return true;
}

/// The check before a filter takes (x, P): P is symmetrised in place; fault_non_finite when x or P
/// holds NaN/inf, fault_not_pd when P is not positive definite, else ok with L its lower factor.
/// The factorisation is the check; P is scanned for NaN/inf only when it fails.
template <class Vec, class Mat> inline FilterStatus check_state(const Vec& x, Mat& P, Mat& L) {
  symmetrise(P);
  if (!x.allFinite()) return FilterStatus::fault_non_finite;
  if (cholesky_lower(P, L)) return FilterStatus::ok;
  return P.allFinite() ? FilterStatus::fault_not_pd : FilterStatus::fault_non_finite;
}

/// Meas::kLinear == true when the model declares it (then Meas::H() exists).
template <class Meas, class = void> struct is_linear_measurement : std::false_type {};
template <class Meas>
struct is_linear_measurement<Meas, std::enable_if_t<Meas::kLinear>> : std::true_type {};

/// A linear Meas whose H() picks the states Meas::kIndex (each row one 1, at kIndex[row]): checked
/// once per type against H() itself (a model may declare kIndex and add columns, e.g. GPS error states).
template <class Meas, class = void> struct has_state_index : std::false_type {};
template <class Meas>
struct has_state_index<Meas, std::void_t<decltype(Meas::kIndex[0])>> : std::true_type {};
template <class Meas> bool selects_states() {
  if constexpr (has_state_index<Meas>::value) {
    static const bool picks = [] {
      auto S = Meas::H();
      S.setZero();
      for (int i = 0; i < Meas::kDim; ++i) S(i, Meas::kIndex[i]) = 1;
      return S == Meas::H();
    }();
    return picks;
  } else {
    return false;
  }
}

}  // namespace usv_fusion::detail
