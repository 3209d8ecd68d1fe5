#pragma once
// What every fuzz target shares: the readers under test take a path, so each input is written to a file in a
// folder of the fuzzing process first (in /dev/shm when there is one: no disk traffic per input).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace palpate::fuzz {

/// This process's scratch folder (created on first use, removed at exit).
const std::string& ScratchDir();

/// Writes bytes to ScratchDir()/name (name may hold one level of folder, created) and returns the path.
std::string WriteInput(const std::string& name, std::string_view bytes);

/// Splits an input into parts at every line "%%%" (the marker's newlines are not part of either side), so one
/// input can hold several files (sweep.json, results.csv, ...). Always at least one part.
std::vector<std::string_view> SplitParts(std::string_view bytes);

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace palpate::fuzz
