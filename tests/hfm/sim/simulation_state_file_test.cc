// Simulation-state files (hfm/sim/simulation_state_file.h): a state read back is bitwise the
// state written, and every malformed file is refused by name.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "common/file_io.h"
#include "hfm/sim/simulation_state_file.h"
#include "support/error_of.h"

namespace hfm::sim {
namespace {

using Catch::Matchers::Contains;
using hfm::testing::ErrorOf;

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "hfm_simulation_state_file_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

bool BitwiseEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::signbit(a[i]) != std::signbit(b[i]) || !(a[i] == b[i])) return false;
  return true;
}

TEST_CASE("a simulation state read back is bitwise the state written", "[sim][state_file]") {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  SimulationState s;
  s.step = 70;
  s.t = 123.0;  // not stored: t is next_step dt
  s.x.resize(40);
  for (Eigen::Index i = 0; i < s.x.size(); ++i) s.x[i] = mantissa(rng) * std::pow(10.0, exponent(rng));
  s.x[0] = -0.0;
  s.x[1] = std::numeric_limits<double>::denorm_min();
  s.x[2] = std::numeric_limits<double>::max();
  s.x[3] = 1.0;  // integer-looking
  s.memory.has_previous = true;
  s.memory.previous_xDt = -s.x;
  const std::string path = TempPath("state.toml");
  WriteSimulationStateFile(s, path);
  const SimulationState r = ReadSimulationStateFile(path, 40, 0.5);
  CHECK(r.step == 70);
  CHECK(r.t == 35.0);
  CHECK(BitwiseEqual(r.x, s.x));
  CHECK(r.memory.has_previous);
  CHECK(BitwiseEqual(r.memory.previous_xDt, s.memory.previous_xDt));

  // Without AB2 memory the list is empty.
  s.memory = {};
  WriteSimulationStateFile(s, path);
  const SimulationState r2 = ReadSimulationStateFile(path, 40, 0.5);
  CHECK_FALSE(r2.memory.has_previous);
  CHECK(r2.memory.previous_xDt.size() == 0);
}

TEST_CASE("a malformed simulation-state file is refused naming file, key and value",
          "[sim][state_file]") {
  SimulationState s;
  s.step = 3;
  s.x = Eigen::VectorXd::Constant(4, 2.0);
  s.memory.has_previous = true;
  s.memory.previous_xDt = Eigen::VectorXd::Constant(4, 1.0);
  const std::string path = TempPath("bad.toml");
  WriteSimulationStateFile(s, path);
  // The model has another number of states.
  CHECK_THAT(ErrorOf([&] { ReadSimulationStateFile(path, 5, 0.1); }),
             Contains("bad.toml") && Contains("x = [2.0, 2.0, 2.0, 2.0]") &&
                 Contains("a list of 5 numbers"));
  const auto rewrite = [&](const std::string& from, const std::string& to) {
    std::string text = common::ReadTextFile(path);
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    common::WriteFileAtomically(TempPath("edited.toml"), text);
    return TempPath("edited.toml");
  };
  CHECK_THAT(ErrorOf([&] { ReadSimulationStateFile(rewrite("version = 1", "version = 2"), 4, 0.1); }),
             Contains("edited.toml") && Contains("version = 2"));
  CHECK_THAT(ErrorOf([&] {
               ReadSimulationStateFile(rewrite("\"hfm-simulation-state\"", "\"other\""), 4, 0.1);
             }),
             Contains("format = \"other\""));
  CHECK_THAT(ErrorOf([&] { ReadSimulationStateFile(rewrite("has_previous = true", "has_previous = false"), 4, 0.1); }),
             Contains("previous_xDt") && Contains("a list of 0 numbers"));
  CHECK_THAT(ErrorOf([&] { ReadSimulationStateFile(rewrite("next_step = 3", "next_step = 3\nnext_stp = 4"), 4, 0.1); }),
             Contains("unknown key 'next_stp'"));
  CHECK_THAT(ErrorOf([&] { ReadSimulationStateFile(rewrite("next_step = 3", "next_step = -3"), 4, 0.1); }),
             Contains("next_step = -3"));
  CHECK_THAT(ErrorOf([&] { ReadSimulationStateFile(TempPath("absent.toml"), 4, 0.1); }),
             Contains("absent.toml"));
  // A file cut short (a crash while copying it) is a TOML syntax error, not a shorter state.
  std::string text = common::ReadTextFile(path);
  common::WriteFileAtomically(TempPath("cut.toml"), text.substr(0, text.find("x = [") + 12));
  CHECK_THAT(ErrorOf([&] { ReadSimulationStateFile(TempPath("cut.toml"), 4, 0.1); }),
             Contains("cut.toml:"));
}

}  // namespace
}  // namespace hfm::sim
