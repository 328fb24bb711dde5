#include "hfm/sim/azimuth_step.h"

#include <stdexcept>

#include "common/error.h"
#include "common/text.h"
#include "common/units.h"

namespace hfm::sim {

std::string AzimuthStep::Describe() {
  return "an azimuth step in degrees, in [" + common::FormatDouble(kMinDeg) + ", " +
         common::FormatDouble(kMaxDeg) + "], that divides 360 deg into whole steps";
}

AzimuthStep AzimuthStep::FromDegrees(double delta_psi_deg) {
  const std::string given = "azimuth step " + common::FormatDouble(delta_psi_deg) + " deg";
  if (!std::isfinite(delta_psi_deg) || delta_psi_deg < kMinDeg || delta_psi_deg > kMaxDeg)
    throw common::InputError(given + ": expected " + Describe());
  const double n = 360.0 / delta_psi_deg;
  const double n_whole = std::round(n);
  if (std::abs(n - n_whole) > 1e-9 * n_whole)
    throw common::InputError(given + " gives " + common::FormatDouble(n) +
                             " steps per revolution: expected " + Describe());
  // The radian value is the degree value converted once (not 2 pi / N), so that results do
  // not depend on which constructor made the step.
  return AzimuthStep(delta_psi_deg, common::DegToRad(delta_psi_deg), static_cast<int>(n_whole));
}

AzimuthStep AzimuthStep::FromStepsPerRevolution(int steps_per_revolution) {
  if (steps_per_revolution < 12 || steps_per_revolution > 36000)
    throw common::InputError(std::to_string(steps_per_revolution) +
                             " steps per revolution: expected an integer in [12, 36000] (" +
                             Describe() + ")");
  return FromDegrees(360.0 / steps_per_revolution);
}

double AzimuthStep::CalcTimeStep(double rotor_speed_rad_per_s) const {
  if (!(rotor_speed_rad_per_s > 0.0) || !std::isfinite(rotor_speed_rad_per_s))
    throw std::invalid_argument("AzimuthStep::CalcTimeStep: the rotor speed must be positive");
  return rad_ / rotor_speed_rad_per_s;
}

}  // namespace hfm::sim
