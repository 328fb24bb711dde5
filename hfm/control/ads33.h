// ADS-33E-PRF ("Handling Qualities Requirements for Military Rotorcraft", US Army, 2000)
// mission-task-element (MTE) performance checks for the two landing segments the seed flies
// (Section 5.2, Figs 12-13): the lateral reposition (B-C) and the vertical manoeuvre
// (descent, C-D); and for the hover MTE. Given a flown time history and the reference
// trajectory, each criterion reports the measured value, its desired and adequate limits,
// the rating and where the limits come from.
//
// Figures (data/ads33e/README.md): ADS-33E-PRF Section 3.11, Cargo/Utility rotorcraft, good
// visual environment, as reproduced by two NASA papers: Malpica et al. 2023 (lateral
// reposition, their Table 3; hover, their Table 2) and Altamirano et al. 2023 (vertical
// maneuver, their Table 11). The sub-paragraph numbers (3.11.x) of the standard are not cited:
// the data give Section 3.11 only. 1 ft = 0.3048 m.
//
// How they are applied (as in the seed, Section 5.2): the seed's manoeuvres are shorter than
// the standard's (18 m instead of 400 ft; 10 m instead of 25 ft), and it checks them "within
// the tolerance set for similar manoeuvres in the ADS33 document". So the position, altitude
// and heading bands of the standard apply as they are, as half-widths about the reference
// trajectory; the standard's completion times belong to its own distances and are not
// applied. The descent's time limit is the seed's own: complete within 8 s (a separate
// criterion, labelled as the seed's).
//
// For plots (seed Figs 12-13 shade the bands): every band criterion (IsBand) says which
// tracking error it bounds (Quantity; CalcTrackingError computes it exactly as CheckMte does),
// the desired and adequate half-widths about zero error (|error| <= desired is desired
// performance), and in its CriterionResult the time interval [band_start_time,
// band_end_time] over which it applies. Shade, on a plot of that error against time, the
// inner band +-desired and the outer band +-adequate over that interval (or the same
// half-widths about the reference signal on a plot of the flown signal).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hfm/control/trajectory.h"

