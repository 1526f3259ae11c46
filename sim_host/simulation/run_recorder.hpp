// Records a run as a table (one row per control tick, named columns) and writes it as CSV; writes a flat JSON
// summary. Start-up and end-of-run code: rows are reserved up front, so recording a tick does not allocate as
// long as the run stays within the reserved length.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace rmpwbc::sim {

class RunRecorder {
 public:
  RunRecorder() = default;
  RunRecorder(std::vector<std::string> columns, std::size_t expected_rows);

  [[nodiscard]] std::size_t columnCount() const { return columns_.size(); }
  [[nodiscard]] std::size_t rowCount() const { return columns_.empty() ? 0 : values_.size() / columns_.size(); }
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  // Index of a column by name; throws std::out_of_range if absent.
  [[nodiscard]] std::size_t column(const std::string& name) const;
  [[nodiscard]] double at(std::size_t row, std::size_t column) const { return values_[row * columns_.size() + column]; }

  // Appends one row; `values` must hold columnCount() numbers.
  void addRow(const double* values);

  // Writes the table; throws std::runtime_error with the path on failure. Numbers with 17 significant digits
  // (round-trip exact).
  void writeCsv(const std::string& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;
};

// A flat JSON object with keys in insertion order.
class JsonSummary {
 public:
  using Value = std::variant<double, long long, bool, std::string>;
  void set(const std::string& key, Value value);
  [[nodiscard]] std::string toString() const;
  void write(const std::string& path) const;  // throws std::runtime_error on failure

 private:
  std::vector<std::pair<std::string, Value>> entries_;
};

}  // namespace rmpwbc::sim
