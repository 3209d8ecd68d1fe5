// ParseObjectSpec (diagrams/object_spec.h): each shape with its numbers, and the whole text refused (not a prefix
// read) when it is not one of them, naming the option, the text and the syntax.
#include "diagrams/object_spec.h"

#include <gtest/gtest.h>

#include <string>

#include "systems/common/text_parse.h"

namespace palpate {
namespace {

TEST(ObjectSpecTest, EachShapeWithItsNumbers) {
  ObjectSpec o = ParseObjectSpec("slab", "--object");
  EXPECT_EQ(o.shape, ObjectSpec::Shape::kSlab);
  o = ParseObjectSpec("sphere:20", "--object");
  EXPECT_EQ(o.shape, ObjectSpec::Shape::kSphere);
  EXPECT_EQ(o.radius_mm, 20.0);
  o = ParseObjectSpec("cylinder:12.5", "--object");
  EXPECT_EQ(o.shape, ObjectSpec::Shape::kCylinder);
  EXPECT_EQ(o.radius_mm, 12.5);
  o = ParseObjectSpec("lump:4:7.5", "--object");
  EXPECT_EQ(o.shape, ObjectSpec::Shape::kLump);
  EXPECT_EQ(o.radius_mm, 4.0);
  EXPECT_EQ(o.depth_mm, 7.5);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseObjectSpec(text, "scenario.yaml:3: field 'object'");
  } catch (const ParseError& e) { return e.what(); }
  return "";
}

TEST(ObjectSpecTest, BadTextIsRefusedNamingWhereWhatAndTheSyntax) {
  for (const std::string text : {"sphere:20abc", "sphere:20:30", "sphere:20/../x", "sphere:", "sphere:-5", "sphere:0",
                                 "sphere:nan", "lump:4", "slab:3", "cube:3", "", "Slab"}) {
    const std::string e = ErrorOf(text);
    EXPECT_NE(e.find("scenario.yaml:3: field 'object': '" + text + "' is not slab | sphere:R"), std::string::npos)
        << text << ": " << e;
  }
  EXPECT_NE(ErrorOf("sphere:20:30").find("sphere has 3 ':'-separated parts, sphere takes 2"), std::string::npos);
  EXPECT_NE(ErrorOf("lump:4").find("lump has 2 ':'-separated parts, lump takes 3"), std::string::npos);
  EXPECT_NE(ErrorOf("slab:3").find("slab takes 1"), std::string::npos);
  EXPECT_NE(ErrorOf("sphere:-5").find("the radius R (mm)"), std::string::npos) << ErrorOf("sphere:-5");
  EXPECT_NE(ErrorOf("lump:4:0").find("the lump's depth D (mm)"), std::string::npos) << ErrorOf("lump:4:0");
}

}  // namespace
}  // namespace palpate
