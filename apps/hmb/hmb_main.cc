// hmb: the MPI flow solver program.
//
//   mpirun -np N hmb case.toml [--restart file.hmbr]
//
// Exit codes: 0 success, 2 bad input (bad command line, case file, grid or restart file; the
// message names the file, section, key, value and what was expected), 1 other failures (e.g.
// a diverged solution). One progress line per step on stdout (rank 0).
//
// Case file (TOML, common/config_file.h; unknown keys are errors with "did you mean").
// Flow quantities are non-dimensional (suffix _nd; seed Table 2, common/hmb_nondim.h):
// rho / rho_ref, u / V_ref, p / (rho_ref V_ref^2), x / L_ref, t / (L_ref / V_ref), with
// rho_ref the free-stream density, L_ref = 1 grid unit and V_ref the velocity that `mach` and
// `reynolds` refer to (free stream, lid or, earth-fixed, the rotor tip speed).
//
//   [grid]     generator = cavity | box | channel | flat_plate | cylinder | plot3d
//              num_cells = [ni, nj, nk]                     (generators)
//              cylinder: radius_nd (0.5), far_field_radius_nd (10), span_nd (0.1),
//                        radial_stretch_ratio (1.15); wall family "cylinder"
//              channel, flat_plate: wall_stretch_ratio (1)
//              plot3d: plot3d_file = path; connectivity_file = path (boundary conditions and
//                      connections; without it connections are searched and every other face
//                      is an error "without a boundary condition")
//   [flow]     mach = M_ref; reynolds = Re_ref (0: inviscid); prandtl; sutherland = bool;
//              velocity_nd = [u, v, w] (free stream and initial velocity; [0, 0, 0] for the
//              earth-fixed frame, the grid moving through still air);
//              initial_velocity_nd = [..] (initial field only; default velocity_nd)
//   [numerics] flux = osher | roe; first_order = bool; kappa; limiter = bool;
//              low_mach_preconditioning = bool; cfl; cfl_max; cfl_growth;
//              gmres_restart; gmres_max_iterations; gmres_rel_tol
//   [time]     mode = steady | dual | explicit; steps (number of the last step: a continued
//              run goes on up to it); dt_nd (dual/explicit); inner_iterations; inner_tol
//              (dual); residual_drop (steady stop); explicit_cfl (explicit, 0.8)
//   [wall.<family>]   velocity_nd = [..]; temperature_nd = T (isothermal; absent: adiabatic)
//   [reference]       SI reference values (optional; used for dimensional output only):
//              frame = earth_fixed: rotor_radius_m, rotor_speed_rad_per_s, density_kg_per_m3
//                      (Table 2 "HMB earth-fixed frame" column: V_ref = Omega R, L_ref = 1 m)
//              frame = wind_tunnel: rotor_radius_m, rotor_speed_rad_per_s, chord_m,
//                      freestream_speed_m_per_s, density_kg_per_m3 (V_ref = U_inf,
//                      L_ref = chord: Table 2 "wind-tunnel" column)
//              frame = generic: length_m, velocity_m_per_s, density_kg_per_m3
//   [motion]   rigid grid motion in the earth-fixed frame G (seed Sec. 2.4; needs mode = dual):
//              velocity_nd | velocity_m_per_s = [..] (translation);
//              rotation_rate_nd | rotation_rate_rad_per_s = [..]; centre_nd | centre_m = [..]
//              (rotation centre at t = 0, moving with the translation); _m/_m_per_s/_rad_per_s
//              need [reference]. No-slip walls move with the grid.
//   [probe.<name>]    position_nd = [x, y, z] (in the grid at t = 0; moves with it)
//   [loads.<family>]  moment_centre_nd = [..] (grid-attached, default origin);
//              reference_area_nd (1); reference_length_nd (1)
//   [output]   directory (.); basename (hmb); vtk_every (0: only at the end)
//   [restart]  write_every = N (0: only at the end; a file is written at the end whenever
//              write_every or file is given);
//              file = name in the output directory ("{step}" -> step number;
//              default <basename>_restart.hmbr); read = path (continue from it; relative to
//              the case file; --restart overrides it)
//   [coupling]  serve the coupling.v1 protocol to a flight-mechanics client instead of running
//              [time] steps (apps/hmb/coupling_server.h: the client's aircraft state moves the
//              grid; needs mode = dual, [reference], no [motion], no steps):
//              endpoint (tcp://127.0.0.1:*); aircraft_hash (must equal the client's);
//              grid_origin_e_m = [..] (origin of the z-up grid frame G in E, NED; default 0);
//              hello_timeout_s (60). Prints "LISTENING <endpoint>" once bound.
//   [coupling.component.<name>]  wall_family = <no-slip wall family> (one per component)
//
// Output in [output] directory:
//   <basename>.vtm (+ <basename>_<step>.vtm every vtk_every steps): VTK multi-block, cell data
//     density_nd, velocity_nd, pressure_nd, mach_number (+ SI arrays with [reference]);
//   <basename>_probes.csv (with [probe.*]), <basename>_loads.csv (with [loads.*]): one line
//     per step, columns named with their units, the frame stated in the header;
//   restart files (with [restart]): the exact state (fields, step count, dt of the last step,
//     time, pseudo-CFL, ALE state), partition-independent: a run continued from one, on any
//     number of ranks, reproduces the uninterrupted run (bitwise for the same number of ranks;
//     explicit mode on any number). A continued run's CSV files hold the steps after the
//     restart.
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "case_file.h"
#include "common/error.h"
#include "hmb/parallel/partition.h"
#include "hmb/solver/flow_solver.h"
#include "outputs.h"
#if HMB_WITH_COUPLING
#include "coupling_server.h"
#endif

