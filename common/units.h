// Unit conversions. SI inside the code, angles in radians; non-SI values (suffix _deg, _kt,
// _rpm, _ft) exist only in I/O code and are converted here, once.
#pragma once

#include <numbers>

namespace common {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kMetresPerFoot = 0.3048;          // exact (international foot)
inline constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;  // exact
inline constexpr double kRadPerSecondPerRpm = 2.0 * kPi / 60.0;

constexpr double DegToRad(double deg) { return deg * kRadPerDeg; }
constexpr double RadToDeg(double rad) { return rad * kDegPerRad; }
constexpr double KnotsToMetresPerSecond(double kt) { return kt * kMetresPerSecondPerKnot; }
constexpr double MetresPerSecondToKnots(double v) { return v / kMetresPerSecondPerKnot; }
constexpr double FeetToMetres(double ft) { return ft * kMetresPerFoot; }
constexpr double MetresToFeet(double m) { return m / kMetresPerFoot; }
constexpr double RpmToRadPerSecond(double rpm) { return rpm * kRadPerSecondPerRpm; }

/// Standard gravity [m/s^2] (ISO 80000-3 / ISA).
inline constexpr double kStandardGravity = 9.80665;

}  // namespace common
