#pragma once
// Unscented Kalman filter on a compile-time Model (e.g. UsvModel<double>), paper eqs. 6-24.
// Fixed-size Eigen only; no heap allocation after construction. Every Cholesky is checked;
// P is symmetrised after every step and kept positive definite: a step that would break it
// returns a fault and leaves the state unchanged.
//
// Model: Scalar, kStateDim, State, StateCov, Input, f(x,u,dt), add(x,dx), residual(a,b),
//        input_finite(u); optional kLinearTail = k > 0 with tail_transition(u, dt) (the diagonal of
//        Phi): the last k states evolve linearly, x_t' = Phi x_t, and enter f of no other state (e.g. the
//        Gauss-Markov GPS error of UsvGpsErrorModel). predict() then takes sigma points of the
//        other n - k states only (the "marginalised" UKF): the head's mean and covariance are those
//        of an (n - k)-state UKF, the tail's are exact, and the head-tail covariance is carried by
//        the head's statistical linearisation A = C P_hh^-1. Cost: an (n - k)-state predict.
//        Optional kSigmaPairs with f_sigma_set<K>(Y, u, dt): f of a whole sigma set at once (one
//        sin/cos per pair, models/usv_model.hpp); optional carry_noise(Q, u, dt) (see below).
// Meas:  kDim, State, Vector, Cov, h(x), residual(a,b), add(z,dz); optional kLinear + H().
//
// Covariance interval (UkfParams::covariance_interval N, default 1 = the paper's UKF): the sigma
// points drawn at a factorisation of P are carried through up to N predicts (the state is their
// weighted mean after every predict); P is formed from them (plus the carried process noise) and
// factored at the N-th predict, before an update of a tail state, and on covariance(). A fault then
// returns the filter to the state of the last factorisation. N > 1 skips the resampling between, the
// cost that dominates a high-rate IMU (docs: bench_fuse_log, test_perf_equivalence.cpp).
// A linear update of head states only (compass, GPS velocity) between is carried too: the mean and
// covariance it gives are those of the update of the formed P (eqs. 22-24, exact for a linear h),
// kept as the points' residuals through (I - K H) and the carried noise by the Joseph form
// (I - K H) Q (I - K H)' + K R K' (update_carried). Its P is checked at the next factorisation.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "usv_fusion/filter/checks.hpp"
#include "usv_fusion/filter/innovation.hpp"
#include "usv_fusion/filter/sigma_points.hpp"
#include "usv_fusion/filter/status.hpp"

