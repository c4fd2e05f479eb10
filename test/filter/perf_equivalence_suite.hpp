#pragma once
// The typed suite behind test_perf_equivalence.cpp (the paper's and the bias model) and
// test_perf_equivalence_gps_error.cpp (the 10-state model): one program per model group, so that
// each compiles in a part of the time.
// Proof that the fast UKF is an exact refactor of the textbook algorithm. ref::TextbookUkf is the
// UKF of eqs. 6-24 as written: sigma points drawn from a factorised P at every predict and update,
// P formed after every step and checked by Eigen's LLT (with the marginalised predict of a linear
// tail). Against it, Ukf at covariance_interval 1 over long random predict/update chains on all
// three models, to ~1e-12 relative; the fixed-size Cholesky's verdicts (ok / not PD / non-finite)
// against the textbook check for NaN/inf anywhere; the pair-wise sigma propagation against f per
// point (headings at +-pi, no IMU); and the covariance interval N > 1: reading P changes nothing, a
// linear model gives the N single predicts exactly, a fault returns to the last factorisation, and
// an update carried between factorisations is the update of the formed covariance.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_bias_model.hpp"
#include "usv_fusion/models/usv_gps_error_model.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace ref {
using namespace usv_fusion;

/// The textbook check: symmetrise, allFinite, Eigen's LLT, L finite with a positive diagonal.
template <class Vec, class Mat> inline FilterStatus textbook_check_state(const Vec& x, Mat& P, Mat& L) {
  usv_fusion::detail::symmetrise(P);
  if (!x.allFinite() || !P.allFinite()) return FilterStatus::fault_non_finite;
  Eigen::LLT<Mat> llt(P);
  if (llt.info() != Eigen::Success) return FilterStatus::fault_not_pd;
  L = llt.matrixL();
  return L.allFinite() && (L.diagonal().array() > 0).all() ? FilterStatus::ok : FilterStatus::fault_not_pd;
}

