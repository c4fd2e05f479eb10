#pragma once
// Entry header of the filter layer: Ukf<Model> (paper eqs. 6-24). The layer lives in filter/:
//   filter/ukf.hpp           the unscented Kalman filter
//   filter/ekf.hpp           an EKF with the same API, for the paper's UKF-vs-EKF comparison
//   filter/sigma_points.hpp  Merwe scaled sigma points and the angle-aware mean
//   filter/status.hpp        FilterStatus, UpdateResult
//   filter/checks.hpp        symmetrise / Cholesky / finiteness checks shared by both filters
#include "usv_fusion/filter/ukf.hpp"
