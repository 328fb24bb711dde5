// The LQR result file: a design written and read back is bitwise equal; bad files are
// rejected by message.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include <catch2/catch.hpp>

#include "common/error.h"
#include "hfm/control/lqr_file.h"

using Catch::Matchers::Contains;
using namespace hfm::control;

namespace {

// A lightly damped pitch/heave model with names and units (4 states, 2 controls).
hfm::linear::LinearModel Model() {
  hfm::VectorLayout s, c;
  s.Add("u", "m/s");
  s.Add("w", "m/s");
  s.Add("q", "rad/s");
  s.Add("theta", "rad");
  c.Add("theta_0", "rad", "collective");
  c.Add("theta_1s", "rad");
  Eigen::MatrixXd A(4, 4), B(4, 2);
  A << -0.02, 0.01, 0.3, -9.81,  //
      -0.05, -0.4, 1.0 / 3.0, -0.2,  //
      0.01, 0.002, -0.9, 0.0,  //
      0.0, 0.0, 1.0, 0.0;
  B << 1.1, 7.0, -60.0, -2.0, 1.0 / 7.0, -10.0, 0.0, 0.0;
  hfm::linear::TrimPoint trim;
  trim.state = Eigen::VectorXd::Zero(4);
  trim.controls = Eigen::VectorXd::Zero(2);
  return hfm::linear::LinearModel(s, c, A, B, trim, "test model");
}

struct Design {
  Eigen::MatrixXd Q, R;
  LqrResult result;
};

Design MakeDesign() {
  Design d;
  d.Q = Eigen::Vector4d(0.25, 0.25, 25.0, 100.0 / 3.0).asDiagonal();
  d.R = Eigen::Vector2d(400.0, 1e3 / 7.0).asDiagonal();
  const auto m = Model();
  d.result = CalcLqr(m.A(), m.B(), d.Q, d.R);
  return d;
}

bool BitwiseEqual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseLqrResultJson(text, "lqr.json");
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "(no common::InputError)";
}

std::string Edited(const std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.substr(0, pos) + to + text.substr(pos + from.size());
}

}  // namespace

TEST_CASE("LQR result file round-trips bitwise", "[lqr_file]") {
  const auto model = Model();
  const Design d = MakeDesign();
  REQUIRE(d.result.status == CareStatus::kSuccess);
  const std::string path =
      (std::filesystem::temp_directory_path() / "hfm_lqr_file_test.json").string();
  WriteLqrResultFile(d.result, model, d.Q, d.R, path);
  const LqrFileContents back = ReadLqrResultFile(path);
  std::remove(path.c_str());
  CHECK(BitwiseEqual(back.K, d.result.K));
  CHECK(BitwiseEqual(back.P, d.result.S));
  CHECK(BitwiseEqual(back.Q, d.Q));
  CHECK(BitwiseEqual(back.R, d.R));
  REQUIRE(back.closed_loop_eigenvalues.size() == 4);
  CHECK(BitwiseEqual(back.closed_loop_eigenvalues.real(), d.result.closed_loop_eigenvalues.real()));
  CHECK(BitwiseEqual(back.closed_loop_eigenvalues.imag(), d.result.closed_loop_eigenvalues.imag()));
  CHECK(std::memcmp(&back.relative_residual, &d.result.relative_residual, sizeof(double)) == 0);
  CHECK(back.status == CareStatus::kSuccess);
  CHECK(back.diagnostics == d.result.diagnostics);
  CHECK(back.description == "test model");
  REQUIRE(back.states.size() == 4);
  REQUIRE(back.controls.size() == 2);
  CHECK(back.states[2].name == "q");
  CHECK(back.states[2].unit == "rad/s");
  CHECK(back.controls[0].name == "theta_0");
  CHECK(back.controls[0].unit == "rad");
  CHECK(back.controls[0].description == "collective");
  // K has one row per control; the text says so and names the format.
  const std::string text = FormatLqrResultJson(d.result, model, d.Q, d.R);
  CHECK_THAT(text, Contains("\"format\": \"hfm-lqr-result\"") && Contains("\"version\": 1"));
  CHECK(d.result.K.rows() == 2);
}

TEST_CASE("LQR result file: bad files and bad arguments are rejected by message",
          "[lqr_file]") {
  const auto model = Model();
  const Design d = MakeDesign();
  const std::string text = FormatLqrResultJson(d.result, model, d.Q, d.R);
  CHECK(ErrorOf(Edited(text, "\"hfm-lqr-result\"", "\"hfm-linear-model\"")) ==
        "lqr.json: \"format\" must be \"hfm-lqr-result\", got \"hfm-linear-model\"");
  CHECK(ErrorOf(Edited(text, "\"version\": 1", "\"version\": 2")) ==
        "lqr.json: unsupported \"version\" 2 (this reader knows version 1)");
  CHECK_THAT(ErrorOf(Edited(text, "\"relative_residual\"", "\"relative_residue\"")),
             Contains("lqr.json: unknown key \"relative_residue\" in the LQR result; did you "
                      "mean \"relative_residual\"?"));
  CHECK(ErrorOf(Edited(text, "\"status\": \"success\"", "\"status\": \"fine\"")) ==
        "lqr.json: \"status\" must be \"success\" or \"inaccurate\", got \"fine\"");
  // K with a row missing: 1 x 4 instead of 2 x 4.
  const auto k0 = text.find("\"K\"");
  const auto p0 = text.find("\"P\"");
  REQUIRE(k0 != std::string::npos);
  REQUIRE(p0 != std::string::npos);
  const std::string one_row = text.substr(0, k0) + "\"K\": [[1, 2, 3, 4]],\n  " + text.substr(p0);
  CHECK(ErrorOf(one_row) == "lqr.json: \"K\": expected 2 x 4 (controls x states), got 1 rows");
  CHECK(ErrorOf(Edited(text, "\"closed_loop_eigenvalues\": [\n    [", "\"closed_loop_eigenvalues\": [\n    [0.5, 0], [")) ==
        "lqr.json: \"closed_loop_eigenvalues\": expected 4 x 2 (one [re, im] per state), got 5 "
        "rows");
  CHECK_THAT(ErrorOf("{\"format\": \"hfm-lqr-result\", \"version\": 1,}"),
             Contains("lqr.json: line 1, column 43: syntax error"));
  // Writer: sizes must agree.
  CHECK_THROWS_WITH(FormatLqrResultJson(d.result, model, Eigen::MatrixXd::Identity(3, 3), d.R),
                    Contains("Q must be 4 x 4, got 3 x 3"));
  LqrResult bad = d.result;
  bad.K(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(FormatLqrResultJson(bad, model, d.Q, d.R),
                    Contains("K row 0 entry 0 is not finite"));
}