using namespace hmb;

namespace {

constexpr const char* kUsage = "usage: mpirun -np N hmb case.toml [--restart file.hmbr]";

struct CommandLine {
  std::string case_path;
  std::optional<std::string> restart;
  bool help{false};
};

CommandLine ParseCommandLine(int argc, char** argv) {
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      cl.help = true;
    } else if (a == "--restart") {
      if (i + 1 >= argc) throw common::InputError("--restart: expected a file name after it");
      cl.restart = argv[++i];
    } else if (a.rfind("--", 0) == 0) {
      throw common::InputError("unknown option '" + a + "'; " + kUsage);
    } else if (cl.case_path.empty()) {
      cl.case_path = a;
    } else {
      throw common::InputError("unexpected argument '" + a + "'; " + kUsage);
    }
  }
  if (cl.help) return cl;
  if (cl.case_path.empty()) throw common::InputError(std::string("no case file given; ") + kUsage);
  return cl;
}

int Run(const CommandLine& cl, MPI_Comm comm, int rank, int size) {
  if (cl.help) {
    if (rank == 0)
      std::printf("%s\nThe case-file format is documented at the top of apps/hmb/hmb_main.cc; "
                  "examples in examples/hmb/.\n", kUsage);
    return 0;
  }
  app::Case c = app::ReadCase(cl.case_path);  // every rank reads and validates: all throw together
  if (cl.restart) c.restart.read = cl.restart;
  auto part = parallel::PartitionGrid(c.grid, size);
  solver::FlowSolver s(part.grid, part.distribution, comm, c.config);
  // Earth-fixed frame (seed Sec. 2.4): the grid moves rigidly; t_nodes is the time of the
  // solver's current node positions (t^{n+1} during a step), for the wall velocities.
  auto t_nodes = std::make_shared<double>(0.0);
  if (c.motion.enabled) {
    const grid::MultiBlockGrid& g0 = part.grid;
    const app::MotionCase mo = c.motion;
    s.SetGridMotion([&g0, mo](double t, int b, std::vector<solver::Vec3>& nodes) {
      const auto& x0 = g0.block(b).nodes();
      for (std::size_t n = 0; n < nodes.size(); ++n) nodes[n] = mo.Position(t, x0[n]);
    });
    s.SetWallVelocityField([mo, t_nodes](int, const solver::Vec3& x) { return mo.Velocity(*t_nodes, x); });
  }
  solver::Primitive q0 = c.config.freestream;
  q0.u = c.initial_velocity_nd;
  s.Initialise([q0](int, const solver::Vec3&) { return q0; });
  if (c.coupling.enabled) {
#if HMB_WITH_COUPLING
    if (c.restart.read)
      throw common::InputError(c.path + ": [coupling]: a coupled run restarts when its client asks "
                            "(RestartRequest), not from --restart or [restart] read");
    if (rank == 0)
      std::printf("hmb: %s: %s, %lld cells, %d ranks: coupling server (seed Sec. 2.4 earth-fixed frame)\n",
                  c.path.c_str(), c.grid_description.c_str(), static_cast<long long>(s.global_cells()), size);
    return app::ServeCoupling(c, s, part.grid, part.distribution, comm);
#else
    throw common::InputError(c.path + ": [coupling]: this hmb was built without coupling_proto "
                          "(configure with -DSKDI_BUILD_COUPLING=ON)");
#endif
  }
  app::ProgramRestartState prog;
  if (c.restart.read) {
    prog = app::ReadRestartFile(*c.restart.read, c, s, part.grid, part.distribution, comm);
    *t_nodes = s.time();
  }
  if (rank == 0) {
    std::printf("hmb: %s: %s, %lld cells, %d blocks, %d ranks (%s)\n", c.path.c_str(),
                c.grid_description.c_str(), static_cast<long long>(s.global_cells()),
                part.grid.num_blocks(), size, part.report.ToString().c_str());
    std::printf("hmb: mode %s, Mach %g, Re %g%s\n", c.mode_name.c_str(), c.mach, c.reynolds,
                c.motion.enabled ? ", moving grid (earth-fixed frame)" : "");
    if (c.reference)
      std::printf("hmb: reference (%s, seed Table 2): L_ref %g m, V_ref %g m/s, rho_ref %g kg/m^3, "
                  "t_ref %g s, F_ref %g N\n",
                  c.reference_kind.c_str(), c.reference->length, c.reference->velocity,
                  c.reference->density, c.reference->time(), c.reference->force());
    if (c.restart.read)
      std::printf("hmb: continuing from %s at step %d, t_nd %.17g\n", c.restart.read->c_str(),
                  prog.step, s.time());
    std::fflush(stdout);
  }
  std::unique_ptr<app::ProbeCsv> probes;
  std::unique_ptr<app::LoadsCsv> loads;
  if (!c.probes.empty()) probes = std::make_unique<app::ProbeCsv>(c, part.grid, part.distribution, comm);
  if (!c.loads.empty()) loads = std::make_unique<app::LoadsCsv>(c, comm);
  int last_restart = -1;
  auto write_restart = [&](int step) {
    prog.step = step;
    const std::string p = app::WriteRestartFile(c, s, part.grid, part.distribution, comm, prog);
    last_restart = step;
    if (rank == 0) std::printf("hmb: restart file %s (step %d)\n", p.c_str(), step);
  };
  int step = prog.step;
  while (step < c.steps) {
    ++step;
    const auto t0 = std::chrono::steady_clock::now();
    solver::IterationReport r;
    if (c.mode == app::TimeMode::kSteady) {
      r = s.SteadyIteration();
    } else if (c.mode == app::TimeMode::kDual) {
      *t_nodes = s.time() + c.dt_nd;  // the time DualTimeStep moves the grid to
      r = s.DualTimeStep(c.dt_nd, c.inner_iterations, c.inner_tol);
    } else {
      s.ExplicitStep(std::min(c.dt_nd, s.CalcExplicitTimeStep(c.explicit_cfl)));
      s.CalcResidual();
      r.residual_l2 = s.ResidualNorm();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (step == 1) prog.residual_first = r.residual_l2;
    if (probes) probes->Record(step, s);
    if (loads) loads->Record(step, s);
    if (rank == 0) {
      const double r0 = prog.residual_first;
      std::printf("step %6d  t_nd %.6e  res %.4e  drop %.3e  inner %3d  linear %4d%s  %.3f s",
                  step, s.time(), r.residual_l2, r0 > 0 ? r.residual_l2 / r0 : 0.0,
                  r.inner_iterations, r.linear_iterations,
                  r.linear_converged || c.mode == app::TimeMode::kExplicit ? "" : "*", wall);
      if (loads)
        std::printf("  F_nd(%s) %.5e %.5e %.5e", c.loads[0].family.c_str(), loads->first_force_nd().x(),
                    loads->first_force_nd().y(), loads->first_force_nd().z());
      std::printf("\n");
      std::fflush(stdout);
    }
    if (c.vtk_every > 0 && step % c.vtk_every == 0)
      app::WriteFlowVtk(s, c, part.grid, part.distribution, comm, c.basename + "_" + std::to_string(step));
    if (c.restart.write && c.restart.write_every > 0 && step % c.restart.write_every == 0)
      write_restart(step);
    if (c.mode == app::TimeMode::kSteady && step > 1 &&
        r.residual_l2 < c.residual_drop * prog.residual_first) {
      if (rank == 0) std::printf("hmb: residual dropped by %g: converged\n", c.residual_drop);
      break;
    }
  }
  if (c.restart.write && last_restart != step) write_restart(step);
  app::WriteFlowVtk(s, c, part.grid, part.distribution, comm, c.basename);
  if (rank == 0) std::printf("hmb: done, step %d, output in %s\n", step, c.out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  MPI_Comm comm = MPI_COMM_WORLD;  // the program owns the world; the library gets it passed in
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int rc = 0;
  try {
    rc = Run(ParseCommandLine(argc, argv), comm, rank, size);
  } catch (const common::InputError& e) {
    if (rank == 0) std::fprintf(stderr, "hmb: error: %s\n", e.what());
    rc = 2;
  } catch (const std::exception& e) {
    if (rank == 0) std::fprintf(stderr, "hmb: error: %s\n", e.what());
    rc = 1;
  }
  MPI_Finalize();
  return rc;
}
