#pragma once
// Strict parsing of values from text: command-line options, YAML scalars, CSV cells and JSON strings all go through
// these functions, so every input of the program obeys the same rules:
//   - the whole text is the value ("20abc", "1.5 ", "0x10" and "" are refused, not read as 20, 1.5, 0 or a default);
//   - numbers are finite ("inf" and "nan" are refused) and within the range the caller documents;
//   - the error names what was being read (`what`: an option, a file and line, a field), the text, and what is allowed.
// The functions throw ParseError; callers that know a file and line put them into `what`.

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace palpate {

/// A value that could not be read or is out of its range. what() is a whole sentence for the user.
class ParseError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A closed or half-open interval of allowed values, with a short text for messages ("> 0", "in [0, 1]").
struct ValueRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< true: lo itself is not allowed
  bool hi_open = false;

  static ValueRange Any() { return {}; }
  static ValueRange Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static ValueRange NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static ValueRange Closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]
  static ValueRange OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }

  bool Contains(double v) const;
  /// "> 0", ">= 0", "in [0, 1]", "in (0, 40]", "any finite number".
  std::string Describe() const;
};

/// The whole of `text` as a finite decimal number in `range`. Accepts what C++'s from_chars accepts in general
/// format ("-1.5", "2e-3", "7"); refuses leading or trailing characters (spaces included), hex, inf and nan.
double ParseDouble(std::string_view text, std::string_view what, const ValueRange& range = ValueRange::Any());

/// The whole of `text` as a decimal integer in [lo, hi] (no sign for unsigned, no fraction, no exponent).
std::int64_t ParseInteger(std::string_view text, std::string_view what,
                          std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                          std::int64_t hi = std::numeric_limits<std::int64_t>::max());
std::uint64_t ParseUnsigned(std::string_view text, std::string_view what,
                            std::uint64_t hi = std::numeric_limits<std::uint64_t>::max());

/// `value` itself checked: finite and within `range`; returns it. For values that arrive already as numbers
/// (a parsed YAML scalar, a struct filled in code).
double CheckValue(double value, std::string_view what, const ValueRange& range = ValueRange::Any());

/// Splits `text` at every `sep` and parses each part with ParseDouble; exactly `count` parts unless count is 0.
/// what names the whole ("--tilt-deg"); an error names the part's position too.
std::vector<double> ParseDoubleList(std::string_view text, char sep, std::size_t count, std::string_view what,
                                    const ValueRange& range = ValueRange::Any());

/// One of `allowed`, exactly; the error lists them.
const std::string& ParseChoice(std::string_view text, std::string_view what, const std::vector<std::string>& allowed);

/// True where `name` is safe as one path component derived from a value: not empty, not "." or "..", and only
/// letters, digits and "._+-=,:@" (no slash, no backslash, no space, no control or shell character).
bool IsSafePathComponent(std::string_view name);

}  // namespace palpate
