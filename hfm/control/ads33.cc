#include "hfm/control/ads33.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hfm/control/pi_augmentation.h"
#include "common/units.h"

namespace hfm::control::ads33 {
namespace {

const char* kNotFound =
    "ADS-33E-PRF Section 3.11 MTE performance standard: figure not available to this project "
    "(document not found); fill in from ADS-33E-PRF";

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

}  // namespace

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
  s.name = "lateral reposition (ADS-33E-PRF 3.11, 'Lateral reposition' MTE)";
  s.criteria = {
      {"longitudinal track", Quantity::kLongitudinalError, std::nullopt, std::nullopt, kNotFound},
      {"altitude", Quantity::kAltitudeError, std::nullopt, std::nullopt, kNotFound},
      {"heading", Quantity::kHeadingError, std::nullopt, std::nullopt, kNotFound},
      {"completion time", Quantity::kCompletionTime, std::nullopt, std::nullopt, kNotFound},
  };
  return s;
}

MteSpec MakeDescentSpec() {
  MteSpec s;
  s.name = "descent (ADS-33E-PRF 3.11, 'Vertical maneuver' MTE)";
  s.criteria = {
      {"longitudinal position", Quantity::kLongitudinalError, std::nullopt, std::nullopt,
       kNotFound},
      {"lateral position", Quantity::kLateralError, std::nullopt, std::nullopt, kNotFound},
      {"heading", Quantity::kHeadingError, std::nullopt, std::nullopt, kNotFound},
      {"completion time", Quantity::kCompletionTime, 8.0, 8.0,
       "seed paper Section 5.2: the descent 'should be completed in under eight seconds' "
       "(not an ADS-33E figure)"},
  };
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
  double max_long = 0, max_lat = 0, max_alt = 0, max_psi = 0;
  size_t count = 0;
  const Eigen::Vector3d p_end = reference.Evaluate(t_end).p_E;
  // For the completion time the end point moves with the reference frame (the ship).
  double completion = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (size_t k = 0; k < n; ++k) {
    const double t = flown.time[k];
    if (k > 0 && !(t > flown.time[k - 1]))
      throw std::invalid_argument("ads33::CheckMte: times must increase (sample " +
                                  std::to_string(k) + ")");
    if (t < t_start) continue;
    const auto ref = reference.Evaluate(t);
    const Eigen::Vector3d e = flown.p_E[k] - ref.p_E;
    const double c = std::cos(ref.psi), s = std::sin(ref.psi);
    if (t <= t_end) {
      ++count;
      max_long = std::max(max_long, std::abs(c * e.x() + s * e.y()));
      max_lat = std::max(max_lat, std::abs(-s * e.x() + c * e.y()));
      max_alt = std::max(max_alt, std::abs(e.z()));
      max_psi = std::max(max_psi, std::abs(WrapAngle(flown.psi[k] - ref.psi)));
    }
    const Eigen::Vector3d end_now = p_end + reference.reference_velocity_E() * (t - t_end);
    const bool in = (flown.p_E[k] - end_now).norm() <= spec.completion_radius;
    if (in && !inside) completion = t - t_start;
    if (!in) completion = std::numeric_limits<double>::infinity();
    inside = in;
  }
  if (count == 0)
    throw std::invalid_argument("ads33::CheckMte: no samples in the window [t_start, t_end]");
  std::vector<CriterionResult> out;
  for (const auto& cr : spec.criteria) {
    CriterionResult r;
    r.name = cr.name;
    r.quantity = cr.quantity;
    r.desired = cr.desired;
    r.adequate = cr.adequate;
    r.note = cr.source;
    switch (cr.quantity) {
      case Quantity::kLongitudinalError: r.measured = max_long; break;
      case Quantity::kLateralError: r.measured = max_lat; break;
      case Quantity::kAltitudeError: r.measured = max_alt; break;
      case Quantity::kHeadingError: r.measured = max_psi; break;
      case Quantity::kCompletionTime: r.measured = completion; break;
    }
    if (!cr.desired && !cr.adequate) r.rating = Rating::kNotEvaluated;
    else if (cr.desired && r.measured <= *cr.desired) r.rating = Rating::kDesired;
    else if (cr.adequate && r.measured <= *cr.adequate) r.rating = Rating::kAdequate;
    else if (cr.adequate || cr.desired) r.rating = Rating::kInadequate;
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
       << "): " << RatingName(r.rating);
    if (r.rating == Rating::kNotEvaluated) os << " [" << r.note << "]";
    os << "\n";
  }
  return os.str();
}

}  // namespace hfm::control::ads33
