// LinearModel: validation, and the heuristic mode names on a model built from decoupled
// blocks whose modes are known by construction.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include <catch2/catch.hpp>

#include "hfm/linear/linear_model.h"

using Catch::Matchers::Contains;
using hfm::VectorLayout;
using hfm::linear::CalcModes;
using hfm::linear::LinearModel;
using hfm::linear::ModeKind;
using hfm::linear::TrimPoint;

namespace {

VectorLayout RigidBodyStates() {
  VectorLayout s;
  for (const char* n : {"u", "v", "w"}) s.Add(n, "m/s");
  for (const char* n : {"p", "q", "r"}) s.Add(n, "rad/s");
  for (const char* n : {"x_e", "y_e", "z_e"}) s.Add(n, "m");
  for (const char* n : {"Phi", "Theta", "Psi"}) s.Add(n, "rad");
  return s;
}

VectorLayout MainControls() {
  VectorLayout c;
  for (const char* n : {"theta_0", "theta_1c", "theta_1s", "theta_0T"}) c.Add(n, "rad");
  return c;
}

TrimPoint ZeroTrim(int n, int m) {
  TrimPoint t;
  t.state = Eigen::VectorXd::Zero(n);
  t.controls = Eigen::VectorXd::Zero(m);
  t.flight_condition = {{"forward_speed", "m/s", 10.0}};
  return t;
}

}  // namespace

TEST_CASE("Mode identification names the modes of a model built from known blocks",
          "[linear_model]") {
  const auto S = RigidBodyStates();
  auto i = [&](const char* n) { return S.IndexOf(n); };
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, 12);
  // Phugoid: u' = -0.02 u - g Theta, Theta' = q + 0.005 u  -> omega ~ 0.22 rad/s.
  A(i("u"), i("u")) = -0.02;
  A(i("u"), i("Theta")) = -9.81;
  A(i("Theta"), i("u")) = 0.005;
  A(i("Theta"), i("q")) = 1.0;
  // Heave subsidence and pitch subsidence.
  A(i("w"), i("w")) = -0.4;
  A(i("q"), i("q")) = -2.0;
  // Roll subsidence and a slow spiral (Phi' = p - 0.05 Phi).
  A(i("p"), i("p")) = -3.0;
  A(i("Phi"), i("p")) = 1.0;
  A(i("Phi"), i("Phi")) = -0.05;
  // Dutch roll: v' = -0.1 v - 10 r, r' = 0.05 v - 0.3 r -> s^2 + 0.4 s + 0.53.
  A(i("v"), i("v")) = -0.1;
  A(i("v"), i("r")) = -10.0;
  A(i("r"), i("v")) = 0.05;
  A(i("r"), i("r")) = -0.3;
  A(i("Psi"), i("r")) = 1.0;
  // Kinematics.
  A(i("x_e"), i("u")) = 1.0;
  A(i("y_e"), i("v")) = 1.0;
  A(i("z_e"), i("w")) = 1.0;
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(12, 4);
  const LinearModel model(S, MainControls(), A, B, ZeroTrim(12, 4), "synthetic");
  const auto modes = CalcModes(model);
  std::map<ModeKind, int> count;
  for (const auto& m : modes) ++count[m.kind];
  INFO(hfm::linear::FormatModes(model, modes));
  CHECK(count[ModeKind::kPhugoid] == 1);
  CHECK(count[ModeKind::kHeaveSubsidence] == 1);
  CHECK(count[ModeKind::kPitchSubsidence] == 1);
  CHECK(count[ModeKind::kRollSubsidence] == 1);
  CHECK(count[ModeKind::kSpiral] == 1);
  CHECK(count[ModeKind::kDutchRoll] == 1);
  // Four zero eigenvalues (x_e, y_e, z_e, Psi): the eigensolver may mix them.
  CHECK(count[ModeKind::kPosition] + count[ModeKind::kHeading] + count[ModeKind::kNeutral] == 4);
  // 12 eigenvalues = 2 pairs + 8 real -> 10 modes; sorted by |lambda|.
  REQUIRE(modes.size() == 10);
  for (size_t k = 1; k < modes.size(); ++k)
    CHECK(modes[k].natural_frequency >= modes[k - 1].natural_frequency);
  for (const auto& m : modes) {
    if (m.kind == ModeKind::kDutchRoll) {
      CHECK(m.natural_frequency == Approx(std::sqrt(0.53)).epsilon(1e-9));
      CHECK(m.damping_ratio == Approx(0.2 / std::sqrt(0.53)).epsilon(1e-9));
      CHECK(m.eigenvalue.imag() > 0);
      CHECK(m.stable);
    }
    if (m.kind == ModeKind::kPhugoid) {
      CHECK(m.eigenvalue.imag() > 0.2);
      CHECK(m.content(i("u")) > 0.5);
    }
    if (m.kind == ModeKind::kRollSubsidence) {
      CHECK(m.eigenvalue.real() == Approx(-3.0));
      CHECK(m.time_to_half_or_double == Approx(std::log(2.0) / 3.0));
    }
  }
}

