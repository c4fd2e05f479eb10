// Proof that the fast UKF is an exact refactor of the textbook algorithm. ref::TextbookUkf is the
// UKF of eqs. 6-24 as written: sigma points drawn from a factorised P at every predict and update,
// P formed after every step and checked by Eigen's LLT (with the marginalised predict of a linear
// tail). Against it, Ukf at covariance_interval 1 over long random predict/update chains on all
// three models, to ~1e-12 relative; the fixed-size Cholesky's verdicts (ok / not PD / non-finite)
// against the textbook check for NaN/inf anywhere; the pair-wise sigma propagation against f per
// point (headings at +-pi, no IMU); and the covariance interval N > 1: reading P changes nothing, a
// linear model gives the N single predicts exactly, a fault returns to the last factorisation, and
// an update carried between factorisations is the update of the formed covariance.
#include "filter/perf_equivalence_suite.hpp"

namespace {
using PaperAndBias = ::testing::Types<Paper, Bias>;
INSTANTIATE_TYPED_TEST_SUITE_P(Models, PerfEquivalence, PaperAndBias);
}  // namespace

TEST(PerfEquivalenceCheck, SmallAngleCosSinIsStd) {
  double worst = 0;
  for (int i = -100000; i <= 100000; ++i) {
    const double a = 0.5 * i / 100000.0;
    double c, s;
    small_angle_cos_sin(a, c, s);
    worst = std::max({worst, std::abs(c - std::cos(a)), std::abs(s - std::sin(a))});
  }
  EXPECT_LT(worst, 4e-16);
  double c, s;
  small_angle_cos_sin(2.0, c, s);  // outside: std
  EXPECT_EQ(c, std::cos(2.0));
  EXPECT_EQ(s, std::sin(2.0));
  small_angle_cos_sin(std::nan(""), c, s);
  EXPECT_TRUE(std::isnan(c) && std::isnan(s));
}

// The fixed-size Cholesky gives Eigen's factor and the textbook check's verdicts: NaN or inf anywhere in
// P (either triangle, the diagonal), x non-finite, not PD, on the edge.
TEST(PerfEquivalenceCheck, CholeskyVerdictsEqualTheOldCheck) {
  using Mat = Eigen::Matrix<double, 10, 10>;
  using Vec = Eigen::Matrix<double, 10, 1>;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> idx(0, 9);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(), 1e308};
  int counts[5] = {0, 0, 0, 0, 0};
  for (int trial = 0; trial < 4000; ++trial) {
    const Mat A = Mat::Random();
    Mat P = A * A.transpose() + Mat::Identity() * (trial % 3 == 0 ? 1e-9 : 0.1);
    Vec x = Vec::Random();
    switch (trial % 8) {
      case 1: P(idx(rng), idx(rng)) = bad[trial % 4]; break;
      case 2: P(idx(rng), idx(rng)) = bad[(trial / 8) % 4]; break;
      case 3: { const int i = idx(rng); P(i, i) = bad[(trial / 8) % 4]; break; }
      case 4: x[idx(rng)] = bad[(trial / 8) % 3]; break;
      case 5: P(idx(rng), idx(rng)) -= 50.0; break;  // usually not PD
      case 6: { const int i = idx(rng); P.row(i).setZero(); P.col(i).setZero(); break; }  // singular
      default: break;
    }
    Mat P_old = P, P_new = P, L_old = Mat::Zero(), L_new = Mat::Zero();
    const FilterStatus s_old = ref::textbook_check_state(x, P_old, L_old);
    const FilterStatus s_new = detail::check_state(x, P_new, L_new);
    ASSERT_EQ(s_new, s_old) << "trial " << trial;
    ++counts[static_cast<int>(s_new)];
    if (s_new == FilterStatus::ok) {  // the same factor to the conditioning's precision, as exact
      const double cond_tol = trial % 3 == 0 ? 1e-8 : 1e-12;  // a 1e-9 ridge: condition ~1e10
      EXPECT_LT((L_new - L_old).cwiseAbs().maxCoeff() / L_old.cwiseAbs().maxCoeff(), cond_tol) << "trial " << trial;
      EXPECT_LT((L_new * L_new.transpose() - P_new).cwiseAbs().maxCoeff() / P_new.cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_TRUE((L_new.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().array() == 0).all());
    }
  }
  EXPECT_GT(counts[static_cast<int>(FilterStatus::ok)], 500);  // all three verdicts were exercised
  EXPECT_GT(counts[static_cast<int>(FilterStatus::fault_not_pd)], 200);
  EXPECT_GT(counts[static_cast<int>(FilterStatus::fault_non_finite)], 500);
}

