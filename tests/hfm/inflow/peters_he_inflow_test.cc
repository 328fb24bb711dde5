#include "hfm/inflow/peters_he_inflow.h"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/units.h"

using common::kPi;
using hfm::inflow::ApparentMass;
using hfm::inflow::PetersHeConfig;
using hfm::inflow::PetersHeInflow;
using hfm::inflow::PetersHeInput;
using Catch::Matchers::Contains;

namespace {

// Classical 4th-order Runge-Kutta in psi with fixed step; returns x(psi_end).
Eigen::Vector3d Integrate(const PetersHeInflow& model, const PetersHeInput& in, Eigen::Vector3d x,
                          double psi_end, double dpsi) {
  const int n = static_cast<int>(std::lround(psi_end / dpsi));
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d k1 = model.CalcStateDerivatives(in, x);
    const Eigen::Vector3d k2 = model.CalcStateDerivatives(in, x + 0.5 * dpsi * k1);
    const Eigen::Vector3d k3 = model.CalcStateDerivatives(in, x + 0.5 * dpsi * k2);
    const Eigen::Vector3d k4 = model.CalcStateDerivatives(in, x + dpsi * k3);
    x += dpsi / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

// Central-difference Jacobian of dx/dpsi with respect to x.
Eigen::Matrix3d Jacobian(const PetersHeInflow& model, const PetersHeInput& in,
                         const Eigen::Vector3d& x) {
  Eigen::Matrix3d J;
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-7;
    Eigen::Vector3d xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (model.CalcStateDerivatives(in, xp) - model.CalcStateDerivatives(in, xm)) / (2 * h);
  }
  return J;
}

// Glauert's forward-flight momentum theory by plain fixed-point iteration (independent path):
// lambda_0 = C_T / (2 sqrt(mu^2 + (lambda_free + lambda_0)^2)).
double GlauertInflow(double C_T, double mu, double lambda_free) {
  double l0 = std::sqrt(C_T / 2.0);
  for (int k = 0; k < 10000; ++k) {
    const double next =
        C_T / (2.0 * std::sqrt(mu * mu + (lambda_free + l0) * (lambda_free + l0)));
    l0 = 0.5 * (l0 + next);  // damped: converges for all mu
  }
  return l0;
}

}  // namespace

TEST_CASE("Peters-He hover steady state is momentum theory, by ODE and by CalcSteadyState",
          "[inflow]") {
  for (ApparentMass form : {ApparentMass::kPetersHe, ApparentMass::kPittPeters}) {
    const PetersHeInflow model(PetersHeConfig{form});
    for (double C_T : {0.004, 0.008, 0.012}) {
      INFO("C_T = " << C_T);
      const PetersHeInput in{0.0, 0.0, C_T, 0.0, 0.0};
      const double expected = std::sqrt(C_T / 2.0);
      const Eigen::Vector3d steady = model.CalcSteadyState(in);
      CHECK(steady[0] == Approx(expected).epsilon(1e-13));
      CHECK(steady[1] == 0.0);
      CHECK(steady[2] == 0.0);
      // From zero inflow (V_T = 0 at the start: the mass-flow floor keeps it finite).
      const Eigen::Vector3d x = Integrate(model, in, Eigen::Vector3d::Zero(), 300.0, 0.02);
      CHECK(x[0] == Approx(expected).epsilon(1e-10));
      CHECK(std::abs(x[1]) < 1e-15);
      CHECK(std::abs(x[2]) < 1e-15);
    }
  }
}

TEST_CASE("Peters-He hover transient from rest is lambda_bar tanh(2 lambda_bar psi / m0)",
          "[inflow]") {
  // With mu = lambda_free = 0 the lambda_0 equation is m0 dl/dpsi = C_T - 2 l^2, whose exact
  // solution from l(0) = 0 is l = l_bar tanh(2 l_bar psi / m0), l_bar = sqrt(C_T / 2).
  const double C_T = 0.008;
  const double l_bar = std::sqrt(C_T / 2.0);
  const PetersHeInput in{0.0, 0.0, C_T, 0.0, 0.0};
  Eigen::Vector3d at_5[2];
  int k = 0;
  for (ApparentMass form : {ApparentMass::kPetersHe, ApparentMass::kPittPeters}) {
    const PetersHeInflow model(PetersHeConfig{form});
    const double m0 = form == ApparentMass::kPetersHe ? 128.0 / (75.0 * common::kPi) : 8.0 / (3.0 * common::kPi);
    CHECK(model.apparent_mass_0() == Approx(m0).epsilon(1e-15));
    for (double psi : {1.0, 2.0, 5.0, 10.0}) {
      INFO("psi = " << psi);
      const Eigen::Vector3d x = Integrate(model, in, Eigen::Vector3d::Zero(), psi, 0.005);
      CHECK(x[0] == Approx(l_bar * std::tanh(2.0 * l_bar * psi / m0)).epsilon(1e-9));
    }
    at_5[k++] = Integrate(model, in, Eigen::Vector3d::Zero(), 5.0, 0.005);
  }
  // The larger Pitt-Peters apparent mass (8/(3 pi) > 128/(75 pi)) makes the build-up slower.
  CHECK(at_5[1][0] < 0.9 * at_5[0][0]);
}

