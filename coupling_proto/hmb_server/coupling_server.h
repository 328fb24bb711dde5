// hmb as a coupling.v1 server (coupling_proto/README.md), target hmb_coupling (links hmb and
// coupling): `mpirun -np N hmb case.toml` with a [coupling] section answers a
// flight-mechanics client step by step instead of running [time] steps of its own. Rank 0 holds the session; every command is broadcast to all ranks,
// which run the flow solver together.
//
// The grid and the aircraft (seed Section 2.4, earth-fixed frame): the grid moves rigidly with
// the aircraft through the earth-fixed grid frame G (z-up, origin at [coupling]
// grid_origin_e_m in E; common::MakeHmbGridFrameZUp). Its node coordinates x0 in the case are
// those of the aircraft at zero attitude with its CG at the origin, in G's axes, so at a state
// (p_EB_E, R_EB) a node is at
//     x_G = p_GB_G + R_GB R_EG x0,   R_GB = R_GE R_EB,   p_GB_G = R_GE (p_EB_E - p_EGo_E),
// non-dimensional by L_ref; no-slip walls move with the velocity v_GB_G + w_GB_G x (x - p_GB_G).
//
// Steps: request k carries the state at its time t_k. The first request of a fresh run places
// the grid at that state and returns the loads of the initial flow (no time step: a cold
// start, which the client's hold-and-cancel of seed Section 3.3 is for). Every later request
// advances the flow by one BDF2 dual-time step from t_{k-1} to t_k = t_{k-1} + dt, the grid
// moved to the state of t_k, and returns the loads at t_k: the loads belong to the state that
// was sent (no extrapolation, no lag). dt is the agreed dt_s = [time] dt_nd * t_ref.
//
// Loads: per [coupling.component.<name>], pressure (gauge: the free-stream pressure) and
// viscous forces on the no-slip walls of its family and their moment about the CG, in G axes,
// HMB non-dimensional (hmb/io/wall_loads.h); the client converts them to SI body axes.
// Checkpoint / restart: the exact solver state (restart file format of the program) in
// <output directory>/<basename>_checkpoint_<tag>.hmbr.
// Output: <basename>_coupling.csv (the loads sent, one line per step) and, at the end, the
// flow on the grid at the last state (<basename>.vtm).
#pragma once

#include <mpi.h>

#include "common/exit_codes.h"
#include "hmb/run/case_file.h"
#include "hmb/parallel/block_distribution.h"
#include "hmb/solver/flow_solver.h"

namespace hmb_server {

/// Serves one coupling session (collective over comm; rank 0 talks). Prints
/// "LISTENING <endpoint>" on stdout (rank 0) once bound. Returns the program's exit code
/// (coupling::ToExitCode of the session's end on rank 0; kSuccess on the other ranks): kSuccess after the
/// client's Shutdown, kPeerLost if the client was lost or aborted, kPeerRefused if the
/// handshake was refused, kNoPeer if no client came. Throws like the solver on failures
/// during a step.
/// @pre c.coupling.enabled; s built on `grid` (the case grid at t = 0, partitioned), nothing
/// stepped yet.
common::ExitCode ServeCoupling(const hmb::run::Case& c, hmb::solver::FlowSolver& s,
                               const hmb::grid::MultiBlockGrid& grid,
                               const hmb::parallel::BlockDistribution& dist, MPI_Comm comm);

}  // namespace hmb_server