// Covariance interval N > 1 (a structural change, not a refactor): its properties.
TEST(PerfEquivalenceInterval, ReadingTheCovarianceChangesNothing) {
  UkfParams<double> p;
  p.covariance_interval = 5;
  Ukf<Gm> a(p), b(p);
  ASSERT_EQ(a.reset(start_state<Gm>(), start_cov<Gm>()), FilterStatus::ok);
  ASSERT_EQ(b.reset(start_state<Gm>(), start_cov<Gm>()), FilterStatus::ok);
  int max_pending = 0;
  for (const Step& s : chain(5, 1000)) {
    const auto Q = Gm::process_noise(s.dt, noise());
    ASSERT_EQ(a.predict(s.dt, s.u, Q), FilterStatus::ok);
    ASSERT_EQ(b.predict(s.dt, s.u, Q), FilterStatus::ok);
    max_pending = std::max(max_pending, a.pending_predicts());
    const Gm::StateCov P = b.covariance();  // b is read every step, a never between updates
    ASSERT_EQ((P - P.transpose()).cwiseAbs().maxCoeff(), 0.0);
    ASSERT_GT(P.ldlt().vectorD().minCoeff(), 0.0);
    // The output's block, formed alone, is covariance()'s block exactly (pending or not).
    ASSERT_EQ(b.covariance_block<5>(), (P.topLeftCorner<5, 5>().eval()));
    ASSERT_EQ(b.covariance_block<Gm::kStateDim - Gm::kLinearTail>(),
              (P.topLeftCorner<Gm::kStateDim - Gm::kLinearTail, Gm::kStateDim - Gm::kLinearTail>().eval()));
    if (s.update == 2) {  // position updates only: up to 4 predicts stay pending
      apply_update<Gm>(a, s);
      apply_update<Gm>(b, s);
    }
  }
  EXPECT_EQ(max_pending, 4);
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(a.covariance(), b.covariance());
}

TEST(PerfEquivalenceInterval, IntervalOneIsTheDefaultExactly) {
  UkfParams<double> p;
  p.covariance_interval = 1;
  Ukf<Gm> a(p), b;
  ASSERT_EQ(a.reset(start_state<Gm>(), start_cov<Gm>()), FilterStatus::ok);
  ASSERT_EQ(b.reset(start_state<Gm>(), start_cov<Gm>()), FilterStatus::ok);
  for (const Step& s : chain(6, 300)) {
    const auto Q = Gm::process_noise(s.dt, noise());
    ASSERT_EQ(a.predict(s.dt, s.u, Q), FilterStatus::ok);
    ASSERT_EQ(b.predict(s.dt, s.u, Q), FilterStatus::ok);
    ASSERT_EQ(a.pending_predicts(), 0);
  }
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(a.covariance(), b.covariance());
}

// A linear model (the paper's, without acceleration input: p += v dt, theta += w dt): carrying the
// sigma points and the noise over N predicts is the N single predicts exactly (to rounding).
TEST(PerfEquivalenceInterval, LinearModelGivesTheSinglePredictsExactly) {
  UkfParams<double> p;
  p.covariance_interval = 7;
  Ukf<Paper> lazy(p), single;
  ASSERT_EQ(lazy.reset(start_state<Paper>(), start_cov<Paper>()), FilterStatus::ok);
  ASSERT_EQ(single.reset(start_state<Paper>(), start_cov<Paper>()), FilterStatus::ok);
  const ImuInput<double> u{0.0, 0.0, 0.3};
  for (int k = 0; k < 700; ++k) {
    const double dt = k % 10 == 3 ? 0.1 : 0.02;
    const auto Q = Paper::process_noise(dt, 0.05, 1e-4);
    ASSERT_EQ(lazy.predict(dt, u, Q), FilterStatus::ok);
    ASSERT_EQ(single.predict(dt, u, Q), FilterStatus::ok);
    ASSERT_LT(rel_diff(lazy.state(), single.state()), 1e-12);
    ASSERT_LT(rel_diff(lazy.covariance(), single.covariance()), 1e-11) << "step " << k;
  }
}

// A fault in a carried predict returns the filter to the last factorisation, and it works on after.
TEST(PerfEquivalenceInterval, FaultReturnsToTheLastFactorisation) {
  UkfParams<double> p;
  p.covariance_interval = 5;
  Ukf<Gm> f(p);
  ASSERT_EQ(f.reset(start_state<Gm>(), start_cov<Gm>()), FilterStatus::ok);
  const ImuInput<double> u{0.2, 0.1, 0.05};
  const auto Q = Gm::process_noise(0.02, noise());
  ASSERT_EQ(f.predict(0.02, u, Q), FilterStatus::ok);
  ASSERT_EQ(f.predict(0.02, u, Q), FilterStatus::ok);
  ASSERT_EQ(f.pending_predicts(), 2);
  ImuInput<double> huge{1e300, 1e300, 0.0};  // finite input, the propagated points overflow
  EXPECT_NE(f.predict(1e10, huge, Q), FilterStatus::ok);
  EXPECT_EQ(f.pending_predicts(), 0);
  EXPECT_EQ(f.state(), start_state<Gm>());
  EXPECT_EQ(f.predict(0.02, u, Q), FilterStatus::ok);
}
