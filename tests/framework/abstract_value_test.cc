// AbstractValue and Value<T> (systems/framework/abstract_value.h): a type-erased value keeps its type, clones and
// assigns by value, and a read or assignment as another type throws naming both types.
#include "systems/framework/abstract_value.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace palpate {
namespace {

struct Probe {
  int id = 0;
  std::vector<double> samples;
};

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::logic_error& e) { return e.what(); }
  return "";
}

TEST(AbstractValueTest, HoldsItsTypeAndValue) {
  Value<Probe> v(Probe{7, {1.0, 2.0}});
  const AbstractValue& a = v;
  EXPECT_EQ(a.type(), std::type_index(typeid(Probe)));
  EXPECT_EQ(a.type_name(), "palpate::(anonymous namespace)::Probe");
  EXPECT_EQ(a.get<Probe>().id, 7);
  v.get_mutable<Probe>().samples.push_back(3.0);
  EXPECT_EQ(v.value().samples.size(), 3u);
  EXPECT_EQ(Value<int>().value(), 0);  // value-initialized
}

TEST(AbstractValueTest, CloneAndSetFromCopyTheValue) {
  Value<Probe> v(Probe{1, {0.5}});
  std::unique_ptr<AbstractValue> c = v.Clone();
  v.mutable_value().id = 2;  // the clone is a copy, not a view
  EXPECT_EQ(c->get<Probe>().id, 1);
  c->SetFrom(v);
  EXPECT_EQ(c->get<Probe>().id, 2);
  EXPECT_EQ(c->get<Probe>().samples, std::vector<double>{0.5});
}

TEST(AbstractValueTest, TheWrongTypeThrowsNamingBoth) {
  Value<double> d(1.5);
  Value<std::string> s("x");
  const std::string want = "abstract value type mismatch: expected int, got double";
  EXPECT_EQ(ErrorOf([&] { d.get<int>(); }), want);
  EXPECT_EQ(ErrorOf([&] { d.get_mutable<int>(); }), want);
  const std::string set = ErrorOf([&] { d.SetFrom(s); });
  EXPECT_NE(set.find("expected double, got std::"), std::string::npos) << set;
  EXPECT_EQ(d.value(), 1.5);  // unchanged
}

TEST(AbstractValueTest, TypeNamesAreDemangled) {
  EXPECT_EQ(TypeName<double>(), "double");
  EXPECT_EQ(TypeName<std::vector<int>>(), "std::vector<int, std::allocator<int> >");
  EXPECT_EQ(DemangledTypeName(typeid(Probe)), "palpate::(anonymous namespace)::Probe");
}

}  // namespace
}  // namespace palpate