TEST_CASE("LinearModel rejects inconsistent sizes with expected vs got", "[linear_model]") {
  const auto S = RigidBodyStates();
  const auto C = MainControls();
  CHECK_THROWS_WITH(LinearModel(S, C, Eigen::MatrixXd::Zero(11, 12), Eigen::MatrixXd::Zero(12, 4),
                                ZeroTrim(12, 4)),
                    Contains("A must be 12x12 (states x states), got 11x12"));
  CHECK_THROWS_WITH(LinearModel(S, C, Eigen::MatrixXd::Zero(12, 12), Eigen::MatrixXd::Zero(12, 3),
                                ZeroTrim(12, 4)),
                    Contains("B must be 12x4 (states x controls), got 12x3"));
  CHECK_THROWS_WITH(LinearModel(S, C, Eigen::MatrixXd::Zero(12, 12), Eigen::MatrixXd::Zero(12, 4),
                                ZeroTrim(12, 3)),
                    Contains("trim controls must have 4 entries (one per control), got 3"));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, 12);
  A(3, 4) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(LinearModel(S, C, A, Eigen::MatrixXd::Zero(12, 4), ZeroTrim(12, 4)),
                    Contains("A has non-finite entries"));
  VectorLayout outputs;
  outputs.Add("u_e", "m/s");
  CHECK_THROWS_WITH(LinearModel(S, C, outputs, Eigen::MatrixXd::Zero(12, 12),
                                Eigen::MatrixXd::Zero(12, 4), Eigen::MatrixXd::Zero(1, 11),
                                Eigen::MatrixXd::Zero(1, 4), ZeroTrim(12, 4)),
                    Contains("C must be 1x12 (outputs x states), got 1x11"));
  auto trim = ZeroTrim(12, 4);
  trim.flight_condition.push_back({"forward_speed", "m/s", 3.0});
  CHECK_THROWS_WITH(LinearModel(S, C, Eigen::MatrixXd::Zero(12, 12), Eigen::MatrixXd::Zero(12, 4),
                                trim),
                    Contains("flight condition 'forward_speed' appears twice"));
}

// ---------------------------------------------------------------------------------------
// JSON files.

#include "common/error.h"

namespace {

LinearModel SmallModel(bool with_outputs) {
  VectorLayout s, c, y;
  s.Add("u", "m/s", "body x velocity");
  s.Add("q", "rad/s");
  c.Add("theta_1s", "rad");
  y.Add("u_e", "m/s");
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << -0.0213, -0.1 / 3.0, 0.0126, -1.0 / 7.0;  // not exactly representable in decimal
  B << 1e-300, -9.81;
  C << 1, 0;
  D << 0;
  TrimPoint trim;
  trim.state = Eigen::Vector2d(10.0, 0.0);
  trim.controls = Eigen::VectorXd::Constant(1, -0.02);
  trim.flight_condition = {{"forward_speed", "m/s", 10.0}, {"altitude", "m", 30.0}};
  if (with_outputs) {
    trim.outputs = Eigen::VectorXd::Constant(1, 10.0);
    return LinearModel(s, c, y, A, B, C, D, trim, "test model");
  }
  return LinearModel(s, c, A, B, trim, "test model");
}

// The JSON text of SmallModel(false) with `from` replaced by `to`.
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = hfm::linear::FormatLinearModelJson(SmallModel(false));
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  text.replace(pos, from.size(), to);
  return text;
}

}  // namespace

