// Time integration and the start of coupled manoeuvres.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/units.h"
#include "hfm/dynamics/rigid_body.h"
#include "hfm/sim/residual_cancellation.h"
#include "hfm/sim/simulation.h"
#include "hfm/trim/trimmer.h"

namespace hfm::sim {
namespace {

const vehicle::Helicopter& SeaKing() {
  static const vehicle::Helicopter h = vehicle::Helicopter::FromFile(
      std::string(SKDI_SOURCE_DIR) + "/examples/aircraft/sea_king_mk50.toml");
  return h;
}

const trim::TrimResult& Trim10() {
  static const trim::TrimResult r = [] {
    trim::TrimCondition c;
    c.speed = 10.0;
    return trim::CalcTrim(SeaKing(), {}, c);
  }();
  return r;
}

// Altitude and roll after the seed's pull-up, flown for `duration` with a given integrator.
Eigen::VectorXd FlyPullup(IntegrationMethod method, double azimuth_step_deg, double duration) {
  SimulationConfig cfg;
  cfg.method = method;
  cfg.azimuth_step = hfm::sim::AzimuthStep::FromDegrees(azimuth_step_deg);
  cfg.duration = duration;
  const CollectivePullup pullup;
  const Eigen::VectorXd u_trim = Trim10().controls;
  return Simulate(SeaKing(), {}, Trim10().state,
                  [&](double t, const Eigen::VectorXd&, Eigen::VectorXd* u) {
                    *u = u_trim;
                    (*u)[vehicle::kTheta0] += pullup.CalcDeltaCollective(t);
                  },
                  cfg)
      .final_state;
}

}  // namespace

TEST_CASE("the three integrators converge to the same pull-up trajectory", "[sim]") {
  REQUIRE(Trim10().converged);
  // Whole revolutions, so that every step size ends at the same instant.
  const double T = 8 * 2 * common::kPi / SeaKing().main_rotor().config().rotor_speed;
  const Eigen::VectorXd rk4_fine = FlyPullup(IntegrationMethod::kRk4, 0.5, T);
  const Eigen::VectorXd rk4 = FlyPullup(IntegrationMethod::kRk4, 1.0, T);
  const Eigen::VectorXd heun = FlyPullup(IntegrationMethod::kHeun2, 1.0, T);
  const Eigen::VectorXd ab2 = FlyPullup(IntegrationMethod::kAdamsBashforth2, 1.0, T);
  const Eigen::VectorXd ab2_fine = FlyPullup(IntegrationMethod::kAdamsBashforth2, 0.5, T);
  const auto position_error = [&](const Eigen::VectorXd& x) {
    return (x.segment<3>(dynamics::kXe) - rk4_fine.segment<3>(dynamics::kXe)).norm();
  };
  INFO("climb " << -rk4_fine[dynamics::kZe] << " m; position errors rk4 " << position_error(rk4)
                << ", heun2 " << position_error(heun) << ", ab2 " << position_error(ab2)
                << ", ab2 at 0.5 deg " << position_error(ab2_fine) << " m");
  CHECK(-rk4_fine[dynamics::kZe] > 3.0);  // it did climb
  // The aerofoil tables are piecewise linear (derivatives jump at table nodes), so no method
  // shows its full order; the tolerances are those of a 2nd-order convergence.
  CHECK(position_error(rk4) < 0.005);
  CHECK(position_error(heun) < 0.02);
  CHECK(position_error(ab2) < 0.05);
  // Second order: halving the step divides the AB2 error by about 4.
  CHECK(position_error(ab2_fine) < 0.4 * position_error(ab2));
}

TEST_CASE("holding the body and cancelling the residual starts a mis-trimmed aircraft in "
          "equilibrium (seed Section 3.3)", "[sim]") {
  REQUIRE(Trim10().converged);
  vehicle::ModelLoadsSource model(SeaKing(), {});
  Eigen::VectorXd u = Trim10().controls;
  u[vehicle::kTheta0] += common::DegToRad(0.5);  // as if the loads came from another (CFD) model
  SimulationConfig cfg;
  const HeldStart held = HoldAndMeasureResidual(SeaKing(), {}, Trim10().state, u, cfg, 3, model);
  CHECK(held.num_steps == 3 * 360);
  CHECK(held.residual.head<3>().norm() > 1000.0);  // 0.5 deg of collective is > 1 kN of lift
  CHECK(held.state.segment<3>(dynamics::kXe) == Trim10().state.segment<3>(dynamics::kXe));

  // With the cancellation the averaged residual of the held body is gone.
  ResidualCancellingLoadsSource cancelled(model, held.residual);
  CHECK(cancelled.component_names().back() == "residual_cancellation");
  const HeldStart again = HoldAndMeasureResidual(SeaKing(), {}, held.state, u, cfg, 1, cancelled);
  CHECK(again.residual.head<3>().norm() < 1e-3 * SeaKing().weight({}));

  // Free flight for 1 s: the cancelled start barely moves vertically, the uncancelled climbs.
  cfg.duration = 1.0;
  const ControlLaw hold_u = [&](double, const Eigen::VectorXd&, Eigen::VectorXd* uu) { *uu = u; };
  const Eigen::VectorXd free_x = Simulate(SeaKing(), {}, held.state, hold_u, cfg, {}, &model).final_state;
  const Eigen::VectorXd cancel_x =
      Simulate(SeaKing(), {}, held.state, hold_u, cfg, {}, &cancelled).final_state;
  const double dz_free = free_x[dynamics::kZe] - held.state[dynamics::kZe];
  const double dz_cancel = cancel_x[dynamics::kZe] - held.state[dynamics::kZe];
  INFO("altitude change in 1 s: " << -dz_free << " m uncancelled, " << -dz_cancel << " m cancelled");
  CHECK(-dz_free > 0.1);
  CHECK(std::abs(dz_cancel) < 0.1 * std::abs(dz_free));
}

TEST_CASE("integration method names are parsed or refused with the choices", "[sim]") {
  CHECK(ParseIntegrationMethod("ab2") == IntegrationMethod::kAdamsBashforth2);
  CHECK_THROWS_WITH(ParseIntegrationMethod("euler"), Catch::Contains("rk4, heun2, ab2"));
}

}  // namespace hfm::sim
