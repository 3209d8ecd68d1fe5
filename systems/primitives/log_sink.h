#pragma once
// LogSink: records a vector port with its time, at every simulator step or at a period, in memory and/or streamed
// to a CSV file as it goes (a long run loses nothing if it stops early).

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"

namespace palpate {

struct LogSinkOptions {
  double period = 0.0;  ///< > 0: record at offset + k period; 0: record at every simulator step
  double offset = 0.0;
  std::string csv_path;                   ///< empty: no file. The file is opened at the first record of each context.
  std::vector<std::string> column_names;  ///< one per element; default: the port's component names or u0, u1, ...
  bool keep_in_memory = true;
  int reserve_rows = 0;  ///< rows preallocated in memory (beyond them the log grows geometrically)
};

/// The recorded data of one context.
struct LogData {
  int width = 0;
  std::vector<double> times;
  std::vector<double> values;  ///< row-major, width per row
  std::shared_ptr<std::FILE> file;
  std::string csv_path;
  long rows_written = 0;
  int num_rows() const { return static_cast<int>(times.size()); }
  Eigen::Map<const Eigen::VectorXd> row(int i) const {
    return Eigen::Map<const Eigen::VectorXd>(values.data() + static_cast<std::size_t>(i) * width, width);
  }
};

///   [ u ] -> LogSink
class LogSink final : public LeafSystem {
 public:
  LogSink(int size, LogSinkOptions options = {});
  const LogData& GetLog(const Context& root) const;
  /// Overrides the CSV path for this context (before the first record).
  void SetCsvPath(const Context& root, const std::string& path) const;
  void Flush(const Context& root) const;
  const std::vector<std::string>& column_names() const { return columns_; }
  const VectorInputPort& u_port() const { return u_; }

 private:
  void Record(const LeafContext& context) const;
  LogSinkOptions options_;
  std::vector<std::string> columns_;
  VectorInputPort u_;
  int storage_ = -1;
};

/// Adds a LogSink named `name` to the builder and connects `port` to it.
LogSink& LogOutput(DiagramBuilder& builder, const OutputPort& port, std::string name, LogSinkOptions options = {});

}  // namespace palpate
