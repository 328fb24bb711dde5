// Builds a small curvilinear 2 x 2-block grid with the installed hmb's generators, sets the
// free stream (Mach 0.5, oblique) and evaluates the residual on MPI_COMM_WORLD (1 rank): a
// uniform flow is an exact solution of the discrete equations, so the residual must be zero
// to round-off, and stay so after a few implicit pseudo-time iterations. A disturbed cell
// must then give a residual far from zero (so the first check cannot pass by accident).
#include <cstdio>
#include <exception>

#include <mpi.h>

#include "hmb/grid/generators.h"
#include "hmb/parallel/block_distribution.h"
#include "hmb/solver/flow_solver.h"

namespace {

int Run() {
  int num_ranks = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &num_ranks);
  if (num_ranks != 1) {
    std::fprintf(stderr, "hmb_example: run on 1 rank (got %d)\n", num_ranks);
    return 2;
  }
  hmb::grid::BoxConfig box;
  box.hi = Eigen::Vector3d(1.0, 1.0, 0.125);
  box.num_cells = {8, 8, 1};
  box.bc = {hmb::grid::BcType::kFarField, ""};
  const hmb::grid::MultiBlockGrid grid =
      hmb::grid::MakeMultiBlockBox(box, {2, 2, 1}, /*perturb=*/0.1, /*rotate_blocks=*/true);

  hmb::solver::SolverConfig config;
  // rho = 1, p = 1/gamma: the speed of sound is 1, so |u| = 0.5 is Mach 0.5.
  config.freestream = {1.0, hmb::numerics::Vec3(0.4, 0.3, 0.0), 1.0 / 1.4};
  hmb::solver::FlowSolver solver(grid,
                                 hmb::parallel::BlockDistribution::AllOnRankZero(grid.num_blocks()),
                                 MPI_COMM_WORLD, config);
  solver.Initialise();
  solver.CalcResidual();
  const double free_stream_residual = solver.ResidualNorm();
  for (int it = 0; it < 3; ++it) solver.SteadyIteration();
  solver.CalcResidual();
  const double residual_after_iterations = solver.ResidualNorm();

  solver.state().block(0)(2, 2, 0, 0) *= 1.01;  // density of one cell up 1 %
  solver.CalcResidual();
  const double disturbed_residual = solver.ResidualNorm();

  std::printf("hmb: %lld cells in %d blocks; free-stream residual %.3e, after 3 iterations "
              "%.3e, one cell disturbed %.3e\n",
              static_cast<long long>(solver.global_cells()), grid.num_blocks(),
              free_stream_residual, residual_after_iterations, disturbed_residual);
  const bool ok = free_stream_residual < 1e-12 && residual_after_iterations < 1e-12 &&
                  disturbed_residual > 1e-4;
  if (!ok) std::fprintf(stderr, "hmb_example: the free stream is not preserved\n");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rc = 1;
  try {
    rc = Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hmb_example: error: %s\n", e.what());
  }
  MPI_Finalize();
  return rc;
}
