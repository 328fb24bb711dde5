// Method of Manufactured Solutions verification of the viscous compressible solver (Roache
// 2002; Salari & Knupp 2000; Roy et al. 2004, see manufactured_solution.h): smooth periodic
// flows made exact by a volume source (FlowSolver::SetSource) computed by automatic
// differentiation; observed orders of accuracy of density, velocity and temperature with the
// limiter off, on fixed grids (2D, 3D multi-block) and on moving, deforming grids (BDF2 dual
// time). Also: the source generator against exact Euler solutions and hand derivatives, and
// the solver's source time levels (RK3 stage times, BDF2 at t^{n+1}) on a uniform state.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "common/units.h"
#include "hmb/grid/generators.h"
#include "hmb/parallel/block_distribution.h"
#include "hmb/solver/flow_solver.h"
#include "manufactured_solution.h"
#include "solver_cases.h"

using namespace hmb;
using namespace hmb::solver;
using hmb::solver::testing::Deformation;
using hmb::solver::testing::PeriodicSquare;
using grid::BcType;
using test::mms::Field;
using test::mms::kPi;
using test::mms::ManufacturedSolution;
using test::mms::Wave;

namespace {

// L2 (volume-weighted RMS) errors of the cell values against the exact solution at the cell
// centroids (the difference between the cell average and the centroid value is O(h^2) too).
struct Errors {
  double rho{0.0}, u{0.0}, v{0.0}, w{0.0}, T{0.0};
};

Errors CalcErrors(FlowSolver& s, const grid::MultiBlockGrid& g, const ManufacturedSolution& ms,
                  double t) {
  Errors e;
  double vol = 0.0;
  for (int b = 0; b < g.num_blocks(); ++b) {
    const auto& m = s.metrics(b);
    for (int k = 0; k < m.num_cells[2]; ++k)
      for (int j = 0; j < m.num_cells[1]; ++j)
        for (int i = 0; i < m.num_cells[0]; ++i) {
          const auto c = m.CellIndex(i, j, k);
          const Primitive q = s.CellPrimitive(b, i, j, k);
          const Primitive x = ms.At(t, m.centre[c]);
          const double V = m.volume[c];
          const double Rg = ms.gas.gas_constant;
          e.rho += std::pow(q.rho - x.rho, 2) * V;
          e.u += std::pow(q.u[0] - x.u[0], 2) * V;
          e.v += std::pow(q.u[1] - x.u[1], 2) * V;
          e.w += std::pow(q.u[2] - x.u[2], 2) * V;
          e.T += std::pow(q.p / (q.rho * Rg) - x.p / (x.rho * Rg), 2) * V;
          vol += V;
        }
  }
  for (double* p : {&e.rho, &e.u, &e.v, &e.w, &e.T}) *p = std::sqrt(*p / vol);
  return e;
}

struct Orders {
  double rho, u, v, w, T;
};
Orders ObservedOrders(const Errors& coarse, const Errors& fine) {
  // A component without error (w in 2D) has no order: +inf (without a trapped 0/0).
  auto p = [](double a, double b) {
    return b > 0.0 ? std::log2(a / b) : std::numeric_limits<double>::infinity();
  };
  return {p(coarse.rho, fine.rho), p(coarse.u, fine.u), p(coarse.v, fine.v),
          p(coarse.w, fine.w), p(coarse.T, fine.T)};
}

// The order test of every case: density, u, the second velocity component that carries the
// solution's variation (v in 2D, w in 3D) and temperature, each at least p.
void CheckOrdersAtLeast(const Orders& o, double p, bool three_d) {
  CHECK(o.rho >= p);
  CHECK(o.u >= p);
  CHECK((three_d ? o.w : o.v) >= p);
  CHECK(o.T >= p);
}

std::string Describe(const std::vector<int>& n, const std::vector<Errors>& e) {
  std::ostringstream os;
  for (std::size_t q = 0; q < n.size(); ++q) {
    os << "n = " << n[q] << ": L2 rho " << e[q].rho << ", u " << e[q].u << ", v " << e[q].v
       << ", w " << e[q].w << ", T " << e[q].T << "\n";
    if (q > 0) {
      const Orders o = ObservedOrders(e[q - 1], e[q]);
      os << "  orders rho " << o.rho << ", u " << o.u << ", v " << o.v << ", w " << o.w
         << ", T " << o.T << "\n";
    }
  }
  return os.str();
}

// A manufactured flow on the unit square (2D: no z dependence, w = 0) or cube: a Mach ~0.5
// mean flow plus wavenumber-1 plane waves of 5-10 % amplitude with arbitrary phases, so that
// every term of the equations is active and no derivative vanishes at a grid line (Roy et al.
// 2004 recommend such "general" functions). Re = 1 / mu_ref = 25 at unit length: convective
// and viscous terms are of the same size on the grids used. omega > 0: waves travel in time.
ManufacturedSolution MakeSolution(bool three_d, double omega, bool sutherland) {
  ManufacturedSolution ms;
  ms.gas.mu_ref = 0.04;
  ms.gas.sutherland = sutherland;
  ms.viscous = true;
  const int kz = three_d ? 1 : 0;
  ms.rho = Field{1.0, {{0.10, 1, 0, 0, omega, 0.3}, {0.08, 0, 1, kz, 0.7 * omega, 1.1},
                       {0.05, 1, 1, 0, omega, 0.7}}};
  ms.u = Field{0.5, {{0.10, 0, 1, kz, omega, 0.2}, {0.06, 1, -1, 0, 0.5 * omega, 0.5}}};
  ms.v = Field{0.3, {{0.08, 1, 0, kz, omega, 0.9}, {0.05, 1, 1, 0, 1.3 * omega, 1.7}}};
  ms.w = three_d ? Field{0.2, {{0.07, 1, 0, 1, omega, 2.5}, {0.05, 0, 1, -1, omega, 0.1}}}
                 : Field{0.0, {}};
  ms.p = Field{1.0 / 1.4, {{0.06, 1, 0, kz, omega, 2.1}, {0.05, 0, 1, 0, 0.8 * omega, 0.4},
                           {0.03, 1, 1, kz, omega, 1.3}}};
  return ms;
}

SolverConfig MmsConfig(const ManufacturedSolution& ms, numerics::FluxScheme flux) {
  SolverConfig c;
  c.gas = ms.gas;
  c.viscous = true;
  c.flux = flux;
  c.muscl.limiter = false;       // order verification: limiter off (the issue)
  c.muscl.kappa = 1.0 / 3.0;
  c.freestream = {1.0, Vec3(0.5, 0.3, 0.0), 1.0 / 1.4};  // not used on periodic grids
  c.cfl = 20.0;
  c.cfl_max = 1e4;
  c.cfl_growth = 1.5;
  c.gmres.restart = 30;
  c.gmres.max_iterations = 60;
  c.gmres.rel_tol = 1e-3;
  return c;
}

SourceDensity SourceOf(const ManufacturedSolution& ms) {
  return [&ms](double t, const Vec3& x) { return ms.CalcSource(t, x); };
}

// Steady source on a periodic grid. The fluxes telescope, so sum_cells R = -sum_cells int S
// and a discrete steady state exists only if the cell integrals of S sum to zero (the
// compatibility condition of a periodic or pure-Neumann problem). The exact integral of S over
// the periodic domain is zero, the Gauss sum is not: aliasing of high harmonics (exponentially
// small on uniform cells, but ~1e-5 of |S| at 8 cells per wavelength) and O(h^4) quadrature
// errors on curvilinear cells. Without a correction the residual stalls there and the
// iterations drift along the conserved totals, so the mean of the integrals is removed: a
// change of the source by far less than the O(h^2) discretisation error being measured.
void SetCompatibleSource(FlowSolver& s, const grid::MultiBlockGrid& g,
                         const ManufacturedSolution& ms) {
  s.SetSource(SourceOf(ms));
  s.CalcResidual();
  numerics::Vec5 total = numerics::Vec5::Zero();
  double volume = 0.0;
  for (int b = 0; b < g.num_blocks(); ++b) {
    const auto& S = s.source_integrals().block(b);
    const auto& m = s.metrics(b);
    for (int k = 0; k < m.num_cells[2]; ++k)
      for (int j = 0; j < m.num_cells[1]; ++j)
        for (int i = 0; i < m.num_cells[0]; ++i)
          for (int v = 0; v < 5; ++v) total[v] += S(i, j, k, v);
    for (double V : m.volume) volume += V;
  }
  const numerics::Vec5 mean = total / volume;
  INFO("mean source removed " << mean.transpose());
  CHECK(mean.norm() < 1e-3);  // a small correction, not a different problem
  s.SetSource([&ms, mean](double t, const Vec3& x) { numerics::Vec5 v = ms.CalcSource(t, x) - mean; return v; });
}

// Steady iterations until the residual has dropped by `drop`; returns the final drop.
double ConvergeSteady(FlowSolver& s, int max_iterations, double drop) {
  double r0 = 0.0, r = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    r = s.SteadyIteration().residual_l2;
    if (it == 0) r0 = r;
    if (r <= drop * r0) break;
  }
  return r / r0;
}



}  // namespace

