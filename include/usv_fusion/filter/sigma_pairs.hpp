#pragma once
// The sigma-point propagation of eq. 9 for a model whose heading enters f through the sine and
// cosine of one midpoint heading (the paper's model and its successors, eq. 1 at the step's
// midpoint): the points come in pairs symmetric about the centre, so each pair shares one sin/cos
// by the angle-addition formulas. Ukf<Model> calls it through Model::f_sigma_set when
// Model::kSigmaPairs is true.
#include <Eigen/Core>
#include <cmath>

#include "usv_fusion/core/angles.hpp"

namespace usv_fusion {

/// f of the model M over a sigma set Y = [c, p_0 .. p_K-1, m_0 .. m_K-1], in place:
/// each pair (p_k, m_k) lies symmetric about c in the states theta_mid depends on (heading, yaw-rate
/// bias), which f keeps so (it is linear in them), whether drawn (filter/sigma_points.hpp order) or
/// carried through earlier steps. Their midpoint headings are theta_mid(c) +- delta_k, so a pair shares
/// one sin/cos of delta_k by the angle-addition formulas: one std::sin/cos evaluation instead of 2K + 1
/// (delta_k's by small_angle_cos_sin), equal to f per point to rounding (test_perf_equivalence.cpp).
/// M: State, Input, Scalar, kStateDim, mid_heading(x, u, dt) (= theta_mid of f at x),
///    f_rotated(x, u, dt, cos_mid, sin_mid, y) (= f(x, u, dt) with the given cos/sin of theta_mid).
template <class M, int K>
inline void propagate_sigma_pairs(Eigen::Matrix<typename M::Scalar, M::kStateDim, 2 * K + 1>& Y,
                                  const typename M::Input& u, typename M::Scalar dt) {
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  const State c = Y.col(0);
  const Scalar th = M::mid_heading(c, u, dt);
  const Scalar c0 = std::cos(th), s0 = std::sin(th);
  State y;
  M::f_rotated(c, u, dt, c0, s0, y);
  Y.col(0) = y;
  for (int k = 0; k < K; ++k) {
    const State p = Y.col(1 + k), m = Y.col(1 + K + k);
    const Scalar del =
        Scalar(0.5) * (wrap_pi(M::mid_heading(p, u, dt) - th) - wrap_pi(M::mid_heading(m, u, dt) - th));
    Scalar cd, sd;
    small_angle_cos_sin(del, cd, sd);
    const Scalar cc = c0 * cd, ss = s0 * sd, sc = s0 * cd, cs = c0 * sd;
    M::f_rotated(p, u, dt, cc - ss, sc + cs, y);  // cos, sin of theta_mid + delta
    Y.col(1 + k) = y;
    M::f_rotated(m, u, dt, cc + ss, sc - cs, y);  // of theta_mid - delta
    Y.col(1 + K + k) = y;
  }
}

}  // namespace usv_fusion
