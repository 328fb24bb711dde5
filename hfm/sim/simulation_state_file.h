// A simulation state on disk: the caller-owned SimulationState (x, integrator memory, next
// step), so that a run can stop and a later one continue bitwise (coupled_run's client-side
// checkpoint; the server keeps its own half). TOML, read through common::ConfigDocument:
//
//   # hfm simulation state
//   [simulation_state]
//   format = "hfm-simulation-state"
//   version = 1
//   next_step = 70
//   x = [10.0, 0.0, ...]          # Helicopter::state_layout() order, SI
//   has_previous = true           # the AB2 memory
//   previous_xDt = [...]          # empty unless has_previous
//
// Every number is written so that it reads back exactly (common::FormatConfigNumber).
#pragma once

#include <string>

#include "hfm/sim/simulation.h"

namespace hfm::sim {

/// Writes `state` atomically (common::WriteFileAtomically).
void WriteSimulationStateFile(const SimulationState& state, const std::string& path);

/// Reads a file written by WriteSimulationStateFile for a model with `num_states` states and
/// time step dt [s] (t = next_step dt). Throws common::InputError naming the file, line, key,
/// value and what was expected: a missing or unreadable file, another format or version, a
/// state of the wrong size, a memory inconsistent with has_previous, unknown keys.
SimulationState ReadSimulationStateFile(const std::string& path, int num_states, double dt);

}  // namespace hfm::sim
