#include "sim_host/simulation/run_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rmpwbc::sim {
namespace {

std::string formatNumber(double x) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

RunRecorder::RunRecorder(std::vector<std::string> columns, std::size_t expected_rows)
    : columns_(std::move(columns)) {
  values_.reserve(expected_rows * columns_.size());
}

std::size_t RunRecorder::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) return i;
  }
  throw std::out_of_range("no column named '" + name + "'");
}

void RunRecorder::addRow(const double* values) { values_.insert(values_.end(), values, values + columns_.size()); }

void RunRecorder::writeCsv(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  for (std::size_t c = 0; c < columns_.size(); ++c) out << (c ? "," : "") << columns_[c];
  out << '\n';
  const std::size_t rows = rowCount();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) out << (c ? "," : "") << formatNumber(at(r, c));
    out << '\n';
  }
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

void JsonSummary::set(const std::string& key, Value value) {
  for (auto& e : entries_) {
    if (e.first == key) {
      e.second = std::move(value);
      return;
    }
  }
  entries_.emplace_back(key, std::move(value));
}

std::string JsonSummary::toString() const {
  std::ostringstream out;
  out << "{\n";
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& [key, value] = entries_[i];
    out << "  " << jsonString(key) << ": ";
    if (const auto* d = std::get_if<double>(&value)) {
      out << (std::isfinite(*d) ? formatNumber(*d) : "null");
    } else if (const auto* n = std::get_if<long long>(&value)) {
      out << *n;
    } else if (const auto* b = std::get_if<bool>(&value)) {
      out << (*b ? "true" : "false");
    } else {
      out << jsonString(std::get<std::string>(value));
    }
    out << (i + 1 < entries_.size() ? ",\n" : "\n");
  }
  out << "}\n";
  return out.str();
}

void JsonSummary::write(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out << toString();
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

}  // namespace rmpwbc::sim
