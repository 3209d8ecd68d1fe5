// Fuzz target: BioTacRecording::Read, the reader of recording CSV files, plain or gzip (the reader opens both
// through zlib, which passes plain text through; the seed corpus has both). A refusal (std::exception) is the
// expected outcome of a bad file; anything else (a sanitizer report, a crash, a hang) is a defect.
#include <exception>

#include "systems/sensors/biotac_recording.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = palpate::fuzz::WriteInput("recording.csv.gz", palpate::fuzz::AsText(data, size));
  try {
    const palpate::BioTacRecording rec = palpate::BioTacRecording::Read(path);
    // What a reader of the rows touches: every row and every extra value.
    double sum = 0;
    for (int i = 0; i < rec.size(); ++i) {
      sum += rec.rows[static_cast<std::size_t>(i)].t + rec.rows[static_cast<std::size_t>(i)].E[18];
      for (std::size_t c = 0; c < rec.extra_columns.size(); ++c) sum += static_cast<double>(rec.extra(i, c).size());
    }
    volatile double sink = sum;
    (void)sink;
  } catch (const std::exception&) {}
  return 0;
}
