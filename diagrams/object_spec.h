#pragma once
// The object of a scenario as text (Scenario::object, `palpate press --object`, `palpate sweep --objects`):
//   slab | sphere:R | cylinder:R | lump:R:D   (R a radius, D the depth of a rigid lump's centre, both in mm)
// parsed strictly: the whole text is the object ("sphere:20abc", "sphere:20:30", "sphere:20/../x" are refused, not
// read as sphere:20), and the numbers are finite and > 0. The ranges that depend on the rest of the scenario (the
// radius in [5, 500] mm, a lump inside its slab) are ValidateScenario's.

#include <string>
#include <string_view>

namespace palpate {

struct ObjectSpec {
  enum class Shape { kSlab, kSphere, kCylinder, kLump };
  Shape shape = Shape::kSlab;
  double radius_mm = 0;  ///< sphere, cylinder, lump
  double depth_mm = 0;   ///< lump
};

/// Parses `text`; throws ParseError (systems/common/text_parse.h) naming `what` (an option, or a file's field), the
/// text and the syntax above.
ObjectSpec ParseObjectSpec(std::string_view text, std::string_view what);

}  // namespace palpate
