#pragma once
// Van der Merwe scaled sigma points (FilterPy's MerweScaledSigmaPoints semantics) and the
// angle-aware weighted mean used by Ukf<Model>. Paper eqs. 6-8, 10, 12-17, 19.
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "usv_fusion/core/angles.hpp"

namespace usv_fusion {

/// Merwe scaling parameters. lambda = alpha^2 (n + kappa) - n (paper, after eq. 14).
///
/// Default alpha = 1, beta = 2, kappa = 0 (lambda = 0): W0m = 0, W0c = 2, Wi = 1/(2n), sigma
/// points at +-sqrt(n) sigma. The product's engine draws them over its 8 head states
/// (UsvGpsErrorModel without its 2 linear GPS error states): Wi = 0.0625 and +-2.83 sigma; the
/// paper's 5-state model: Wi = 0.1 and +-2.24 sigma. All weights are
/// non-negative, so the predicted covariance (eq. 11) is a positive combination of outer
/// products plus Q and stays PSD by construction, also in float. The often quoted alpha = 1e-3
/// gives W0m ~ -1e6: the mean and covariance then cancel ~6 significant digits, which float
/// (7 digits) cannot afford. The price of alpha = 1: sigma points of the heading spread over
/// sqrt(n) sigma_theta, so the wrapped mean is right while sigma_theta < pi / sqrt(n): ~64 deg
/// for n = 8 (~80 deg for n = 5).
template <typename Scalar> struct UkfParams {
  Scalar alpha = Scalar(1);
  Scalar beta = Scalar(2);
  Scalar kappa = Scalar(0);
  int covariance_interval = 1;  // predicts per factorisation of P (filter/ukf.hpp); 1: every predict
};

/// Weights of the 2N+1 sigma points (eqs. 12-14) and the spread gamma = sqrt(N + lambda).
template <typename Scalar, int N> struct MerweWeights {
  static constexpr int kNumSigmas = 2 * N + 1;
  using WeightVector = Eigen::Matrix<Scalar, kNumSigmas, 1>;
  WeightVector wm = WeightVector::Zero();
  WeightVector wc = WeightVector::Zero();
  Scalar lambda = 0;
  Scalar gamma = 0;

  /// Throws std::invalid_argument for parameters without a valid spread (N + lambda <= 0).
  static MerweWeights make(const UkfParams<Scalar>& p) {
    if (!(std::isfinite(p.alpha) && std::isfinite(p.beta) && std::isfinite(p.kappa)) ||
        !(p.alpha > 0) || !(p.alpha * p.alpha * (Scalar(N) + p.kappa) > 0))
      throw std::invalid_argument("UkfParams: need finite alpha > 0 and n + kappa > 0");
    MerweWeights w;
    const Scalar n = Scalar(N);
    w.lambda = p.alpha * p.alpha * (n + p.kappa) - n;
    w.gamma = std::sqrt(n + w.lambda);
    const Scalar wi = Scalar(0.5) / (n + w.lambda);                       // eq. 14
    w.wm.setConstant(wi);
    w.wc.setConstant(wi);
    w.wm[0] = w.lambda / (n + w.lambda);                                  // eq. 12
    w.wc[0] = w.lambda / (n + w.lambda) + (Scalar(1) - p.alpha * p.alpha + p.beta);  // eq. 13
    return w;
  }
};

/// Sigma points from a mean m and the lower Cholesky factor L of P (eqs. 6-8, 15-17):
/// X0 = m, Xi = m (+) gamma L_i, X(i+N) = m (+) -gamma L_i, with (+) = Space::add.
/// FilterPy takes rows of the upper factor of (N+lambda)P: the same vectors.
template <class Space, int N, typename Scalar>
inline void merwe_sigma_points(const Eigen::Matrix<Scalar, N, 1>& m, const Eigen::Matrix<Scalar, N, N>& L,
                               Scalar gamma, Eigen::Matrix<Scalar, N, 2 * N + 1>& X) {
  X.col(0) = m;
  for (int k = 0; k < N; ++k) {
    const Eigen::Matrix<Scalar, N, 1> d = gamma * L.col(k);
    X.col(1 + k) = Space::add(m, d);
    X.col(1 + N + k) = Space::add(m, -d);
  }
}

namespace detail {
/// Space::kAngleIndex: the one angle entry of a D-vector whose other entries are Euclidean
/// (Space::residual is then a - b with that entry wrapped); -1 when the space does not declare it.
template <class Space, int D, class = void> struct angle_index : std::integral_constant<int, -1> {};
template <class Space, int D>
struct angle_index<Space, D, std::enable_if_t<(Space::kStateDim == D && Space::kAngleIndex >= 0)>>
    : std::integral_constant<int, Space::kAngleIndex> {};
}  // namespace detail

/// R_i = Y_i (-) m for every column (Space::residual), vectorised when the space declares its angle.
template <class Space, int D, int S, typename Scalar>
inline void sigma_residuals(const Eigen::Matrix<Scalar, D, S>& Y, const Eigen::Matrix<Scalar, D, 1>& m,
                            Eigen::Matrix<Scalar, D, S>& R) {
  using Vec = Eigen::Matrix<Scalar, D, 1>;
  if constexpr (detail::angle_index<Space, D>::value >= 0) {
    constexpr int a = detail::angle_index<Space, D>::value;
    R = Y.colwise() - m;
    for (int i = 0; i < S; ++i) R(a, i) = wrap_pi(R(a, i));
  } else {
    for (int i = 0; i < S; ++i) R.col(i) = Space::residual(Vec(Y.col(i)), m);
  }
}

/// The first K rows of sigma_residuals(Y, m), transposed (a point per row, so that covariance sums
/// run down contiguous columns); for a space that declares its angle, without forming the other rows.
template <class Space, int K, int D, int S, typename Scalar>
inline Eigen::Matrix<Scalar, S, K> sigma_residuals_head_t(const Eigen::Matrix<Scalar, D, S>& Y,
                                                         const Eigen::Matrix<Scalar, D, 1>& m) {
  static_assert(K >= 1 && K <= D, "sigma_residuals_head_t: K rows of D");
  Eigen::Matrix<Scalar, S, K> Rt;
  if constexpr (detail::angle_index<Space, D>::value >= 0) {  // sigma_residuals' arithmetic, K rows of it
    constexpr int a = detail::angle_index<Space, D>::value;
    Rt = (Y.template topRows<K>().colwise() - m.template head<K>()).transpose();
    if constexpr (a < K) {
      for (int i = 0; i < S; ++i) Rt(i, a) = wrap_pi(Rt(i, a));
    }
  } else {
    Eigen::Matrix<Scalar, D, S> R;
    sigma_residuals<Space>(Y, m, R);
    Rt = R.template topRows<K>().transpose();
  }
  return Rt;
}

/// Weighted mean of sigma points (eqs. 10, 19) on the Space's manifold: the weighted mean
/// of the residuals about the centre point Y0, added back to Y0. For Euclidean components
/// this is sum_i Wm_i Y_i (the weights sum to 1); for an angle it cannot flip by pi the
/// way a sin/cos mean can when W0 is negative (docs/design.md, The filter's numerics).
template <class Space, int D, int S, typename Scalar>
inline Eigen::Matrix<Scalar, D, 1> sigma_mean(const Eigen::Matrix<Scalar, D, S>& Y,
                                              const Eigen::Matrix<Scalar, S, 1>& wm) {
  using Vec = Eigen::Matrix<Scalar, D, 1>;
  const Vec y0 = Y.col(0);
  Vec acc = Vec::Zero();
  if constexpr (detail::angle_index<Space, D>::value >= 0) {
    // sigma_residuals' arithmetic without storing them: the plain residuals summed as vectors, the
    // angle's wrapped residuals summed apart (in the same order) and put in their place.
    constexpr int a = detail::angle_index<Space, D>::value;
    Scalar acc_a = 0;
    for (int i = 1; i < S; ++i) {
      acc.noalias() += wm[i] * (Y.col(i) - y0);
      acc_a += wm[i] * wrap_pi(Y(a, i) - y0[a]);
    }
    acc[a] = acc_a;
  } else {
    for (int i = 1; i < S; ++i) acc += wm[i] * Space::residual(Vec(Y.col(i)), y0);
  }
  return Space::add(y0, acc);
}

}  // namespace usv_fusion
