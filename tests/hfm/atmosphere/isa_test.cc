#include "hfm/atmosphere/isa.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "common/units.h"

using hfm::atmosphere::AtmosphereState;
using hfm::atmosphere::CalcIsa;
using Catch::Matchers::Contains;

namespace {
// Relative closeness; the published table values carry 5 significant digits, so a relative
// tolerance of 1e-4 is the table's rounding (half a unit in the 5th digit is 5e-5..5e-4 rel).
bool RelClose(double value, double expected, double rel) {
  return std::abs(value - expected) <= rel * std::abs(expected);
}
}  // namespace

TEST_CASE("ISA sea level matches ISO 2533 standard values", "[atmosphere]") {
  const AtmosphereState s = CalcIsa(0.0);
  CHECK(s.temperature == 288.15);
  CHECK(s.pressure == 101325.0);
  CHECK(RelClose(s.density, 1.225, 1e-6));  // 1.2250 kg/m^3 (ISO 2533, 5 digits)
  CHECK(std::abs(s.speed_of_sound - 340.294) < 5e-4);
  CHECK(RelClose(s.dynamic_viscosity, 1.7894e-5, 5e-5));
}

TEST_CASE("ISA matches ICAO Doc 7488 table at 5, 11, 15 and 20 km", "[atmosphere]") {
  struct Row {
    double h, T, p, rho, a;
  };
  // ICAO Doc 7488/3 Table 1 (geopotential altitude), 5 significant digits.
  const Row rows[] = {{5000.0, 255.65, 54020.0, 0.73612, 320.53},
                      {11000.0, 216.65, 22632.0, 0.36392, 295.07},
                      {15000.0, 216.65, 12045.0, 0.19367, 295.07},
                      {20000.0, 216.65, 5474.9, 0.088035, 295.07}};
  for (const Row& r : rows) {
    INFO("h = " << r.h);
    const AtmosphereState s = CalcIsa(r.h);
    CHECK(std::abs(s.temperature - r.T) < 1e-9);
    CHECK(RelClose(s.pressure, r.p, 1e-4));
    CHECK(RelClose(s.density, r.rho, 1e-4));
    CHECK(RelClose(s.speed_of_sound, r.a, 2e-5));
  }
}

TEST_CASE("ISA is continuous at the tropopause", "[atmosphere]") {
  const double h = hfm::atmosphere::kTropopauseAltitude;
  const AtmosphereState below = CalcIsa(h - 1e-7);
  const AtmosphereState above = CalcIsa(h + 1e-7);
  CHECK(RelClose(below.temperature, above.temperature, 1e-10));
  CHECK(RelClose(below.pressure, above.pressure, 1e-10));
  CHECK(RelClose(below.density, above.density, 1e-10));
}

TEST_CASE("ISA pressure obeys hydrostatics dp/dh = -rho g0 and the gas law", "[atmosphere]") {
  const double dh = 0.5;  // central difference; truncation error ~ (dh/H_scale)^2 ~ 1e-9
  for (double h : {-1500.0, 0.0, 3000.0, 7000.0, 10900.0, 11100.0, 15000.0, 19900.0}) {
    INFO("h = " << h);
    const AtmosphereState s = CalcIsa(h);
    const double dpdh = (CalcIsa(h + dh).pressure - CalcIsa(h - dh).pressure) / (2.0 * dh);
    CHECK(RelClose(dpdh, -s.density * common::kStandardGravity, 1e-7));
    CHECK(RelClose(s.pressure,
                   s.density * hfm::atmosphere::kSpecificGasConstantAir * s.temperature, 1e-14));
  }
}

TEST_CASE("ISA temperature offset keeps pressure and changes density by the gas law",
          "[atmosphere]") {
  const AtmosphereState standard = CalcIsa(2000.0);
  const AtmosphereState hot = CalcIsa(2000.0, 20.0);
  CHECK(hot.temperature == Approx(standard.temperature + 20.0).epsilon(1e-15));
  CHECK(hot.pressure == standard.pressure);
  CHECK(hot.density == Approx(standard.density * standard.temperature / hot.temperature)
                           .epsilon(1e-14));
  CHECK(hot.speed_of_sound ==
        Approx(standard.speed_of_sound * std::sqrt(hot.temperature / standard.temperature))
            .epsilon(1e-14));
  CHECK(hot.dynamic_viscosity > standard.dynamic_viscosity);
}

TEST_CASE("ISA rejects altitudes and offsets outside the modelled range", "[atmosphere]") {
  CHECK_THROWS_WITH(CalcIsa(20000.5),
                    Contains("altitude 20000.5 m") && Contains("[-2000, 20000] m"));
  CHECK_THROWS_AS(CalcIsa(-2000.5), std::invalid_argument);
  CHECK_THROWS_WITH(CalcIsa(-2000.5), Contains("-2000.5"));
  CHECK_THROWS_WITH(CalcIsa(1000.0, 150.0),
                    Contains("temperature offset 150 K") && Contains("[-100, 100] K"));
  CHECK_NOTHROW(CalcIsa(20000.0));
  CHECK_NOTHROW(CalcIsa(-2000.0));
}
