#include "systems/common/text_parse.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace palpate {
namespace {

std::string Quoted(std::string_view text) {
  // Shows the text as the user typed it, with control characters made visible.
  std::string out = "'";
  for (char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

}  // namespace

bool ValueRange::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string ValueRange::Describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "any finite number";
  if (has_lo && !has_hi) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (!has_lo && has_hi) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}

double CheckValue(double value, std::string_view what, const ValueRange& range) {
  if (!std::isfinite(value)) {
    throw ParseError(fmt::format("{}: {} is not a finite number (allowed: {})", what, value, range.Describe()));
  }
  if (!range.Contains(value)) {
    throw ParseError(fmt::format("{}: {} is out of range (allowed: {})", what, value, range.Describe()));
  }
  return value;
}

double ParseDouble(std::string_view text, std::string_view what, const ValueRange& range) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (text.empty()) throw ParseError(fmt::format("{}: an empty value is not a number ({})", what, range.Describe()));
  auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    throw ParseError(fmt::format("{}: {} is too large to be a number ({})", what, Quoted(text), range.Describe()));
  }
  if (ec != std::errc() || ptr != last) {
    throw ParseError(fmt::format("{}: {} is not a number ({})", what, Quoted(text), range.Describe()));
  }
  if (!std::isfinite(v)) {
    throw ParseError(fmt::format("{}: {} is not a finite number ({})", what, Quoted(text), range.Describe()));
  }
  if (!range.Contains(v)) {
    throw ParseError(fmt::format("{}: {} is out of range (allowed: {})", what, Quoted(text), range.Describe()));
  }
  return v;
}

std::int64_t ParseInteger(std::string_view text, std::string_view what, std::int64_t lo, std::int64_t hi) {
  std::int64_t v = 0;
  const char* last = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), last, v, 10);
  const std::string allowed = fmt::format("a whole number in [{}, {}]", lo, hi);
  if (text.empty()) throw ParseError(fmt::format("{}: an empty value is not {}", what, allowed));
  if (ec == std::errc::result_out_of_range) {
    throw ParseError(fmt::format("{}: {} is too large (allowed: {})", what, Quoted(text), allowed));
  }
  if (ec != std::errc() || ptr != last) {
    throw ParseError(fmt::format("{}: {} is not a whole number (allowed: {})", what, Quoted(text), allowed));
  }
  if (v < lo || v > hi) throw ParseError(fmt::format("{}: {} is out of range (allowed: {})", what, v, allowed));
  return v;
}

std::uint64_t ParseUnsigned(std::string_view text, std::string_view what, std::uint64_t hi) {
  std::uint64_t v = 0;
  const char* last = text.data() + text.size();
  const std::string allowed = fmt::format("a whole number in [0, {}]", hi);
  if (text.empty()) throw ParseError(fmt::format("{}: an empty value is not {}", what, allowed));
  auto [ptr, ec] = std::from_chars(text.data(), last, v, 10);
  if (ec == std::errc::result_out_of_range) {
    throw ParseError(fmt::format("{}: {} is too large (allowed: {})", what, Quoted(text), allowed));
  }
  if (ec != std::errc() || ptr != last) {
    throw ParseError(fmt::format("{}: {} is not {}", what, Quoted(text), allowed));
  }
  if (v > hi) throw ParseError(fmt::format("{}: {} is out of range (allowed: {})", what, v, allowed));
  return v;
}

std::vector<double> ParseDoubleList(std::string_view text, char sep, std::size_t count, std::string_view what,
                                    const ValueRange& range) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(sep, start);
    const std::string_view part =
        text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    out.push_back(ParseDouble(part, fmt::format("{} (value {} of {})", what, out.size() + 1, Quoted(text)), range));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (count != 0 && out.size() != count) {
    throw ParseError(
        fmt::format("{}: {} has {} values, expected {} separated by '{}'", what, Quoted(text), out.size(), count, sep));
  }
  return out;
}

const std::string& ParseChoice(std::string_view text, std::string_view what, const std::vector<std::string>& allowed) {
  for (const auto& a : allowed)
    if (a == text) return a;
  throw ParseError(fmt::format("{}: {} is not one of: {}", what, Quoted(text), fmt::join(allowed, ", ")));
}

bool IsSafePathComponent(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '+' || c == '-' || c == '=' || c == ',' || c == ':' || c == '@';
    if (!ok) return false;
  }
  return true;
}

}  // namespace palpate