namespace hfm::control::ads33 {

/// What a criterion measures over its evaluation interval. Errors are flown minus reference;
/// horizontal errors are resolved in the frame of the reference heading psi_ref (x along
/// psi_ref, y to its right); altitude is positive up. For the ship's heading 0 the
/// longitudinal error is the x_e error, the lateral error the y_e error and the altitude
/// error minus the z_e error.
enum class Quantity {
  kLongitudinalError,  ///< max |error along the reference heading| [m]
  kLateralError,       ///< max |error across the reference heading| [m]
  kHorizontalError,    ///< max horizontal distance from the reference, sqrt(lon^2 + lat^2) [m]
  kAltitudeError,      ///< max |altitude error| over the whole window [m]
  kEndAltitudeError,   ///< max |altitude error| over the final hold only: from the time the
                       ///< reference reaches its end point (and stays) until t_end [m]
  kHeadingError,       ///< max |heading error| (wrapped to [-pi, pi]) [rad]
  kCompletionTime,     ///< Time from the start of the manoeuvre until the aircraft is within
                       ///< MteSpec::completion_radius of the end point and stays there [s].
};

/// True for the quantities that are bands about the reference (all but kCompletionTime).
bool IsBand(Quantity quantity);

/// Printable name of the quantity, with the unit of CalcTrackingError / limits, e.g.
/// "longitudinal error [m]", "heading error [rad]", "completion time [s]".
std::string QuantityName(Quantity quantity);

/// The signed tracking error a band criterion bounds, at one instant: flown (p_E, psi)
/// against the reference sample `ref` (for kHorizontalError the distance, >= 0).
/// Units: m, or rad for kHeadingError. Throws std::invalid_argument for kCompletionTime.
double CalcTrackingError(Quantity quantity, const TrajectorySample& ref,
                         const Eigen::Vector3d& p_E, double psi);

struct Criterion {
  std::string name;  ///< e.g. "altitude".
  Quantity quantity{Quantity::kAltitudeError};
  /// Desired performance: for a band (IsBand), the half-width of the band about the reference,
  /// |error| <= desired, in SI units (m; rad for heading); for kCompletionTime the time limit
  /// [s]. std::nullopt: no figure applies (reported as not evaluated, with the measured value).
  std::optional<double> desired;
  std::optional<double> adequate;  ///< Adequate performance, as `desired`; >= desired.
  std::string source;              ///< Where the limits come from (document, table), or why none.
};

struct MteSpec {
  std::string name;
  std::vector<Criterion> criteria;
  double completion_radius{1.0};  ///< [m] radius around the end point for kCompletionTime.
};

/// Lateral reposition (ADS-33E-PRF Section 3.11, Lateral reposition MTE; Malpica et al. 2023,
/// Table 3): longitudinal track +-3.048 m / +-6.096 m (10 / 20 ft), altitude +-3.048 m /
/// +-4.572 m (10 / 15 ft), heading +-10 / +-15 deg (desired / adequate); the completion time
/// is measured but not rated (the standard's 18 s / 22 s are for 400 ft; the seed gives none).
MteSpec MakeLateralRepositionSpec();
/// Vertical manoeuvre (ADS-33E-PRF Section 3.11, Vertical maneuver MTE; Altamirano et al. 2023,
/// Table 11), applied to the descent: longitudinal and lateral position +-0.914 m / +-1.829 m
/// (3 / 6 ft), altitude at the end point (kEndAltitudeError) +-0.914 m / +-1.829 m, heading
/// +-5 / +-10 deg; plus the seed's "complete within 8 s" (seed Section 5.2, desired =
/// adequate = 8 s) in place of the standard's 13 s / 18 s for 25 ft.
MteSpec MakeDescentSpec();
/// Hover (ADS-33E-PRF Section 3.11, Hover MTE; Malpica et al. 2023, Table 2): horizontal
/// position +-0.914 m / +-1.829 m (3 / 6 ft), altitude +-0.610 m / +-1.219 m (2 / 4 ft),
/// heading +-5 / +-10 deg, time to stabilise 5 s / 8 s (kCompletionTime from t_start, the
/// start of the deceleration, to within completion_radius = 0.914 m, the desired position
/// band, of the hover point). The standard holds the hover 30 s: pass that hold as the window.
MteSpec MakeHoverSpec();

/// A flown time history (same length vectors, increasing times).
struct FlownHistory {
  std::vector<double> time;             ///< [s]
  std::vector<Eigen::Vector3d> p_E;     ///< NED position [m]
  std::vector<double> psi;              ///< Heading [rad]
};

enum class Rating { kDesired, kAdequate, kInadequate, kNotEvaluated };
std::string RatingName(Rating rating);  ///< "desired", "adequate", "inadequate", "not evaluated"

struct CriterionResult {
  std::string name;
  Quantity quantity{};
  double measured{};                 ///< SI; +inf for a completion never reached.
  std::optional<double> desired, adequate;  ///< As in Criterion (band half-widths, SI).
  Rating rating{Rating::kNotEvaluated};
  std::string note;                  ///< The source of the limits (Criterion::source).
  /// The interval the criterion was evaluated over [s] (absolute times of the history): the
  /// window [t_start, t_end], or for kEndAltitudeError the final hold [t_arrive, t_end].
  /// Plots shade the band over this interval.
  double band_start_time{};
  double band_end_time{};
};

/// Evaluates every criterion of `spec` over [t_start, t_end] of `flown` against `reference`.
/// The manoeuvre starts at t_start (completion time is measured from it) and its end point is
/// reference.Evaluate(t_end). Rating: measured <= desired -> desired, else <= adequate ->
/// adequate, else inadequate; no limits -> not evaluated. Throws std::invalid_argument on
/// inconsistent histories, a window with no samples, or (with a kEndAltitudeError criterion)
/// a reference that is not at its end point at t_end.
std::vector<CriterionResult> CheckMte(const MteSpec& spec, const Trajectory& reference,
                                      const FlownHistory& flown, double t_start, double t_end);

/// One line per criterion, with the source of its limits: "altitude: 0.420 m (desired <=
/// 3.048 m, adequate <= 4.572 m): desired [ADS-33E-PRF Section 3.11, ...]".
std::string FormatResults(const std::vector<CriterionResult>& results);

}  // namespace hfm::control::ads33
