#include "systems/perception/rank_correlation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace palpate {
namespace {

TEST(RankCorrelationTest, RanksWithTies) { EXPECT_EQ(Ranks({10, 30, 20, 20}), (std::vector<double>{1, 4, 2.5, 2.5})); }

TEST(RankCorrelationTest, KnownValues) {
  EXPECT_DOUBLE_EQ(SpearmanRho({1, 2, 3, 4}, {10, 100, 1000, 1e4}), 1.0);  // monotone, not linear
  EXPECT_DOUBLE_EQ(SpearmanRho({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // d = (0, 0, 1, -1, 0): rho = 1 - 6 * 2 / (5 * 24) = 0.9
  EXPECT_NEAR(SpearmanRho({1, 2, 3, 4, 5}, {1, 2, 4, 3, 5}), 0.9, 1e-12);
  // NaN pairs are left out.
  EXPECT_DOUBLE_EQ(SpearmanRho({1, NAN, 3, 4}, {1, 5, 3, 4}), 1.0);
  EXPECT_TRUE(std::isnan(SpearmanRho({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(SpearmanRho({1}, {1})));
  EXPECT_THROW(SpearmanRho({1, 2}, {1}), std::invalid_argument);
}

}  // namespace
}  // namespace palpate
