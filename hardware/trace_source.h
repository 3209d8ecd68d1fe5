#pragma once
// TraceSource: more columns for the executor's trace from outside the diagram, e.g. a device's own view of the run
// (the emulated world's time, its lag behind the wall clock, its ground-truth contact force and normal), which a
// real robot cannot report but which tells whether a run on the emulator is a fair test of the controller.

#include <string>
#include <vector>

namespace palpate {

class TraceSource {
 public:
  virtual ~TraceSource() = default;
  /// The column names; asked once, when the executor is built (the count must not change afterwards).
  virtual std::vector<std::string> trace_columns() const = 0;
  /// Writes one value per column into out. Called in the real-time thread for every trace row: allocation-free,
  /// non-blocking, noexcept.
  virtual void FillTraceRow(double* out) const noexcept = 0;
};

}  // namespace palpate
