// Verification of the hmb flow solver (serial cases, MPI_COMM_SELF): Sod shock tube against
// the exact solution, observed order of accuracy on fixed and moving/deforming grids,
// freestream preservation (GCL) on a moving deforming grid. (The lid-driven cavity against
// Ghia, Ghia & Shin (1982) is in cavity_test.cc.)
#include <catch2/catch.hpp>
#include <cmath>

#include "common/units.h"
#include "hmb/grid/generators.h"
#include "hmb/numerics/exact_riemann.h"
#include "hmb/parallel/block_distribution.h"
#include "hmb/solver/flow_solver.h"
#include "solver_cases.h"

using namespace hmb;
using namespace hmb::solver;
using hmb::solver::testing::Deformation;
using hmb::solver::testing::PeriodicSquare;
using grid::BcType;
using grid::Face;

namespace {
using common::kPi;

grid::MultiBlockGrid SodGrid(int n) {
  grid::BoxConfig c;
  c.hi = Eigen::Vector3d(1.0, 1.0 / n, 1.0 / n);
  c.num_cells = {n, 1, 1};
  c.bc = {BcType::kSymmetry, ""};
  auto g = grid::MakeBox(c);
  g.mutable_block(0).SetFaceBc(Face::kIMin, {BcType::kExtrapolate, ""});
  g.mutable_block(0).SetFaceBc(Face::kIMax, {BcType::kExtrapolate, ""});
  return g;
}


// Entropy wave: exact Euler solution rho = 1 + 0.2 sin(2 pi (x + y - (u + v) t)), uniform
// velocity (1, 0.5, 0) and pressure.
const Vec3 kWaveVelocity(1.0, 0.5, 0.0);
Primitive EntropyWave(const Vec3& x, double t) {
  const double ph = 2 * common::kPi * (x[0] + x[1] - (kWaveVelocity[0] + kWaveVelocity[1]) * t);
  return {1.0 + 0.2 * std::sin(ph), kWaveVelocity, 1.0 / 1.4};
}

double DensityErrorL1(FlowSolver& s, int block, double t) {
  const auto& m = s.metrics(block);
  double err = 0.0, vol = 0.0;
  for (int k = 0; k < m.num_cells[2]; ++k)
    for (int j = 0; j < m.num_cells[1]; ++j)
      for (int i = 0; i < m.num_cells[0]; ++i) {
        const auto c = m.CellIndex(i, j, k);
        err += std::abs(s.CellPrimitive(block, i, j, k).rho - EntropyWave(m.centre[c], t).rho) *
               m.volume[c];
        vol += m.volume[c];
      }
  return err / vol;
}

SolverConfig EulerConfig() {
  SolverConfig c;
  c.freestream = {1.0, kWaveVelocity, 1.0 / 1.4};
  c.muscl.limiter = false;
  c.muscl.kappa = 1.0 / 3.0;
  return c;
}

}  // namespace

TEST_CASE("Sod shock tube: Osher + MUSCL + Van Albada vs exact solution", "[hmb][solver]") {
  const int n = 200;
  const auto g = SodGrid(n);
  SolverConfig cfg;
  cfg.muscl.limiter = true;
  FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF, cfg);
  s.Initialise([](int, const Vec3& x) {
    return x[0] < 0.5 ? Primitive{1.0, Vec3::Zero(), 1.0} : Primitive{0.125, Vec3::Zero(), 0.1};
  });
  const double t_end = 0.2;
  while (s.time() < t_end - 1e-12) s.ExplicitStep(std::min(s.CalcExplicitTimeStep(0.6), t_end - s.time()));
  numerics::ExactRiemannSolver exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1});
  const auto& m = s.metrics(0);
  double l1 = 0.0, x_shock = 0.0;
  const double rho_post = exact.Sample(exact.RightShockSpeed() - 1e-9).rho;  // 0.26557
  const double rho_mid = 0.5 * (rho_post + 0.125);
  for (int i = 0; i < n; ++i) {
    const double x = m.centre[m.CellIndex(i, 0, 0)][0];
    const double rho = s.CellPrimitive(0, i, 0, 0).rho;
    l1 += std::abs(rho - exact.Sample((x - 0.5) / t_end).rho) / n;
    if (i + 1 < n) {
      const double rn = s.CellPrimitive(0, i + 1, 0, 0).rho;
      if (x > 0.75 && rho >= rho_mid && rn < rho_mid)
        x_shock = x + (rho - rho_mid) / (rho - rn) / n;
    }
  }
  const double x_shock_exact = 0.5 + exact.RightShockSpeed() * t_end;  // 0.8504
  INFO("L1(rho) = " << l1 << ", shock at " << x_shock << " (exact " << x_shock_exact << ")");
  // Second-order MUSCL on 200 cells: L1 ~ 4e-3 (first order would be ~ 1e-2).
  CHECK(l1 < 6e-3);
  CHECK(std::abs(x_shock - x_shock_exact) < 1.0 / n);
}

TEST_CASE("Observed order >= 1.9 on a fixed grid (entropy wave, limiter off, RK3)",
          "[hmb][solver][order]") {
  std::vector<double> err;
  for (int n : {16, 32, 64}) {
    const auto g = PeriodicSquare(n);
    FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF, EulerConfig());
    s.Initialise([](int, const Vec3& x) { return EntropyWave(x, 0.0); });
    const double t_end = 0.25;
    const double dt = t_end / std::ceil(t_end / s.CalcExplicitTimeStep(0.5));
    while (s.time() < t_end - 1e-12) s.ExplicitStep(dt);
    err.push_back(DensityErrorL1(s, 0, t_end));
  }
  const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
  INFO("L1 errors " << err[0] << " " << err[1] << " " << err[2] << ", orders " << p1 << " " << p2);
  CHECK(p2 >= 1.9);
  CHECK(p1 >= 1.8);  // coarsest pair slightly pre-asymptotic
}

