#pragma once

#include <algorithm>
#include <cmath>

namespace sar_slam {
namespace core {

/// The sum of max(log f, floor) over a sequence of values 0 <= f <= 1 (the endpoint field's range,
/// so that no product can overflow either), with one log per run of values
/// instead of one per value: the log of the product of max(f, e^floor) over each run. A run is
/// short enough that its product stays far above the smallest normal double (e^-708), so the sum
/// equals the per-value one to rounding. The scan matcher's objective is such a sum over a scan's
/// endpoints, evaluated some forty times a particle a scan; the per-value log was a tenth of the
/// filter's time.
class FlooredLogSum {
 public:
  /// -700 <= floor < 0, so that e^floor is a normal double (the schema allows -50 to -0.01).
  explicit FlooredLogSum(double floor)
      : floor_value_(std::exp(floor)), run_(std::max(1, static_cast<int>(kLeastLog / -floor))) {}

  void Add(double f) {
    product_ *= f > floor_value_ ? f : floor_value_;
    if (++in_run_ == run_) {
      sum_ += std::log(product_);
      product_ = 1.0;
      in_run_ = 0;
    }
  }

  double Total() const { return sum_ + std::log(product_); }

 private:
  static constexpr double kLeastLog = 600.0;  ///< a run's product is at least e^-600

  double floor_value_;
  int run_;
  int in_run_ = 0;
  double product_ = 1.0;
  double sum_ = 0.0;
};

}  // namespace core
}  // namespace sar_slam
