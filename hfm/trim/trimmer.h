// Trim of straight flight (seed Section 3.1, eq. (5)-(10)).
//
// Full trim: Newton iteration on x = (theta_0, theta_1c, theta_1s, Theta, Phi, theta_0T) so
// that f = (F_x, F_y, F_z, L, M, N), the loads on the body about the CG with gravity included,
// averaged over one main-rotor revolution once the blade flapping and the inflow are periodic,
// vanish. The body is held at the trim velocity while the rotor states are integrated (so the
// averaged loads are those of a periodic rotor). The Jacobian J = df/dx is by forward
// differences and recomputed at every iteration (seed: "The matrix is recalculated before each
// iteration to increase stability and convergence speed"); dx = -J^-1 f, limited in size.
//
// Hybrid trim (eq. (9)-(10)): the attitudes are frozen at a previous trim and
// x = (theta_0, theta_1c, theta_1s, theta_0T), f = (F_z, L, M, N), with the aerodynamic loads
// from a pluggable loads source (CFD); the Jacobian is that of the built-in model about the
// previous trim (seed Section 5: CFD Jacobians are too expensive, HFM's are used).
//
// An unconverged trim is returned as a result with diagnostics (converged = false), not thrown.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hfm/loads/loads_source.h"
#include "hfm/sim/integrator.h"
#include "hfm/vehicle/helicopter.h"

namespace hfm::trim {

using Vector6 = Eigen::Matrix<double, 6, 1>;

/// Straight flight at constant velocity.
struct TrimCondition {
  double speed{};       ///< Horizontal ground speed along the heading [m/s].
  double heading{};     ///< Psi [rad].
  double climb_rate{};  ///< Vertical speed, positive up [m/s].
};

struct TrimConfig {
  sim::AzimuthStep azimuth_step{sim::AzimuthStep::FromDegrees(1.0)};  ///< Main-rotor azimuth step (1 deg).
  sim::IntegrationMethod method{sim::IntegrationMethod::kRk4};
  int max_iterations{30};
  double force_tolerance{2e-4};   ///< Converged when |F| < tol * weight ...
  double moment_tolerance{2e-4};  ///< ... and |M| < tol * weight * main-rotor radius.
  int settle_revolutions{2};      ///< Revolutions before the first average of an evaluation.
  int max_average_revolutions{8}; ///< Averaging repeated until two successive agree.
  /// Finite-difference steps of the trim variables [rad].
  Vector6 perturbation{(Vector6() << 0.002, 0.002, 0.002, 0.002, 0.002, 0.002).finished()};
  double max_step{0.05};          ///< Largest Newton update per variable [rad].
};

struct TrimIteration {
  int iteration{};
  Vector6 variables;  ///< (theta_0, theta_1c, theta_1s, Theta, Phi, theta_0T) [rad]
  Vector6 residual;   ///< (F_x, F_y, F_z [N], L, M, N [N m])
  double force_error{};   ///< |F| [N]
  double moment_error{};  ///< |M| [N m]
};

struct TrimResult {
  bool converged{false};
  std::string message;
  TrimCondition condition;
  Vector6 variables{Vector6::Zero()};  ///< (theta_0, theta_1c, theta_1s, Theta, Phi, theta_0T)
  Eigen::VectorXd controls;            ///< (theta_0, theta_1c, theta_1s, theta_0T) [rad]
  Eigen::VectorXd state;               ///< Full periodic state at the end of the average.
  Vector6 residual{Vector6::Zero()};   ///< Averaged loads at the solution.
  Eigen::Matrix<double, 6, 6> jacobian{Eigen::Matrix<double, 6, 6>::Zero()};
  std::vector<TrimIteration> log;
  double main_rotor_power{};  ///< Averaged [W].
  double tail_rotor_power{};  ///< Averaged [W].
  double main_rotor_thrust{}; ///< Averaged [N].
  double tail_rotor_thrust{}; ///< Averaged [N].
  int model_evaluations{};
};

/// Full 6x6 trim. initial (optional) supplies the starting variables and rotor state.
TrimResult CalcTrim(const vehicle::Helicopter& helicopter, const vehicle::Environment& env,
                    const TrimCondition& condition, const TrimConfig& config = {},
                    const TrimResult* initial = nullptr);

/// Hybrid 4x4 trim with loads from `loads` (seed eq. (9)-(10)), starting from `previous`.
TrimResult CalcHybridTrim(const vehicle::Helicopter& helicopter, const vehicle::Environment& env,
                          const TrimResult& previous, loads::LoadsSource& loads,
                          const TrimConfig& config = {});

/// A starting guess for the trim variables at a speed (hover-like collective, small
/// attitudes), used when no previous trim is given.
Vector6 MakeTrimGuess(const vehicle::Helicopter& helicopter, const TrimCondition& condition);

/// Body state (12 rigid-body entries) of straight flight with the given attitudes.
Eigen::Matrix<double, 12, 1> CalcTrimBodyState(const TrimCondition& condition, double theta,
                                               double phi);

}  // namespace hfm::trim
