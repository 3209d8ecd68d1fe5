// Fuzz target: ReadTraceCsv, the reader of a press's trace.csv that a resumed sweep rebuilds its rows from. A
// refusal (std::exception) is the expected outcome of a bad file; anything else is a defect.
#include <exception>

#include "diagrams/sweep_table.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = palpate::fuzz::WriteInput("trace.csv", palpate::fuzz::AsText(data, size));
  try {
    const std::vector<palpate::TraceRow> rows = palpate::ReadTraceCsv(path);
    double sum = 0;
    for (const auto& r : rows) sum += r.t + r.q[6] + r.F_est_B.z() + r.frame.electrodes[18];
    volatile double sink = sum;
    (void)sink;
  } catch (const std::exception&) {}
  return 0;
}