namespace usv_fusion {

namespace detail {
template <class Model, class = void> struct linear_tail : std::integral_constant<int, 0> {};
template <class Model>
struct linear_tail<Model, std::void_t<decltype(Model::kLinearTail)>> : std::integral_constant<int, Model::kLinearTail> {};
/// Model::kSigmaPairs == true: the model propagates a whole set of sigma points at once
/// (Model::f_sigma_set<K>(Y, u, dt), equal to f per point; filter/sigma_pairs.hpp).
template <class Model, class = void> struct has_sigma_pairs : std::false_type {};
template <class Model>
struct has_sigma_pairs<Model, std::enable_if_t<Model::kSigmaPairs>> : std::true_type {};
/// Model::carry_noise(Q, u, dt): Q <- F Q F' for the model's linear part F of one step, for the process
/// noise carried between factorisations (without it the carried noise is the plain sum).
template <class Model, class = void> struct has_noise_carry : std::false_type {};
template <class Model>
struct has_noise_carry<Model, std::void_t<decltype(Model::carry_noise(std::declval<typename Model::StateCov&>(),
                                                                       std::declval<const typename Model::Input&>(),
                                                                       std::declval<typename Model::Scalar>()))>>
    : std::true_type {};
}  // namespace detail

template <class Model> class Ukf {
 public:
  using Scalar = typename Model::Scalar;
  static constexpr int kN = Model::kStateDim;
  static constexpr int kNumSigmas = 2 * kN + 1;
  using State = typename Model::State;
  using StateCov = typename Model::StateCov;
  using Input = typename Model::Input;
  using Params = UkfParams<Scalar>;
  using Weights = MerweWeights<Scalar, kN>;
  using SigmaMatrix = Eigen::Matrix<Scalar, kN, kNumSigmas>;
  static constexpr int kTail = detail::linear_tail<Model>::value;  // linear tail states (see above)
  static constexpr int kHead = kN - kTail;
  using HeadWeights = MerweWeights<Scalar, kHead>;

  /// A filter at x = 0, P = I until reset(). Throws std::invalid_argument for invalid parameters
  /// (see MerweWeights::make).
  explicit Ukf(Params params = {})
      : params_(params), weights_(Weights::make(params)), head_weights_(HeadWeights::make(params)) {
    if (!(params.covariance_interval >= 1)) throw std::invalid_argument("UkfParams: covariance_interval must be >= 1");
    x_.setZero();
    state_at_factor_.setZero();
    P_.setIdentity();
    L_.setIdentity();
    head_tail_whitened_.setZero();
    carried_points_.setZero();
    carried_noise_.setZero();
    carried_tail_transition_.setOnes();
  }

  /// A copy of the filter's whole state (mean, covariance, factor and carried points).
  Ukf(const Ukf&) = default;
  /// A copy (the engine's history snapshots one per IMU sample): the weights only when the
  /// parameters differ, the carried sigma points only when predicts are pending.
  Ukf& operator=(const Ukf& o) {
    if (this == &o) return *this;
    if (!same_params(params_, o.params_)) {
      params_ = o.params_;
      weights_ = o.weights_;
      head_weights_ = o.head_weights_;
    }
    x_ = o.x_;
    detail::copy_matrix(P_, o.P_);
    detail::copy_matrix(L_, o.L_);
    head_tail_whitened_ = o.head_tail_whitened_;
    factor_ok_ = o.factor_ok_;
    pending_ = o.pending_;
    if (pending_ > 0) {
      detail::copy_matrix(carried_points_, o.carried_points_);
      detail::copy_matrix(carried_noise_, o.carried_noise_);
      carried_tail_transition_ = o.carried_tail_transition_;
      state_at_factor_ = o.state_at_factor_;
      tail_spread_ = o.tail_spread_;
    }
    return *this;
  }

  /// Set the state. P is symmetrised; returns fault_not_pd / fault_non_finite (and then
  /// every later predict/update faults until the next good reset) if it cannot be used.
  FilterStatus reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
    pending_ = 0;
    tail_spread_ = false;
    const FilterStatus st = detail::check_state(x_, P_, L_);
    factor_ok_ = st == FilterStatus::ok;
    if (factor_ok_) solve_tail();
    return st;
  }

  /// The mean: after every predict and update (the carried points' weighted mean).
  const State& state() const { return x_; }
  /// P (formed from the carried sigma points when predicts are pending; see the file comment).
  StateCov covariance() const {
    if (pending_ == 0) return P_;
    StateCov P;
    form_covariance(P);
    detail::symmetrise(P);
    return P;
  }
  /// The top-left K x K block of covariance(), K <= the sigma-point (head) states, without forming
  /// the rest: with predicts pending, only that block's sums over the carried points (the output's
  /// [p, v, theta] block; equal to covariance()'s, test_perf_equivalence.cpp).
  template <int K> Eigen::Matrix<Scalar, K, K> covariance_block() const {
    static_assert(K >= 1 && K <= kHead, "covariance_block: K must be within the head states");
    if (pending_ == 0) return P_.template topLeftCorner<K, K>();
    const Eigen::Matrix<Scalar, kSet, K> Rt = sigma_residuals_head_t<Model, K>(carried_points_, x_);
    return head_block<K>(Rt, head_weights_.wc.asDiagonal() * Rt);
  }
  /// Predicts since the last factorisation of P (0 .. covariance_interval - 1).
  int pending_predicts() const { return pending_; }
  /// The sigma-point parameters, and their weights over all n states.
  const Params& params() const { return params_; }
  const Weights& weights() const { return weights_; }

