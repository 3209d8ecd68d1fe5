// DiscreteStateSlot and AbstractStateSlot (systems/framework/state_slot.h): a slot applied to a vector gives its
// slice (one double, a fixed-size or a dynamic segment) to read and to write, and nothing outside it.
#include "systems/framework/state_slot.h"

#include <gtest/gtest.h>

#include <type_traits>

#include <Eigen/Core>

namespace palpate {
namespace {

TEST(StateSlotTest, SlicesReadTheirPartOfTheVector) {
  Eigen::VectorXd x(7);
  x << 0, 1, 2, 3, 4, 5, 6;
  const DiscreteStateSlot<1> scalar(2, 1);
  const DiscreteStateSlot<3> fixed(3, 3);
  const DiscreteStateSlot<> dynamic(5, 2);
  EXPECT_EQ(scalar(x), 2.0);
  EXPECT_EQ(Eigen::Vector3d(fixed(x)), Eigen::Vector3d(3, 4, 5));
  EXPECT_EQ(Eigen::Vector2d(dynamic(x)), Eigen::Vector2d(5, 6));
  EXPECT_EQ(fixed.offset(), 3);
  EXPECT_EQ(fixed.size(), 3);
  EXPECT_EQ(dynamic.size(), 2);
  // A fixed-size slot's slice has its size in the type; a dynamic one's at run time.
  EXPECT_EQ(decltype(fixed(x))::RowsAtCompileTime, 3);
  EXPECT_EQ(decltype(dynamic(x))::RowsAtCompileTime, Eigen::Dynamic);
}

TEST(StateSlotTest, SlicesWriteOnlyTheirPart) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  Eigen::Map<Eigen::VectorXd> next(x.data(), x.size());  // what an update's State::discrete() gives
  const DiscreteStateSlot<1> count(0, 1);
  const DiscreteStateSlot<2> pair(1, 2);
  const DiscreteStateSlot<> rest(3, 3);
  count(next) += 4;
  ++count(next);
  pair(next) << 7, 8;
  rest(next).setConstant(-1);
  Eigen::VectorXd expected(6);
  expected << 5, 7, 8, -1, -1, -1;
  EXPECT_EQ(x, expected);
  // A scalar slot gives a reference into the vector, not a copy.
  static_assert(std::is_same_v<decltype(count(next)), double&>);
  const Eigen::Map<const Eigen::VectorXd> read(x.data(), x.size());
  EXPECT_EQ(pair(read)[1], 8.0);
}

TEST(StateSlotTest, AbstractSlotCarriesItsIndexAndType) {
  struct Memo {
    int n = 0;
  };
  const AbstractStateSlot<Memo> none;
  EXPECT_EQ(none.index(), -1);  // not declared
  const AbstractStateSlot<Memo> slot(3);
  EXPECT_EQ(slot.index(), 3);
  EXPECT_EQ(static_cast<int>(slot), 3);
  static_assert(std::is_same_v<AbstractStateSlot<Memo>::ValueType, Memo>);
  const DiscreteStateSlot<2> undeclared;
  EXPECT_EQ(undeclared.offset(), -1);
  EXPECT_EQ(undeclared.size(), 0);
}

}  // namespace
}  // namespace palpate
