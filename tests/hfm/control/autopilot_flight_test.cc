// hfm::control::DesignGainSchedule / FlyAutopilot (the flight of `hfm fly --trajectory`) and
// the autopilot weights reader: the recorded history is consistent with the trajectory and the
// flown states, the seed's descent is flown within its 8 s, and bad input names what is wrong.
#include "hfm/control/autopilot_flight.h"

#include <cmath>
#include <fstream>

#include <catch2/catch.hpp>

#include "common/file_io.h"
#include "common/units.h"
#include "hfm/sim/simulation.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

using namespace hfm::control;
using Catch::Matchers::Contains;

namespace {

const std::string kSeaKing = std::string(SKDI_SOURCE_DIR) + "/examples/aircraft/sea_king_mk50.toml";
const std::string kWeights =
    std::string(SKDI_SOURCE_DIR) + "/examples/autopilot/sea_king_lqr_pi.toml";

const hfm::vehicle::Helicopter& SeaKing() {
  static const hfm::vehicle::Helicopter h = hfm::vehicle::Helicopter::FromFile(kSeaKing);
  return h;
}

}  // namespace

TEST_CASE("autopilot weights: the example file holds the built-in Sea King weights",
          "[autopilot_flight]") {
  const AutopilotWeights file = ReadAutopilotWeightsFile(kWeights, 12, 4);
  const AutopilotWeights built_in = MakeSeaKingAutopilotWeights();
  CHECK(file.q_diagonal == built_in.q_diagonal);
  CHECK(file.r_diagonal == built_in.r_diagonal);
  CHECK(file.pi.K_P == built_in.pi.K_P);
  CHECK(file.pi.K_I == built_in.pi.K_I);
  CHECK(file.control_authority == Approx(common::DegToRad(10.0)).epsilon(1e-15));
}

TEST_CASE("autopilot weights: wrong counts, bad values and unknown keys name file and key",
          "[autopilot_flight]") {
  hfm::testing::TempDir dir("hfm_autopilot_weights");
  const auto write = [&](const std::string& text) {
    const std::string path = dir / "w.toml";
    common::WriteFileAtomically(path, text);
    return path;
  };
  const std::string short_q = write("[lqr]\nq_diagonal = [1.0, 2.0]\nr_diagonal = [1.0]\n");
  CHECK_THAT(hfm::testing::ErrorOf([&] { ReadAutopilotWeightsFile(short_q, 3, 1); }),
             Contains("w.toml") && Contains("q_diagonal") && Contains("3"));
  const std::string zero_r = write("[lqr]\nq_diagonal = [1.0]\nr_diagonal = [0.0]\n");
  CHECK_THAT(hfm::testing::ErrorOf([&] { ReadAutopilotWeightsFile(zero_r, 1, 1); }),
             Contains("w.toml") && Contains("r_diagonal"));
  const std::string typo =
      write("[lqr]\nq_diagonal = [1.0]\nr_diagonal = [1.0]\nq_diagnal = [1.0]\n");
  CHECK_THAT(hfm::testing::ErrorOf([&] { ReadAutopilotWeightsFile(typo, 1, 1); }),
             Contains("w.toml") && Contains("q_diagnal"));
  // Without [pi] the Sea King PI gains stay.
  const AutopilotWeights w =
      ReadAutopilotWeightsFile(write("[lqr]\nq_diagonal = [2.0]\nr_diagonal = [3.0]\n"), 1, 1);
  CHECK(w.q_diagonal(0) == 2.0);
  CHECK(w.r_diagonal(0) == 3.0);
  CHECK(w.pi.K_I == MakeSeaKingAutopilotWeights().pi.K_I);
}

TEST_CASE("autopilot manoeuvres: the seed's segments carry their ADS-33E spec; files are read",
          "[autopilot_flight]") {
  const AutopilotManoeuvre lateral = MakeAutopilotManoeuvre("lateral-reposition");
  REQUIRE(lateral.spec);
  CHECK(lateral.spec->name == ads33::MakeLateralRepositionSpec().name);
  CHECK(lateral.evaluation_start == LandingManoeuvreConfig{}.start_delay);
  const AutopilotManoeuvre descent = MakeAutopilotManoeuvre("descent");
  REQUIRE(descent.spec);
  CHECK(descent.spec->name == ads33::MakeDescentSpec().name);
  // Both start 25 m above the deck.
  CHECK(lateral.trajectory.Evaluate(0.0).p_E.z() == Approx(-25.0));
  CHECK(descent.trajectory.Evaluate(0.0).p_E.z() == Approx(-25.0));
  CHECK_FALSE(MakeAutopilotManoeuvre("landing").spec);
  CHECK_THAT(hfm::testing::ErrorOf([] { MakeAutopilotManoeuvre("/nonexistent/path.toml"); }),
             Contains("/nonexistent/path.toml"));
}

