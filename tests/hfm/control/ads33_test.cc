// ADS-33E-PRF checks: measured values from synthetic flown histories with known deviations;
// ratings against the built-in bands (desired, adequate, inadequate by known margins); the
// sources of the figures; the band intervals the plots shade.
#include <cmath>

#include <catch2/catch.hpp>

#include "common/units.h"
#include "hfm/control/ads33.h"

using Catch::Matchers::Contains;
using namespace hfm::control;
using namespace hfm::control::ads33;

namespace {

// The reference flown with a lag of `lag` seconds, plus a lateral sway of `sway` m and a
// heading wobble of `wobble` rad.
FlownHistory Fly(const Trajectory& ref, double lag, double sway, double wobble) {
  FlownHistory h;
  for (double t = 0; t <= ref.end_time() + 1e-9; t += 0.01) {
    const auto s = ref.Evaluate(t - lag);
    // The lagged point moved with the ship for `lag` less: put it back on the moving frame.
    Eigen::Vector3d p = s.p_E + ref.reference_velocity_E() * lag;
    const double c = std::cos(s.psi), sn = std::sin(s.psi);
    p += sway * std::sin(1.3 * t) * Eigen::Vector3d(-sn, c, 0);
    h.time.push_back(t);
    h.p_E.push_back(p);
    h.psi.push_back(s.psi + wobble * std::sin(0.7 * t));
  }
  return h;
}

const CriterionResult& Find(const std::vector<CriterionResult>& r, const std::string& name) {
  for (const auto& x : r)
    if (x.name == name) return x;
  FAIL("no criterion " << name);
  return r.front();
}

}  // namespace

TEST_CASE("Descent check measures deviations and the completion time", "[ads33]") {
  const LandingManoeuvreConfig cfg;  // starts at 1 s, 10 m in 4 s
  const Trajectory ref = MakeDescentTrajectory(cfg);
  const FlownHistory flown = Fly(ref, 0.5, 0.3, 0.02);
  const auto results = CheckMte(MakeDescentSpec(), ref, flown, cfg.start_delay, ref.end_time());
  INFO(FormatResults(results));
  const auto& lat = Find(results, "lateral position");
  CHECK(lat.measured == Approx(0.3).epsilon(0.01));
  CHECK(lat.rating == Rating::kDesired);  // within +-3 ft
  CHECK_THAT(lat.note, Contains("Vertical maneuver") && Contains("Altamirano et al. 2023, Table 11"));
  CHECK(Find(results, "longitudinal position").measured < 1e-9);
  CHECK(Find(results, "heading").measured == Approx(0.02).epsilon(0.01));
  // Completion: the lagged descent is within 1 m of D when the reference, lagged by 0.5 s, is
  // 1 m short of the end: somewhat before 1 s (start) + 4 s + 0.5 s.
  const auto& done = Find(results, "completion time");
  CHECK(done.measured > 3.5);
  CHECK(done.measured < 4.5);
  CHECK(done.rating == Rating::kDesired);  // seed: within 8 s
  // The time limit is labelled as the seed's, the bands as ADS-33E-PRF's.
  CHECK_THAT(FormatResults(results),
             Contains("s (desired <= 8.000 s, adequate <= 8.000 s): desired [seed paper Section "
                      "5.2") &&
                 Contains("heading: 1.146 deg (desired <= 5.000 deg, adequate <= 10.000 deg): "
                          "desired [ADS-33E-PRF Section 3.11, Vertical maneuver MTE"));
  // A descent lagging by 5 s misses the seed's 8 s.
  const auto late = CheckMte(MakeDescentSpec(), ref, Fly(ref, 5.0, 0.0, 0.0), cfg.start_delay,
                             ref.end_time());
  CHECK(Find(late, "completion time").rating == Rating::kInadequate);
  CHECK_THAT(Find(late, "completion time").note, Contains("seed paper Section 5.2"));
}

