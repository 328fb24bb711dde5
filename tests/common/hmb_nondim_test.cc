// Round trips of every HMB conversion (common/hmb_nondim.h) and the Table 2 identities.
#include "common/hmb_nondim.h"

#include <random>

#include <catch2/catch.hpp>

#include "hfm/core/frames.h"
#include "common/units.h"

namespace {

// Sea King-like main rotor: R = 9.45 m, Omega = 21 rad/s, chord 0.4635 m.
constexpr double kRadius = 9.45, kOmega = 21.0, kChord = 0.4635, kRho = 1.225;
// Round trips: a few ulps of the largest magnitude involved.
constexpr double kTol = 1e-15;

double RelErr(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

}  // namespace

TEST_CASE("Table 2, earth-fixed column", "[hmb_nondim]") {
  const auto ref = common::MakeHmbEarthFixedReference(kRadius, kOmega, kRho);
  const double N = 360.0;  // 1 degree per step
  CHECK(ref.length == 1.0);
  CHECK(common::CalcHmbTipSpeed(ref) == Approx(1.0).epsilon(1e-15));
  CHECK(common::CalcHmbRotationalSpeed(ref) == Approx(1.0 / kRadius).epsilon(1e-15));
  CHECK(common::CalcHmbTimeStep(ref, N) == Approx(2 * common::kPi * kRadius / N).epsilon(1e-15));
  // The non-dimensional time step is the SI HFM time step divided by t_ref.
  const double dt_si = common::CalcHfmTimeStep(kRadius, kOmega * kRadius, N);
  CHECK(dt_si == Approx(2 * common::kPi / (N * kOmega)).epsilon(1e-15));
  CHECK(ref.NondimTime(dt_si) == Approx(common::CalcHmbTimeStep(ref, N)).epsilon(1e-14));
  // Azimuth step omega dt, identical in both systems.
  CHECK(common::CalcHmbRotationalSpeed(ref) * common::CalcHmbTimeStep(ref, N) ==
        Approx(common::CalcAzimuthStep(N)).epsilon(1e-14));
  CHECK(kOmega * dt_si == Approx(common::CalcAzimuthStep(N)).epsilon(1e-14));
  CHECK(common::CalcAzimuthStep(N) == Approx(common::DegToRad(1.0)).epsilon(1e-15));
}

TEST_CASE("Table 2, wind-tunnel column", "[hmb_nondim]") {
  const double U = 40.0;
  const auto ref = common::MakeHmbWindTunnelReference(kRadius, kOmega, kChord, U, kRho);
  const double mu = U / (kOmega * kRadius);
  const double R_nd = kRadius / kChord;
  const double N = 720.0;
  CHECK(common::CalcHmbAdvanceRatio(ref) == Approx(mu).epsilon(1e-15));
  CHECK(common::CalcHmbTipSpeed(ref) == Approx(1.0 / mu).epsilon(1e-15));
  CHECK(common::CalcHmbRotationalSpeed(ref) == Approx(1.0 / (mu * R_nd)).epsilon(1e-14));
  CHECK(common::CalcHmbTimeStep(ref, N) == Approx(2 * common::kPi * mu * R_nd / N).epsilon(1e-14));
  CHECK(common::CalcHmbRotationalSpeed(ref) * common::CalcHmbTimeStep(ref, N) ==
        Approx(common::CalcAzimuthStep(N)).epsilon(1e-14));
  CHECK(ref.NondimTime(common::CalcHfmTimeStep(kRadius, kOmega * kRadius, N)) ==
        Approx(common::CalcHmbTimeStep(ref, N)).epsilon(1e-14));
}

TEST_CASE("non-dimensional <-> SI round trips to machine precision", "[hmb_nondim]") {
  std::mt19937 rng(20240);
  std::uniform_real_distribution<double> d(-1e4, 1e4);
  for (const auto& ref : {common::MakeHmbEarthFixedReference(kRadius, kOmega, kRho),
                          common::MakeHmbWindTunnelReference(kRadius, kOmega, kChord, 35.0, kRho)}) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d x(d(rng), d(rng), d(rng));
      CHECK(RelErr(ref.SiLength(ref.NondimLength(x)), x) < kTol);
      CHECK(RelErr(ref.SiVelocity(ref.NondimVelocity(x)), x) < kTol);
      CHECK(RelErr(ref.SiAngularRate(ref.NondimAngularRate(x)), x) < kTol);
      CHECK(RelErr(ref.SiForce(ref.NondimForce(x)), x) < kTol);
      CHECK(RelErr(ref.SiMoment(ref.NondimMoment(x)), x) < kTol);
      CHECK(RelErr(ref.NondimForce(ref.SiForce(x)), x) < kTol);
      const double t = std::abs(d(rng));
      CHECK(ref.SiTime(ref.NondimTime(t)) == Approx(t).epsilon(kTol));
      CHECK(ref.SiPressure(ref.NondimPressure(t)) == Approx(t).epsilon(kTol));
    }
    // Consistency of the derived references: F = p L^2, w = 1/t, M = F L.
    CHECK(ref.force() == Approx(ref.pressure() * ref.length * ref.length).epsilon(1e-15));
    CHECK(ref.angular_rate() * ref.time() == Approx(1.0).epsilon(1e-15));
    CHECK(ref.moment() == Approx(ref.force() * ref.length).epsilon(1e-15));
  }
}

