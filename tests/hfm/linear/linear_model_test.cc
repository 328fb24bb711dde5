// LinearModel: validation, and the heuristic mode names on a model built from decoupled
// blocks whose modes are known by construction.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <random>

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
  int multiplicity = 0;
  for (const auto& m : modes) multiplicity += m.eigenvalue.imag() == 0 ? 1 : 2;
  CHECK(multiplicity == 12);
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

TEST_CASE("Real roots with a round-off imaginary part count once and print as real",
          "[linear_model]") {
  using hfm::linear::CollapseConjugatePairs;
  using hfm::linear::FormatEigenvalue;
  using hfm::linear::IsRealRoot;
  using C = std::complex<double>;
  // As a complex eigensolver returns them for a real matrix: two real roots with +-1.6e-22i
  // (one of them negative: the old `imag() < 0` filter dropped it), one pair, one zero.
  Eigen::VectorXcd ev(6);
  ev << C(-0.428, 1.6e-22), C(-1.9, -1.6e-22), C(-0.1, 0.5), C(-0.1, -0.5), C(0.0, 0.0),
      C(-2.0, 3e-9);
  const auto roots = CollapseConjugatePairs(ev);
  REQUIRE(roots.size() == 5);
  CHECK(roots[0] == C(-0.428, 0.0));  // Im set to exactly 0
  CHECK(roots[1] == C(-1.9, 0.0));
  CHECK(roots[2] == C(-0.1, 0.5));
  CHECK(roots[3] == C(0.0, 0.0));
  CHECK(roots[4] == C(-2.0, 3e-9));  // 1.5e-9 |lambda|: above the tolerance, a pair
  CHECK(IsRealRoot(C(-2.0, 1.9e-9)));
  CHECK_FALSE(IsRealRoot(C(-2.0, 2.1e-9)));
  CHECK(FormatEigenvalue(C(-0.428, 1.6e-22)) == "-0.428");
  CHECK(FormatEigenvalue(C(-0.428, -1.6e-22)) == "-0.428");
  CHECK(FormatEigenvalue(C(-0.1, 0.53)) == "-0.1 +- 0.53i");
  CHECK(FormatEigenvalue(C(-0.1, -0.53)) == "-0.1 +- 0.53i");
  CHECK(FormatEigenvalue(C(-0.123456789, 0.0), 3) == "-0.123");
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

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "(no common::InputError)";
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
    CHECK(back.trim().outputs == m.trim().outputs);
    CHECK(back.num_outputs() == m.num_outputs());
    CHECK(back.states()[0].name == "u");
    CHECK(back.states()[0].unit == "m/s");
    CHECK(back.states()[0].description == "body x velocity");
    CHECK(back.controls()[0].name == "theta_1s");
    CHECK(back.controls()[0].unit == "rad");
    CHECK(back.trim().FindFlightCondition("altitude") == 30.0);
    CHECK(back.description() == "test model");
    // Written again, the text is the same (order of keys kept, numbers identical).
    CHECK(hfm::linear::FormatLinearModelJson(back) == text);
  }
  // The layout: keys in schema order, matrix rows on one line, shortest round-trip numbers.
  const std::string text = hfm::linear::FormatLinearModelJson(SmallModel(false));
  CHECK(text.find("\"format\"") < text.find("\"version\""));
  CHECK(text.find("\"A\"") < text.find("\"B\""));
  CHECK_THAT(text, Contains("\"version\": 1,") && Contains("[1e-300]") &&
                       Contains("[-0.0213, -0.03333333333333333]"));
  // Many doubles through a file, bitwise.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  VectorLayout s, c;
  for (int k = 0; k < 12; ++k) s.Add("x" + std::to_string(k), "m");
  for (int k = 0; k < 4; ++k) c.Add("u" + std::to_string(k), "rad");
  Eigen::MatrixXd A(12, 12), B(12, 4);
  for (double* p = A.data(); p != A.data() + A.size(); ++p)
    *p = std::ldexp(mantissa(rng), exponent(rng) / 4);
  for (double* p = B.data(); p != B.data() + B.size(); ++p)
    *p = mantissa(rng) * std::pow(10.0, exponent(rng));
  B(0, 0) = std::numeric_limits<double>::denorm_min();
  B(1, 0) = std::numeric_limits<double>::max();
  B(2, 0) = -0.0;
  const LinearModel big(s, c, A, B, ZeroTrim(12, 4), "random");
  const std::string path =
      (std::filesystem::temp_directory_path() / "hfm_linear_model_test_roundtrip.json").string();
  hfm::linear::WriteLinearModelFile(big, path);
  const LinearModel read = hfm::linear::ReadLinearModelFile(path);
  CHECK(std::memcmp(read.A().data(), A.data(), sizeof(double) * A.size()) == 0);
  CHECK(std::memcmp(read.B().data(), B.data(), sizeof(double) * B.size()) == 0);
  CHECK(std::signbit(read.B()(2, 0)));
  hfm::linear::WriteLinearModelFile(SmallModel(true), path);
  CHECK(hfm::linear::ReadLinearModelFile(path).C() == SmallModel(true).C());
  std::remove(path.c_str());
}