// ---- the textbook UKF: what filter/ukf.hpp computes, step by step as the paper writes it ----
template <class Model> class TextbookUkf {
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
  static constexpr int kTail = usv_fusion::detail::linear_tail<Model>::value;  // linear tail states (see above)
  static constexpr int kHead = kN - kTail;
  using HeadWeights = MerweWeights<Scalar, kHead>;

  /// Throws std::invalid_argument for invalid parameters (see MerweWeights::make).
  explicit TextbookUkf(Params params = {})
      : params_(params), w_(Weights::make(params)), wh_(HeadWeights::make(params)) {
    x_.setZero();
    P_.setIdentity();
    L_.setIdentity();
  }

  /// Set the state. P is symmetrised; returns fault_not_pd / fault_non_finite (and then
  /// every later predict/update faults until the next good reset) if it cannot be used.
  FilterStatus reset(const State& x, const StateCov& P) {
    x_ = x;
    P_ = P;
    const FilterStatus st = textbook_check_state(x_, P_, L_);
    factor_ok_ = st == FilterStatus::ok;
    return st;
  }

  const State& state() const { return x_; }
  const StateCov& covariance() const { return P_; }
  const Params& params() const { return params_; }
  const Weights& weights() const { return w_; }

  /// Time update over dt with input u and process noise Q (eqs. 6-11).
  FilterStatus predict(Scalar dt, const Input& u, const StateCov& Q) {
    if (!std::isfinite(dt) || !Q.allFinite() || !Model::input_finite(u)) return FilterStatus::fault_non_finite;
    if (dt < Scalar(0)) return FilterStatus::bad_input;
    if (!factor_ok_) return FilterStatus::fault_not_pd;
    if constexpr (kTail > 0) return predict_marginal(dt, u, Q);
    SigmaMatrix X;
    merwe_sigma_points<Model>(x_, L_, w_.gamma, X);                // eqs. 6-8
    for (int i = 0; i < kNumSigmas; ++i) X.col(i) = Model::f(State(X.col(i)), u, dt);  // eq. 9
    const State m = sigma_mean<Model>(X, w_.wm);                    // eq. 10
    StateCov P = Q;                                                 // eq. 11
    for (int i = 0; i < kNumSigmas; ++i) {
      const State d = Model::residual(State(X.col(i)), m);
      P.noalias() += w_.wc[i] * (d * d.transpose());
    }
    return commit(m, P);
  }

  /// Measurement update (eqs. 15-24) with the exact linear fast path when Meas::kLinear,
  /// otherwise sigma points regenerated from the current m-, P- (never stale ones).
  /// nis > gate_nis: rejected, state unchanged. Any fault: state unchanged.
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                          Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    if constexpr (usv_fusion::detail::is_linear_measurement<Meas>::value) {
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
    if (!usv_fusion::detail::update_inputs_finite(z, R, gate_nis)) return res;  // fault_non_finite
    if (!factor_ok_) return fail(res, FilterStatus::fault_not_pd);
    SigmaMatrix X;
    merwe_sigma_points<Model>(x_, L_, w_.gamma, X);                 // eqs. 15-17
    Eigen::Matrix<Scalar, M, kNumSigmas> Y;
    for (int i = 0; i < kNumSigmas; ++i) Y.col(i) = Meas::h(State(X.col(i)));  // eq. 18
    const MVec mu = sigma_mean<Meas>(Y, w_.wm);                     // eq. 19
    MCov S = R;                                                     // eq. 20
    Eigen::Matrix<Scalar, kN, M> C = Eigen::Matrix<Scalar, kN, M>::Zero();  // eq. 21
    for (int i = 0; i < kNumSigmas; ++i) {
      const MVec dy = Meas::residual(MVec(Y.col(i)), mu);
      const State dx = Model::residual(State(X.col(i)), x_);
      S.noalias() += w_.wc[i] * (dy * dy.transpose());
      C.noalias() += w_.wc[i] * (dx * dy.transpose());
    }
    return correct<Meas>(z, mu, S, C, gate_nis, res);
  }

  /// Exact update for a linear measurement z = H x (angle residuals wrapped): mu = h(m),
  /// S = H P H' + R, C = P H'. Equal to update_sigma for such models (test_ukf.cpp).
  template <class Meas>
  UpdateResult<Scalar, Meas::kDim> update_linear(const typename Meas::Vector& z, const typename Meas::Cov& R,
                                                 Scalar gate_nis = std::numeric_limits<Scalar>::infinity()) {
    check_meas<Meas>();
    static_assert(usv_fusion::detail::is_linear_measurement<Meas>::value, "update_linear needs Meas::kLinear and Meas::H()");
    constexpr int M = Meas::kDim;
    UpdateResult<Scalar, M> res;
    if (!usv_fusion::detail::update_inputs_finite(z, R, gate_nis)) return res;  // fault_non_finite
    if (!factor_ok_) return fail(res, FilterStatus::fault_not_pd);
    const Eigen::Matrix<Scalar, M, kN> H = Meas::H();
    const typename Meas::Vector mu = Meas::h(x_);
    const Eigen::Matrix<Scalar, kN, M> C = P_ * H.transpose();
    typename Meas::Cov S = H * C + R;
    return correct<Meas>(z, mu, S, C, gate_nis, res);
  }

 private:
  /// predict() with a linear tail (see the file comment): eqs. 6-11 on the head's sigma points.
  FilterStatus predict_marginal(Scalar dt, const Input& u, const StateCov& Q) {
    constexpr int S = 2 * kHead + 1;
    Eigen::Matrix<Scalar, kN, S> X;
    X.col(0) = x_;
    for (int k = 0; k < kHead; ++k) {  // eqs. 6-8: the head's factor is the top-left block of L
      State d = State::Zero();
      d.template head<kHead>() = wh_.gamma * L_.template block<kHead, kHead>(0, 0).col(k);
      X.col(1 + k) = Model::add(x_, d);
      X.col(1 + kHead + k) = Model::add(x_, -d);
    }
    for (int i = 0; i < S; ++i) X.col(i) = Model::f(State(X.col(i)), u, dt);  // eq. 9
    const State m = sigma_mean<Model>(X, wh_.wm);                             // eq. 10
    using HeadCov = Eigen::Matrix<Scalar, kHead, kHead>;
    HeadCov Phh = Q.template topLeftCorner<kHead, kHead>();                   // eq. 11, head block
    Eigen::Matrix<Scalar, kHead, kHead> D;  // columns wc gamma (Y+ - Y-): C = D L_hh', A = C P_hh^-1 = D L_hh^-1
    for (int i = 0; i < S; ++i) {
      const auto d = Model::residual(State(X.col(i)), m).template head<kHead>().eval();
      Phh.noalias() += wh_.wc[i] * (d * d.transpose());
    }
    // Each point's residual from the mean, not the pair's own difference: with a heading spread over
    // pi the pair's difference wraps (and flips A's sign), their residuals from m do not.
    for (int k = 0; k < kHead; ++k)
      D.col(k) = wh_.wc[1 + k] * wh_.gamma *
                 (Model::residual(State(X.col(1 + k)), m) - Model::residual(State(X.col(1 + kHead + k)), m))
                     .template head<kHead>();
    // Head-tail block: A P_ht Phi' = D (L_hh^-1 P_ht) Phi', by forward substitution (small, fixed size).
    Eigen::Matrix<Scalar, kHead, kTail> W = P_.template topRightCorner<kHead, kTail>();
    for (int r = 0; r < kHead; ++r) {
      for (int c = 0; c < r; ++c) W.row(r) -= L_(r, c) * W.row(c);
      W.row(r) /= L_(r, r);
    }
    const auto phi = Model::tail_transition(u, dt);  // diagonal of Phi
    StateCov P;
    P.template topLeftCorner<kHead, kHead>() = Phh;
    P.template topRightCorner<kHead, kTail>() =
        (D * W) * phi.asDiagonal() + Q.template topRightCorner<kHead, kTail>();
    P.template bottomLeftCorner<kTail, kHead>() = P.template topRightCorner<kHead, kTail>().transpose();
    P.template bottomRightCorner<kTail, kTail>() =
        phi.asDiagonal() * P_.template bottomRightCorner<kTail, kTail>() * phi.asDiagonal() +
        Q.template bottomRightCorner<kTail, kTail>();
    return commit(m, P);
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
               const Eigen::Matrix<Scalar, kN, Meas::kDim>& C, Scalar gate_nis, Res& res) {
    Eigen::LLT<typename Meas::Cov> llt;
    if (!usv_fusion::detail::gate_innovation<Meas>(z, mu, S, gate_nis, res, llt)) return res;
    // K = C S^-1 (eq. 22), computed as (S^-1 C')'.
    const Eigen::Matrix<Scalar, kN, Meas::kDim> K = llt.solve(C.transpose()).transpose();
    const State m = Model::add(x_, K * res.innovation);            // eq. 23
    const StateCov P = P_ - K * S * K.transpose();                  // eq. 24
    res.status = commit(m, P);
    return res;
  }

  // Store (m, P) if P is finite and SPD after symmetrisation; keep its factor for the next step.
  FilterStatus commit(const State& m, StateCov P) {
    StateCov L;
    if (const FilterStatus st = textbook_check_state(m, P, L); st != FilterStatus::ok) return st;
    x_ = m;
    P_ = P;
    L_ = L;
    return FilterStatus::ok;
  }

  Params params_;
  Weights w_;
  HeadWeights wh_;
  State x_;
  StateCov P_;
  StateCov L_;  // lower Cholesky factor of P_, valid when factor_ok_
  bool factor_ok_ = true;
};

}  // namespace ref