TEST_CASE("MMS source generator: zero for exact solutions, equal to hand derivatives",
          "[hmb][solver][mms]") {
  SECTION("uniform flow, viscous: S = 0") {
    ManufacturedSolution ms;
    ms.gas.mu_ref = 0.1;
    ms.rho = Field{1.2, {}};
    ms.u = Field{0.4, {}};
    ms.v = Field{-0.2, {}};
    ms.w = Field{0.1, {}};
    ms.p = Field{0.9, {}};
    CHECK(ms.CalcSource(0.3, Vec3(0.1, 0.2, 0.3)).norm() < 1e-14);
  }
  SECTION("entropy wave (exact Euler solution): inviscid S = 0, viscous S != 0") {
    // rho = 1 + 0.2 sin(2 pi (x + y - (u + v) t)), u = (1, 0.5, 0), p uniform.
    ManufacturedSolution ms;
    ms.viscous = false;
    ms.rho = Field{1.0, {{0.2, 1, 1, 0, 2 * common::kPi * 1.5, 0.0}}};
    ms.u = Field{1.0, {}};
    ms.v = Field{0.5, {}};
    ms.w = Field{0.0, {}};
    ms.p = Field{1.0 / 1.4, {}};
    for (const Vec3& x : {Vec3(0.1, 0.2, 0.0), Vec3(0.77, 0.31, 0.5)}) {
      const numerics::Vec5 s = ms.CalcSource(0.37, x);
      INFO("S = " << s.transpose());
      CHECK(s.norm() < 1e-12);
    }
    // With viscosity the temperature varies (p uniform, rho not): heat conduction remains.
    ms.viscous = true;
    ms.gas.mu_ref = 0.1;
    CHECK(std::abs(ms.CalcSource(0.37, Vec3(0.1, 0.2, 0.0))[4]) > 1e-3);
  }
  SECTION("shear layer u = U sin(2 pi y): viscous momentum and work terms by hand") {
    // rho = 1, p uniform, constant mu: S_mx = -mu u'' = mu (2 pi)^2 U sin(2 pi y),
    // S_E = -d/dy(u tau_xy) = -mu (u'^2 + u u'') = -mu (2 pi)^2 U^2 cos(4 pi y).
    ManufacturedSolution ms;
    ms.gas.mu_ref = 0.05;
    ms.gas.sutherland = false;
    const double U = 0.3;
    ms.rho = Field{1.0, {}};
    ms.u = Field{0.0, {{U, 0, 1, 0, 0.0, 0.0}}};
    ms.v = Field{0.0, {}};
    ms.w = Field{0.0, {}};
    ms.p = Field{1.0 / 1.4, {}};
    const double y = 0.137, mu = 0.05, k2 = 4 * common::kPi * common::kPi;
    const numerics::Vec5 s = ms.CalcSource(0.0, Vec3(0.4, y, 0.2));
    const numerics::Vec5 hand(0.0, mu * k2 * U * std::sin(2 * common::kPi * y), 0.0, 0.0,
                              -mu * k2 * U * U * std::cos(4 * common::kPi * y));
    INFO("AD " << s.transpose() << ", hand " << hand.transpose());
    CHECK((s - hand).norm() < 1e-12);
  }
  SECTION("fluid at rest, p = p0 + a sin(2 pi x): pressure gradient and heat conduction") {
    // rho = 1, u = 0: T = p / R, S_mx = p' = 2 pi a cos(2 pi x),
    // S_E = -d/dx(k T') = k a (2 pi)^2 sin(2 pi x) / R, k = mu cp / Pr.
    ManufacturedSolution ms;
    ms.gas.mu_ref = 0.05;
    ms.gas.sutherland = false;
    const double a = 0.07, p0 = 1.0 / 1.4;
    ms.rho = Field{1.0, {}};
    ms.u = Field{0.0, {}};
    ms.v = Field{0.0, {}};
    ms.w = Field{0.0, {}};
    ms.p = Field{p0, {{a, 1, 0, 0, 0.0, 0.0}}};
    const double x = 0.61;
    const double k = ms.gas.Conductivity(ms.gas.mu_ref);
    const numerics::Vec5 s = ms.CalcSource(0.0, Vec3(x, 0.3, 0.9));
    const numerics::Vec5 hand(0.0, 2 * common::kPi * a * std::cos(2 * common::kPi * x), 0.0, 0.0,
                              k * a * 4 * common::kPi * common::kPi * std::sin(2 * common::kPi * x) / ms.gas.gas_constant);
    INFO("AD " << s.transpose() << ", hand " << hand.transpose());
    CHECK((s - hand).norm() < 1e-12);
  }
  SECTION("Sutherland law of the generator equals GasModel::Viscosity") {
    ManufacturedSolution ms;
    ms.gas.mu_ref = 0.01;
    for (double T : {0.7, 1.0, 1.6}) CHECK(ms.Viscosity(T) == Approx(ms.gas.Viscosity(T)).epsilon(1e-14));
  }
}

