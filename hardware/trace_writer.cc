#include "hardware/trace_writer.h"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

namespace palpate {

TraceWriter::TraceWriter(const std::string& path, std::vector<std::string> columns, std::size_t ring_rows,
                         std::vector<ColumnLabel> labels)
    : path_(path), columns_(std::move(columns)), labels_(std::move(labels)), ring_(ring_rows) {
  if (!labels_.empty() && labels_.size() != columns_.size())
    throw std::runtime_error(fmt::format("TraceWriter '{}': {} labels for {} columns (give one per column, or none)",
                                         path, labels_.size(), columns_.size()));
  labels_.resize(columns_.size(), nullptr);
  if (static_cast<int>(columns_.size()) > kMaxColumns)
    throw std::runtime_error(
        fmt::format("TraceWriter '{}': {} columns, at most {} are supported", path, columns_.size(), kMaxColumns));
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error(
        fmt::format("TraceWriter: cannot open '{}' for writing (does the directory exist?)", path));
  for (std::size_t i = 0; i < columns_.size(); ++i) std::fprintf(file_, "%s%s", i ? "," : "", columns_[i].c_str());
  std::fprintf(file_, "\n");
  std::fflush(file_);
  thread_ = std::thread([this] { Loop(); });
}

TraceWriter::~TraceWriter() { Stop(); }

bool TraceWriter::Push(const double* values) noexcept {
  Row* row = ring_.BeginPush();
  if (row == nullptr) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const int n = num_columns();
  row->n = n;
  for (int i = 0; i < n; ++i) row->v[static_cast<std::size_t>(i)] = values[i];
  ring_.CommitPush();
  pushed_.fetch_add(1, std::memory_order_release);
  return true;
}

void TraceWriter::Drain() {
  Row row;
  bool any = false;
  while (ring_.TryPop(&row)) {
    for (int i = 0; i < row.n; ++i) {
      const double v = row.v[static_cast<std::size_t>(i)];
      if (i) std::fputc(',', file_);
      if (const ColumnLabel label = labels_[static_cast<std::size_t>(i)])
        std::fputs(label(v), file_);
      else
        std::fprintf(file_, "%.10g", v);
    }
    std::fputc('\n', file_);
    written_.fetch_add(1, std::memory_order_release);
    any = true;
  }
  if (any) std::fflush(file_);
}

void TraceWriter::Loop() {
  while (!done_.load(std::memory_order_acquire)) {
    Drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  Drain();
}

void TraceWriter::Flush() {
  const std::int64_t target = pushed_.load(std::memory_order_acquire);
  while (thread_.joinable() && written_.load(std::memory_order_acquire) < target)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (file_) std::fflush(file_);
}

void TraceWriter::Stop() {
  if (thread_.joinable()) {
    done_.store(true, std::memory_order_release);
    thread_.join();
  }
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
}

}  // namespace palpate
