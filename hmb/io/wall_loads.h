// Loads that the flow puts on the no-slip walls of one family: the resultant force and its
// moment about a point, integrated face by face from FlowSolver::SampleWall (pressure and
// viscous shear). Non-dimensional (common/hmb_nondim.h: force by rho_ref V_ref^2 L_ref^2,
// moment by that times L_ref), in the axes of the grid's node coordinates (the CFD frame G).
//
// Pressure enters as the gauge pressure p - p_gauge (for a closed wall a constant drops out;
// for an open one, e.g. a plate, the far-field pressure is the natural gauge). Moment arms go
// from the moment point to the centre of the wall-adjacent cell (SampleWall's centre): exact
// for the force, O(h) for the moment arm normal to the wall.
#pragma once

#include <mpi.h>

#include <Eigen/Core>
#include <string>

#include "hmb/solver/flow_solver.h"

namespace hmb::io {

struct WallLoads {
  Eigen::Vector3d pressure_force{Eigen::Vector3d::Zero()};  ///< [-] (F / F_ref)
  Eigen::Vector3d viscous_force{Eigen::Vector3d::Zero()};   ///< [-]
  Eigen::Vector3d moment{Eigen::Vector3d::Zero()};          ///< total, about the point [-]
  double wetted_area{0.0};                                  ///< sum of |S| [-]
  long long num_faces{0};
  Eigen::Vector3d force() const { return pressure_force + viscous_force; }
};

/// Collective over comm (the solver's communicator): integrates over the wall faces of
/// `family` on every rank and sums (the sum is over a fixed per-rank order: reproducible for
/// a given partition).
WallLoads CalcWallLoads(solver::FlowSolver& solver, const std::string& family,
                        const Eigen::Vector3d& moment_point, double p_gauge, MPI_Comm comm);

}  // namespace hmb::io
