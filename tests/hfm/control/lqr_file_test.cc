// hfm::control::WriteLqrResultFile: the LQR result as JSON, read back at full precision.
#include "hfm/control/lqr_file.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "common/file_io.h"
#include "support/temp_dir.h"

TEST_CASE("LQR result file: K, P, eigenvalues and residual read back exactly", "[lqr_file]") {
  // A double integrator: x = (position, velocity), u = force per mass.
  hfm::VectorLayout states, controls;
  states.Add("x_e", "m");
  states.Add("u", "m/s");
  controls.Add("a", "m/s^2");
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  hfm::linear::TrimPoint trim;
  trim.state = Eigen::Vector2d::Zero();
  trim.controls = Eigen::VectorXd::Zero(1);
  const hfm::linear::LinearModel model(states, controls, A, B, trim);
  const hfm::control::LqrResult r = hfm::control::CalcLqr(
      A, B, Eigen::Matrix2d::Identity() * 3.0, Eigen::MatrixXd::Identity(1, 1) / 7.0);

  hfm::testing::TempDir dir("hfm_lqr_file");
  const std::string path = dir / "lqr.json";
  hfm::control::WriteLqrResultFile(r, model, path);
  const nlohmann::json j = nlohmann::json::parse(common::ReadTextFile(path));
  CHECK(j["format"] == "hfm-lqr-result");
  CHECK(j["version"] == 1);
  CHECK(j["states"][1]["name"] == "u");
  CHECK(j["states"][1]["unit"] == "m/s");
  CHECK(j["controls"][0]["name"] == "a");
  REQUIRE(j["K"].size() == 1);
  REQUIRE(j["K"][0].size() == 2);
  for (int c = 0; c < 2; ++c) CHECK(j["K"][0][c].get<double>() == r.K(0, c));  // exact
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < 2; ++c) CHECK(j["P"][i][c].get<double>() == r.S(i, c));
  REQUIRE(j["closed_loop_eigenvalues"].size() == 2);
  CHECK(j["closed_loop_eigenvalues"][0]["real"].get<double>() ==
        r.closed_loop_eigenvalues[0].real());
  CHECK(j["closed_loop_eigenvalues"][0]["real"].get<double>() < 0.0);
  CHECK(j["relative_residual"].get<double>() == r.relative_residual);

  hfm::control::LqrResult wrong = r;
  wrong.K.resize(2, 2);
  CHECK_THROWS_WITH(hfm::control::WriteLqrResultFile(wrong, model, path),
                    Catch::Matchers::Contains("K is 2 x 2") &&
                        Catch::Matchers::Contains("expected K 1 x 2"));
}
