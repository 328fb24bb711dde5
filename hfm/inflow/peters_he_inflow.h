// Peters-He three-state dynamic inflow for one rotor disk (seed paper ref. 59: Peters & He,
// JAHS 36(3), 1991; the three-state form is the Pitt-Peters / Peters-HaQuang model:
// Pitt & Peters, Vertica 5, 1981; Peters & HaQuang, JAHS 33(4), 1988; reviewed in Chen,
// NASA TM 102219, 1990, and Gaonkar & Peters, Vertica 12, 1988).
// Immutable; the caller owns the state x = (lambda_0, lambda_1s, lambda_1c).
//
// Equations (non-dimensional time psi = Omega t):
//   M dx/dpsi + [V] L^-1 x = C,    C = (C_T, C_1s, C_1c),    [V] = diag(V_T, V, V)
//   M = diag(m_0, 16/(45 pi), 16/(45 pi))
//   L = [ 1/2           0            -15 pi X/64  ]
//       [ 0             2 (1 + X^2)   0           ]        X = tan(chi/2)
//       [ 15 pi X/64    0             2 (1 - X^2) ]
// with total inflow lambda = lambda_free + lambda_0, wake skew chi = atan2(mu, lambda), the
// mass-flow parameters V_T = sqrt(mu^2 + lambda^2) (lambda_0 row) and
// V = (mu^2 + lambda (lambda + lambda_0)) / V_T (harmonic rows). In hover V_T = lambda_0 and
// V = 2 lambda_0, so L = diag(1/2, 2, 2) reproduces momentum theory: lambda_0 = sqrt(C_T/2)
// and lambda_1c = 2 C_1c / V = C_1c / lambda_0. In terms of chi, 2 (1 + X^2) = 4/(1 + cos chi)
// and 2 (1 - X^2) = 4 cos chi/(1 + cos chi), the form printed by Peters & HaQuang.
//
// Sign convention (the one this class fixes for the whole project):
//  - inflow ratios are positive opposite to thrust ("down" through a main rotor);
//  - C_1s, C_1c are the first sine/cosine moments of the thrust loading in the hub-wind frame W,
//    psi_W = 0 pointing DOWNWIND (x_W), psi_W increasing in the sense of rotation;
//  - lambda_i(r_bar, psi_W) = lambda_0 + r_bar (lambda_1s sin psi_W + lambda_1c cos psi_W), so a
//    positive lambda_1c means more inflow at the downwind (rear) side of the disk. In forward
//    flight with C_1s = C_1c = 0 the steady state is lambda_1c / lambda_0 = (15 pi/32) tan(chi/2)
//    > 0: Glauert's longitudinal inflow gradient with the Pitt-Peters factor.
//  - With the moments signed as first moments (so that the diagonal of L is positive), the
//    wake-skew coupling is antisymmetric: thrust raises the inflow at the rear (L_31 > 0) and a
//    load concentrated at the rear lowers the mean inflow (L_13 < 0), because the wake of the
//    rear of the disk is convected away from it. The literature writes the pair with equal
//    signs only when C_M is a pitching moment (nose up positive, the opposite sign of C_1c);
//    Peters & HaQuang's L_13 = -15 pi/64 sqrt((1 - sin a)/(1 + sin a)) is this -15 pi X/64.
//
// Apparent mass of lambda_0 (ApparentMass):
//  - kPetersHe (default): m_0 = 128/(75 pi) ~ 0.543. This is the value of the Peters-He
//    finite-state theory (the seed's ref. 59) for its lowest state written in terms of uniform
//    inflow, identical to the "corrected" Pitt-Peters value; the seed says it uses Peters-He,
//    so the default follows it.
//  - kPittPeters: m_0 = 8/(3 pi) ~ 0.849, the potential-flow apparent mass of an impermeable disk
//    (Tuckerman), used by the original Pitt-Peters derivation.
//  The harmonic apparent masses are 16/(45 pi) in both. The choice changes transients (the
//  hover time constant is m_0 / (2 V)) but not the steady state.
//
// Guards:
//  - V_T and V are floored at kMinMassFlow (1e-6, i.e. 1e-6 Omega R) so that a start from zero
//    inflow in hover (V_T = 0) divides by nothing; the floor is far below any physical inflow.
//  - chi is clamped to [0, max_wake_skew]. The default pi/2 (edgewise flow) is the largest
//    angle for which the model's influence coefficients stay physical (2 (1 - X^2) >= 0); a
//    negative total inflow (windmill/vortex-ring states in descent), where atan2 gives chi >
//    pi/2, is treated as edgewise flow. The model is outside its validity there anyway.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "common/units.h"

