// Gain schedule: nearest-speed selection, gains built by LQR per model, file round trip, bad
// files by message.
#include <catch2/catch.hpp>

#include <cmath>

#include "hfm/control/gain_schedule.h"
#include "hfm/control/lqr.h"

using Catch::Matchers::Contains;
using Eigen::MatrixXd;
using hfm::VectorLayout;
using hfm::control::GainSchedule;
using hfm::linear::LinearModel;

namespace {

LinearModel MakeModel(double speed) {
  VectorLayout s, c;
  s.Add("x_e", "m");
  s.Add("u", "m/s");
  c.Add("theta_1s", "rad");
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, -0.02 * (1 + speed);  // speed-dependent drag
  B << 0, -9.81 * (1 + 0.01 * speed);
  hfm::linear::TrimPoint trim;
  trim.state = Eigen::Vector2d(0, speed);
  trim.controls = Eigen::VectorXd::Constant(1, -0.01 * speed);
  trim.flight_condition = {{"forward_speed", "m/s", speed}};
  return LinearModel(s, c, A, B, trim);
}

}  // namespace

TEST_CASE("Gain schedule picks the nearest trimmed condition", "[gain_schedule]") {
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  // Given out of order; the schedule sorts by speed.
  const GainSchedule gs = hfm::control::CalcGainSchedule(
      {MakeModel(20), MakeModel(0), MakeModel(10)}, Q, R);
  REQUIRE(gs.points().size() == 3);
  CHECK(gs.FindNearestIndex(-3.0) == 0);
  CHECK(gs.FindNearestIndex(4.9) == 0);
  CHECK(gs.FindNearestIndex(5.0) == 0);  // tie -> lower speed
  CHECK(gs.FindNearestIndex(5.1) == 1);
  CHECK(gs.FindNearestIndex(14.0) == 1);
  CHECK(gs.FindNearestIndex(99.0) == 2);
  CHECK(gs.FindNearest(10.2).forward_speed == 10.0);
  // Each gain is the LQR gain of its own model.
  for (double V : {0.0, 10.0, 20.0}) {
    const auto m = MakeModel(V);
    const auto lqr = hfm::control::CalcLqr(m.A(), m.B(), Q, R);
    CHECK((gs.FindNearest(V).K - lqr.K).norm() < 1e-12);
    CHECK(gs.FindNearest(V).trim_controls(0) == Approx(-0.01 * V));
  }
  // The gains differ between speeds (the schedule matters).
  CHECK((gs.points()[0].K - gs.points()[2].K).norm() > 1e-3);
}