TEST_CASE("The built-in bands are the ADS-33E-PRF figures, each with its source", "[ads33]") {
  using common::DegToRad;
  using common::FeetToMetres;
  const auto limits = [](const MteSpec& spec, const std::string& name) {
    for (const auto& c : spec.criteria)
      if (c.name == name) return std::make_pair(c.desired.value(), c.adequate.value());
    FAIL("no criterion " << name);
    return std::make_pair(0.0, 0.0);
  };
  const MteSpec lat = MakeLateralRepositionSpec();
  CHECK(limits(lat, "longitudinal track") == std::make_pair(FeetToMetres(10), FeetToMetres(20)));
  CHECK(limits(lat, "altitude") == std::make_pair(FeetToMetres(10), FeetToMetres(15)));
  CHECK(limits(lat, "heading") == std::make_pair(DegToRad(10), DegToRad(15)));
  const MteSpec des = MakeDescentSpec();
  CHECK(limits(des, "longitudinal position") == std::make_pair(FeetToMetres(3), FeetToMetres(6)));
  CHECK(limits(des, "lateral position") == std::make_pair(FeetToMetres(3), FeetToMetres(6)));
  CHECK(limits(des, "altitude at the end point") ==
        std::make_pair(FeetToMetres(3), FeetToMetres(6)));
  CHECK(limits(des, "heading") == std::make_pair(DegToRad(5), DegToRad(10)));
  CHECK(limits(des, "completion time") == std::make_pair(8.0, 8.0));
  const MteSpec hov = MakeHoverSpec();
  CHECK(limits(hov, "horizontal position") == std::make_pair(FeetToMetres(3), FeetToMetres(6)));
  CHECK(limits(hov, "altitude") == std::make_pair(FeetToMetres(2), FeetToMetres(4)));
  CHECK(limits(hov, "heading") == std::make_pair(DegToRad(5), DegToRad(10)));
  CHECK(limits(hov, "time to stabilise") == std::make_pair(5.0, 8.0));
  for (const auto* spec : {&lat, &des, &hov})
    for (const auto& c : spec->criteria) {
      INFO(spec->name << ": " << c.name);
      CHECK_FALSE(c.source.empty());
      if (IsBand(c.quantity)) CHECK_THAT(c.source, Contains("ADS-33E-PRF Section 3.11"));
    }
  // The standard's completion times are for its own distances: not applied to the seed's.
  for (const auto& c : lat.criteria)
    if (c.quantity == Quantity::kCompletionTime) {
      CHECK_FALSE(c.desired);
      CHECK_THAT(c.source, Contains("400 ft"));
    }
}

TEST_CASE("A history outside a band by a known amount is rated adequate or inadequate",
          "[ads33]") {
  using common::DegToRad;
  using common::FeetToMetres;
  const LandingManoeuvreConfig cfg;
  const Trajectory ref = MakeLateralRepositionTrajectory(cfg);
  const auto check = [&](double dz, double dpsi) {
    FlownHistory flown = Fly(ref, 0.0, 0.0, 0.0);
    for (size_t k = 0; k < flown.time.size(); ++k) {
      flown.p_E[k].z() -= dz;  // dz above the reference
      flown.psi[k] += dpsi;
    }
    return CheckMte(MakeLateralRepositionSpec(), ref, flown, cfg.start_delay, ref.end_time());
  };
  // Altitude +-10 ft desired, +-15 ft adequate; heading +-10 / +-15 deg.
  auto r = check(FeetToMetres(9.9), DegToRad(9.9));
  INFO(FormatResults(r));
  CHECK(Find(r, "altitude").measured == Approx(FeetToMetres(9.9)));
  CHECK(Find(r, "altitude").rating == Rating::kDesired);
  CHECK(Find(r, "heading").rating == Rating::kDesired);
  CHECK(Find(r, "longitudinal track").rating == Rating::kDesired);
  r = check(FeetToMetres(10.1), DegToRad(10.1));
  CHECK(Find(r, "altitude").rating == Rating::kAdequate);
  CHECK(Find(r, "heading").rating == Rating::kAdequate);
  r = check(FeetToMetres(15.1), -DegToRad(15.1));
  CHECK(Find(r, "altitude").rating == Rating::kInadequate);
  CHECK(Find(r, "heading").measured == Approx(DegToRad(15.1)));
  CHECK(Find(r, "heading").rating == Rating::kInadequate);
  const std::string text = FormatResults(r);
  CHECK_THAT(text, Contains("altitude: 4.602 m (desired <= 3.048 m, adequate <= 4.572 m): "
                            "inadequate [ADS-33E-PRF Section 3.11, Lateral reposition MTE") &&
                       Contains("Malpica et al. 2023, Table 3]"));
  CHECK_THAT(text, Contains("completion time: ") && Contains("not evaluated [not rated"));
  // Along track +-10 ft (3.048 m) desired, +-20 ft adequate: 5 m behind is adequate.
  FlownHistory lagging = Fly(ref, 0.0, 0.0, 0.0);
  for (auto& p : lagging.p_E) p.x() -= 5.0;
  r = CheckMte(MakeLateralRepositionSpec(), ref, lagging, cfg.start_delay, ref.end_time());
  CHECK(Find(r, "longitudinal track").measured == Approx(5.0));
  CHECK(Find(r, "longitudinal track").rating == Rating::kAdequate);
}