namespace hfm::inflow {

enum class ApparentMass {
  kPetersHe,    ///< m_0 = 128/(75 pi) (Peters-He finite-state theory; default).
  kPittPeters,  ///< m_0 = 8/(3 pi) (impermeable-disk potential-flow apparent mass).
};

struct PetersHeConfig {
  ApparentMass apparent_mass = ApparentMass::kPetersHe;
  /// Largest wake skew angle used in the influence matrix [rad], in [0, pi/2].
  double max_wake_skew = common::kPi / 2.0;
};

/// Non-dimensional inputs, normalised by Omega R (velocities), rho pi R^2 (Omega R)^2 (thrust),
/// and rho pi R^2 (Omega R)^2 R (moments).
struct PetersHeInput {
  double mu{};           ///< In-plane airspeed at the hub / (Omega R), >= 0 [-].
  double lambda_free{};  ///< Free-stream inflow through the disk (component of the relative air
                         ///< velocity normal to the disk, positive opposite to thrust, i.e.
                         ///< "down" through a main rotor) / (Omega R) [-].
  double C_T{};          ///< Thrust coefficient, positive along the thrust axis [-].
  double C_1s{};  ///< First sine moment of the thrust loading: sum dT r_bar sin(psi_W) /
                  ///< (rho pi R^2 (Omega R)^2 R) [-].
  double C_1c{};  ///< First cosine moment: sum dT r_bar cos(psi_W) / (...) [-]; psi_W = 0 points
                  ///< DOWNWIND (x_W).
};

/// Mass-flow parameters and wake skew at one state (for tests, logs and linearisation).
struct PetersHeMassFlow {
  double V_T{};  ///< Total flow through the disk sqrt(mu^2 + lambda^2), floored [-].
  double V{};    ///< Harmonic mass-flow parameter (mu^2 + lambda (lambda + lambda_0))/V_T [-].
  double chi{};  ///< Wake skew angle used, after clamping [rad].
};

class PetersHeInflow final {
 public:
  static constexpr int kNumStates = 3;  // lambda_0, lambda_1s, lambda_1c [-]
  /// Floor on V_T and V [-] (see the header comment).
  static constexpr double kMinMassFlow = 1e-6;
  static constexpr double kApparentMassPetersHe = 128.0 / (75.0 * common::kPi);
  static constexpr double kApparentMassPittPeters = 8.0 / (3.0 * common::kPi);
  static constexpr double kApparentMassHarmonic = 16.0 / (45.0 * common::kPi);

  /// Throws std::invalid_argument if max_wake_skew is outside [0, pi/2].
  explicit PetersHeInflow(PetersHeConfig config = {});

  const PetersHeConfig& config() const { return config_; }
  /// Apparent mass m_0 of lambda_0 for the configured form [-].
  double apparent_mass_0() const { return m0_; }

  /// dx/dpsi (psi = Omega t); multiply by Omega for dx/dt.
  /// Throws std::invalid_argument if an input is not finite or in.mu is negative.
  Eigen::Vector3d CalcStateDerivatives(const PetersHeInput& in, const Eigen::Vector3d& x) const;

  /// Induced inflow ratio (positive opposite to thrust) at r_bar in [0, 1] and azimuth psi_W
  /// [rad] in the hub-wind frame W (0 = downwind):
  /// lambda_i = lambda_0 + r_bar (lambda_1s sin psi_W + lambda_1c cos psi_W).
  static double CalcInducedInflowRatio(const Eigen::Vector3d& x, double r_bar, double psi_W) {
    return x[0] + r_bar * (x[1] * std::sin(psi_W) + x[2] * std::cos(psi_W));
  }

  /// Steady state for given loads: solves lambda_0 = C_T/(2 V_T) - (15 pi X/64) C_1c / V
  /// (V_T, V and X depend on lambda_0) by safeguarded Newton iteration, then
  /// lambda_1s = 2 (1 + X^2) C_1s / V and lambda_1c = (15 pi X/64) C_T/V_T + 2 (1 - X^2) C_1c/V.
  /// For trim initial guesses and tests. Throws std::invalid_argument like CalcStateDerivatives.
  Eigen::Vector3d CalcSteadyState(const PetersHeInput& in) const;

  /// Mass-flow parameters and clamped wake skew at uniform inflow state lambda_0.
  PetersHeMassFlow CalcMassFlow(const PetersHeInput& in, double lambda_0) const;

  /// Influence matrix L at wake skew chi [rad] (used as given, no clamping).
  static Eigen::Matrix3d CalcInfluenceMatrix(double chi);

 private:
  PetersHeConfig config_;
  double m0_;
};

}  // namespace hfm::inflow
