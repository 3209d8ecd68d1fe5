#include "diagrams/object_spec.h"

#include <vector>

#include <fmt/format.h>

#include "diagrams/scenario.h"
#include "systems/common/text_parse.h"

namespace palpate {

ObjectSpec ParseObjectSpec(std::string_view text, std::string_view what) {
  std::vector<std::string_view> parts;
  for (std::size_t a = 0;;) {
    const std::size_t b = text.find(':', a);
    parts.push_back(text.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a));
    if (b == std::string_view::npos) break;
    a = b + 1;
  }
  auto bad = [&](const std::string& why) {
    return ParseError(fmt::format("{}: '{}' is not {}{}", what, text, ObjectSyntaxHelp(), why));
  };
  auto number = [&](std::string_view part, const char* name) {
    try {
      return ParseDouble(part, name, ValueRange::Positive());
    } catch (const ParseError& e) { throw bad(fmt::format(": {}", e.what())); }
  };
  ObjectSpec o;
  const std::string_view shape = parts[0];
  if (shape == "slab" && parts.size() == 1) return o;
  if ((shape == "sphere" || shape == "cylinder") && parts.size() == 2) {
    o.shape = shape == "sphere" ? ObjectSpec::Shape::kSphere : ObjectSpec::Shape::kCylinder;
    o.radius_mm = number(parts[1], "the radius R (mm)");
    return o;
  }
  if (shape == "lump" && parts.size() == 3) {
    o.shape = ObjectSpec::Shape::kLump;
    o.radius_mm = number(parts[1], "the lump's radius R (mm)");
    o.depth_mm = number(parts[2], "the lump's depth D (mm)");
    return o;
  }
  if (shape == "slab" || shape == "sphere" || shape == "cylinder" || shape == "lump")
    throw bad(fmt::format(": {} has {} ':'-separated part{}, {} takes {}", shape, parts.size(),
                          parts.size() == 1 ? "" : "s", shape,
                          shape == "slab"   ? 1
                          : shape == "lump" ? 3
                                            : 2));
  throw bad("");
}

}  // namespace palpate