namespace {
using namespace usv_fusion;
using Paper = UsvModel<double>;
using Bias = UsvBiasModel<double>;
using Gm = UsvGpsErrorModel<double>;

template <class M> typename M::State start_state() {
  typename M::State x = M::State::Zero();
  x.template head<5>() << 120, -45, 1.5, -0.7, 2.9;
  if constexpr (M::kStateDim >= 8) x.template segment<3>(5) << 0.01, -0.02, 1e-4;
  if constexpr (M::kStateDim == 10) x.template tail<2>() << 0.7, -0.4;
  return x;
}
template <class M> typename M::StateCov start_cov() {
  typename M::StateCov P = M::StateCov::Identity() * 1e-4;
  P.diagonal().template head<5>() << 2, 3, 0.04, 0.05, 0.004;
  P(0, 2) = P(2, 0) = 0.05;
  P(4, 3) = P(3, 4) = 0.002;
  if constexpr (M::kStateDim == 10) {
    P(8, 8) = P(9, 9) = 1.5;
    P(0, 8) = P(8, 0) = -0.9;
    P(1, 9) = P(9, 1) = -1.1;
    P(4, 8) = P(8, 4) = 0.01;
  }
  return P;
}
NoiseDensities<double> noise() { return NoiseDensities<double>{2e-4, 2e-6, 1e-5, 1e-10, 1.25, 90.0}; }

/// Largest |a - b| relative to max(1, |b|) over the entries.
template <class A, class B> double rel_diff(const A& a, const B& b) {
  return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
}

/// One random step of a chain: mostly 50 Hz IMU predicts with turning and accelerating input,
/// sometimes a long or a no-IMU step, a compass, GPS position or velocity update.
struct Step {
  double dt;
  ImuInput<double> u;
  int update;  // 0 none, 1 compass, 2 position, 3 velocity
  double noise_z;
};
std::vector<Step> chain(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Step> out;
  for (int k = 0; k < n; ++k) {
    Step s{0.02, ImuInput<double>{0.8 * uni(rng), 0.5 * uni(rng), 0.6 * uni(rng)}, 0, uni(rng)};
    const double r = 0.5 * (uni(rng) + 1.0);
    if (r < 0.05) s.dt = 0.3 * (uni(rng) + 1.0);
    if (r > 0.97) s.u = ImuInput<double>{0, 0, 0, false};
    s.u.gps_error_decay = std::exp(-s.dt / noise().gps_error_tau_s);
    if (k % 5 == 4) s.update = 1;
    if (k % 50 == 49) s.update = 2;
    if (k % 50 == 24) s.update = 3;
    out.push_back(s);
  }
  return out;
}

template <class M, class F> void apply_update(F& f, const Step& s) {
  using Pos = std::conditional_t<M::kHasGpsError, GpsPositionOf<M>, GpsPosition<double, M>>;
  if (s.update == 1) {
    using Meas = CompassYaw<double, M>;
    const typename Meas::Vector z(wrap_pi(f.state()[M::THETA] + 0.02 * s.noise_z));
    ASSERT_NE(f.template update<Meas>(z, typename Meas::Cov(4e-4)).status, FilterStatus::fault_not_pd);
  } else if (s.update == 2) {
    typename Pos::Vector z = f.state().template head<2>() + Eigen::Vector2d(1.5 * s.noise_z, -s.noise_z);
    ASSERT_NE(f.template update<Pos>(z, Pos::Cov::Identity() * 2.0).status, FilterStatus::fault_not_pd);
  } else if (s.update == 3) {
    using Meas = GpsVelocityEnu<double, M>;
    const typename Meas::Vector z = f.state().template segment<2>(2) + Eigen::Vector2d(0.1 * s.noise_z, 0.05);
    ASSERT_NE(f.template update<Meas>(z, Meas::Cov::Identity() * 0.01).status, FilterStatus::fault_not_pd);
  }
}

template <class M> class PerfEquivalence : public ::testing::Test {};
TYPED_TEST_SUITE_P(PerfEquivalence);

// The refactored predict (one fixed-size covariance product, one sin/cos per sigma pair, the
// Cholesky as the PD check, Q cached by the engine) equals the textbook one along 3000-step chains.
TYPED_TEST_P(PerfEquivalence, PredictAndUpdateChainsEqualTheTextbookFilter) {
  using M = TypeParam;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    ref::TextbookUkf<M> textbook;
    Ukf<M> now;
    ASSERT_EQ(textbook.reset(start_state<M>(), start_cov<M>()), FilterStatus::ok);
    ASSERT_EQ(now.reset(start_state<M>(), start_cov<M>()), FilterStatus::ok);
    double worst_x = 0, worst_p = 0;
    for (const Step& s : chain(seed, 3000)) {
      const auto Q = M::process_noise(s.dt, noise());
      ASSERT_EQ(textbook.predict(s.dt, s.u, Q), FilterStatus::ok);
      ASSERT_EQ(now.predict(s.dt, s.u, Q), FilterStatus::ok);
      apply_update<M>(textbook, s);
      apply_update<M>(now, s);
      worst_x = std::max(worst_x, rel_diff(now.state(), textbook.state()));
      worst_p = std::max(worst_p, rel_diff(now.covariance(), textbook.covariance()));
    }
    // ~1e-13 typically; rounding differences compound over 3000 steps with 360 updates
    EXPECT_LT(worst_x, 1e-11) << "seed " << seed;
    EXPECT_LT(worst_p, 1e-11) << "seed " << seed;
    std::printf("  seed %u: worst relative difference, state %.2e, covariance %.2e\n", seed, worst_x, worst_p);
    EXPECT_GT(now.covariance()(0, 0), 0.0);
  }
}