TEST_CASE("Gain schedule file round-trips and bad files are rejected", "[gain_schedule]") {
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  const GainSchedule gs = hfm::control::CalcGainSchedule({MakeModel(0), MakeModel(10)}, Q, R);
  const std::string text = hfm::control::FormatGainScheduleConfig(gs);
  const GainSchedule back = hfm::control::ParseGainScheduleConfig(text, "gains.toml");
  REQUIRE(back.points().size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    CHECK(back.points()[i].K == gs.points()[i].K);  // exact: shortest round-trip formatting
    CHECK(back.points()[i].trim_state == gs.points()[i].trim_state);
  }
  CHECK(back.states()[1].unit == "m/s");
  const std::string head =
      "[gain_schedule]\nformat = \"hfm-gain-schedule\"\nversion = 1\nstates = [\"x_e\", \"u\"]\n"
      "state_units = [\"m\", \"m/s\"]\ncontrols = [\"theta_1s\"]\ncontrol_units = [\"rad\"]\n";
  const std::string p0 =
      "[point.hover]\nforward_speed_m_per_s = 0\ntrim_state = [0, 0]\ntrim_controls = [0]\n"
      "K = [[1, 2]]\n";
  CHECK_NOTHROW(hfm::control::ParseGainScheduleConfig(head + p0, "g.toml"));
  CHECK_THROWS_WITH(
      hfm::control::ParseGainScheduleConfig(
          head + "[point.a]\nforward_speed_m_per_s = 0\ntrim_state = [0, 0]\n"
                 "trim_controls = [0]\nK = [[1, 2, 3]]\n",
          "g.toml"),
      Contains("g.toml") && Contains("K"));
  CHECK_THROWS_WITH(
      hfm::control::ParseGainScheduleConfig(
          head + p0 + "[point.b]\nforward_speed_m_per_s = 0\ntrim_state = [0, 0]\n"
                      "trim_controls = [0]\nK = [[1, 2]]\n",
          "g.toml"),
      Contains("speeds must increase strictly"));
  CHECK_THROWS_WITH(
      hfm::control::ParseGainScheduleConfig(
          head + "[point.a]\nforward_speed_m_per_s = 0\ntrim_state = [0]\n"
                 "trim_controls = [0]\nK = [[1, 2]]\n",
          "g.toml"),
      Contains("trim_state"));
  CHECK_THROWS_WITH(hfm::control::ParseGainScheduleConfig(head, "g.toml"),
                    Contains("needs at least one [point.<label>] section"));
  CHECK_THROWS_WITH(hfm::control::ParseGainScheduleConfig(head + p0 + "gain = 3\n", "g.toml"),
                    Contains("gain"));
  // The type and the builder.
  CHECK_THROWS_WITH(GainSchedule(gs.states(), gs.controls(), {}), Contains("at least one point"));
  auto bad = MakeModel(0);
  hfm::linear::TrimPoint trim = bad.trim();
  trim.flight_condition.clear();
  const LinearModel no_speed(bad.states(), bad.controls(), bad.A(), bad.B(), trim);
  CHECK_THROWS_WITH(hfm::control::CalcGainSchedule({no_speed}, Q, R),
                    Contains("no flight condition 'forward_speed'"));
}

TEST_CASE("Gain schedule file: TOML floats, odd labels and units read back exactly",
          "[gain_schedule]") {
  VectorLayout s, c;
  s.Add("x_e", "m");
  s.Add("u", "m/s \"quoted\"");
  c.Add("theta_1s", "rad");
  auto point = [](std::string label, double V, double k0, double k1) {
    hfm::control::GainSchedulePoint p;
    p.label = std::move(label);
    p.forward_speed = V;
    p.trim_state = Eigen::Vector2d(1.0, 1e-5);
    p.trim_controls = Eigen::VectorXd::Constant(1, -0.0);
    p.K = MatrixXd(1, 2);
    p.K << k0, k1;
    return p;
  };
  // "1" and "1e-05" as TOML; labels that are not TOML keys, twice the same label.
  const GainSchedule gs(s, c, {point("V0", 0.0, 1.0, 1e-5), point("10 m/s", 1e-5, 1.0 / 3.0, 2.0),
                               point("9lives", 1.0, 1.2345678901234568e20, -2.5e-300),
                               point("V0", 20.0, 5.0, 6.0)});
  const std::string text = hfm::control::FormatGainScheduleConfig(gs);
  CHECK_THAT(text, Contains("forward_speed_m_per_s = 1e-05\n") &&
                       Contains("forward_speed_m_per_s = 1.0\n") &&
                       Contains("trim_state = [1.0, 1e-05]\n") && Contains("[point.p1]") &&
                       Contains("[point.p2]") && Contains("[point.p3]"));
  const GainSchedule back = hfm::control::ParseGainScheduleConfig(text, "odd.toml");
  REQUIRE(back.points().size() == 4);
  CHECK(back.states()[1].unit == "m/s \"quoted\"");
  for (size_t i = 0; i < 4; ++i) {
    CHECK(back.points()[i].forward_speed == gs.points()[i].forward_speed);
    CHECK(back.points()[i].trim_state == gs.points()[i].trim_state);
    CHECK(std::signbit(back.points()[i].trim_controls(0)));  // -0.0 stays -0.0
    CHECK(back.points()[i].K == gs.points()[i].K);
  }
}
