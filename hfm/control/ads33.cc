#include "hfm/control/ads33.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hfm/control/pi_augmentation.h"
#include "common/units.h"

namespace hfm::control::ads33 {
namespace {

using common::DegToRad;
using common::FeetToMetres;

// Where each figure comes from (data/ads33e/README.md).
const char* kLateralRepositionSource =
    "ADS-33E-PRF Section 3.11, Lateral reposition MTE, Cargo/Utility, GVE; as reproduced in "
    "Malpica et al. 2023, Table 3";
const char* kVerticalManeuverSource =
    "ADS-33E-PRF Section 3.11, Vertical maneuver MTE, Cargo/Utility, GVE; as reproduced in "
    "Altamirano et al. 2023, Table 11";
const char* kHoverSource =
    "ADS-33E-PRF Section 3.11, Hover MTE, Cargo/Utility, GVE; as reproduced in Malpica et al. "
    "2023, Table 2";

// A reference position this close to its (ship-moving) end point is "at the end point".
constexpr double kAtEndTolerance = 1e-6;  // [m]

bool IsAngle(Quantity q) { return q == Quantity::kHeadingError; }
bool IsTime(Quantity q) { return q == Quantity::kCompletionTime; }

std::string Value(double v, Quantity q) {
  std::ostringstream os;
  os.precision(3);
  if (IsAngle(q)) os << std::fixed << common::RadToDeg(v) << " deg";
  else if (IsTime(q)) os << std::fixed << v << " s";
  else os << std::fixed << v << " m";
  return os.str();
}

Criterion Band(std::string name, Quantity q, double desired, double adequate,
               const char* source) {
  return {std::move(name), q, desired, adequate, source};
}

}  // namespace

bool IsBand(Quantity quantity) { return quantity != Quantity::kCompletionTime; }

std::string QuantityName(Quantity quantity) {
  switch (quantity) {
    case Quantity::kLongitudinalError: return "longitudinal error [m]";
    case Quantity::kLateralError: return "lateral error [m]";
    case Quantity::kHorizontalError: return "horizontal position error [m]";
    case Quantity::kAltitudeError: return "altitude error [m]";
    case Quantity::kEndAltitudeError: return "altitude error at the end point [m]";
    case Quantity::kHeadingError: return "heading error [rad]";
    case Quantity::kCompletionTime: return "completion time [s]";
  }
  return "unknown";
}

double CalcTrackingError(Quantity quantity, const TrajectorySample& ref,
                         const Eigen::Vector3d& p_E, double psi) {
  const Eigen::Vector3d e = p_E - ref.p_E;
  const double c = std::cos(ref.psi), s = std::sin(ref.psi);
  const double lon = c * e.x() + s * e.y();
  const double lat = -s * e.x() + c * e.y();
  switch (quantity) {
    case Quantity::kLongitudinalError: return lon;
    case Quantity::kLateralError: return lat;
    case Quantity::kHorizontalError: return std::hypot(lon, lat);
    case Quantity::kAltitudeError:
    case Quantity::kEndAltitudeError: return -e.z();
    case Quantity::kHeadingError: return WrapAngle(psi - ref.psi);
    case Quantity::kCompletionTime: break;
  }
  throw std::invalid_argument("ads33::CalcTrackingError: " + QuantityName(quantity) +
                              " is not a tracking error");
}

std::string RatingName(Rating rating) {
  switch (rating) {
    case Rating::kDesired: return "desired";
    case Rating::kAdequate: return "adequate";
    case Rating::kInadequate: return "inadequate";
    case Rating::kNotEvaluated: return "not evaluated";
  }
  return "not evaluated";
}

MteSpec MakeLateralRepositionSpec() {
  MteSpec s;
  s.name = "lateral reposition (ADS-33E-PRF Section 3.11, Lateral reposition MTE)";
  s.criteria = {
      Band("longitudinal track", Quantity::kLongitudinalError, FeetToMetres(10), FeetToMetres(20),
           kLateralRepositionSource),
      Band("altitude", Quantity::kAltitudeError, FeetToMetres(10), FeetToMetres(15),
           kLateralRepositionSource),
      Band("heading", Quantity::kHeadingError, DegToRad(10), DegToRad(15),
           kLateralRepositionSource),
      {"completion time", Quantity::kCompletionTime, std::nullopt, std::nullopt,
       "not rated: ADS-33E-PRF's 18 s / 22 s are for its 400 ft reposition, the seed's is 18 m "
       "and the seed gives no time limit"},
  };
  return s;
}

MteSpec MakeDescentSpec() {
  MteSpec s;
  s.name = "descent (ADS-33E-PRF Section 3.11, Vertical maneuver MTE; time limit from the seed)";
  s.criteria = {
      Band("longitudinal position", Quantity::kLongitudinalError, FeetToMetres(3),
           FeetToMetres(6), kVerticalManeuverSource),
      Band("lateral position", Quantity::kLateralError, FeetToMetres(3), FeetToMetres(6),
           kVerticalManeuverSource),
      Band("altitude at the end point", Quantity::kEndAltitudeError, FeetToMetres(3),
           FeetToMetres(6), kVerticalManeuverSource),
      Band("heading", Quantity::kHeadingError, DegToRad(5), DegToRad(10),
           kVerticalManeuverSource),
      {"completion time", Quantity::kCompletionTime, 8.0, 8.0,
       "seed paper Section 5.2: the descent 'should be completed in under eight seconds' "
       "(not an ADS-33E figure; the standard's 13 s / 18 s are for its 25 ft manoeuvre)"},
  };
  return s;
}

MteSpec MakeHoverSpec() {
  MteSpec s;
  s.name = "hover (ADS-33E-PRF Section 3.11, Hover MTE)";
  s.criteria = {
      Band("horizontal position", Quantity::kHorizontalError, FeetToMetres(3), FeetToMetres(6),
           kHoverSource),
      Band("altitude", Quantity::kAltitudeError, FeetToMetres(2), FeetToMetres(4), kHoverSource),
      Band("heading", Quantity::kHeadingError, DegToRad(5), DegToRad(10), kHoverSource),
      {"time to stabilise", Quantity::kCompletionTime, 5.0, 8.0, kHoverSource},
  };
  s.completion_radius = FeetToMetres(3);
  return s;
}

std::vector<CriterionResult> CheckMte(const MteSpec& spec, const Trajectory& reference,
                                      const FlownHistory& flown, double t_start, double t_end) {
  const size_t n = flown.time.size();
  if (flown.p_E.size() != n || flown.psi.size() != n)
    throw std::invalid_argument("ads33::CheckMte: time, p_E and psi must have the same length (" +
                                std::to_string(n) + ", " + std::to_string(flown.p_E.size()) +
                                ", " + std::to_string(flown.psi.size()) + ")");
  if (!(t_end > t_start))
    throw std::invalid_argument("ads33::CheckMte: t_end must be greater than t_start");
  if (!(spec.completion_radius > 0))
    throw std::invalid_argument("ads33::CheckMte: completion_radius must be > 0");
  const Eigen::Vector3d p_end = reference.Evaluate(t_end).p_E;
  // The end point moves with the reference frame (the ship).
  const auto end_at = [&](double t) {
    return Eigen::Vector3d(p_end + reference.reference_velocity_E() * (t - t_end));
  };
  // Pass 1: the window's samples and the time the reference arrives at its end point for good.
  std::vector<size_t> window;
  double t_arrive = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < n; ++k) {
    const double t = flown.time[k];
    if (k > 0 && !(t > flown.time[k - 1]))
      throw std::invalid_argument("ads33::CheckMte: times must increase (sample " +
                                  std::to_string(k) + ")");
    if (t < t_start || t > t_end) continue;
    window.push_back(k);
    const bool ref_at_end = (reference.Evaluate(t).p_E - end_at(t)).norm() <= kAtEndTolerance;
    if (!ref_at_end) t_arrive = std::numeric_limits<double>::infinity();
    else if (!std::isfinite(t_arrive)) t_arrive = t;
  }
  if (window.empty())
    throw std::invalid_argument("ads33::CheckMte: no samples in the window [t_start, t_end]");
  // Pass 2: maximum |error| per quantity over its interval.
  const auto max_error = [&](Quantity q, double from) {
    double m = 0;
    for (size_t k : window) {
      if (flown.time[k] < from) continue;
      const auto ref = reference.Evaluate(flown.time[k]);
      m = std::max(m, std::abs(CalcTrackingError(q, ref, flown.p_E[k], flown.psi[k])));
    }
    return m;
  };
  // Completion: within completion_radius of the end point from some time on (samples after
  // t_end count, so that a late arrival is seen).
  double completion = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (size_t k = 0; k < n; ++k) {
    const double t = flown.time[k];
    if (t < t_start) continue;
    const bool in = (flown.p_E[k] - end_at(t)).norm() <= spec.completion_radius;
    if (in && !inside) completion = t - t_start;
    if (!in) completion = std::numeric_limits<double>::infinity();
    inside = in;
  }
  std::vector<CriterionResult> out;
  for (const auto& cr : spec.criteria) {
    CriterionResult r;
    r.name = cr.name;
    r.quantity = cr.quantity;
    r.desired = cr.desired;
    r.adequate = cr.adequate;
    r.note = cr.source;
    r.band_start_time = t_start;
    r.band_end_time = t_end;
    if (cr.quantity == Quantity::kCompletionTime) {
      r.measured = completion;
    } else if (cr.quantity == Quantity::kEndAltitudeError) {
      if (!std::isfinite(t_arrive))
        throw std::invalid_argument("ads33::CheckMte: '" + cr.name +
                                    "' needs the reference at its end point at t_end");
      r.band_start_time = t_arrive;
      r.measured = max_error(cr.quantity, t_arrive);
    } else {
      r.measured = max_error(cr.quantity, t_start);
    }
    if (!cr.desired && !cr.adequate) r.rating = Rating::kNotEvaluated;
    else if (cr.desired && r.measured <= *cr.desired) r.rating = Rating::kDesired;
    else if (cr.adequate && r.measured <= *cr.adequate) r.rating = Rating::kAdequate;
    else r.rating = Rating::kInadequate;
    out.push_back(std::move(r));
  }
  return out;
}

std::string FormatResults(const std::vector<CriterionResult>& results) {
  std::ostringstream os;
  for (const auto& r : results) {
    os << r.name << ": " << (std::isfinite(r.measured) ? Value(r.measured, r.quantity) : "never")
       << " (desired <= " << (r.desired ? Value(*r.desired, r.quantity) : "n/a")
       << ", adequate <= " << (r.adequate ? Value(*r.adequate, r.quantity) : "n/a")
       << "): " << RatingName(r.rating) << " [" << r.note << "]";
    os << "\n";
  }
  return os.str();
}

}  // namespace hfm::control::ads33