TEST_CASE("The descent's end-point altitude band applies over the final hold only",
          "[ads33]") {
  using common::FeetToMetres;
  const LandingManoeuvreConfig cfg;  // descent from 1 s to 5 s, hold to 9 s
  const Trajectory ref = MakeDescentTrajectory(cfg);
  const double t_arrive = cfg.start_delay + cfg.descent_duration;
  // 1.5 m high during the descent only (before the reference arrives at D): the end-point
  // altitude is still desired, and the band's interval starts at the arrival.
  FlownHistory flown = Fly(ref, 0.0, 0.0, 0.0);
  for (size_t k = 0; k < flown.time.size(); ++k)
    if (flown.time[k] < t_arrive - 0.05) flown.p_E[k].z() -= 1.5;
  auto r = CheckMte(MakeDescentSpec(), ref, flown, cfg.start_delay, ref.end_time());
  INFO(FormatResults(r));
  const auto& end_alt = Find(r, "altitude at the end point");
  CHECK(end_alt.measured < 1e-9);
  CHECK(end_alt.rating == Rating::kDesired);
  CHECK(end_alt.band_start_time == Approx(t_arrive).margin(0.011));  // 0.01 s samples
  CHECK(end_alt.band_end_time == ref.end_time());
  CHECK(Find(r, "heading").band_start_time == cfg.start_delay);
  // 1.2 m low in the hold: adequate (+-3 ft desired, +-6 ft adequate); 2 m low: inadequate.
  FlownHistory low = Fly(ref, 0.0, 0.0, 0.0);
  for (size_t k = 0; k < low.time.size(); ++k)
    if (low.time[k] >= t_arrive) low.p_E[k].z() += 1.2;
  r = CheckMte(MakeDescentSpec(), ref, low, cfg.start_delay, ref.end_time());
  CHECK(Find(r, "altitude at the end point").measured == Approx(1.2));
  CHECK(Find(r, "altitude at the end point").rating == Rating::kAdequate);
  for (size_t k = 0; k < low.time.size(); ++k)
    if (low.time[k] >= t_arrive) low.p_E[k].z() += 0.8;  // 2.0 m low
  r = CheckMte(MakeDescentSpec(), ref, low, cfg.start_delay, ref.end_time());
  CHECK(Find(r, "altitude at the end point").rating == Rating::kInadequate);
}

TEST_CASE("Tracking errors for the plots are signed and resolved along the reference heading",
          "[ads33]") {
  TrajectorySample ref;
  ref.p_E = Eigen::Vector3d(10, 20, -30);
  ref.psi = common::kPi / 2;  // heading east: along track is +y_e, to the right is -x_e
  const Eigen::Vector3d p(10 + 1.0, 20 + 2.0, -30 - 0.5);
  CHECK(CalcTrackingError(Quantity::kLongitudinalError, ref, p, 0.0) == Approx(2.0));
  CHECK(CalcTrackingError(Quantity::kLateralError, ref, p, 0.0) == Approx(-1.0));
  CHECK(CalcTrackingError(Quantity::kHorizontalError, ref, p, 0.0) == Approx(std::sqrt(5.0)));
  CHECK(CalcTrackingError(Quantity::kAltitudeError, ref, p, 0.0) == Approx(0.5));  // above
  CHECK(CalcTrackingError(Quantity::kHeadingError, ref, p, ref.psi + 0.1) == Approx(0.1));
  CHECK(CalcTrackingError(Quantity::kHeadingError, ref, p, ref.psi + 2 * common::kPi - 0.1) ==
        Approx(-0.1));
  CHECK_THROWS_WITH(CalcTrackingError(Quantity::kCompletionTime, ref, p, 0.0),
                    Contains("not a tracking error"));
  CHECK(IsBand(Quantity::kEndAltitudeError));
  CHECK_FALSE(IsBand(Quantity::kCompletionTime));
}

TEST_CASE("ADS-33 check rejects inconsistent histories", "[ads33]") {
  const Trajectory ref = MakeDescentTrajectory({});
  FlownHistory h;
  h.time = {0.0, 1.0};
  h.p_E = {Eigen::Vector3d::Zero()};
  h.psi = {0.0, 0.0};
  CHECK_THROWS_WITH(CheckMte(MakeDescentSpec(), ref, h, 0, 5),
                    Contains("must have the same length"));
  h.p_E.push_back(Eigen::Vector3d::Zero());
  CHECK_THROWS_WITH(CheckMte(MakeDescentSpec(), ref, h, 3, 5), Contains("no samples"));
}