TEST_CASE("Peters-He hover time constants equal the linearised closed form", "[inflow]") {
  // Climb (lambda_free > 0): lambda_0 = -lambda_f/2 + sqrt(lambda_f^2/4 + C_T/2) (momentum
  // theory); linearising m0 dl/dpsi = C_T - 2 l (lambda_f + l) gives the eigenvalue
  // -2 (lambda_f + 2 l) / m0 = -2 V / m0, and the harmonic rows -V / (2 m_1) (L_22 = L_33 = 2).
  const double C_T = 0.007, lambda_f = 0.03;
  const double l0 = -lambda_f / 2.0 + std::sqrt(lambda_f * lambda_f / 4.0 + C_T / 2.0);
  const double V = lambda_f + 2.0 * l0;
  for (ApparentMass form : {ApparentMass::kPetersHe, ApparentMass::kPittPeters}) {
    const PetersHeInflow model(PetersHeConfig{form});
    const PetersHeInput in{0.0, lambda_f, C_T, 0.0, 0.0};
    const Eigen::Vector3d x = model.CalcSteadyState(in);
    REQUIRE(x[0] == Approx(l0).epsilon(1e-13));
    CHECK(model.CalcMassFlow(in, x[0]).V == Approx(V).epsilon(1e-13));
    const Eigen::Matrix3d J = Jacobian(model, in, x);
    const double m1 = PetersHeInflow::kApparentMassHarmonic;
    CHECK(J(0, 0) == Approx(-2.0 * V / model.apparent_mass_0()).epsilon(1e-6));
    CHECK(J(1, 1) == Approx(-V / (2.0 * m1)).epsilon(1e-6));
    CHECK(J(2, 2) == Approx(-V / (2.0 * m1)).epsilon(1e-6));
    CHECK(std::abs(J(0, 2)) < 1e-9);  // no skew coupling in axial flow
  }
}

TEST_CASE("Peters-He hover harmonic response to moments: lambda_1 = C_1 / lambda_0", "[inflow]") {
  // Hover: V = 2 lambda_0 and L_22 = L_33 = 2, so lambda_1s = 2 C_1s / V = C_1s / lambda_0
  // (the local momentum-theory result for a linear loading perturbation).
  const PetersHeInflow model;
  const PetersHeInput in{0.0, 0.0, 0.006, 2.0e-4, -1.5e-4};
  const double l0 = std::sqrt(in.C_T / 2.0);
  const Eigen::Vector3d steady = model.CalcSteadyState(in);
  CHECK(steady[0] == Approx(l0).epsilon(1e-13));
  CHECK(steady[1] == Approx(in.C_1s / l0).epsilon(1e-13));
  CHECK(steady[2] == Approx(in.C_1c / l0).epsilon(1e-13));
  const Eigen::Vector3d x = Integrate(model, in, Eigen::Vector3d::Zero(), 300.0, 0.02);
  CHECK((x - steady).norm() < 1e-10);
}

TEST_CASE("Peters-He forward flight steady lambda_0 is Glauert's and lambda_1c/lambda_0 is "
          "(15 pi/32) tan(chi/2) > 0",
          "[inflow]") {
  const PetersHeInflow model;
  for (double mu : {0.05, 0.15, 0.3}) {
    for (double lambda_f : {-0.02, 0.0, 0.02}) {
      INFO("mu = " << mu << ", lambda_free = " << lambda_f);
      const PetersHeInput in{mu, lambda_f, 0.007, 0.0, 0.0};
      const double glauert = GlauertInflow(in.C_T, mu, lambda_f);
      const Eigen::Vector3d steady = model.CalcSteadyState(in);
      CHECK(steady[0] == Approx(glauert).epsilon(1e-12));
      CHECK(steady[1] == 0.0);
      // Wake skew; at mu = 0.3 with lambda_free = -0.02 the total inflow is slightly negative
      // (autorotation-like) and chi is clamped to the default max_wake_skew = pi/2.
      const double chi = std::min(std::atan2(mu, lambda_f + glauert), common::kPi / 2.0);
      CHECK(steady[2] / steady[0] == Approx(15.0 * common::kPi / 32.0 * std::tan(chi / 2.0)).epsilon(1e-12));
      CHECK(steady[2] > 0.0);
      // More inflow at the downwind (rear) tip than at the upwind (front) tip.
      CHECK(PetersHeInflow::CalcInducedInflowRatio(steady, 1.0, 0.0) >
            PetersHeInflow::CalcInducedInflowRatio(steady, 1.0, common::kPi));
      // Second path: time integration from hover inflow.
      const Eigen::Vector3d x0(std::sqrt(in.C_T / 2.0), 0.0, 0.0);
      const Eigen::Vector3d x = Integrate(model, in, x0, 400.0, 0.02);
      CHECK((x - steady).norm() < 1e-10);
    }
  }
}

