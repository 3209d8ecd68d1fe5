// LineFit (systems/perception/line_fit.h): least squares of y on x from running sums; NaN for fewer than three
// points or no spread in x; non-finite points are skipped.
#include "systems/perception/line_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace palpate {
namespace {

TEST(LineFitTest, ExactLineAndNoisyLine) {
  LineFit exact;
  for (int i = 0; i < 10; ++i) exact.Add(i, 2.5 * i - 1.0);
  EXPECT_NEAR(exact.Slope(), 2.5, 1e-12);
  EXPECT_NEAR(exact.At(0.0), -1.0, 1e-12);
  EXPECT_NEAR(exact.At(4.0), 9.0, 1e-12);
  // y = x + e with e = +0.1, -0.1, +0.1, -0.1 at x = 0..3: slope = sum dx dy / sum dx^2 = 4.8 / 5, by hand.
  LineFit noisy;
  const double e[4] = {0.1, -0.1, 0.1, -0.1};
  for (int i = 0; i < 4; ++i) noisy.Add(i, i + e[i]);
  EXPECT_NEAR(noisy.Slope(), 0.96, 1e-12);
  EXPECT_NEAR(noisy.At(1.5), 1.5, 1e-12);  // the line passes through the means
}

TEST(LineFitTest, TooFewPointsOrNoSpreadIsNaN) {
  LineFit f;
  EXPECT_TRUE(std::isnan(f.Slope()));
  f.Add(0, 0);
  f.Add(1, 1);
  EXPECT_TRUE(std::isnan(f.Slope()));  // two points: no fit is claimed
  EXPECT_TRUE(std::isnan(f.At(0.5)));
  f.Add(2, 2);
  EXPECT_NEAR(f.Slope(), 1.0, 1e-12);
  LineFit vertical;
  for (int i = 0; i < 5; ++i) vertical.Add(3.0, i);
  EXPECT_TRUE(std::isnan(vertical.Slope()));
}

TEST(LineFitTest, NonFinitePointsAreSkipped) {
  LineFit f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  f.Add(nan, 1);
  f.Add(1, inf);
  for (int i = 0; i < 4; ++i) f.Add(i, -3.0 * i);
  EXPECT_EQ(f.n, 4);
  EXPECT_NEAR(f.Slope(), -3.0, 1e-12);
}

}  // namespace
}  // namespace palpate