TEST_CASE("body <-> earth <-> grid frame round trips to machine precision", "[hmb_nondim]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-3.0, 3.0), pitch(-1.5, 1.5), pos(-500.0, 500.0);
  common::HmbGridFrame grid = common::MakeHmbGridFrameZUp({12.0, -3.0, 4.0});
  grid.Validate();
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R_EB = hfm::CalcRotationEB(ang(rng), pitch(rng), ang(rng));
    const Eigen::Vector3d p_EB_E(pos(rng), pos(rng), pos(rng));
    const Eigen::Vector3d v(pos(rng), pos(rng), pos(rng));
    CHECK(RelErr(grid.VectorGToB(R_EB, grid.VectorBToG(R_EB, v)), v) < kTol * 10);
    CHECK(RelErr(grid.VectorGToE(grid.VectorEToG(v)), v) < kTol * 10);
    CHECK(RelErr(grid.PointGToE(grid.PointEToG(v)), v) < kTol * 10);
    CHECK(RelErr(grid.PointGToB(p_EB_E, R_EB, grid.PointBToG(p_EB_E, R_EB, v)), v) < 1e-14);
    // Rotations preserve length.
    CHECK(grid.VectorBToG(R_EB, v).norm() == Approx(v.norm()).epsilon(1e-15));
  }
  // Z-up grid: NED "down" is grid "-z", north is grid +x, east is grid -y.
  CHECK(RelErr(grid.VectorEToG({0, 0, 1}), {0, 0, -1}) < kTol);
  CHECK(RelErr(grid.VectorEToG({0, 1, 0}), {0, -1, 0}) < kTol);
  CHECK(RelErr(grid.PointEToG({12.0, -3.0, 4.0}), Eigen::Vector3d::Zero()) < kTol);
}

TEST_CASE("moment shift is consistent with point forces in any frame", "[hmb_nondim]") {
  // Two point forces; the moment about q computed directly equals common::ShiftMoment from p, also
  // after transforming everything to the grid frame and non-dimensionalising.
  const Eigen::Vector3d r1(1, 2, 3), f1(10, -4, 2), r2(-2, 0.5, 1), f2(-3, 7, 9);
  const Eigen::Vector3d p(0.3, -0.2, 1.0), q(-1.0, 4.0, 2.0);
  const Eigen::Vector3d F = f1 + f2;
  const Eigen::Vector3d M_p = (r1 - p).cross(f1) + (r2 - p).cross(f2);
  const Eigen::Vector3d M_q = (r1 - q).cross(f1) + (r2 - q).cross(f2);
  CHECK(RelErr(common::ShiftMoment(M_p, F, p, q), M_q) < 1e-14);

  const auto ref = common::MakeHmbEarthFixedReference(kRadius, kOmega, kRho);
  const auto grid = common::MakeHmbGridFrameZUp({5, 6, 7});
  const Eigen::Matrix3d R_EB = hfm::CalcRotationEB(0.1, -0.2, 2.5);
  const Eigen::Vector3d p_EB_E(100, 200, -50);
  // Body quantities -> grid, non-dimensional; shift there; back to SI body.
  const Eigen::Vector3d F_nd = ref.NondimForce(grid.VectorBToG(R_EB, F));
  const Eigen::Vector3d M_p_nd = ref.NondimMoment(grid.VectorBToG(R_EB, M_p));
  const Eigen::Vector3d p_nd = ref.NondimLength(grid.PointBToG(p_EB_E, R_EB, p));
  const Eigen::Vector3d q_nd = ref.NondimLength(grid.PointBToG(p_EB_E, R_EB, q));
  const Eigen::Vector3d M_q_back =
      grid.VectorGToB(R_EB, ref.SiMoment(common::ShiftMoment(M_p_nd, F_nd, p_nd, q_nd)));
  CHECK(RelErr(M_q_back, M_q) < 1e-13);  // a few roundings of positions ~200 m
}

TEST_CASE("invalid reference values and grid poses are refused with a reason", "[hmb_nondim]") {
  CHECK_THROWS_WITH(common::MakeHmbEarthFixedReference(-1.0, kOmega, kRho),
                    Catch::Contains("rotor_radius") && Catch::Contains("expected a finite value > 0"));
  CHECK_THROWS_WITH(common::MakeHmbWindTunnelReference(kRadius, kOmega, kChord, 0.0, kRho),
                    Catch::Contains("velocity"));
  common::HmbReference bad = common::MakeHmbEarthFixedReference(kRadius, kOmega, kRho);
  bad.velocity *= 2;
  CHECK_THROWS_WITH(bad.Validate(), Catch::Contains("velocity == tip_speed"));
  common::HmbGridFrame g;
  g.R_EG(0, 0) = 2.0;
  CHECK_THROWS_WITH(g.Validate(), Catch::Contains("not a proper rotation"));
}
