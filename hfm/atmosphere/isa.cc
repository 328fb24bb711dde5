#include "hfm/atmosphere/isa.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/units.h"

namespace hfm::atmosphere {

double CalcSutherlandViscosity(double temperature) {
  return kSutherlandBeta * temperature * std::sqrt(temperature) /
         (temperature + kSutherlandTemperature);
}

AtmosphereState CalcIsa(double altitude_m_geopotential, double temperature_offset) {
  const double h = altitude_m_geopotential;
  if (!(h >= kMinAltitude && h <= kMaxAltitude)) {
    std::ostringstream os;
    os << "CalcIsa: altitude " << h << " m (geopotential) is outside the modelled ISA range ["
       << kMinAltitude << ", " << kMaxAltitude << "] m";
    throw std::invalid_argument(os.str());
  }
  if (!(std::abs(temperature_offset) <= kMaxTemperatureOffset)) {
    std::ostringstream os;
    os << "CalcIsa: temperature offset " << temperature_offset << " K is outside ["
       << -kMaxTemperatureOffset << ", " << kMaxTemperatureOffset << "] K";
    throw std::invalid_argument(os.str());
  }
  // g_0 / (R L) and the tropopause state follow from the defining constants (ISO 2533 eq. for
  // a layer with non-zero gradient: p = p_b (T / T_b)^(-g_0 / (R L))).
  const double exponent = -common::kStandardGravity / (kSpecificGasConstantAir * kTroposphereLapseRate);
  const double T_tropopause = kSeaLevelTemperature + kTroposphereLapseRate * kTropopauseAltitude;
  double T_standard, p;
  if (h <= kTropopauseAltitude) {
    T_standard = kSeaLevelTemperature + kTroposphereLapseRate * h;
    p = kSeaLevelPressure * std::pow(T_standard / kSeaLevelTemperature, exponent);
  } else {
    // Isothermal layer: p = p_b exp(-g_0 (H - H_b) / (R T_b)).
    const double p_tropopause =
        kSeaLevelPressure * std::pow(T_tropopause / kSeaLevelTemperature, exponent);
    T_standard = T_tropopause;
    p = p_tropopause * std::exp(-common::kStandardGravity * (h - kTropopauseAltitude) /
                                (kSpecificGasConstantAir * T_tropopause));
  }
  AtmosphereState s;
  s.temperature = T_standard + temperature_offset;
  s.pressure = p;
  s.density = p / (kSpecificGasConstantAir * s.temperature);
  s.speed_of_sound = std::sqrt(kRatioOfSpecificHeats * kSpecificGasConstantAir * s.temperature);
  s.dynamic_viscosity = CalcSutherlandViscosity(s.temperature);
  return s;
}

}  // namespace hfm::atmosphere
