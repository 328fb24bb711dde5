// The one azimuth-step type (hfm/sim/azimuth_step.h): its three views agree with seed Table 2
// and every value outside the one allowed range is refused by name.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "common/units.h"
#include "hfm/sim/azimuth_step.h"
#include "support/error_of.h"

namespace hfm::sim {
namespace {

using Catch::Matchers::Contains;
using hfm::testing::ErrorOf;

TEST_CASE("an azimuth step gives delta psi, dt = delta psi / Omega and N = 2 pi / delta psi",
          "[sim][azimuth]") {
  const AzimuthStep step = AzimuthStep::FromDegrees(1.0);
  CHECK(step.deg() == 1.0);
  CHECK(step.rad() == common::DegToRad(1.0));
  CHECK(step.steps_per_revolution() == 360);
  // Sea King main rotor: 21 rad/s -> dt = (pi / 180) / 21.
  CHECK(step.CalcTimeStep(21.0) == Approx(common::kPi / 180.0 / 21.0).epsilon(1e-15));
  // N steps of dt cover exactly one revolution of the rotor.
  CHECK(step.steps_per_revolution() * step.rad() == Approx(2.0 * common::kPi).epsilon(1e-14));

  const AzimuthStep five = AzimuthStep::FromStepsPerRevolution(72);
  CHECK(five.deg() == Approx(5.0).epsilon(1e-15));
  CHECK(five.steps_per_revolution() == 72);
  CHECK(AzimuthStep::FromDegrees(0.5).steps_per_revolution() == 720);
  CHECK(AzimuthStep::FromDegrees(30.0).steps_per_revolution() == 12);
}

TEST_CASE("an azimuth step outside the range, not finite or not dividing 360 deg is refused",
          "[sim][azimuth]") {
  CHECK_THAT(ErrorOf([] { AzimuthStep::FromDegrees(0.0); }),
             Contains("azimuth step 0 deg") && Contains("[0.01, 30]"));
  CHECK_THAT(ErrorOf([] { AzimuthStep::FromDegrees(-1.0); }), Contains("azimuth step -1 deg"));
  CHECK_THAT(ErrorOf([] { AzimuthStep::FromDegrees(45.0); }), Contains("[0.01, 30]"));
  CHECK_THAT(ErrorOf([] { AzimuthStep::FromDegrees(std::numeric_limits<double>::quiet_NaN()); }),
             Contains("nan"));
  CHECK_THAT(ErrorOf([] { AzimuthStep::FromDegrees(7.0); }),
             Contains("azimuth step 7 deg") && Contains("steps per revolution") &&
                 Contains("divides 360"));
  CHECK_THAT(ErrorOf([] { AzimuthStep::FromStepsPerRevolution(5); }),
             Contains("5 steps per revolution"));
  CHECK_THROWS_AS(AzimuthStep::FromDegrees(1.0).CalcTimeStep(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace hfm::sim
