// A time history recorded by the hfm program: named columns (units in the names, as in the
// CSV files), one row per step; columns are read back by name for plots.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "common/error.h"

namespace hfm::apps {

struct TimeHistory {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  /// The column `name` (which must exist), each value times `scale`.
  std::vector<double> Column(const std::string& name, double scale = 1.0) const {
    const auto it = std::find(names.begin(), names.end(), name);
    COMMON_ASSERT(it != names.end());
    const auto c = static_cast<size_t>(it - names.begin());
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

}  // namespace hfm::apps