TEST_CASE("Volume source: Gauss cell integrals on a curvilinear grid, R = fluxes - integral",
          "[hmb][solver][mms]") {
  // Uniform flow on a perturbed 2x2x2-block box: the fluxes cancel, so R = -int S. The 2x2x2
  // Gauss rule is exact for S linear in x on trilinear cells (x det J has degree <= 3 per
  // reference coordinate), so the integrals sum to the exact ones over the unit cube.
  grid::BoxConfig c;
  c.num_cells = {6, 6, 6};
  c.bc = {BcType::kFarField, ""};
  const auto g = grid::MakeMultiBlockBox(c, {2, 2, 2}, 0.3, true);
  SolverConfig cfg;
  cfg.freestream = {1.0, Vec3(0.3, 0.1, -0.2), 1.0 / 1.4};
  FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(g.num_blocks()), MPI_COMM_SELF, cfg);
  s.Initialise();
  s.SetSource([](double, const Vec3& x) {
    numerics::Vec5 v;
    v << 1.0, x[0], x[1], x[2], 2.0 * x[0] - x[1] + 3.0 * x[2];
    return v;
  });
  s.CalcResidual();
  numerics::Vec5 total = numerics::Vec5::Zero();
  double max_mismatch = 0.0;
  for (int b = 0; b < g.num_blocks(); ++b) {
    const auto& S = s.source_integrals().block(b);
    const auto& R = s.residual().block(b);
    const auto& m = s.metrics(b);
    for (int k = 0; k < m.num_cells[2]; ++k)
      for (int j = 0; j < m.num_cells[1]; ++j)
        for (int i = 0; i < m.num_cells[0]; ++i)
          for (int v = 0; v < 5; ++v) {
            total[v] += S(i, j, k, v);
            max_mismatch = std::max(max_mismatch, std::abs(R(i, j, k, v) + S(i, j, k, v)));
          }
  }
  numerics::Vec5 exact;
  exact << 1.0, 0.5, 0.5, 0.5, 2.0;
  INFO("sum of cell integrals " << total.transpose());
  CHECK((total - exact).norm() < 1e-13);
  CHECK(max_mismatch < 1e-13);
  // Removing the source restores the plain residual.
  s.SetSource(nullptr);
  s.CalcResidual();
  CHECK(s.ResidualNorm() < 1e-13);
}

