// Ukf<UsvModel<double>> replays scripts/make_ukf_reference.py's inputs and must equal
// FilterPy 2.0.0's x and P after every predict and update to 1e-9 (test/data/ukf_reference.json).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "usv_fusion/filter/ukf.hpp"
#include "usv_fusion/models/measurements.hpp"
#include "usv_fusion/models/usv_model.hpp"

namespace {
using namespace usv_fusion;
using Model = UsvModel<double>;
using Filter = Ukf<Model>;
using json = nlohmann::json;

json load_reference() {
  std::ifstream in(std::string(USV_FUSION_TEST_DATA_DIR) + "/ukf_reference.json");
  EXPECT_TRUE(in.good()) << "missing test/data/ukf_reference.json";
  return json::parse(in);
}

template <class Mat> Mat from_json(const json& a) {
  Mat m;
  EXPECT_EQ(a.size(), static_cast<size_t>(m.size()));
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = a.at(r * m.cols() + c).template get<double>();  // row-major
  return m;
}

enum class Path { dispatch, sigma };

template <class Meas> FilterStatus do_update(Filter& f, const json& step, Path path) {
  const auto z = from_json<typename Meas::Vector>(step["z"]);
  const auto R = from_json<typename Meas::Cov>(step["R"]);
  return path == Path::sigma ? f.update_sigma<Meas>(z, R).status : f.update<Meas>(z, R).status;
}

struct Errors {
  double x = 0, P = 0;
  int steps = 0, predicts = 0, updates = 0;
};

Errors replay(const json& c, Path path) {
  Filter f(UkfParams<double>{c["alpha"].get<double>(), c["beta"].get<double>(), c["kappa"].get<double>()});
  EXPECT_EQ(f.reset(from_json<Model::State>(c["x0"]), from_json<Model::StateCov>(c["P0"])), FilterStatus::ok);
  Errors e;
  for (const auto& s : c["steps"]) {
    FilterStatus st;
    const std::string op = s["op"];
    if (op == "predict") {
      const auto& u = s["u"];
      const double dt = s["dt"];
      const Model::Input in{u[0].get<double>(), u[1].get<double>(), u[2].get<double>()};
      st = f.predict(dt, in, Model::process_noise(dt, s["accel_psd"], s["yaw_rate_psd"]));
      ++e.predicts;
    } else {
      const std::string m = s["model"];
      if (m == "gps_position") st = do_update<GpsPosition<double>>(f, s, path);
      else if (m == "compass_yaw") st = do_update<CompassYaw<double>>(f, s, path);
      else if (m == "gps_position_yaw") st = do_update<GpsPositionYaw<double>>(f, s, path);
      else if (m == "gps_velocity") st = do_update<GpsVelocityEnu<double>>(f, s, path);
      else {
        ADD_FAILURE() << "unknown model " << m;
        return e;
      }
      ++e.updates;
    }
    EXPECT_EQ(st, FilterStatus::ok) << "step " << e.steps;
    const auto x_ref = from_json<Model::State>(s["x"]);
    const auto P_ref = from_json<Model::StateCov>(s["P"]);
    // heading compared as a wrapped difference (both sides are in (-pi, pi])
    Model::State dx = Model::residual(f.state(), x_ref);
    e.x = std::max(e.x, dx.cwiseAbs().maxCoeff());
    e.P = std::max(e.P, (f.covariance() - P_ref).cwiseAbs().maxCoeff());
    EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-9) << "x at step " << e.steps;
    EXPECT_LT((f.covariance() - P_ref).cwiseAbs().maxCoeff(), 1e-9) << "P at step " << e.steps;
    ++e.steps;
  }
  return e;
}

TEST(UkfVsFilterPy, ReferenceCoversTheBrief) {
  const json ref = load_reference();
  EXPECT_EQ(ref["filterpy"], "2.0.0");
  ASSERT_GE(ref["cases"].size(), 1u);
  for (const auto& c : ref["cases"]) {
    EXPECT_GE(c["steps"].size(), 200u);
    EXPECT_GE(c["heading_wraps"].get<int>(), 2);
    int models[4] = {0, 0, 0, 0};
    int same_time_updates = 0, run = 0;
    for (const auto& s : c["steps"]) {
      if (s["op"] == "predict") {
        run = 0;
        continue;
      }
      if (++run >= 2) ++same_time_updates;
      const std::string m = s["model"];
      models[m == "gps_position" ? 0 : m == "compass_yaw" ? 1 : m == "gps_position_yaw" ? 2 : 3]++;
    }
    for (int n : models) EXPECT_GT(n, 0);
    EXPECT_GT(same_time_updates, 5);
  }
}

TEST(UkfVsFilterPy, SigmaPointPathMatchesTo1e9) {
  const json ref = load_reference();
  for (const auto& c : ref["cases"]) {
    const Errors e = replay(c, Path::sigma);
    EXPECT_GE(e.steps, 200);
    std::printf("[%s] sigma-point path: %d steps (%d predict, %d update), max |dx| = %.3g, max |dP| = %.3g\n",
                c["name"].get<std::string>().c_str(), e.steps, e.predicts, e.updates, e.x, e.P);
  }
}

TEST(UkfVsFilterPy, DefaultPathWithLinearFastPathMatchesTo1e9) {
  const json ref = load_reference();
  for (const auto& c : ref["cases"]) {
    const Errors e = replay(c, Path::dispatch);
    EXPECT_GE(e.steps, 200);
    std::printf("[%s] update<> (linear fast path): max |dx| = %.3g, max |dP| = %.3g\n",
                c["name"].get<std::string>().c_str(), e.x, e.P);
  }
}

}  // namespace
