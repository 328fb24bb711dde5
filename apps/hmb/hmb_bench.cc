// hmb_bench: cost per cell of the hmb solver (prints figures; never a test).
//   mpirun -np N hmb_bench [--full] [--cells n] [--iters k] [--restart m] [--max-its k]
//                          [--rel-tol t] [--jacobian-interval k] [--blocks b]
// Grid: one n^3 box (default n = 32, 32 768 cells; --full: n = 100, 1 M cells) split over the
// ranks; viscous, Osher, MUSCL kappa = 1/3 with Van Albada, free stream M = 0.5 with a smooth
// density perturbation. Reports wall time per cell for: a residual evaluation, one implicit
// pseudo-iteration (residual + first-order Jacobian + BILU(0) + GMRES), one BDF2 dual-time
// step (inner iterations as set), and memory per cell. A pseudo-iteration is everything of one
// SteadyIteration(): residual (with ghost exchange and boundary conditions) and its norm,
// first-order Jacobian assembly (with the interface couplings), BILU(0) factorisation, the
// right-hand side, GMRES (restart 10, at most 10 iterations, rel_tol 0.1 unless set) and the
// update with its positivity check. The breakdown is the solver's own timers (max over ranks).
// --blocks b splits each rank's part further into b blocks (interface couplings inside a rank).
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "apps/cli/cli.h"

#include "hmb/grid/generators.h"
#include "hmb/parallel/partition.h"
#include "hmb/solver/flow_solver.h"

using namespace hmb;