// A head-only linear update between factorisations (compass, GPS velocity) is carried: the filter's
// state and covariance() after it are those of the update of the formed prior (eqs. 20-24 by hand),
// also when an earlier carried update has spread the points into the tail; the predicts stay pending.
TYPED_TEST_P(PerfEquivalence, CarriedUpdateIsTheUpdateOfTheFormedCovariance) {
  using M = TypeParam;
  UkfParams<double> p;
  p.covariance_interval = 7;
  Ukf<M> f(p);
  ASSERT_EQ(f.reset(start_state<M>(), start_cov<M>()), FilterStatus::ok);
  int carried = 0, after_carried = 0;
  double worst_x = 0, worst_p = 0;
  auto by_hand = [&](auto meas, const auto& z, const auto& R) {
    using Meas = decltype(meas);
    const typename M::State x = f.state();
    const typename M::StateCov P = f.covariance();
    const auto H = Meas::H();
    const Eigen::Matrix<double, M::kStateDim, Meas::kDim> C = P * H.transpose();
    const typename Meas::Cov S = H * C + R;
    const Eigen::Matrix<double, M::kStateDim, Meas::kDim> K = S.llt().solve(C.transpose()).transpose();
    const typename M::State xp = M::add(x, K * Meas::residual(z, Meas::h(x)));
    const typename M::StateCov Pp = P - K * S * K.transpose();
    const int pending = f.pending_predicts();
    ASSERT_GT(pending, 0);
    ASSERT_EQ(f.template update<Meas>(z, R).status, FilterStatus::ok);
    ASSERT_EQ(f.pending_predicts(), pending);  // carried: nothing factored
    worst_x = std::max(worst_x, rel_diff(f.state(), xp));
    worst_p = std::max(worst_p, rel_diff(f.covariance(), Pp));
    ++carried;
  };
  bool last_carried = false;
  for (const Step& s : chain(7, 1400)) {
    ASSERT_EQ(f.predict(s.dt, s.u, M::process_noise(s.dt, noise())), FilterStatus::ok);
    if ((s.update == 1 || s.update == 3) && f.pending_predicts() > 0) {
      after_carried += last_carried ? 1 : 0;
      if (s.update == 1) {
        using Meas = CompassYaw<double, M>;
        by_hand(Meas{}, typename Meas::Vector(wrap_pi(f.state()[M::THETA] + 0.02 * s.noise_z)), typename Meas::Cov(4e-4));
      } else {
        using Meas = GpsVelocityEnu<double, M>;
        by_hand(Meas{}, typename Meas::Vector(f.state().template segment<2>(2) + Eigen::Vector2d(0.1 * s.noise_z, 0.05)),
                typename Meas::Cov(Meas::Cov::Identity() * 0.01));
      }
      last_carried = true;
    } else {
      apply_update<M>(f, s);
      if (s.update != 0 || f.pending_predicts() == 0) last_carried = false;
    }
  }
  EXPECT_LT(worst_x, 1e-12);
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_GT(carried, 150);
  EXPECT_GT(after_carried, 20);  // carried updates on points that an earlier one had spread
  std::printf("  %d carried updates (%d after another): worst relative difference, state %.2e, covariance %.2e\n",
              carried, after_carried, worst_x, worst_p);
}

