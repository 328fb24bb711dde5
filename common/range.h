// A closed, open or half-open interval of admissible values, for validating numbers read
// from files and command lines. Infinite bounds mean "unbounded".
#pragma once

#include <limits>
#include <string>

#include "common/text.h"

namespace common {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  /// Any finite number.
  static Range Any() { return {}; }
  /// (0, inf).
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  /// [0, inf).
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  /// [lo, hi].
  static Range Closed(double lo, double hi) { return {lo, hi, true, true}; }
  /// (lo, hi).
  static Range Open(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi].
  static Range OpenClosed(double lo, double hi) { return {lo, hi, false, true}; }
  /// [lo, hi).
  static Range ClosedOpen(double lo, double hi) { return {lo, hi, true, false}; }

  bool Contains(double x) const {
    const bool above = min_inclusive ? x >= min : x > min;
    const bool below = max_inclusive ? x <= max : x < max;
    return above && below;
  }
  bool is_unbounded() const {
    return min == -std::numeric_limits<double>::infinity() &&
           max == std::numeric_limits<double>::infinity();
  }
  /// Interval notation, e.g. "(0, 50]", "[0, inf)"; infinite ends are always open.
  std::string ToString() const {
    const bool lo_inf = min == -std::numeric_limits<double>::infinity();
    const bool hi_inf = max == std::numeric_limits<double>::infinity();
    return std::string(min_inclusive && !lo_inf ? "[" : "(") + (lo_inf ? "-inf" : FormatDouble(min)) +
           ", " + (hi_inf ? "inf" : FormatDouble(max)) + (max_inclusive && !hi_inf ? "]" : ")");
  }
  /// "a number in (0, 50]", or "a number" when unbounded.
  std::string Describe() const {
    return is_unbounded() ? std::string("a number") : "a number in " + ToString();
  }
};

}  // namespace common
