#include "systems/common/text_parse.h"

#include <functional>

#include <gtest/gtest.h>

namespace palpate {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParseError& e) { return e.what(); }
  return "";
}

TEST(TextParseTest, DoublesMustBeWholeAndFinite) {
  EXPECT_DOUBLE_EQ(ParseDouble("2.5", "x"), 2.5);
  EXPECT_DOUBLE_EQ(ParseDouble("-1e-3", "x"), -1e-3);
  EXPECT_DOUBLE_EQ(ParseDouble("7", "x"), 7.0);
  for (const char* bad : {"", "20abc", "1.5 ", " 1.5", "0x10", "inf", "nan", "-inf", "1e400", "+", "1,5"}) {
    EXPECT_THROW(ParseDouble(bad, "--rtol"), ParseError) << bad;
  }
  const std::string m = MessageOf([] { ParseDouble("20abc", "--object sphere radius"); });
  EXPECT_NE(m.find("--object sphere radius"), std::string::npos) << m;
  EXPECT_NE(m.find("'20abc'"), std::string::npos) << m;
}

TEST(TextParseTest, RangesAreCheckedAndDescribed) {
  EXPECT_THROW(ParseDouble("0", "--target-force", ValueRange::Positive()), ParseError);
  EXPECT_THROW(ParseDouble("-5", "--target-force", ValueRange::Positive()), ParseError);
  EXPECT_DOUBLE_EQ(ParseDouble("0", "x", ValueRange::NonNegative()), 0.0);
  EXPECT_THROW(ParseDouble("1.5", "x", ValueRange::Closed(0, 1)), ParseError);
  const std::string m = MessageOf([] { ParseDouble("-5", "--target-force", ValueRange::Positive()); });
  EXPECT_NE(m.find("> 0"), std::string::npos) << m;
  EXPECT_EQ(ValueRange::OpenClosed(0, 40).Describe(), "in (0, 40]");
  EXPECT_THROW(CheckValue(std::numeric_limits<double>::quiet_NaN(), "hold_s"), ParseError);
  EXPECT_THROW(CheckValue(1e300, "hold_s", ValueRange::OpenClosed(0, 1e4)), ParseError);
  EXPECT_DOUBLE_EQ(CheckValue(2.0, "hold_s", ValueRange::Positive()), 2.0);
}

TEST(TextParseTest, IntegersRefuseFractionsSignsAndOverflow) {
  EXPECT_EQ(ParseInteger("-3", "--jobs"), -3);
  EXPECT_THROW(ParseInteger("-3", "--jobs", 1, 64), ParseError);
  EXPECT_THROW(ParseInteger("2.0", "--jobs"), ParseError);
  EXPECT_THROW(ParseInteger("99999999999999999999", "--seed"), ParseError);
  EXPECT_EQ(ParseUnsigned("18446744073709551615", "--seed"), 18446744073709551615ull);
  EXPECT_THROW(ParseUnsigned("-5", "--seed"), ParseError);
  EXPECT_THROW(ParseUnsigned("99999999999999999999", "--seed"), ParseError);
}

TEST(TextParseTest, ListsHaveTheirCountAndNameTheBadPart) {
  const auto v = ParseDoubleList("10,-5", ',', 2, "--tilt-deg");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_DOUBLE_EQ(v[1], -5.0);
  EXPECT_THROW(ParseDoubleList("10", ',', 2, "--tilt-deg"), ParseError);
  EXPECT_THROW(ParseDoubleList("10,-5,3", ',', 2, "--tilt-deg"), ParseError);
  const std::string m = MessageOf([] { ParseDoubleList("10,x", ',', 2, "--tilt-deg"); });
  EXPECT_NE(m.find("value 2"), std::string::npos) << m;
}

TEST(TextParseTest, ChoicesAndPathComponents) {
  const std::vector<std::string> allowed{"cvode-bdf", "arkode-erk"};
  EXPECT_EQ(ParseChoice("arkode-erk", "--integrator", allowed), "arkode-erk");
  const std::string m = MessageOf([&] { ParseChoice("rk45", "--integrator", allowed); });
  EXPECT_NE(m.find("cvode-bdf, arkode-erk"), std::string::npos) << m;
  EXPECT_TRUE(IsSafePathComponent("sphere:20"));
  EXPECT_TRUE(IsSafePathComponent("polyurethane_30a"));
  for (const char* bad : {"", ".", "..", "a/b", "x';touch", "$(id)", "a b", "a\\b", "a\nb"}) {
    EXPECT_FALSE(IsSafePathComponent(bad)) << bad;
  }
}

}  // namespace
}  // namespace palpate