// usv_sigma_pairs (one sin/cos per pair) is f per point, also across the +-pi cut and without IMU.
TYPED_TEST_P(PerfEquivalence, SigmaPairsEqualFPerPoint) {
  using M = TypeParam;
  constexpr int N = M::kStateDim;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    typename M::State x = start_state<M>();
    x[M::THETA] = trial % 2 ? 3.1 + 0.04 * uni(rng) : 0.5 * uni(rng);  // near +-pi on odd trials
    Eigen::Matrix<double, N, 2 * N + 1> Y, Yref;
    Y.col(0) = x;
    for (int k = 0; k < N; ++k) {
      typename M::State d = M::State::Random() * 0.3;
      d[M::THETA] = 0.4 * uni(rng);
      Y.col(1 + k) = M::add(x, d);
      Y.col(1 + N + k) = M::add(x, -d);
    }
    ImuInput<double> u{uni(rng), uni(rng), uni(rng)};
    if (trial % 7 == 0) u = ImuInput<double>{0, 0, 0, false};
    u.gps_error_decay = 0.99;
    for (int i = 0; i < 2 * N + 1; ++i) Yref.col(i) = M::f(typename M::State(Y.col(i)), u, 0.05);
    M::template f_sigma_set<N>(Y, u, 0.05);
    for (int i = 0; i < 2 * N + 1; ++i)
      EXPECT_LT(M::residual(typename M::State(Y.col(i)), typename M::State(Yref.col(i))).cwiseAbs().maxCoeff(), 1e-13)
          << "trial " << trial << " point " << i;
  }
}
REGISTER_TYPED_TEST_SUITE_P(PerfEquivalence, PredictAndUpdateChainsEqualTheTextbookFilter, CarriedUpdateIsTheUpdateOfTheFormedCovariance, SigmaPairsEqualFPerPoint);

}  // namespace