TEST_CASE("Volume source time levels: RK3 stage times (order 3), BDF2 at t^{n+1} (order 2)",
          "[hmb][solver][mms]") {
  // Fluid at rest with a uniform mass source A cos(t): the state stays uniform (the fluxes
  // cancel), rho(t) = 1 + A sin(t), p constant. A source evaluated at t^n instead of the stage
  // times or t^{n+1} would make either scheme first order.
  const double A = 0.5, t_end = 1.0;
  const auto g = PeriodicSquare(4);
  SolverConfig cfg;
  cfg.freestream = {1.0, Vec3::Zero(), 1.0 / 1.4};
  auto source = [A](double t, const Vec3&) {
    numerics::Vec5 v = numerics::Vec5::Zero();
    v[0] = A * std::cos(t);
    return v;
  };
  auto error = [&](bool explicit_rk, int steps) {
    FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF, cfg);
    s.Initialise();
    s.SetSource(source);
    const double dt = t_end / steps;
    for (int q = 0; q < steps; ++q) {
      if (explicit_rk)
        s.ExplicitStep(dt);
      else
        s.DualTimeStep(dt, 20, 1e-13);
    }
    return std::abs(s.CellPrimitive(0, 1, 2, 0).rho - (1.0 + A * std::sin(t_end)));
  };
  const double rk1 = error(true, 10), rk2 = error(true, 20);
  const double bdf1 = error(false, 10), bdf2 = error(false, 20);
  INFO("RK3 errors " << rk1 << " " << rk2 << ", BDF2 errors " << bdf1 << " " << bdf2);
  CHECK(std::log2(rk1 / rk2) >= 2.8);
  CHECK(std::log2(bdf1 / bdf2) >= 1.8);
}

