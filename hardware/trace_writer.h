#pragma once
// TraceWriter: streams fixed-width rows of doubles to a CSV file from a thread outside the real-time loop. The loop
// hands each row over through a lock-free single-producer single-consumer ring (hardware/spsc_ring.h): Push()
// copies at most kMaxColumns doubles and never blocks, waits or allocates; if the writer falls behind and the ring
// is full, the row is dropped and counted. Flush() and Stop() drain the ring to disk, so a run that ends for any
// reason leaves its trace up to the last tick on disk.
//
// A column may have a label function (ColumnLabel): the writer thread then writes label(value) as text instead of
// the number, e.g. the supervisor's phase name next to its number. The real-time side still pushes only doubles.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "hardware/spsc_ring.h"

namespace palpate {

/// Text for a column's value (called in the writer thread; must return a string that outlives the call, e.g. a
/// literal, and must not throw).
using ColumnLabel = const char* (*)(double value);

class TraceWriter {
 public:
  static constexpr int kMaxColumns = 96;
  struct Row {
    int n = 0;
    std::array<double, kMaxColumns> v{};
  };

  /// Opens path (truncates), writes the header line and starts the writer thread. Throws std::runtime_error if
  /// the file cannot be opened or there are more than kMaxColumns columns. labels: empty, or one per column
  /// (nullptr: the number).
  TraceWriter(const std::string& path, std::vector<std::string> columns, std::size_t ring_rows = 8192,
              std::vector<ColumnLabel> labels = {});
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  int num_columns() const { return static_cast<int>(columns_.size()); }
  const std::string& path() const { return path_; }

  /// Real-time side: the row's first num_columns() values. False if the ring was full (the row is dropped).
  bool Push(const double* values) noexcept;
  /// Waits until every pushed row is on disk (fflush'ed).
  void Flush();
  /// Drains, closes the file and joins the thread. Idempotent.
  void Stop();

  std::int64_t rows_written() const { return written_.load(); }
  std::int64_t rows_dropped() const { return dropped_.load(); }

 private:
  void Loop();
  void Drain();

  std::string path_;
  std::vector<std::string> columns_;
  std::vector<ColumnLabel> labels_;
  std::FILE* file_ = nullptr;
  SpscRing<Row> ring_;
  std::atomic<bool> done_{false};
  std::atomic<std::int64_t> written_{0}, dropped_{0};
  std::atomic<std::int64_t> pushed_{0};
  std::thread thread_;
};

}  // namespace palpate
