// Trim of the Sea King (seed eq. (5)-(10)).
#include "hfm/trim/trimmer.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

#include "common/units.h"

namespace hfm::trim {
namespace {

const std::string kSeaKing = std::string(SKDI_SOURCE_DIR) + "/examples/aircraft/sea_king_mk50.toml";

const vehicle::Helicopter& SeaKing() {
  static const vehicle::Helicopter h = vehicle::Helicopter::FromFile(kSeaKing);
  return h;
}

// Trims are costly; each speed is computed once per test binary.
const TrimResult& Trimmed(double speed) {
  static std::map<double, TrimResult> cache;
  auto it = cache.find(speed);
  if (it == cache.end()) {
    TrimCondition c;
    c.speed = speed;
    it = cache.emplace(speed, CalcTrim(SeaKing(), {}, c)).first;
  }
  return it->second;
}

}  // namespace

TEST_CASE("the Sea King trims at hover and 10 m/s with residuals below 2e-4 of the weight",
          "[trim]") {
  const double W = SeaKing().weight({});
  const double R = SeaKing().main_rotor().config().radius;
  for (double speed : {0.0, 10.0}) {
    const TrimResult& r = Trimmed(speed);
    INFO("speed " << speed << ": " << r.message);
    REQUIRE(r.converged);
    CHECK(r.residual.head<3>().norm() < 2e-4 * W);
    CHECK(r.residual.tail<3>().norm() < 2e-4 * W * R);
    // The main rotor carries the weight (fuselage download is not modelled; the tail rotor
    // thrust is horizontal): thrust within 2 % of the weight.
    CHECK(std::abs(r.main_rotor_thrust / W - 1.0) < 0.02);
    // The iteration log records every Newton step and ends at the converged residual.
    REQUIRE(r.log.size() >= 2);
    CHECK(r.log.back().force_error == Approx(r.residual.head<3>().norm()));
    CHECK(r.log.front().force_error > r.log.back().force_error);
  }
}

TEST_CASE("the trim Jacobian pins the control sign conventions", "[trim]") {
  const TrimResult& r = Trimmed(0.0);
  REQUIRE(r.converged);
  const auto& J = r.jacobian;  // rows F_x F_y F_z L M N; columns theta_0 theta_1c theta_1s Theta Phi theta_0T
  CHECK(J(2, 0) < 0.0);  // more collective: more thrust, upwards (-z_B)
  CHECK(J(4, 2) > 0.0);  // theta_1s > 0: nose-up pitching moment
  CHECK(J(3, 1) < 0.0);  // theta_1c > 0: left rolling moment
  CHECK(J(5, 5) < 0.0);  // theta_0T > 0: more tail thrust to starboard, nose-left yaw moment
  CHECK(J(0, 3) < 0.0);  // nose up: gravity component pulls backwards
}

TEST_CASE("an unconverged trim is returned with diagnostics, not thrown", "[trim]") {
  TrimConfig cfg;
  cfg.max_iterations = 1;
  TrimCondition c;
  c.speed = 30.0;
  const TrimResult r = CalcTrim(SeaKing(), {}, c, cfg);
  CHECK_FALSE(r.converged);
  CHECK_THAT(r.message, Catch::Contains("not converged after 1 iterations"));
  CHECK(r.log.size() == 2);
}

TEST_CASE("hybrid trim with the model as the loads source reproduces the full trim",
          "[trim]") {
  const TrimResult& full = Trimmed(10.0);
  REQUIRE(full.converged);
  vehicle::ModelLoadsSource source(SeaKing(), {});
  // Start the hybrid trim from perturbed controls: it must come back to the same point.
  TrimResult start = full;
  start.variables[0] += common::DegToRad(0.5);
  start.variables[5] -= common::DegToRad(0.5);
  const TrimResult hybrid = CalcHybridTrim(SeaKing(), {}, start, source);
  INFO(hybrid.message);
  REQUIRE(hybrid.converged);
  // Attitudes frozen, controls back to the full trim (the loads held over a step differ from
  // the per-stage loads by O(dt), so allow 0.02 deg).
  CHECK(hybrid.variables[3] == full.variables[3]);
  CHECK(hybrid.variables[4] == full.variables[4]);
  for (int i : {0, 1, 2, 5}) CHECK(std::abs(hybrid.variables[i] - full.variables[i]) < common::DegToRad(0.02));
}

TEST_CASE("main-rotor power against speed has its bucket between 20 and 45 m/s", "[trim]") {
  TrimConfig cfg;
  cfg.azimuth_step = hfm::sim::AzimuthStep::FromDegrees(2.0);  // the curve's shape, not its last watt, is tested
  std::vector<std::pair<double, double>> power;
  TrimResult previous;
  bool have = false;
  for (double v = 0.0; v <= 60.0; v += 5.0) {
    TrimCondition c;
    c.speed = v;
    const TrimResult r = CalcTrim(SeaKing(), {}, c, cfg, have ? &previous : nullptr);
    REQUIRE(r.converged);
    power.emplace_back(v, r.main_rotor_power);
    previous = r;
    have = true;
  }
  const auto best = std::min_element(power.begin(), power.end(),
                                     [](auto a, auto b) { return a.second < b.second; });
  INFO("minimum power " << best->second / 1e3 << " kW at " << best->first << " m/s");
  CHECK(best->first >= 20.0);
  CHECK(best->first <= 45.0);
  CHECK(power.front().second > 1.3 * best->second);  // hover needs much more power
  CHECK(power.back().second > 1.1 * best->second);   // and so does high speed
}

}  // namespace hfm::trim