TEST_CASE("Linear-model JSON: bad files are rejected by message", "[linear_model][json]") {
  using hfm::linear::ParseLinearModelJson;
  const auto error = [](const std::string& text) {
    try {
      ParseLinearModelJson(text, "m.json");
    } catch (const common::InputError& e) {
      return std::string(e.what());
    }
    FAIL("no common::InputError for:\n" << text);
    return std::string();
  };
  CHECK(error(Edited("\"hfm-linear-model\"", "\"other\"")) ==
        "m.json: \"format\" must be \"hfm-linear-model\", got \"other\"");
  CHECK(error(Edited("\"version\": 1", "\"version\": 2")) ==
        "m.json: unsupported \"version\" 2 (this reader knows version 1)");
  CHECK(error(Edited("\"version\": 1,", "")) == "m.json: missing key \"version\" in the file");
  CHECK(error(Edited("\"version\": 1,", "\"version\": 1, \"Q\": 3,")) ==
        "m.json: unknown key \"Q\" in the linear model (allowed: \"format\", \"version\", "
        "\"description\", \"states\", \"controls\", \"outputs\", \"A\", \"B\", \"C\", \"D\", "
        "\"trim\")");
  CHECK_THAT(error(Edited("\"description\"", "\"descripton\"")),
             Contains("unknown key \"descripton\" in the linear model; did you mean "
                      "\"description\"?"));
  CHECK_THAT(error(Edited("\"flight_condition\"", "\"flight_conditions\"")),
             Contains("m.json: unknown key \"flight_conditions\" in \"trim\"; did you mean "
                      "\"flight_condition\"?"));
  // Duplicate keys (nlohmann alone would keep the last one silently).
  CHECK(error(Edited("\"version\": 1,", "\"version\": 1, \"version\": 1,")) ==
        "m.json: key \"version\" appears twice in one object");
  // Names and units of states and controls.
  CHECK(error(Edited("\"name\": \"q\"", "\"name\": \"u\"")) ==
        "m.json: \"states\": name \"u\" appears twice");
  CHECK(error(Edited("\"name\": \"q\"", "\"name\": \"\"")) ==
        "m.json: \"states\" entry 1 has an empty name");
  CHECK(error(Edited("\"name\": \"q\", \"unit\": \"rad/s\"", "\"name\": \"q\"")) ==
        "m.json: missing key \"unit\" in \"states\" entry 1");
  CHECK(error(Edited("\"name\": \"theta_1s\", \"unit\": \"rad\"", "\"name\": \"theta_1s\"")) ==
        "m.json: missing key \"unit\" in \"controls\" entry 0");
  CHECK(error(Edited("\"unit\": \"rad\"", "\"unit\": 3")) ==
        "m.json: \"unit\" in \"controls\" entry 0 must be a string, got number");
  CHECK(error(Edited("\"name\": \"q\"", "\"name\": \"q\", \"units\": \"x\"")) ==
        "m.json: unknown key \"units\" in \"states\" entry 1; did you mean \"unit\"? (allowed: "
        "\"name\", \"unit\", \"description\")");
  // Matrix shapes and numbers.
  const std::string text = hfm::linear::FormatLinearModelJson(SmallModel(false));
  const auto a0 = text.find("\"A\"");
  const auto b0 = text.find("\"B\"");
  REQUIRE(a0 != std::string::npos);
  REQUIRE(b0 != std::string::npos);
  const auto with_A = [&](const std::string& A) {
    return text.substr(0, a0) + "\"A\": " + A + ",\n  " + text.substr(b0);
  };
  CHECK(error(with_A("[[0, 0]]")) == "m.json: \"A\": expected 2 x 2 (states x states), got 1 rows");
  CHECK(error(with_A("[[0, 0], [0]]")) ==
        "m.json: \"A\": expected 2 x 2 (states x states), got 1 columns in row 1");
  CHECK(error(with_A("[[0, 0], 0]")) == "m.json: \"A\" row 1 must be an array of numbers, got number");
  CHECK(error(with_A("[[0, \"1\"], [0, 0]]")) ==
        "m.json: \"A\" row 0, column 1 must be a number, got string");
  CHECK(error(with_A("[[0, 1e999], [0, 0]]")) ==
        "m.json: number overflow parsing '1e999' (numbers must be finite doubles)");
  CHECK(error(with_A("[[0, -1e999], [0, 0]]")) ==
        "m.json: number overflow parsing '-1e999' (numbers must be finite doubles)");
  CHECK(error(Edited("\"controls\": [-0.02]", "\"controls\": [-0.02, 1]")) ==
        "m.json: \"controls\" has 2 entries, expected 1 (one per control)");
  CHECK(error(Edited("\"state\": [10.0, 0.0]", "\"state\": [10.0, null]")) ==
        "m.json: \"state\" entry 1 must be a number, got null");
  CHECK(error(Edited("\"value\": 30.0", "\"value\": true")) ==
        "m.json: \"value\" in \"flight_condition\" entry 1 must be a number, got boolean");
  // Syntax errors: line and column from nlohmann's byte position, and nlohmann's reason.
  const std::string nan_text = with_A("[[0, NaN], [0, 0]]");
  const std::string nan_error = error(nan_text);
  const size_t nan_at = nan_text.find("NaN");
  const size_t line = 1 + static_cast<size_t>(std::count(nan_text.begin(),
                                                          nan_text.begin() + static_cast<long>(nan_at), '\n'));
  const size_t column = nan_at - nan_text.rfind('\n', nan_at);  // 1-based column of 'N'
  CHECK_THAT(nan_error, Contains("m.json: line " + std::to_string(line) + ", column " +
                                 std::to_string(column) + ": syntax error while parsing value"));
  CHECK(error("{\n  \"format\": \"hfm-linear-model\",\n  \"version\": 1,,\n}") ==
        "m.json: line 3, column 16: syntax error while parsing object key - unexpected ','; "
        "expected string literal");
  CHECK_THAT(error(text.substr(0, text.size() / 2)),
             Contains("m.json: line ") && Contains("unexpected end of input"));
  CHECK(error("[1, 2]") == "m.json: the linear model must be a JSON object, got array");
  CHECK_THAT(ErrorOf([] { hfm::linear::ReadLinearModelFile("/nonexistent/model.json"); }),
             Contains("/nonexistent/model.json"));
}
