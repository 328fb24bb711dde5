// Linear time-invariant model about a trim point (seed paper eqs (17)-(19)):
//   d(dx)/dt = A dx + B du,   dy = C dx + D du,
// with dx = x - x*, du = u - u*, dy = y - y*, every state, control and output named with its
// unit, and the trim point (x*, u*, flight condition) it came from. Immutable; validated on
// construction (std::invalid_argument on inconsistent sizes or non-finite entries).
//
// File format (JSON through nlohmann::json, read/written by ReadLinearModelFile /
// WriteLinearModelFile, so that MATLAB's jsondecode and Python's json.load read it directly):
//
//   {
//     "format": "hfm-linear-model",          // required, exactly this
//     "version": 1,                          // required, 1
//     "description": "Sea King, 10 m/s",     // optional string
//     "states":   [{"name": "u", "unit": "m/s"}, ...],     // n entries, unique names
//     "controls": [{"name": "theta_0", "unit": "rad"}, ...],  // m entries
//     "outputs":  [{"name": "u_e", "unit": "m/s"}, ...],    // optional, p entries
//     "A": [[...], ...],                     // n rows of n numbers
//     "B": [[...], ...],                     // n rows of m numbers
//     "C": [[...], ...],                     // p rows of n numbers (only with "outputs")
//     "D": [[...], ...],                     // p rows of m numbers (only with "outputs")
//     "trim": {
//       "state":    [...],                   // n numbers, x*, units of "states"
//       "controls": [...],                   // m numbers, u*, units of "controls"
//       "outputs":  [...],                   // p numbers, y* (optional, only with "outputs")
//       "flight_condition": [{"name": "forward_speed", "unit": "m/s", "value": 10.0}, ...]
//     }
//   }
//
// Rows of a matrix are arrays ("A"[i][j] is row i, column j). Matrices with no columns or
// rows are written as [] (or as n empty rows). Unknown keys are errors (a typo must not be
// ignored; "did you mean" is offered), and so are duplicate keys. Numbers must be finite
// (1e999 is refused). Numbers are written as the shortest text that reads back as the same
// double, so a written model reads back bitwise equal.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hfm/core/vector_layout.h"

namespace hfm::linear {

/// A named scalar of the flight condition, e.g. {"forward_speed", "m/s", 10.0}.
struct FlightConditionEntry {
  std::string name;
  std::string unit;
  double value{};
};

/// The operating point a linear model was taken about.
struct TrimPoint {
  Eigen::VectorXd state;     ///< x*, in the units of the state layout.
  Eigen::VectorXd controls;  ///< u*, in the units of the control layout.
  Eigen::VectorXd outputs;   ///< y* (empty if the model has no outputs).
  std::vector<FlightConditionEntry> flight_condition;

  /// The value of a flight-condition entry, if present.
  std::optional<double> FindFlightCondition(const std::string& name) const;
};

class LinearModel {
 public:
  /// State-space model without outputs.
  LinearModel(VectorLayout states, VectorLayout controls, Eigen::MatrixXd A, Eigen::MatrixXd B,
              TrimPoint trim, std::string description = {});
  /// State-space model with outputs dy = C dx + D du.
  LinearModel(VectorLayout states, VectorLayout controls, VectorLayout outputs,
              Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D,
              TrimPoint trim, std::string description = {});

  int num_states() const { return states_.size(); }
  int num_controls() const { return controls_.size(); }
  int num_outputs() const { return outputs_.size(); }
  bool has_outputs() const { return outputs_.size() > 0; }
  const VectorLayout& states() const { return states_; }
  const VectorLayout& controls() const { return controls_; }
  const VectorLayout& outputs() const { return outputs_; }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }  ///< p x n (0 x n without outputs).
  const Eigen::MatrixXd& D() const { return D_; }  ///< p x m (0 x m without outputs).
  const TrimPoint& trim() const { return trim_; }
  const std::string& description() const { return description_; }

 private:
  void Validate() const;

  VectorLayout states_, controls_, outputs_;
  Eigen::MatrixXd A_, B_, C_, D_;
  TrimPoint trim_;
  std::string description_;
};

