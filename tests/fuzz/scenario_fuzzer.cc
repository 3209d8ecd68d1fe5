// Fuzz target: LoadScenario, the scenario YAML loader (yaml-cpp, then every field read and the whole scenario
// validated). A refusal (std::exception) is the expected outcome of a bad file; anything else is a defect.
#include <exception>

#include "diagrams/scenario.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = palpate::fuzz::WriteInput("scenario.yaml", palpate::fuzz::AsText(data, size));
  try {
    const palpate::Scenario s = palpate::LoadScenario(path);
    palpate::ValidateScenario(s);
  } catch (const std::exception&) {}
  return 0;
}