TEST_CASE("Freestream is preserved to round-off on a moving, deforming 3D grid (GCL)",
          "[hmb][solver][ale]") {
  grid::BoxConfig c;
  c.num_cells = {6, 6, 6};
  c.bc = {BcType::kFarField, ""};
  const auto g = grid::MakeBox(c);
  SolverConfig cfg;
  cfg.freestream = {1.0, Vec3(0.5, -0.3, 0.2), 1.0 / 1.4};
  cfg.viscous = true;
  cfg.gas.mu_ref = 1e-2;
  FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF, cfg);
  s.SetGridMotion(Deformation(g, 0.08, true));
  s.Initialise();
  const numerics::Vec5 w_inf = numerics::ToConserved(cfg.freestream, 1.4);
  for (int step = 0; step < 4; ++step) s.DualTimeStep(0.05, 3, 1e-12);
  double dev = 0.0;
  const auto& W = s.state().block(0);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i)
        for (int v = 0; v < 5; ++v) dev = std::max(dev, std::abs(W(i, j, k, v) - w_inf[v]));
  INFO("max |W - W_inf| = " << dev);
  CHECK(dev < 1e-12);
  // The grid really moved: cell volumes differ from the undeformed ones.
  double dv = 0.0;
  for (double v : s.metrics(0).volume) dv = std::max(dv, std::abs(v - 1.0 / 216.0));
  CHECK(dv > 1e-4);
}

TEST_CASE("Observed order >= 1.9 on a moving, deforming grid (BDF2 dual time, GMRES+BILU)",
          "[hmb][solver][order][ale]") {
  std::vector<double> err;
  for (int n : {16, 32}) {
    const auto g = PeriodicSquare(n);
    SolverConfig cfg = EulerConfig();
    cfg.cfl = 50.0;
    cfg.cfl_max = 1e4;
    cfg.cfl_growth = 2.0;
    cfg.gmres.rel_tol = 1e-3;
    FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF, cfg);
    s.SetGridMotion(Deformation(g, 0.04, false));
    s.Initialise([](int, const Vec3& x) { return EntropyWave(x, 0.0); });
    const double t_end = 0.25;
    const int steps = n / 2;
    for (int k = 0; k < steps; ++k) s.DualTimeStep(t_end / steps, 40, 1e-9);
    err.push_back(DensityErrorL1(s, 0, t_end));
  }
  const double p = std::log2(err[0] / err[1]);
  INFO("L1 errors " << err[0] << " " << err[1] << ", order " << p);
  CHECK(p >= 1.9);
}

TEST_CASE("Observed order on a curvilinear 4-block grid with rotated block index spaces, and in 3D",
          "[hmb][solver][order]") {
  SECTION("2D, 2x2 blocks, perturbed nodes, non-trivial connection transforms") {
    std::vector<double> err;
    for (int n : {16, 32}) {
      grid::BoxConfig c;
      c.hi = Eigen::Vector3d(1.0, 1.0, 1.0 / n);
      c.num_cells = {n, n, 1};
      c.bc = {BcType::kSymmetry, ""};
      c.periodic = {true, true, false};
      const auto g = grid::MakeMultiBlockBox(c, {2, 2, 1}, 0.2, true);
      FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(g.num_blocks()), MPI_COMM_SELF,
                   EulerConfig());
      s.Initialise([](int, const Vec3& x) { return EntropyWave(x, 0.0); });
      const double t_end = 0.25;
      const double dt = t_end / std::ceil(t_end / s.CalcExplicitTimeStep(0.5));
      while (s.time() < t_end - 1e-12) s.ExplicitStep(dt);
      double e = 0.0;
      for (int b = 0; b < g.num_blocks(); ++b) e += DensityErrorL1(s, b, t_end) / g.num_blocks();
      err.push_back(e);
    }
    const double p = std::log2(err[0] / err[1]);
    INFO("L1 errors " << err[0] << " " << err[1] << ", order " << p);
    CHECK(p >= 1.9);
  }
  SECTION("3D periodic box") {
    std::vector<double> err;
    for (int n : {12, 24}) {
      grid::BoxConfig c;
      c.num_cells = {n, n, n};
      c.periodic = {true, true, true};
      const auto g = grid::MakeBox(c);
      FlowSolver s(g, parallel::BlockDistribution::AllOnRankZero(1), MPI_COMM_SELF, EulerConfig());
      auto wave = [](const Vec3& x, double t) {
        const double ph = 2 * common::kPi * (x[0] + x[1] + x[2] - (kWaveVelocity[0] + kWaveVelocity[1]) * t);
        return Primitive{1.0 + 0.2 * std::sin(ph), kWaveVelocity, 1.0 / 1.4};
      };
      s.Initialise([&](int, const Vec3& x) { return wave(x, 0.0); });
      const double t_end = 0.1;
      const double dt = t_end / std::ceil(t_end / s.CalcExplicitTimeStep(0.5));
      while (s.time() < t_end - 1e-12) s.ExplicitStep(dt);
      const auto& m = s.metrics(0);
      double e = 0.0;
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) {
            const auto ci = m.CellIndex(i, j, k);
            e += std::abs(s.CellPrimitive(0, i, j, k).rho - wave(m.centre[ci], t_end).rho) * m.volume[ci];
          }
      err.push_back(e);
    }
    const double p = std::log2(err[0] / err[1]);
    INFO("L1 errors " << err[0] << " " << err[1] << ", order " << p);
    CHECK(p >= 1.9);
  }
}
