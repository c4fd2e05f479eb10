// The paper's USV model (eqs. 1-4 discretised) and the measurement models (eq. 5 + velocity).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace {
using namespace usv_fusion;
using Model = UsvModel<double>;
using State = Model::State;

// Straight line, constant body acceleration, w = 0: the discretisation is exact.
TEST(UsvModel, ExactForConstantAccelerationWithoutTurn) {
  State x;
  x << 3, -2, 1.0, 0.5, 0.7;
  const Model::Input u{0.4, -0.1, 0.0};
  const double c = std::cos(0.7), s = std::sin(0.7);
  const double anx = c * 0.4 + s * 0.1, any = s * 0.4 - c * 0.1;  // eq. 1
  State y = x;
  for (int k = 0; k < 500; ++k) y = Model::f(y, u, 0.02);
  const double T = 10.0;
  EXPECT_NEAR(y[0], 3 + 1.0 * T + 0.5 * anx * T * T, 1e-9);
  EXPECT_NEAR(y[1], -2 + 0.5 * T + 0.5 * any * T * T, 1e-9);
  EXPECT_NEAR(y[2], 1.0 + anx * T, 1e-11);
  EXPECT_NEAR(y[3], 0.5 + any * T, 1e-11);
  EXPECT_DOUBLE_EQ(y[4], 0.7);
}

// Coordinated turn (centripetal ay = w V): a circle of radius V / w; second-order convergence.
double circle_error(double dt) {
  const double V = 3.0, w = 0.2, T = 2 * M_PI / w;  // one full circle
  State x;
  x << 0, 0, V * std::cos(0.3), V * std::sin(0.3), 0.3;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < n; ++k) x = Model::f(x, Model::Input{0.0, w * V, w}, T / n);
  return std::hypot(x[0], x[1]);  // back at the start
}
TEST(UsvModel, CoordinatedTurnIsSecondOrder) {
  const double e1 = circle_error(0.1), e2 = circle_error(0.05);
  EXPECT_LT(e1, 0.02);                  // 94 m circumference, 10 Hz
  EXPECT_NEAR(e1 / e2, 4.0, 0.5);       // halving dt quarters the error
  EXPECT_LT(circle_error(0.02), 1e-3);  // 50 Hz IMU
}

TEST(UsvModel, HeadingWrapsAndRotationFollowsEq1) {
  State x;
  x << 0, 0, 0, 0, M_PI - 0.01;
  const State y = Model::f(x, Model::Input{1.0, 0.0, 1.0}, 0.02);  // heading crosses +180
  EXPECT_NEAR(y[4], -M_PI + 0.01, 1e-12);
  EXPECT_NEAR(y[2], std::cos(M_PI) * 0.02, 1e-5);  // forward accel points West (mid heading ~pi)
  State e;
  e << 0, 0, 0, 0, M_PI / 2;  // facing North: body x -> +y, body y (left) -> -x
  const State z = Model::f(e, Model::Input{1.0, 2.0, 0.0}, 1.0);
  EXPECT_NEAR(z[2], -2.0, 1e-12);
  EXPECT_NEAR(z[3], 1.0, 1e-12);
}

TEST(UsvModel, JacobianMatchesFiniteDifferences) {
  State x;
  x << 5, 6, 1.2, -0.4, 2.9;
  const Model::Input u{0.3, -0.2, 0.4};
  const double dt = 0.1, h = 1e-6;
  const auto F = Model::jacobian(x, u, dt);
  for (int j = 0; j < 5; ++j) {
    State dx = State::Zero();
    dx[j] = h;
    const State col = Model::residual(Model::f(Model::add(x, dx), u, dt), Model::f(Model::add(x, -dx), u, dt)) / (2 * h);
    EXPECT_LT((F.col(j) - col).cwiseAbs().maxCoeff(), 1e-8) << "column " << j;
  }
}

