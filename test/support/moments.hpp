#pragma once
// Running sample mean and standard deviation, for the noise-statistics tests.
#include <cmath>

namespace usv_fusion::testing {

struct Moments {
  double n = 0, sum = 0, sum2 = 0;
  void add(double x) { n += 1; sum += x; sum2 += x * x; }
  double mean() const { return sum / n; }
  double std() const { return std::sqrt((sum2 - sum * sum / n) / (n - 1)); }
};

}  // namespace usv_fusion::testing
