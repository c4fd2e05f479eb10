#pragma once
// GatedChannel<Meas>: one measurement stream's gate, its run of rejections and its reset.
//   - Every update is gated by its NIS against the chi-square quantile of Meas::kDim at
//     gate.probability (docs/design.md, Reliability rules).
//   - After gate.max_consecutive_rejections rejections in a row the filter, not the sensor, is
//     taken to be wrong, and the measured states are reset to the measurement -- but only when
//     the rejected measurements agree with each other: each within rate_bound * dt + 3 sigma of
//     the one before (rate_bound: what the quantity can change per second on a surface vessel).
//     A run of crafted or wild values that disagree is refused (counted), never followed.
#include <cmath>
#include <cstdint>

#include "usv_fusion/core/chi_square.hpp"
#include "usv_fusion/filter/status.hpp"

namespace usv_fusion {

/// used; gated (rejected); refused (gated, and a reset was due but the run disagreed); reset; fault.
/// Sets the components Meas measures to z with covariance R, decorrelated from the rest.
template <class Meas, class Filter>
bool reset_measured_states(Filter& f, const typename Meas::Vector& z, const typename Meas::Cov& R) {
  auto x = f.state();
  auto P = f.covariance();
  const typename Meas::Vector zx = Meas::add(z, Meas::Vector::Zero());  // angles wrapped
  for (int a = 0; a < Meas::kDim; ++a) {
    const int k = Meas::kIndex[a];
    x[k] = zx[a];
    P.row(k).setZero();
    P.col(k).setZero();
  }
  for (int a = 0; a < Meas::kDim; ++a)
    for (int b = 0; b < Meas::kDim; ++b) P(Meas::kIndex[a], Meas::kIndex[b]) = R(a, b);
  return f.reset(x, P) == FilterStatus::ok;
}

enum class ChannelResult : std::uint8_t { used, gated, refused, reset, fault };

template <class Meas> class GatedChannel {
 public:
  using Vector = typename Meas::Vector;
  using Cov = typename Meas::Cov;

  /// rate_bound: largest plausible change of each component per second.
  GatedChannel(double probability, int max_rejections, double rate_bound)
      : gate_(chi_square_quantile(probability, Meas::kDim)), max_rejections_(max_rejections), rate_(rate_bound) {}

  /// Gated update of f with z (covariance R) taken at time t.
  template <class Filter> ChannelResult update(Filter& f, double t, const Vector& z, const Cov& R) {
    const auto r = f.template update<Meas>(z, R, gate_);
    if (r.status == FilterStatus::ok) {
      rejected_ = agreeing_ = 0;
      return ChannelResult::used;
    }
    if (r.status != FilterStatus::rejected) return ChannelResult::fault;
    agreeing_ = (rejected_ > 0 && agrees(t, z, R)) ? agreeing_ + 1 : 1;
    ++rejected_;
    last_ = Rejected{t, z, R.diagonal()};
    if (rejected_ < max_rejections_) return ChannelResult::gated;
    if (agreeing_ < max_rejections_) return ChannelResult::refused;
    rejected_ = agreeing_ = 0;
    return reset_measured_states<Meas>(f, z, R) ? ChannelResult::reset : ChannelResult::fault;
  }

  void clear() { rejected_ = agreeing_ = 0; }
  double gate() const { return gate_; }

 private:
  struct Rejected {
    double t;
    Vector z, var;
  };

  bool agrees(double t, const Vector& z, const Cov& R) const {
    const Vector d = Meas::residual(z, last_.z);
    const double dt = std::abs(t - last_.t);
    for (int i = 0; i < Meas::kDim; ++i)
      if (!(std::abs(d[i]) <= rate_ * dt + 3.0 * std::sqrt(last_.var[i] + R(i, i)))) return false;
    return true;
  }

  double gate_;
  int max_rejections_;
  double rate_;
  int rejected_ = 0, agreeing_ = 0;
  Rejected last_{0.0, Vector::Zero(), Vector::Zero()};
};

}  // namespace usv_fusion