  /// Time update over dt with input u and process noise Q (eqs. 6-11).
  FilterStatus predict(Scalar dt, const Input& u, const StateCov& Q) {
    if (!std::isfinite(dt) || !Q.allFinite() || !Model::input_finite(u)) return FilterStatus::fault_non_finite;
    if (dt < Scalar(0)) return FilterStatus::bad_input;
    if (!factor_ok_) return FilterStatus::fault_not_pd;
    if (pending_ == 0) {  // eqs. 6-8: draw from the factorised P
      state_at_factor_ = x_;
      draw_sigma_points();
      tail_spread_ = false;
      detail::copy_matrix(carried_noise_, Q);
      if constexpr (kTail > 0) carried_tail_transition_ = Model::tail_transition(u, dt);
    } else {  // carry the noise of the predicts since the factorisation through this step
      if constexpr (detail::has_noise_carry<Model>::value) Model::carry_noise(carried_noise_, u, dt);
      carried_noise_ += Q;
      if constexpr (kTail > 0) carried_tail_transition_ = carried_tail_transition_.cwiseProduct(Model::tail_transition(u, dt));
    }
    propagate_sigma_set(dt, u);                         // eq. 9
    ++pending_;
    const State m = sigma_mean<Model>(carried_points_, head_weights_.wm);      // eq. 10
    if (!m.allFinite()) return abandon(FilterStatus::fault_non_finite);
    x_ = m;
    return pending_ >= params_.covariance_interval ? factor_pending() : FilterStatus::ok;  // eq. 11
  }