TEST_CASE("Peters-He wake-skew coupling: a rear-loaded disk has less mean inflow", "[inflow]") {
  // x = L [V]^-1 C with L_13 = -15 pi X/64: C_1c > 0 (load shifted downwind) lowers lambda_0.
  const PetersHeInflow model;
  const PetersHeInput in{0.2, -0.01, 0.007, 1.0e-4, 4.0e-4};
  const Eigen::Vector3d steady = model.CalcSteadyState(in);
  const auto f = model.CalcMassFlow(in, steady[0]);
  const double X = std::tan(f.chi / 2.0);
  const double a = 15.0 * common::kPi / 64.0 * X;
  CHECK(steady[0] == Approx(in.C_T / (2.0 * f.V_T) - a * in.C_1c / f.V).epsilon(1e-12));
  CHECK(steady[1] == Approx(2.0 * (1.0 + X * X) * in.C_1s / f.V).epsilon(1e-12));
  CHECK(steady[2] ==
        Approx(a * in.C_T / f.V_T + 2.0 * (1.0 - X * X) * in.C_1c / f.V).epsilon(1e-12));
  const PetersHeInput no_moment{in.mu, in.lambda_free, in.C_T, 0.0, 0.0};
  CHECK(steady[0] < model.CalcSteadyState(no_moment)[0]);
  // The ODE settles on the same state.
  const Eigen::Vector3d x = Integrate(model, in, Eigen::Vector3d::Zero(), 400.0, 0.02);
  CHECK((x - steady).norm() < 1e-10);
}

TEST_CASE("Peters-He apparent mass changes transients but not the steady state", "[inflow]") {
  const PetersHeInflow peters_he(PetersHeConfig{ApparentMass::kPetersHe});
  const PetersHeInflow pitt_peters(PetersHeConfig{ApparentMass::kPittPeters});
  const PetersHeInput in{0.12, 0.01, 0.0065, -5e-5, 2e-4};
  const Eigen::Vector3d a = peters_he.CalcSteadyState(in);
  const Eigen::Vector3d b = pitt_peters.CalcSteadyState(in);
  CHECK((a - b).norm() == 0.0);
  const Eigen::Vector3d x_a = Integrate(peters_he, in, Eigen::Vector3d::Zero(), 400.0, 0.02);
  const Eigen::Vector3d x_b = Integrate(pitt_peters, in, Eigen::Vector3d::Zero(), 400.0, 0.02);
  CHECK((x_a - a).norm() < 1e-10);
  CHECK((x_b - a).norm() < 1e-10);
  // Transient: after 3 rad the lambda_0 states differ by more than 5 %.
  const Eigen::Vector3d t_a = Integrate(peters_he, in, Eigen::Vector3d::Zero(), 3.0, 0.01);
  const Eigen::Vector3d t_b = Integrate(pitt_peters, in, Eigen::Vector3d::Zero(), 3.0, 0.01);
  CHECK(t_a[0] > 1.05 * t_b[0]);
  // The harmonic apparent mass is the same: dx/dpsi of the harmonic rows coincide.
  const Eigen::Vector3d x(0.03, 0.002, -0.001);
  const Eigen::Vector3d d_a = peters_he.CalcStateDerivatives(in, x);
  const Eigen::Vector3d d_b = pitt_peters.CalcStateDerivatives(in, x);
  CHECK(d_a[1] == d_b[1]);
  CHECK(d_a[2] == d_b[2]);
  CHECK(d_a[0] * peters_he.apparent_mass_0() ==
        Approx(d_b[0] * pitt_peters.apparent_mass_0()).epsilon(1e-14));
}

