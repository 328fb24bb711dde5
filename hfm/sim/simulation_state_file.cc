#include "hfm/sim/simulation_state_file.h"

#include <limits>

#include "common/config_file.h"
#include "common/error.h"
#include "common/file_io.h"

namespace hfm::sim {

namespace {

constexpr const char* kSection = "simulation_state";
constexpr const char* kFormat = "hfm-simulation-state";
constexpr int kVersion = 1;

std::string FormatList(const Eigen::VectorXd& v) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    text += (i ? ", " : "") + common::FormatConfigNumber(v[i]);
  return text + "]";
}

Eigen::VectorXd ToVector(const std::vector<double>& values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) v[static_cast<Eigen::Index>(i)] = values[i];
  return v;
}

}  // namespace

void WriteSimulationStateFile(const SimulationState& state, const std::string& path) {
  std::string text = "# hfm simulation state (hfm/sim/simulation_state_file.h)\n";
  text += std::string("[") + kSection + "]\n";
  text += std::string("format = ") + common::FormatConfigString(kFormat) + "\n";
  text += "version = " + std::to_string(kVersion) + "\n";
  text += "next_step = " + std::to_string(state.step) + "\n";
  text += "x = " + FormatList(state.x) + "\n";
  text += std::string("has_previous = ") + (state.memory.has_previous ? "true" : "false") + "\n";
  text += "previous_xDt = " +
          FormatList(state.memory.has_previous ? state.memory.previous_xDt : Eigen::VectorXd()) +
          "\n";
  common::WriteFileAtomically(path, text);
}

SimulationState ReadSimulationStateFile(const std::string& path, int num_states, double dt) {
  const auto doc = common::ConfigDocument::ParseFile(path);
  const auto& s = doc.Section(kSection);
  s.GetEnum("format", {kFormat});
  s.GetInt("version", kVersion, kVersion);
  SimulationState state;
  state.step = s.GetInt("next_step", 0, std::numeric_limits<int>::max());
  state.x = ToVector(s.GetDoubleList("x", static_cast<std::size_t>(num_states)));
  state.memory.has_previous = s.GetBool("has_previous");
  const std::size_t memory_size = state.memory.has_previous ? static_cast<std::size_t>(num_states) : 0;
  state.memory.previous_xDt = ToVector(s.GetDoubleList("previous_xDt", memory_size));
  doc.CheckAllConsumed();
  state.t = static_cast<double>(state.step) * dt;
  return state;
}

}  // namespace hfm::sim