// ---------------------------------------------------------------------------------------
// Modes.
//
// Heuristic mode identification (documented here, implemented in linear_model.cc). For each
// eigenvalue lambda (one per complex-conjugate pair) with right eigenvector v:
//  1. Only the rigid-body states are looked at, recognised by name: u v w [m/s],
//     p q r [rad/s], Phi Theta Psi [rad] (or phi theta psi) (positions x_e y_e z_e are ignored: they only add
//     the neutral integrator modes). Components are made comparable ("angle-like") by
//     dividing the velocities by a reference speed V_ref = max(|forward_speed|, 10 m/s)
//     (a perturbation velocity over V_ref is an incidence/sideslip angle) and the rates by
//     max(|lambda|, 0.1 1/s) (a rate over the mode's speed is the angle it sweeps). The
//     "content" of each state is |scaled component|^2 / sum over all rigid-body states.
//  2. Longitudinal content = u + w + q + Theta; lateral = v + p + r + Phi + Psi. The larger
//     picks the plane.
//  3. Modes with |lambda| < 1e-6 1/s are neutral: "heading" if Psi dominates, "position"
//     if the position states dominate the unscaled eigenvector, otherwise "neutral".
//  4. Longitudinal: oscillatory -> "phugoid" if u + Theta content > w + q content, else
//     "short period"; real -> "heave subsidence" (w largest), "pitch subsidence" (q or
//     Theta largest), "surge subsidence" (u largest).
//     Lateral: oscillatory -> "Dutch roll" if v + r (+ Psi) content > p + Phi content, else
//     "roll oscillation" (the hover lateral phugoid); real -> "sideslip subsidence" (v
//     above p + Phi and r + Psi), "spiral" (slow, |lambda| < 0.3 1/s, with Phi + Psi >= p + r),
//     else "roll subsidence" (p + Phi >= r + Psi) or "yaw subsidence".
//  5. If no rigid-body state is found by name the mode is "unidentified".
// This is a naming aid for printing, not a modal analysis: strongly coupled helicopter modes
// (hover phugoid with roll, coupled roll/pitch) get the name of their dominant content.

// Eigenvalues of a real matrix. An eigensolver returns a real root with a round-off
// imaginary part (e.g. -0.428 + 1.6e-22i, or -1.6e-22i for its twin); such a root is taken as
// real when |Im lambda| <= kRealRootTolerance |lambda|, and its Im is then set to exactly 0.
// Other roots come in complex-conjugate pairs, represented by the member with Im > 0.

/// Relative tolerance of IsRealRoot [-].
inline constexpr double kRealRootTolerance = 1e-9;

/// |Im lambda| <= kRealRootTolerance * |lambda| (true for lambda = 0).
bool IsRealRoot(std::complex<double> lambda);

/// The eigenvalues of a real matrix, in input order: each real root (IsRealRoot) once with
/// Im = 0, each complex pair once as its member with Im > 0 (members with Im < 0 dropped).
/// Real roots count once and pairs twice towards the matrix order.
std::vector<std::complex<double>> CollapseConjugatePairs(const Eigen::VectorXcd& eigenvalues);

/// "-0.428" for a real root (IsRealRoot), "-0.1 +- 0.53i" for a pair (|Im| printed), with
/// `significant_digits` significant digits.
std::string FormatEigenvalue(std::complex<double> lambda, int significant_digits = 5);

enum class ModeKind {
  kPhugoid, kShortPeriod, kHeaveSubsidence, kPitchSubsidence, kSurgeSubsidence,
  kDutchRoll, kRollOscillation, kRollSubsidence, kYawSubsidence, kSpiral,
  kSideslipSubsidence, kHeading, kPosition, kNeutral, kUnidentified,
};

/// Printable name, e.g. "Dutch roll".
std::string ModeKindName(ModeKind kind);

struct Mode {
  /// Im > 0 for a complex pair (one entry per pair), Im == 0 exactly for a real root
  /// (IsRealRoot) [1/s].
  std::complex<double> eigenvalue;
  ModeKind kind{ModeKind::kUnidentified};
  double natural_frequency{};  ///< |lambda| [rad/s].
  double damping_ratio{};      ///< -Re(lambda)/|lambda| (1 for a real stable root) [-].
  /// Time to half amplitude (stable) or to double amplitude (unstable), ln2/|Re| [s];
  /// infinite for a neutral mode.
  double time_to_half_or_double{};
  bool stable{};               ///< Re(lambda) < 0 (false for a neutral mode, |lambda| < 1e-6).
  Eigen::VectorXd content;  ///< Per state (model order), scaled |v_i|^2 normalised to sum 1.
};

/// Eigenvalues of A with the heuristic names above, sorted by increasing |lambda|: one mode
/// per real root and one per complex pair, so real modes + 2 x oscillatory modes = n.
std::vector<Mode> CalcModes(const LinearModel& model);

/// A multi-line table of the modes (eigenvalue, frequency, damping, name, dominant states).
std::string FormatModes(const LinearModel& model, const std::vector<Mode>& modes);

// ---------------------------------------------------------------------------------------
// Files (JSON, schema above). Errors are common::InputError naming the file, the key and what
// was expected (e.g. "lin.json: \"A\": expected 12 x 12 (states x states), got 11 rows");
// syntax errors give the line and column ("lin.json: line 3, column 7: syntax error ...").

LinearModel ReadLinearModelFile(const std::string& path);
LinearModel ParseLinearModelJson(const std::string& text, const std::string& source_name);
std::string FormatLinearModelJson(const LinearModel& model);
/// Written atomically (common::WriteFileAtomically).
void WriteLinearModelFile(const LinearModel& model, const std::string& path);

}  // namespace hfm::linear