TEST_CASE("Peters-He influence matrix matches the Peters-HaQuang chi form", "[inflow]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> dist(0.0, common::kPi / 2.0);
  for (int k = 0; k < 20; ++k) {
    const double chi = dist(rng);
    const Eigen::Matrix3d L = PetersHeInflow::CalcInfluenceMatrix(chi);
    const double s = std::sin(common::kPi / 2.0 - chi);  // sine of the disk angle of attack
    CHECK(L(0, 0) == 0.5);
    CHECK(L(1, 1) == Approx(4.0 / (1.0 + std::cos(chi))).epsilon(1e-13));
    CHECK(L(2, 2) == Approx(4.0 * std::cos(chi) / (1.0 + std::cos(chi))).margin(1e-13));
    CHECK(L(2, 0) == Approx(15.0 * common::kPi / 64.0 * std::sqrt((1.0 - s) / (1.0 + s))).epsilon(1e-12));
    CHECK(L(0, 2) == -L(2, 0));
    CHECK(L(0, 1) == 0.0);
    CHECK(L(1, 2) == 0.0);
  }
  CHECK(PetersHeInflow::CalcInfluenceMatrix(0.0).isApprox(Eigen::Vector3d(0.5, 2, 2).asDiagonal().toDenseMatrix()));
}

TEST_CASE("Peters-He derivative from zero inflow in hover is C_T / m0 (mass-flow floor)",
          "[inflow]") {
  const PetersHeInflow model;
  const PetersHeInput in{0.0, 0.0, 0.006, 1e-4, -2e-4};
  const Eigen::Vector3d d = model.CalcStateDerivatives(in, Eigen::Vector3d::Zero());
  CHECK(d[0] == Approx(in.C_T / model.apparent_mass_0()).epsilon(1e-15));
  CHECK(d[1] == Approx(in.C_1s / PetersHeInflow::kApparentMassHarmonic).epsilon(1e-15));
  CHECK(d[2] == Approx(in.C_1c / PetersHeInflow::kApparentMassHarmonic).epsilon(1e-15));
  // Zero loads and zero inflow is an equilibrium.
  CHECK(model.CalcStateDerivatives(PetersHeInput{}, Eigen::Vector3d::Zero()).norm() == 0.0);
  CHECK(model.CalcSteadyState(PetersHeInput{}).norm() == 0.0);
}

TEST_CASE("Peters-He clamps the wake skew in descent to max_wake_skew", "[inflow]") {
  const PetersHeInflow model;
  // Negative total inflow (windmill-like state): atan2 gives chi > pi/2.
  const PetersHeInput in{0.05, -0.2, 0.004, 0.0, 0.0};
  const auto f = model.CalcMassFlow(in, 0.01);
  CHECK(f.chi == common::kPi / 2.0);
  CHECK(f.V >= PetersHeInflow::kMinMassFlow);
  const Eigen::Vector3d d = model.CalcStateDerivatives(in, Eigen::Vector3d(0.01, 0.0, 0.0));
  CHECK(std::isfinite(d.norm()));
  const PetersHeInflow tight(PetersHeConfig{ApparentMass::kPetersHe, 0.3});
  CHECK(tight.CalcMassFlow(PetersHeInput{0.3, 0.0, 0.005, 0.0, 0.0}, 0.01).chi == 0.3);
}

TEST_CASE("Peters-He rejects bad configuration and negative mu", "[inflow]") {
  CHECK_THROWS_WITH(PetersHeInflow(PetersHeConfig{ApparentMass::kPetersHe, 2.0}),
                    Contains("max_wake_skew = 2 rad") && Contains("expected in [0, pi/2]"));
  const PetersHeInflow model;
  CHECK_THROWS_WITH(model.CalcStateDerivatives(PetersHeInput{-0.1, 0.0, 0.005, 0.0, 0.0},
                                               Eigen::Vector3d::Zero()),
                    Contains("mu = -0.1,") && Contains("expected >= 0"));
  CHECK_THROWS_AS(model.CalcSteadyState(PetersHeInput{-0.1, 0.0, 0.005, 0.0, 0.0}),
                  std::invalid_argument);
  CHECK_THROWS_WITH(model.CalcSteadyState(PetersHeInput{0.1, 0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0}),
                    Contains("non-finite input") && Contains("C_T = inf"));
}

TEST_CASE("Peters-He induced inflow distribution is lambda_0 + r (l_1s sin + l_1c cos)",
          "[inflow]") {
  const Eigen::Vector3d x(0.05, 0.01, 0.02);
  CHECK(PetersHeInflow::CalcInducedInflowRatio(x, 0.0, 1.0) == 0.05);
  CHECK(PetersHeInflow::CalcInducedInflowRatio(x, 1.0, 0.0) == Approx(0.07).epsilon(1e-15));
  CHECK(PetersHeInflow::CalcInducedInflowRatio(x, 0.5, common::kPi / 2.0) == Approx(0.055).epsilon(1e-15));
  CHECK(PetersHeInflow::CalcInducedInflowRatio(x, 1.0, common::kPi) == Approx(0.03).epsilon(1e-14));
}
