#pragma once
// Strict checks of option values for CLI11 (systems/common/text_parse.h's rules: the whole text, finite, within a
// documented range). A value that fails is a CLI::ValidationError, which main.cc turns into exit code 2 with the
// message "--option: 'text' is out of range (allowed: ...)".
//
//   cmd->add_option("--duration", o.duration, "seconds to run")->check(NumberIn(ValueRange::OpenClosed(0, 3600)));

#include <string>

#include <CLI/CLI.hpp>

#include "systems/common/text_parse.h"

namespace palpate {

/// A CLI11 validator: the option's text must be a finite number in range (ParseDouble).
inline CLI::Validator NumberIn(const ValueRange& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        try {
          ParseDouble(text, "", range);
          return "";
        } catch (const ParseError& e) {
          // ParseError's text starts with the `what` given ("" here) and ": "; CLI11 puts the option's name first.
          const std::string m = e.what();
          return m.rfind(": ", 0) == 0 ? m.substr(2) : m;
        }
      },
      "NUMBER " + range.Describe());
}

}  // namespace palpate
