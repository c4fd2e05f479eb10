#pragma once
// Result types shared by Ukf<Model> and Ekf<Model>.
#include <Eigen/Core>
#include <cstdint>
#include <limits>

namespace usv_fusion {

/// Outcome of a predict or update. On anything but `ok` the filter's state is unchanged.
enum class FilterStatus : std::uint8_t {
  ok,
  rejected,          // update: NIS above the caller's gate
  fault_not_pd,      // a Cholesky factorisation (of P, of S, or of the new P) failed
  fault_non_finite,  // an input (z, R, Q, u, dt) or a result was NaN/inf
  bad_input,         // a finite but invalid input: dt < 0
};

inline const char* to_string(FilterStatus s) {
  switch (s) {
    case FilterStatus::ok: return "ok";
    case FilterStatus::rejected: return "rejected";
    case FilterStatus::fault_not_pd: return "fault_not_pd";
    case FilterStatus::fault_non_finite: return "fault_non_finite";
    case FilterStatus::bad_input: return "bad_input";
  }
  return "unknown";
}

/// What an update saw. nis = innovation' S^-1 innovation (eq. 20 S); it is +inf and
/// innovation/S are zero when the fault happened before they could be computed.
template <typename Scalar, int Dim> struct UpdateResult {
  FilterStatus status = FilterStatus::fault_non_finite;
  Scalar nis = std::numeric_limits<Scalar>::infinity();
  Eigen::Matrix<Scalar, Dim, 1> innovation = Eigen::Matrix<Scalar, Dim, 1>::Zero();
  Eigen::Matrix<Scalar, Dim, Dim> S = Eigen::Matrix<Scalar, Dim, Dim>::Zero();
  bool ok() const { return status == FilterStatus::ok; }
};

}  // namespace usv_fusion
