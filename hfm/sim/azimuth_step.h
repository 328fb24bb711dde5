// The fixed main-rotor azimuth step of every time-stepping computation: trim, simulation,
// linearisation and coupling (seed Table 2: delta_psi = 2 pi / N, dt = delta_psi / Omega).
// One validated type, so that a step is checked once, where it enters (file, command line,
// API), and every user sees the same allowed range.
#pragma once

#include <cmath>
#include <string>

namespace hfm::sim {

class AzimuthStep {
 public:
  /// The allowed range of delta_psi [deg]. The step must also divide one revolution into a
  /// whole number of steps (trim and the residual cancellation average over one revolution).
  static constexpr double kMinDeg = 0.01;
  static constexpr double kMaxDeg = 30.0;

  /// Throws common::InputError naming the value and the allowed range if delta_psi_deg is
  /// not finite, outside [kMinDeg, kMaxDeg] or does not divide 360 deg into whole steps.
  static AzimuthStep FromDegrees(double delta_psi_deg);
  /// N steps per revolution; throws common::InputError if the step is out of range.
  static AzimuthStep FromStepsPerRevolution(int steps_per_revolution);

  /// delta_psi [rad].
  double rad() const { return rad_; }
  /// delta_psi [deg].
  double deg() const { return deg_; }
  /// N = 2 pi / delta_psi.
  int steps_per_revolution() const { return steps_per_revolution_; }
  /// dt = delta_psi / Omega [s] for the main-rotor speed Omega [rad/s] (> 0).
  double CalcTimeStep(double rotor_speed_rad_per_s) const;

  /// "the azimuth step, a number of degrees in [0.01, 30] that divides 360 into whole steps".
  static std::string Describe();

  friend bool operator==(const AzimuthStep&, const AzimuthStep&) = default;

 private:
  AzimuthStep(double deg, double rad, int steps) : deg_(deg), rad_(rad), steps_per_revolution_(steps) {}
  double deg_;
  double rad_;
  int steps_per_revolution_;
};

}  // namespace hfm::sim