namespace {

void Bench(int n, int iters, int restart, int max_its, double rel_tol, int jac_interval,
           int blocks, int rank, int size) {
  grid::BoxConfig bc;
  bc.num_cells = {n, n, n};
  bc.bc = {grid::BcType::kFarField, ""};
  auto part = parallel::PartitionGrid(grid::MakeBox(bc), size, blocks);
  solver::SolverConfig cfg;
  const double mach = 0.5;
  cfg.gas.gas_constant = 1.0 / (1.4 * mach * mach);
  cfg.viscous = true;
  cfg.gas.mu_ref = 1e-4;
  cfg.freestream = {1.0, solver::Vec3(1.0, 0.2, 0.1), 1.0 / (1.4 * mach * mach)};
  cfg.gmres.restart = restart;
  cfg.gmres.max_iterations = max_its;
  cfg.gmres.rel_tol = rel_tol;
  cfg.gmres.jacobian_interval = jac_interval;
  solver::FlowSolver s(part.grid, part.distribution, MPI_COMM_WORLD, cfg);
  const auto fs = cfg.freestream;
  s.Initialise([fs](int, const solver::Vec3& x) {
    auto q = fs;
    q.rho *= 1.0 + 0.1 * std::sin(6.0 * x[0]) * std::cos(5.0 * x[1]) * std::sin(4.0 * x[2] + 1.0);
    return q;
  });
  const double cells = static_cast<double>(s.global_cells());
  auto timed = [&](auto&& f) {
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    f();
    MPI_Barrier(MPI_COMM_WORLD);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  s.CalcResidual();  // warm-up
  const double t_res = timed([&] { for (int k = 0; k < iters; ++k) s.CalcResidual(); }) / iters;
  int lin = 0;
  s.SteadyIteration();  // warm-up: first-touch allocation of the Jacobian and Krylov storage
  s.ResetImplicitTimings();
  const double t_it = timed([&] { for (int k = 0; k < iters; ++k) lin += s.SteadyIteration().linear_iterations; }) / iters;
  const solver::ImplicitTimings tm = s.implicit_timings();
  const double parts_local[8] = {tm.residual_s, tm.jacobian_s, tm.ilu_s, tm.gmres_s,
                                 tm.precond_matvec_s, tm.interface_s, tm.orthogonalisation_s,
                                 tm.update_s};
  double parts[8];
  MPI_Reduce(parts_local, parts, 8, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  const int inner = 5;
  s.mutable_config().cfl = 20.0;
  const double t_step = timed([&] { s.DualTimeStep(0.01, inner, 1e-30); });
  double bpc = s.BytesPerCell(), bmax = 0.0;
  MPI_Reduce(&bpc, &bmax, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    std::printf("hmb_bench: %.0f cells (%d^3), %d ranks, %d blocks; GMRES restart %d, max %d, rel_tol %g, Jacobian every %d\n",
                cells, n, size, part.grid.num_blocks(), restart, max_its, rel_tol, jac_interval);
    std::printf("  residual evaluation       : %8.3f us/cell (x ranks: %.3f core-us/cell)\n", 1e6 * t_res / cells, 1e6 * t_res * size / cells);
    std::printf("  implicit pseudo-iteration : %8.3f us/cell (x ranks: %.3f core-us/cell), %.1f GMRES its/iteration\n",
                1e6 * t_it / cells, 1e6 * t_it * size / cells, static_cast<double>(lin) / iters);
    auto us = [&](double t) { return 1e6 * t / iters / cells; };
    std::printf("    residual (+norm)        : %8.3f us/cell\n", us(parts[0]));
    std::printf("    Jacobian assembly       : %8.3f us/cell (%d assemblies in %d iterations)\n", us(parts[1]), tm.assemblies, tm.pseudo_iterations);
    std::printf("    BILU(0) factorisation   : %8.3f us/cell\n", us(parts[2]));
    std::printf("    GMRES                   : %8.3f us/cell, of which\n", us(parts[3]));
    std::printf("      BILU sweeps + A z     : %8.3f us/cell (%.3f per GMRES iteration; interface product + exchange %.3f)\n",
                us(parts[4]), lin > 0 ? 1e6 * parts[4] / lin / cells : 0.0, us(parts[5]));
    std::printf("      orthogonalisation     : %8.3f us/cell (CGS + reductions + Givens + x update; %d re-orthogonalisations)\n",
                us(parts[6]), tm.reorthogonalisations);
    std::printf("    update                  : %8.3f us/cell\n", us(parts[7]));
    std::printf("  BDF2 time step, %d inner  : %8.3f us/cell (%.3f us/cell per inner iteration)\n", inner,
                1e6 * t_step / cells, 1e6 * t_step / cells / inner);
    std::printf("  memory                    : %8.0f bytes/cell (max over ranks)\n", bmax);
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int n = 32, iters = 5, restart = 10, max_its = 10, jac_interval = 1, blocks = 1;
  // GMRES(10), at most 10 iterations, rel_tol 0.1 (an inexact-Newton inner solve): the same
  // number of pseudo-iterations to a residual drop as rel_tol 1e-2 on this box and a flat plate
  // (12 % more on the lid-driven cavity) at less or equal CPU time; --rel-tol 1e-2 gives the
  // settings of the earlier figures.
  double rel_tol = 0.1;
  if (rank != 0) {  // rank 0 speaks for every rank
    std::cout.rdbuf(nullptr);
    std::cerr.rdbuf(nullptr);
  }
  bool full = false;
  CLI::App app{"hmb_bench: cost per cell of the hmb solver (prints figures; never a test)",
               "hmb_bench"};
  app.add_flag("--full", full, "n = 100 (1 M cells) instead of --cells");
  cli::AddInteger(app, "--cells", n, "cells per direction of the n^3 box", 4, 1000);
  cli::AddInteger(app, "--iters", iters, "timed repetitions of each measurement", 1, 1000000);
  cli::AddInteger(app, "--restart", restart, "GMRES restart length", 1, 1000);
  cli::AddInteger(app, "--max-its", max_its, "GMRES iterations at most per linear solve", 1, 100000);
  cli::AddNumber(app, "--rel-tol", rel_tol, "GMRES relative tolerance",
                 common::Range::OpenClosed(0.0, 1.0));
  cli::AddInteger(app, "--jacobian-interval", jac_interval,
                  "pseudo-iterations between Jacobian assemblies", 1, 1000000);
  cli::AddInteger(app, "--blocks", blocks, "blocks per rank", 1, 100000);
  app.footer(cli::ExitCodeHelp());
  const int rc = cli::Run(app, argc, argv, [&] {
    if (full) n = 100;
    Bench(n, iters, restart, max_its, rel_tol, jac_interval, blocks, rank, size);
    return common::ExitCode::kSuccess;
  });
  MPI_Finalize();
  return rc;
}
