#include "systems/primitives/log_sink.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

LogSink::LogSink(int size, LogSinkOptions options) : options_(std::move(options)) {
  if (!options_.column_names.empty() && static_cast<int>(options_.column_names.size()) != size)
    throw std::invalid_argument(
        fmt::format("LogSink: {} column names for a port of size {}", options_.column_names.size(), size));
  columns_ = options_.column_names;
  if (columns_.empty())
    for (int i = 0; i < size; ++i) columns_.push_back("u" + std::to_string(i));
  u_ = DeclareVectorInputPort("u", size);
  LogData model;
  model.width = size;
  model.csv_path = options_.csv_path;
  if (options_.reserve_rows > 0) {
    model.times.reserve(static_cast<std::size_t>(options_.reserve_rows));
    model.values.reserve(static_cast<std::size_t>(options_.reserve_rows) * static_cast<std::size_t>(size));
  }
  storage_ = DeclareCacheEntry<LogData>(std::move(model), nullptr);  // storage, never invalidated
  if (options_.period > 0.0)
    DeclarePeriodicPublish(options_.period, options_.offset, [this](const LeafContext& c) { Record(c); });
  else
    DeclarePerStepPublish([this](const LeafContext& c) { Record(c); });
}

const LogData& LogSink::GetLog(const Context& root) const {
  return root.mutable_cache_value(root.leaf_index(*this), storage_).get<LogData>();
}

void LogSink::SetCsvPath(const Context& root, const std::string& path) const {
  LogData& log = root.mutable_cache_value(root.leaf_index(*this), storage_).get_mutable<LogData>();
  if (log.file) throw std::logic_error(fmt::format("LogSink '{}': the CSV file is already open", name()));
  log.csv_path = path;
}

void LogSink::Flush(const Context& root) const {
  const LogData& log = GetLog(root);
  if (log.file) std::fflush(log.file.get());
}

void LogSink::Record(const LeafContext& context) const {
  LogData& log = context.root().mutable_cache_value(context.root().leaf_index(*this), storage_).get_mutable<LogData>();
  const auto u = EvalVectorInput(context, u_);
  if (options_.keep_in_memory) {
    log.times.push_back(context.time());
    log.values.insert(log.values.end(), u.data(), u.data() + u.size());
  }
  if (log.csv_path.empty()) return;
  if (!log.file) {
    std::FILE* f = std::fopen(log.csv_path.c_str(), "w");
    if (f == nullptr)
      throw std::runtime_error(
          fmt::format("LogSink '{}': cannot open '{}' for writing: {}", name(), log.csv_path, std::strerror(errno)));
    log.file.reset(f, [](std::FILE* p) { std::fclose(p); });
    std::fputs("t", f);
    for (const auto& c : columns_) std::fprintf(f, ",%s", c.c_str());
    std::fputc('\n', f);
  }
  // Formatted into a fixed buffer: no allocation per row.
  char buffer[64];
  auto n = fmt::format_to_n(buffer, sizeof(buffer) - 1, "{:.9g}", context.time()).size;
  std::fwrite(buffer, 1, n, log.file.get());
  for (int i = 0; i < u.size(); ++i) {
    n = fmt::format_to_n(buffer, sizeof(buffer) - 1, ",{:.9g}", u[i]).size;
    std::fwrite(buffer, 1, n, log.file.get());
  }
  std::fputc('\n', log.file.get());
  ++log.rows_written;
}

LogSink& LogOutput(DiagramBuilder& builder, const OutputPort& port, std::string name, LogSinkOptions options) {
  const PortDescription& d = port.description();
  if (d.kind != PortKind::kVector)
    throw std::invalid_argument(fmt::format("LogOutput: {} is not a vector port", port.FullName()));
  if (options.column_names.empty()) options.column_names = d.component_names;
  auto& sink = builder.AddSystem<LogSink>(std::move(name), d.size, std::move(options));
  builder.Connect(port, sink.u_port());
  return sink;
}

}  // namespace palpate