TEST_CASE("Linear-model JSON round-trips exactly", "[linear_model][json]") {
  for (bool outputs : {false, true}) {
    const LinearModel m = SmallModel(outputs);
    const std::string text = hfm::linear::FormatLinearModelJson(m);
    const LinearModel back = hfm::linear::ParseLinearModelJson(text, "m.json");
    CHECK(back.A() == m.A());  // bitwise: the writer's numbers round-trip
    CHECK(back.B() == m.B());
    CHECK(back.C() == m.C());
    CHECK(back.D() == m.D());
    CHECK(back.trim().state == m.trim().state);
    CHECK(back.trim().controls == m.trim().controls);
    CHECK(back.num_outputs() == m.num_outputs());
    CHECK(back.states()[0].name == "u");
    CHECK(back.states()[0].unit == "m/s");
    CHECK(back.states()[0].description == "body x velocity");
    CHECK(back.trim().FindFlightCondition("altitude") == 30.0);
    CHECK(back.description() == "test model");
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / "hfm_linear_model_test_roundtrip.json").string();
  hfm::linear::WriteLinearModelFile(SmallModel(true), path);
  CHECK(hfm::linear::ReadLinearModelFile(path).C() == SmallModel(true).C());
  std::remove(path.c_str());
}

TEST_CASE("Linear-model JSON: bad files are rejected by message", "[linear_model][json]") {
  using hfm::linear::ParseLinearModelJson;
  CHECK_THROWS_WITH(ParseLinearModelJson(Edited("\"hfm-linear-model\"", "\"other\""), "m.json"),
                    Contains("m.json") && Contains("\"format\" must be \"hfm-linear-model\""));
  CHECK_THROWS_WITH(ParseLinearModelJson(Edited("\"version\": 1", "\"version\": 2"), "m.json"),
                    Contains("unsupported \"version\""));
  CHECK_THROWS_WITH(ParseLinearModelJson(Edited("\"version\": 1,", ""), "m.json"),
                    Contains("version"));
  CHECK_THROWS_WITH(ParseLinearModelJson(Edited("\"version\": 1,", "\"version\": 1, \"Q\": 3,"),
                                         "m.json"),
                    Contains("unknown key \"Q\""));
  const std::string text = hfm::linear::FormatLinearModelJson(SmallModel(false));
  {
    // Replace the whole A by a 1-row matrix.
    const auto a0 = text.find("\"A\"");
    const auto b0 = text.find("\"B\"");
    std::string t = text.substr(0, a0) + "\"A\": [[0, 0]],\n  " + text.substr(b0);
    CHECK_THROWS_WITH(ParseLinearModelJson(t, "m.json"),
                      Contains("\"A\" has 1 rows, expected 2 (one per state)"));
    t = text.substr(0, a0) + "\"A\": [[0, 0], [0]],\n  " + text.substr(b0);
    CHECK_THROWS_WITH(ParseLinearModelJson(t, "m.json"),
                      Contains("\"A\" row 1 has 1 columns, expected 2 (one per state)"));
    t = text.substr(0, a0) + "\"A\": [[0, NaN], [0, 0]],\n  " + text.substr(b0);
    CHECK_THROWS_AS(ParseLinearModelJson(t, "m.json"), common::InputError);
    t = text.substr(0, a0) + "\"A\": [[0, 1e999], [0, 0]],\n  " + text.substr(b0);
    CHECK_THROWS_AS(ParseLinearModelJson(t, "m.json"), common::InputError);
  }
  CHECK_THROWS_WITH(ParseLinearModelJson(Edited("\"controls\": [-0.02]", "\"controls\": [-0.02, 1]"),
                                         "m.json"),
                    Contains("\"controls\" has 2 entries, expected 1 (one per control)"));
  CHECK_THROWS_WITH(ParseLinearModelJson(Edited("\"name\": \"q\"", "\"name\": \"u\""), "m.json"),
                    Contains("name \"u\" appears twice"));
  CHECK_THROWS_AS(hfm::linear::ReadLinearModelFile("/nonexistent/model.json"), common::InputError);
}
