#pragma once
// LineFit: a running least-squares line of y on x, allocation-free (press_features.cc's slopes, diagrams/press.cc's
// indentation at 5 N).

#include <cmath>
#include <limits>

namespace palpate {

struct LineFit {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  /// Adds a point; non-finite points are ignored.
  void Add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  /// The slope; NaN below 3 points or without spread in x.
  double Slope() const {
    if (n < 3) return std::numeric_limits<double>::quiet_NaN();
    const double var = sxx - sx * sx / n;
    if (!(var > 1e-300)) return std::numeric_limits<double>::quiet_NaN();
    return (sxy - sx * sy / n) / var;
  }
  /// The line's value at x; NaN where Slope() is.
  double At(double x) const {
    const double b = Slope();
    return std::isfinite(b) ? (sy + b * (x * n - sx)) / n : b;
  }
};

}  // namespace palpate