TEST(UsvModel, ProcessNoiseIsTheWhiteAccelerationModel) {
  const auto Q = Model::process_noise(0.5, 0.2, 0.01);
  EXPECT_DOUBLE_EQ(Q(0, 0), 0.2 * 0.125 / 3);
  EXPECT_DOUBLE_EQ(Q(0, 2), 0.2 * 0.25 / 2);
  EXPECT_DOUBLE_EQ(Q(2, 0), Q(0, 2));
  EXPECT_DOUBLE_EQ(Q(3, 3), 0.1);
  EXPECT_DOUBLE_EQ(Q(4, 4), 0.005);
  EXPECT_EQ(Q(0, 1), 0.0);
  EXPECT_EQ(Q(0, 4), 0.0);
  Eigen::LLT<Model::StateCov> llt(Q);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(UsvModel, AddAndResidualWrapTheHeading) {
  State a, b;
  a << 1, 2, 3, 4, 3.1;
  b << 0, 0, 0, 0, -3.1;
  const State d = Model::residual(a, b);
  EXPECT_NEAR(d[4], 6.2 - 2 * M_PI, 1e-12);
  EXPECT_NEAR(Model::add(b, d)[4], 3.1, 1e-12);
  EXPECT_DOUBLE_EQ(d[0], 1.0);
}

template <class Meas> void expect_jacobian_is_H_and_fd(const State& x) {
  EXPECT_TRUE(Meas::kLinear);
  const auto H = Meas::H();
  EXPECT_TRUE((Meas::jacobian(x).array() == H.array()).all());
  for (int j = 0; j < 5; ++j) {
    State dx = State::Zero();
    dx[j] = 1e-6;
    const typename Meas::Vector col = Meas::residual(Meas::h(Model::add(x, dx)), Meas::h(Model::add(x, -dx))) / 2e-6;
    EXPECT_LT((H.col(j) - col).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Measurements, HAndJacobians) {
  State x;
  x << 10, -20, 1.5, -0.5, M_PI - 1e-7;  // right at the wrap
  EXPECT_EQ(GpsPosition<double>::h(x), Eigen::Vector2d(10, -20));
  EXPECT_EQ(GpsVelocityEnu<double>::h(x), Eigen::Vector2d(1.5, -0.5));
  EXPECT_EQ(CompassYaw<double>::h(x)[0], x[4]);
  EXPECT_EQ(GpsPositionYaw<double>::h(x), Eigen::Vector3d(10, -20, x[4]));
  expect_jacobian_is_H_and_fd<GpsPosition<double>>(x);
  expect_jacobian_is_H_and_fd<CompassYaw<double>>(x);
  expect_jacobian_is_H_and_fd<GpsPositionYaw<double>>(x);
  expect_jacobian_is_H_and_fd<GpsVelocityEnu<double>>(x);
  // eq. 5 is H x
  EXPECT_LT((GpsPositionYaw<double>::H() * x - GpsPositionYaw<double>::h(x)).norm(), 1e-15);
}

TEST(Measurements, AngleResidualsWrap) {
  using C = CompassYaw<float>;
  EXPECT_NEAR(C::residual(C::Vector::Constant(-3.1f), C::Vector::Constant(3.1f))[0], 2 * float(M_PI) - 6.2f, 1e-5f);
  EXPECT_NEAR(C::add(C::Vector::Constant(3.1f), C::Vector::Constant(0.1f))[0], 3.2f - 2 * float(M_PI), 1e-5f);
  using G = GpsPositionYaw<double>;
  const G::Vector r = G::residual(G::Vector(1, 2, -3.1), G::Vector(0, 0, 3.1));
  EXPECT_DOUBLE_EQ(r[0], 1.0);
  EXPECT_NEAR(r[2], 2 * M_PI - 6.2, 1e-12);
  // GPS residuals are plain differences, even for large values
  EXPECT_EQ(GpsPosition<double>::residual(Eigen::Vector2d(10, 7), Eigen::Vector2d(3, 9)), Eigen::Vector2d(7, -2));
}

}  // namespace