  /// Measurement update (eqs. 15-24) with the exact linear fast path when Meas::kLinear (carried
  /// between factorisations when it measures head states only, see the file comment), otherwise
  /// sigma points regenerated from the current m-, P- (never stale ones).
  /// nis > gate_nis: rejected, state unchanged. Any fault: state unchanged.
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                          Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    if constexpr (detail::is_linear_measurement<Meas>::value) {
      return update_linear<Meas>(z, R, gate_nis);
    } else {
      return update_sigma<Meas>(z, R, gate_nis);
    }
  }

  /// The paper's sigma-point update, eqs. 15-24, for any measurement model.
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update_sigma(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                                Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    check_meas<Meas>();
    constexpr int M = Meas::kDim;
    using MVec = typename Meas::Vector;
    using MCov = typename Meas::Cov;
    UpdateResult<Scalar, M> res;
    if (!detail::update_inputs_finite(z, R, gate_nis)) return res;  // fault_non_finite
    if (!factor_ok_) return fail(res, FilterStatus::fault_not_pd);
    if (const FilterStatus st = factor_pending(); st != FilterStatus::ok) return fail(res, st);
    SigmaMatrix X;
    merwe_sigma_points<Model>(x_, L_, weights_.gamma, X);                 // eqs. 15-17
    Eigen::Matrix<Scalar, M, kNumSigmas> Y;
    for (int i = 0; i < kNumSigmas; ++i) Y.col(i) = Meas::h(State(X.col(i)));  // eq. 18
    const MVec mu = sigma_mean<Meas>(Y, weights_.wm);                     // eq. 19
    MCov S = R;                                                     // eq. 20
    Eigen::Matrix<Scalar, kN, M> C = Eigen::Matrix<Scalar, kN, M>::Zero();  // eq. 21
    for (int i = 0; i < kNumSigmas; ++i) {
      const MVec dy = Meas::residual(MVec(Y.col(i)), mu);
      const State dx = Model::residual(State(X.col(i)), x_);
      S.noalias() += weights_.wc[i] * (dy * dy.transpose());
      C.noalias() += weights_.wc[i] * (dx * dy.transpose());
    }
    return correct<Meas>(z, mu, S, C, gate_nis, res, P_);
  }

  /// Exact update for a linear measurement z = H x (angle residuals wrapped): mu = h(m),
  /// S = H P H' + R, C = P H'. Equal to update_sigma for such models (test/filter/ukf_typed_suite.hpp).
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update_linear(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                                 Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    check_meas<Meas>();
    static_assert(detail::is_linear_measurement<Meas>::value, "update_linear needs Meas::kLinear and Meas::H()");
    constexpr int M = Meas::kDim;
    UpdateResult<Scalar, M> res;
    if (!detail::update_inputs_finite(z, R, gate_nis)) return res;  // fault_non_finite
    if (!factor_ok_) return fail(res, FilterStatus::fault_not_pd);
    if (pending_ > 0 && measures_head_only<Meas>()) return update_carried<Meas>(z, R, gate_nis, res);
    // With predicts pending, the prior P is formed but not factored: the posterior's factorisation
    // in commit() checks what is stored; the prior is factored only when nothing was committed.
    StateCov Pm;
    if (pending_ > 0) {
      form_covariance(Pm);
      detail::symmetrise(Pm);
    }
    const StateCov& Pp = pending_ > 0 ? Pm : P_;
    const Eigen::Matrix<Scalar, M, kN> H = Meas::H();
    const typename Meas::Vector mu = Meas::h(x_);
    const Eigen::Matrix<Scalar, kN, M> C = Pp.lazyProduct(H.transpose());
    typename Meas::Cov S = H * C + R;
    correct<Meas>(z, mu, S, C, gate_nis, res, Pp);
    if (pending_ > 0 && res.status != FilterStatus::ok) {  // nothing was committed: store the prior
      if (const FilterStatus st = commit(x_, Pm); st != FilterStatus::ok)
        return fail(res, abandon(st));  // the prior itself is not usable: back to the last factorisation
    }
    pending_ = 0;
    tail_spread_ = false;
    return res;
  }

 private:
  static constexpr int kSet = 2 * kHead + 1;  // sigma points of predict (of the head states)
  using SetMatrix = Eigen::Matrix<Scalar, kN, kSet>;
  using TailVector = Eigen::Matrix<Scalar, (kTail > 0 ? kTail : 1), 1>;

  /// carried_points_ = x_, x_ (+) gamma L_k, x_ (+) -gamma L_k over the head states (eqs. 6-8; the
  /// head's factor is the top-left block of L_).
  void draw_sigma_points() {
    carried_points_.col(0) = x_;
    for (int k = 0; k < kHead; ++k) {
      State d = State::Zero();
      d.template head<kHead>() = head_weights_.gamma * L_.template block<kHead, kHead>(0, 0).col(k);
      carried_points_.col(1 + k) = Model::add(x_, d);
      carried_points_.col(1 + kHead + k) = Model::add(x_, -d);
    }
  }

  /// carried_points_ <- f(carried_points_) column by column (eq. 9), or by the model's whole-set
  /// f_sigma_set.
  void propagate_sigma_set(Scalar dt, const Input& u) {
    if constexpr (detail::has_sigma_pairs<Model>::value) {
      Model::template f_sigma_set<kHead>(carried_points_, u, dt);
    } else {
      for (int i = 0; i < kSet; ++i) carried_points_.col(i) = Model::f(State(carried_points_.col(i)), u, dt);
    }
  }

  /// P from the carried sigma points (eq. 11): the head block sum_i wc_i r_i r_i' + Q as one
  /// fixed-size product (R diag(wc)) R', r_i = the head of Y_i (-) x_; with a linear tail, the tail
  /// exact and the head-tail block by the statistical linearisation A = D L_hh^-1 (see the file comment).
  void form_covariance(StateCov& P) const {
    if constexpr (kTail > 0) {
      if (tail_spread_) return form_covariance_spread(P);
    }
    const Eigen::Matrix<Scalar, kSet, kHead> Rt = sigma_residuals_head_t<Model, kHead>(carried_points_, x_);
    const Eigen::Matrix<Scalar, kSet, kHead> Rwt = head_weights_.wc.asDiagonal() * Rt;
    P.template topLeftCorner<kHead, kHead>() = head_block<kHead>(Rt, Rwt);
    if constexpr (kTail > 0) {
      // D: columns wc gamma (Y+ - Y-), C = D L_hh', A = C P_hh^-1 = D L_hh^-1. Each point's residual
      // from the mean, not the pair's own difference: with a heading spread over pi the pair's
      // difference wraps (and flips A's sign), their residuals from the mean do not.
      const Eigen::Matrix<Scalar, kHead, kHead> D = pair_differences(Rwt);
      // Head-tail block: A P_ht Phi' = D (L_hh^-1 P_ht) Phi'.
      P.template topRightCorner<kHead, kTail>().noalias() =
          D.lazyProduct(head_tail_whitened_) * carried_tail_transition_.asDiagonal();
      P.template topRightCorner<kHead, kTail>() += carried_noise_.template topRightCorner<kHead, kTail>();
      P.template bottomLeftCorner<kTail, kHead>() = P.template topRightCorner<kHead, kTail>().transpose();
      P.template bottomRightCorner<kTail, kTail>() =
          carried_tail_transition_.asDiagonal() * P_.template bottomRightCorner<kTail, kTail>() * carried_tail_transition_.asDiagonal() +
          carried_noise_.template bottomRightCorner<kTail, kTail>();
    }
  }

  /// D' for the head-tail linearisation: gamma (R_+ - R_-) of the rows of Rwt (one weighted residual per
  /// sigma point, point by row), i.e. each sigma pair's weighted difference, transposed (columns: pairs).
  template <class Derived>
  Eigen::Matrix<Scalar, Derived::ColsAtCompileTime, kHead> pair_differences(const Eigen::MatrixBase<Derived>& Rwt) const {
    return head_weights_.gamma *
           (Rwt.template middleRows<kHead>(1) - Rwt.template middleRows<kHead>(1 + kHead)).transpose();
  }

  /// head_tail_whitened_ = L_hh^-1 P_ht of the factorisation just stored, by forward substitution
  /// (small, fixed size).
  void solve_tail() {
    if constexpr (kTail > 0) {
      head_tail_whitened_ = P_.template topRightCorner<kHead, kTail>();
      for (int r = 0; r < kHead; ++r) {
        for (int c = 0; c < r; ++c) head_tail_whitened_.row(r) -= L_(r, c) * head_tail_whitened_.row(c);
        head_tail_whitened_.row(r) /= L_(r, r);
      }
    }
  }

  /// form_covariance after a carried update, whose points also spread in the tail (the part of the tail
  /// that the update tied to the head): every row's sums over the points, the linear tail's terms
  /// A P_ht Phi' on the tail's columns and rows (now on every row: A = D L_hh^-1 with D of all states),
  /// Phi P_tt Phi', and the carried noise. Without tail spread it is form_covariance's formula.
  void form_covariance_spread(StateCov& P) const {
    if constexpr (kTail > 0) {  // (a member every explicit instantiation compiles, also without a tail)
      const Eigen::Matrix<Scalar, kSet, kN> Rt = sigma_residuals_head_t<Model, kN>(carried_points_, x_);
      const Eigen::Matrix<Scalar, kSet, kN> Rwt = head_weights_.wc.asDiagonal() * Rt;
      P = head_block<kN>(Rt, Rwt);
      const Eigen::Matrix<Scalar, kN, kHead> D = pair_differences(Rwt);
      const Eigen::Matrix<Scalar, kN, kTail> X =
          D.lazyProduct(head_tail_whitened_) * carried_tail_transition_.asDiagonal();
      P.template rightCols<kTail>() += X;
      P.template bottomRows<kTail>() += X.transpose();
      P.template bottomRightCorner<kTail, kTail>() +=
          carried_tail_transition_.asDiagonal() * P_.template bottomRightCorner<kTail, kTail>() * carried_tail_transition_.asDiagonal();
    } else {
      (void)P;
    }
  }

  /// H has no tail column: the update can be carried (update_carried).
  template <class Meas> static bool measures_head_only() {
    if constexpr (kTail == 0) {
      return true;
    } else {
      static const bool head_only = Meas::H().template rightCols<kTail>().isZero(0);  // once per type
      return head_only;
    }
  }

  /// The linear update of the formed P (eqs. 20-24), carried (see the file comment): C = P H' from
  /// the points (sum_i wc_i r_i (H r_i)'), the linear tail's rows Phi W' (H D)' (W:
  /// head_tail_whitened_) and the noise Q H'; then the points' residuals through (I - K H) about the
  /// new mean, and Q by the Joseph form. Gated and faulted as correct(); the state is unchanged
  /// unless it returns ok.
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim>& update_carried(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                                   Scalar gate_nis, UpdateResult<Scalar, Meas::kDim>& res) {
    constexpr int M = Meas::kDim;
    const Eigen::Matrix<Scalar, M, kN> H = Meas::H();
    SetMatrix Rr;  // the points' residuals r_i = Y_i (-) x
    sigma_residuals<Model>(carried_points_, x_, Rr);
    Eigen::Matrix<Scalar, M, kSet> Rh;  // H r_i
    Eigen::Matrix<Scalar, kN, M> G;     // Q H'
    if (detail::selects_states<Meas>()) {  // H picks states: rows and columns, no products
      for (int j = 0; j < M; ++j) {
        Rh.row(j) = Rr.row(Meas::kIndex[j]);
        G.col(j) = carried_noise_.col(Meas::kIndex[j]);
      }
    } else {
      Rh.noalias() = H.lazyProduct(Rr);
      G.noalias() = carried_noise_.lazyProduct(H.transpose());
    }
    const Eigen::Matrix<Scalar, M, kSet> Rwh = Rh * head_weights_.wc.asDiagonal();
    Eigen::Matrix<Scalar, kN, M> C = Rr.lazyProduct(Rwh.transpose()) + G;  // eq. 21
    if constexpr (kTail > 0) {
      const Eigen::Matrix<Scalar, M, kHead> HD = pair_differences(Rwh.transpose());
      C.template bottomRows<kTail>() +=
          carried_tail_transition_.asDiagonal() * head_tail_whitened_.transpose() * HD.transpose();
    }
    typename Meas::Cov S = H * C + R;  // eq. 20
    Eigen::LLT<typename Meas::Cov> llt;
    if (!detail::gate_innovation<Meas>(z, Meas::h(x_), S, gate_nis, res, llt)) return res;
    const Eigen::Matrix<Scalar, kN, M> K = detail::solve_factored(llt, C.transpose()).transpose();  // eq. 22
    const State m = Model::add(x_, K * res.innovation);                                       // eq. 23
    if (!m.allFinite()) return fail(res, FilterStatus::fault_non_finite);  // (a NaN in K alone: the next predict's mean)
    for (int i = 0; i < kSet; ++i) carried_points_.col(i) = Model::add(m, State(Rr.col(i) - K * Rh.col(i)));  // eq. 24: points
    // and the noise: Q - K G' - G K' + K (H G + R) K', its lower triangle mirrored (symmetric as formed)
    const Eigen::Matrix<Scalar, kN, M> KS = K * (H * G + R);
    for (int c = 0; c < kN; ++c)
      for (int r = c; r < kN; ++r)
        carried_noise_(c, r) = carried_noise_(r, c) +=
            KS.row(r).dot(K.row(c)) - K.row(r).dot(G.row(c)) - G.row(r).dot(K.row(c));
    x_ = m;
    if constexpr (kTail > 0) tail_spread_ = true;
    res.status = FilterStatus::ok;
    return res;
  }

  /// The top-left K x K of the head block, sum_i wc_i r_i r_i' + Q, from the carried points'
  /// residuals stored transposed (point by row: the sums run down contiguous columns), Rt, and
  /// diag(wc) Rt.
  template <int K>
  Eigen::Matrix<Scalar, K, K> head_block(const Eigen::Matrix<Scalar, kSet, K>& Rt,
                                         const Eigen::Matrix<Scalar, kSet, K>& Rwt) const {
    Eigen::Matrix<Scalar, K, K> B = carried_noise_.template topLeftCorner<K, K>();
    for (int c = 0; c < K; ++c) {  // lower triangle, mirrored: symmetric by construction
      B(c, c) += Rwt.col(c).dot(Rt.col(c));
      for (int r = c + 1; r < K; ++r) B(c, r) = B(r, c) += Rwt.col(r).dot(Rt.col(c));
    }
    return B;
  }

  /// The pending predicts' P formed and factored (commit); on a fault, back to the last factorisation.
  FilterStatus factor_pending() {
    if (pending_ == 0) return FilterStatus::ok;
    StateCov P;
    form_covariance(P);
    const FilterStatus st = commit(x_, P);
    if (st != FilterStatus::ok) return abandon(st);
    pending_ = 0;
    tail_spread_ = false;
    return FilterStatus::ok;
  }
  FilterStatus abandon(FilterStatus st) {
    x_ = state_at_factor_;
    pending_ = 0;
    tail_spread_ = false;
    return st;
  }

  static bool same_params(const Params& a, const Params& b) {
    return a.alpha == b.alpha && a.beta == b.beta && a.kappa == b.kappa && a.covariance_interval == b.covariance_interval;
  }

  template <class Meas> static constexpr void check_meas() {
    static_assert(std::is_same<typename Meas::State, State>::value, "measurement model is for another state");
  }
  template <class R> static R& fail(R& res, FilterStatus s) {
    res.status = s;
    return res;
  }

  // Common tail of both updates: gate (filter/innovation.hpp), eqs. 22-24 and the commit.
  template <class Meas, class Res>
  Res& correct(const typename Meas::Vector& z, const typename Meas::Vector& mu, typename Meas::Cov& S,
               const Eigen::Matrix<Scalar, kN, Meas::kDim>& C, Scalar gate_nis, Res& res, const StateCov& prior) {
    Eigen::LLT<typename Meas::Cov> llt;
    if (!detail::gate_innovation<Meas>(z, mu, S, gate_nis, res, llt)) return res;
    // K = C S^-1 (eq. 22), computed as (S^-1 C')' with the factor of S (detail::solve_factored).
    const Eigen::Matrix<Scalar, kN, Meas::kDim> K = detail::solve_factored(llt, C.transpose()).transpose();
    const State m = Model::add(x_, K * res.innovation);            // eq. 23
    StateCov P;                                                     // eq. 24
    detail::copy_matrix(P, prior);
    P.noalias() -= (K * S).lazyProduct(K.transpose());  // (coefficient-wise: Eigen's GEMM for 10 x 10 is slower)
    res.status = commit(m, P);
    return res;
  }

  // Store (m, P) if P is finite and SPD after symmetrisation; keep its factor for the next step
  // (the factorisation is the check: detail::check_state).
  FilterStatus commit(const State& m, StateCov& P) {
    StateCov L;
    if (const FilterStatus st = detail::check_state(m, P, L); st != FilterStatus::ok) return st;
    x_ = m;
    detail::copy_matrix(P_, P);
    detail::copy_matrix(L_, L);
    solve_tail();
    return FilterStatus::ok;
  }

  Params params_;
  Weights weights_;
  HeadWeights head_weights_;
  State x_;
  StateCov P_;
  StateCov L_;  // lower Cholesky factor of P_, valid when factor_ok_
  // L_hh^-1 P_ht of P_ (its linear tail's part, filter/ukf.hpp's file comment), formed with each factor
  Eigen::Matrix<Scalar, (kTail > 0 ? kHead : 1), (kTail > 0 ? kTail : 1)> head_tail_whitened_;
  bool factor_ok_ = true;
  // Carried between factorisations (pending_ > 0): the propagated sigma points, the process noise,
  // the tail's transition, the state at the factorisation (restored on a fault), and whether a carried
  // update has spread the points in the tail (form_covariance_spread).
  int pending_ = 0;
  bool tail_spread_ = false;
  SetMatrix carried_points_;
  StateCov carried_noise_;
  TailVector carried_tail_transition_;
  State state_at_factor_;
};

}  // namespace usv_fusion