TEST_CASE("autopilot flight: misuse throws", "[autopilot_flight]") {
  AutopilotFlightConfig config;
  config.schedule_speeds.clear();
  CHECK_THROWS_AS(DesignGainSchedule(SeaKing(), {}, config, 0.0), std::invalid_argument);
  const GainScheduleDesign not_designed;
  CHECK_THROWS_WITH(FlyAutopilot(SeaKing(), {}, AutopilotFlightConfig{}, not_designed,
                                 MakeAutopilotManoeuvre("descent")),
                    Contains("did not converge"));
}

TEST_CASE("autopilot flight: the seed's descent, recorded consistently and within 8 s",
          "[autopilot_flight]") {
  const AutopilotManoeuvre m = MakeAutopilotManoeuvre("descent");
  const AutopilotFlightConfig config;  // as `hfm fly --trajectory descent`: rk4, 1 deg, 10 m/s
  int progress_calls = 0;
  const GainScheduleDesign design =
      DesignGainSchedule(SeaKing(), {}, config, m.trajectory.Evaluate(0.0).psi,
                         [&](double) { ++progress_calls; });
  REQUIRE(design.converged());
  CHECK(design.trims.size() == 1);
  CHECK(design.models.size() == 1);
  CHECK(design.schedule->points().size() == 1);
  CHECK(progress_calls == 1);

  const AutopilotFlight f = FlyAutopilot(SeaKing(), {}, config, design, m);
  const double dt = hfm::sim::CalcTimeStep(SeaKing(), config.trim.azimuth_step);
  CHECK(f.dt == dt);
  const auto steps = static_cast<std::size_t>(
      std::llround((m.trajectory.end_time() - m.trajectory.start_time()) / dt));
  REQUIRE(f.history.rows.size() == steps + 1);
  REQUIRE(f.flown.time.size() == steps + 1);
  std::vector<std::string> names = hfm::sim::OutputChannelNames();
  for (const auto& n : AutopilotTargetChannelNames()) names.push_back(n);
  CHECK(f.history.names == names);
  // Each row: the time, the flown state at the start of the step, the reference at that time.
  const auto t = f.history.Column("time_s");
  const auto x = f.history.Column("x_e_m"), y = f.history.Column("y_e_m");
  const auto z = f.history.Column("z_e_m"), psi = f.history.Column("psi_deg");
  const auto tz = f.history.Column("target_z_e_m");
  double max_height_error = 0;
  for (std::size_t k = 0; k < t.size(); k += 97) {
    CHECK(t[k] == f.flown.time[k]);
    CHECK(x[k] == f.flown.p_E[k].x());
    CHECK(y[k] == f.flown.p_E[k].y());
    CHECK(z[k] == f.flown.p_E[k].z());
    CHECK(psi[k] == Approx(common::RadToDeg(f.flown.psi[k])).epsilon(1e-14));
    CHECK(tz[k] == m.trajectory.Evaluate(t[k]).p_E.z());
    max_height_error = std::max(max_height_error, std::abs(z[k] - tz[k]));
  }
  // Starts at the trajectory's start, ends near its end point (1 m: the completion radius).
  CHECK((f.flown.p_E.front() - m.trajectory.Evaluate(0.0).p_E).norm() < 1e-12);
  CHECK((f.flown.p_E.back() - m.trajectory.Evaluate(m.trajectory.end_time()).p_E).norm() < 1.0);
  CHECK(max_height_error < 2.0);
  // The ADS-33E check ran, with the seed's 8 s completion limit met.
  REQUIRE(f.checks.size() == m.spec->criteria.size());
  bool completion_checked = false;
  for (const auto& r : f.checks) {
    if (r.quantity != ads33::Quantity::kCompletionTime) continue;
    completion_checked = true;
    CHECK(r.rating == ads33::Rating::kDesired);
    CHECK(r.measured < 8.0);
  }
  CHECK(completion_checked);
}