namespace {
// The steady manufactured solution on grid g: converged (residual drop < 1e-8), its errors.
Errors SolveSteady(const ManufacturedSolution& ms, const grid::MultiBlockGrid& g, numerics::FluxScheme flux) {
  FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(g.num_blocks()), MPI_COMM_SELF, MmsConfig(ms, flux));
  s.Initialise([&](int, const Vec3& x) { return ms.At(0.0, x); });
  SetCompatibleSource(s, g, ms);
  const double drop = ConvergeSteady(s, 300, 1e-8);
  INFO("n = " << g.block(0).num_cells()[0] << " (block 0): residual drop " << drop);
  REQUIRE(drop < 1e-8);
  return CalcErrors(s, g, ms, 0.0);
}
}  // namespace

TEST_CASE("MMS 2D steady Navier-Stokes on a fixed periodic grid: order >= 1.9 (Osher, Roe)",
          "[hmb][solver][mms][order]") {
  const ManufacturedSolution ms = MakeSolution(false, 0.0, false);
  for (const auto flux : {numerics::FluxScheme::kOsher, numerics::FluxScheme::kRoe}) {
    const std::vector<int> ns{12, 24, 48};
    std::vector<Errors> err;
    for (int n : ns) {
      err.push_back(SolveSteady(ms, PeriodicSquare(n), flux));
    }
    const Orders o = ObservedOrders(err[1], err[2]);
    INFO((flux == numerics::FluxScheme::kOsher ? "Osher\n" : "Roe\n") << Describe(ns, err));
    CheckOrdersAtLeast(o, 1.9, /*three_d=*/false);
  }
}

TEST_CASE("MMS 3D steady Navier-Stokes, Sutherland, 2x2x2 rotated blocks: order >= 1.9 (Roe)",
          "[hmb][solver][mms][order]") {
  // Uniform node spacing: on a periodic domain a steady state exists only if the discrete
  // source integrals sum to zero (the fluxes telescope); the composite Gauss rule sums the
  // periodic waves to zero on uniform cells. The block interfaces with non-trivial index
  // transforms are exercised by the viscous gradients and the MUSCL stencils across them.
  const ManufacturedSolution ms = MakeSolution(true, 0.0, true);
  const std::vector<int> ns{8, 16};
  std::vector<Errors> err;
  for (int n : ns) {
    grid::BoxConfig c;
    c.num_cells = {n, n, n};
    c.periodic = {true, true, true};
    err.push_back(SolveSteady(ms, grid::MakeMultiBlockBox(c, {2, 2, 2}, 0.2, true), numerics::FluxScheme::kRoe));
  }
  const Orders o = ObservedOrders(err[0], err[1]);
  INFO(Describe(ns, err));
  CheckOrdersAtLeast(o, 1.9, /*three_d=*/true);
}

namespace {
// Unsteady MMS on the periodic unit square/cube deforming with Deformation(); BDF2 dual time
// with dt proportional to h (t_end / dt = n / 2); returns the errors at t_end.
Errors RunMovingGrid(const ManufacturedSolution& ms, const grid::MultiBlockGrid& g, int n,
                     bool three_d, numerics::FluxScheme flux) {
  SolverConfig cfg = MmsConfig(ms, flux);
  cfg.cfl = 50.0;
  FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(g.num_blocks()), MPI_COMM_SELF, cfg);
  s.SetGridMotion(Deformation(g, 0.04, three_d));
  s.SetSource(SourceOf(ms));
  s.Initialise([&](int, const Vec3& x) { return ms.At(0.0, x); });  // centroids at t = 0
  const double t_end = 0.25;
  const int steps = n / 2;
  for (int q = 0; q < steps; ++q) {
    const IterationReport r = s.DualTimeStep(t_end / steps, 60, 1e-8);
    INFO("step " << q << ": inner drop " << r.inner_drop);
    REQUIRE(r.inner_drop < 1e-7);
  }
  return CalcErrors(s, g, ms, t_end);
}
}  // namespace

