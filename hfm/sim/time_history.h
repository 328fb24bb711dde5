// A recorded time history: named columns (units in the names, as in the CSV files written
// from it: time_s, z_e_m, theta_deg, ...), one row per step; columns are read back by name
// (plots, differences between two runs).
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/text.h"

namespace hfm::sim {

struct TimeHistory {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  /// Appends a row; throws std::invalid_argument unless row.size() == names.size().
  void AddRow(std::vector<double> row) {
    if (row.size() != names.size())
      throw std::invalid_argument("TimeHistory::AddRow: expected " +
                                  std::to_string(names.size()) + " values, got " +
                                  std::to_string(row.size()));
    rows.push_back(std::move(row));
  }

  /// The column `name`, each value times `scale`. Throws std::invalid_argument naming the
  /// column (with the closest existing name) if there is none.
  std::vector<double> Column(const std::string& name, double scale = 1.0) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw std::invalid_argument("TimeHistory: no column '" + name + "'" +
                                  common::DidYouMean(name, names));
    const auto c = static_cast<std::size_t>(it - names.begin());
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r[c] * scale);
    return v;
  }

  /// The column as an offset from its first value, times `scale` (e.g. loads relative to trim).
  std::vector<double> OffsetFromStart(const std::string& name, double scale = 1.0) const {
    std::vector<double> v = Column(name, scale);
    const double v0 = v.empty() ? 0.0 : v.front();
    for (auto& x : v) x -= v0;
    return v;
  }
};

}  // namespace hfm::sim
