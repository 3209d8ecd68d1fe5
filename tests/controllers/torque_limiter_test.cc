#include "systems/controllers/torque_limiter.h"

#include <cmath>

#include <gtest/gtest.h>

namespace palpate {
namespace {

TEST(TorqueLimiter, SaturatesAtContinuousTorquesAndReports) {
  TorqueLimiter limiter;
  EXPECT_DOUBLE_EQ(limiter.limits()[1], 84.2);
  EXPECT_DOUBLE_EQ(limiter.limits()[6], 1.36);
  auto ctx = limiter.CreateDefaultContext();
  Eigen::VectorXd p(7), f(7);
  p << 60, 80, -49, 0, 7, -7, NAN;
  f << 2, 5, -2, 1, 0, 0, 0;
  ctx->FixInputPort(limiter.input("tau_p").index, p);
  ctx->FixInputPort(limiter.input("tau_f").index, f);
  const Eigen::VectorXd y = ctx->EvalVectorOutput(limiter.output("torque").index);
  const Eigen::VectorXd s = ctx->EvalVectorOutput(limiter.output("saturated").index);
  Eigen::VectorXd y_expected(7), s_expected(7);
  y_expected << 62, 84.2, -50.1, 1, 6.9, -6.9, 0;
  s_expected << 0, 1, -1, 0, 1, -1, 1;
  EXPECT_NEAR((y - y_expected).norm(), 0, 1e-12) << y.transpose();
  EXPECT_EQ(s, s_expected);
  EXPECT_THROW(TorqueLimiter(Vector7d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