TEST_CASE("MMS unsteady Navier-Stokes on a moving, deforming 2D grid (BDF2): order >= 1.9",
          "[hmb][solver][mms][order][ale]") {
  const ManufacturedSolution ms = MakeSolution(false, 2 * common::kPi, false);
  const std::vector<int> ns{8, 16, 32};
  std::vector<Errors> err;
  for (int n : ns) err.push_back(RunMovingGrid(ms, PeriodicSquare(n), n, false, numerics::FluxScheme::kOsher));
  const Orders o = ObservedOrders(err[1], err[2]);
  INFO(Describe(ns, err));
  CheckOrdersAtLeast(o, 1.9, /*three_d=*/false);
}

TEST_CASE("MMS unsteady Navier-Stokes on a moving, deforming 3D grid (BDF2, Roe, Sutherland)",
          "[hmb][solver][mms][order][ale]") {
  const ManufacturedSolution ms = MakeSolution(true, 2 * common::kPi, true);
  const std::vector<int> ns{8, 16};
  std::vector<Errors> err;
  for (int n : ns) {
    grid::BoxConfig c;
    c.num_cells = {n, n, n};
    c.periodic = {true, true, true};
    err.push_back(RunMovingGrid(ms, grid::MakeBox(c), n, true, numerics::FluxScheme::kRoe));
  }
  const Orders o = ObservedOrders(err[0], err[1]);
  INFO(Describe(ns, err));
  CheckOrdersAtLeast(o, 1.9, /*three_d=*/true);
}

TEST_CASE("MMS negative control: a 10 % error in the solver's viscosity or conductivity is "
          "detected (order < 1.9)", "[hmb][solver][mms][order]") {
  // Failure injection kept as a test: the solver runs with mu_ref (or Pr) off by 10 % from
  // the gas model that made the source, as if its viscous flux were scaled wrongly. The error
  // then tends to the (O(1)) difference of the two continuous solutions and the order test of
  // the 2D case fails.
  const ManufacturedSolution ms = MakeSolution(false, 0.0, false);
  for (int which : {0, 1}) {
    const std::vector<int> ns{16, 32};
    std::vector<Errors> err;
    for (int n : ns) {
      const auto g = PeriodicSquare(n);
      SolverConfig cfg = MmsConfig(ms, numerics::FluxScheme::kOsher);
      if (which == 0) cfg.gas.mu_ref *= 1.1;
      else cfg.gas.prandtl *= 1.1;
      FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF, cfg);
      s.Initialise([&](int, const Vec3& x) { return ms.At(0.0, x); });
      SetCompatibleSource(s, g, ms);
      REQUIRE(ConvergeSteady(s, 300, 1e-8) < 1e-8);
      err.push_back(CalcErrors(s, g, ms, 0.0));
    }
    const Orders o = ObservedOrders(err[0], err[1]);
    INFO((which == 0 ? "mu_ref x 1.1\n" : "Pr x 1.1\n") << Describe(ns, err));
    CHECK(std::min({o.rho, o.u, o.v, o.T}) < 1.0);
  }
}

TEST_CASE("Viscous residual is conservative on a deformed periodic grid with symmetry planes",
          "[hmb][solver][mms]") {
  // The fluxes telescope, so the residuals sum to the boundary fluxes only: zero on a
  // periodic square whose k faces are symmetry planes (w = 0, no z dependence). Regression
  // test: ghost centres at the symmetry planes were the point reflection of the interior
  // centroid through the face centre; on trapezoidal cells that tilted the centre line and
  // produced spurious normal viscous and heat fluxes (sum of R ~ 1e-4 here, an O(1) error).
  const ManufacturedSolution ms = MakeSolution(false, 0.0, false);
  const int n = 16;
  const auto g = PeriodicSquare(n);
  FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF,
               MmsConfig(ms, numerics::FluxScheme::kOsher));
  const GridMotion deform = Deformation(g, 0.04, false);
  s.SetGridMotion([deform](double, int b, std::vector<Vec3>& nodes) { deform(0.25, b, nodes); });
  s.Initialise([&](int, const Vec3& x) { return ms.At(0.0, x); });
  s.CalcResidual();
  numerics::Vec5 total = numerics::Vec5::Zero();
  const auto& R = s.residual().block(0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (int v = 0; v < 5; ++v) total[v] += R(i, j, 0, v);
  INFO("sum of residuals " << total.transpose());
  CHECK(total.norm() < 1e-14);
}
