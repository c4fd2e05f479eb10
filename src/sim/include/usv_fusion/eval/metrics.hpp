#pragma once
// Error statistics for simulation runs: RMSE, mean and spread over seeds, RMSE over time across seeds.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace usv_fusion::eval {

/// Root mean square of errors added one squared error at a time.
struct Rmse {
  double sum_sq = 0.0;
  std::size_t n = 0;
  void add_sq(double e2) {
    sum_sq += e2;
    ++n;
  }
  double value() const { return n ? std::sqrt(sum_sq / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN(); }
};

/// Mean, sample standard deviation, min and max of values (one per seed).
struct Spread {
  std::vector<double> values;
  void add(double v) { values.push_back(v); }
  std::size_t n() const { return values.size(); }
  double mean() const {
    double s = 0.0;
    for (double v : values) s += v;
    return values.empty() ? std::numeric_limits<double>::quiet_NaN() : s / static_cast<double>(values.size());
  }
  double stddev() const {
    if (values.size() < 2) return 0.0;
    const double m = mean();
    double s = 0.0;
    for (double v : values) s += (v - m) * (v - m);
    return std::sqrt(s / static_cast<double>(values.size() - 1));
  }
  double min() const { return values.empty() ? 0.0 : *std::min_element(values.begin(), values.end()); }
  double max() const { return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end()); }
};

/// RMSE at each time bin across runs (the paper's Figs. 9 and 13, over Monte Carlo seeds).
class RmseOverTime {
 public:
  explicit RmseOverTime(double bin_s = 1.0) : bin_(bin_s) {}
  void add_sq(double t, double e2) {
    if (!(t >= 0.0) || !std::isfinite(e2)) return;
    const auto k = static_cast<std::size_t>(std::floor(t / bin_ + 1e-9));
    if (k >= bins_.size()) bins_.resize(k + 1);
    bins_[k].add_sq(e2);
  }
  double bin() const { return bin_; }
  std::size_t size() const { return bins_.size(); }
  double time(std::size_t k) const { return static_cast<double>(k) * bin_; }
  const Rmse& at(std::size_t k) const { return bins_[k]; }
  /// Adds another run's bins (same bin width) to these.
  void merge(const RmseOverTime& o) {
    if (o.bins_.size() > bins_.size()) bins_.resize(o.bins_.size());
    for (std::size_t k = 0; k < o.bins_.size(); ++k) {
      bins_[k].sum_sq += o.bins_[k].sum_sq;
      bins_[k].n += o.bins_[k].n;
    }
  }

 private:
  double bin_;
  std::vector<Rmse> bins_;
};

}  // namespace usv_fusion::eval
