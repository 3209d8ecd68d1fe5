// Fuzz target: ForceCalibration::Load, the reader of a force calibration JSON file (`palpate calibrate` writes it,
// the force estimator reads it). A refusal (std::exception) is the expected outcome of a bad file; anything else is
// a defect.
#include <exception>

#include "systems/sensors/force_estimator.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = palpate::fuzz::WriteInput("calibration.json", palpate::fuzz::AsText(data, size));
  try {
    const palpate::ForceCalibration c = palpate::ForceCalibration::Load(path);
    volatile double sink = c.S.sum() + static_cast<double>(c.notes.size());
    (void)sink;
  } catch (const std::exception&) {}
  return 0;
}
