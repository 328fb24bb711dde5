// Blade-element rotor against closed-form rotor theory.
#include "hfm/rotor/blade_element_rotor.h"

#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Geometry>

#include "common/units.h"

namespace hfm::rotor {
namespace {

constexpr double kLiftSlope = 5.73;  // [1/rad]
constexpr double kRho = 1.225;

// cl = a alpha for |alpha| <= 0.5 rad, cd = 0: the linear aerodynamics of the closed forms.
std::shared_ptr<const aero::AerofoilTable> LinearLiftTable(double cd0 = 0.0) {
  const std::vector<double> alpha = {-common::kPi, -0.5, 0.5, common::kPi};
  const std::vector<double> mach = {0.0, 1.0};
  std::vector<double> cl, cd;
  for (double a : alpha) {
    const double c = std::abs(a) <= 0.5 ? kLiftSlope * a : 0.0;
    cl.insert(cl.end(), {c, c});
    cd.insert(cd.end(), {cd0, cd0});
  }
  return std::make_shared<const aero::AerofoilTable>(
      "linear", aero::SecondAxis::kMach, aero::CoefficientGrid(alpha, mach, cl),
      aero::CoefficientGrid(alpha, mach, cd), aero::CoefficientGrid());
}

// A rotor whose hub frame H has z_H up (thrust) and x_H aft, in a body with z down.
RotorConfig TestRotor(double lock_number) {
  RotorConfig c;
  c.name = "test";
  c.num_blades = 4;
  c.num_elements = 20;
  c.radius = 6.0;
  c.root_cutout = 0.0;
  c.chord = 0.35;
  c.twist = common::DegToRad(-8.0);
  c.hinge_offset = 0.0;
  c.rotor_speed = 30.0;
  c.tip_loss_factor = 1.0;
  c.R_BH = RotorConfig::CalcHubOrientation({0, 0, -1}, {-1, 0, 0});
  // gamma = rho a c R^4 / I_beta, I_beta = m R^2 / 3 (uniform blade, central hinge).
  c.blade_mass = 3.0 * kRho * kLiftSlope * c.chord * c.radius * c.radius / lock_number;
  return c;
}

RotorInput Air(const Eigen::Vector3d& v_EB_B, RotorControls controls) {
  RotorInput in;
  in.v_EB_B = v_EB_B;
  in.density = kRho;
  in.speed_of_sound = 1e9;  // Mach 0: the linear table does not depend on it
  in.dynamic_viscosity = 1.8e-5;
  in.controls = controls;
  return in;
}

double ThrustCoefficient(const BladeElementRotor& r, double thrust) {
  return thrust / (kRho * r.disk_area() * r.tip_speed() * r.tip_speed());
}

// Integrates the flap states (inflow states frozen) to a periodic solution and returns the
// Fourier coefficients (beta_0, beta_1c, beta_1s) of blade 1 over the last revolution.
Eigen::Vector3d PeriodicFlapping(const BladeElementRotor& r, const RotorInput& in,
                                 Eigen::VectorXd x) {
  const int steps_per_rev = 720;
  const double dt = 2 * common::kPi / steps_per_rev / r.config().rotor_speed;
  Eigen::VectorXd k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size());
  const auto f = [&](const Eigen::VectorXd& xs, Eigen::VectorXd* d) {
    r.CalcStateDerivativesFixedHub(in, xs.data(), d->data());
    d->segment<3>(r.inflow_index()).setZero();  // prescribed (uniform) inflow
  };
  Eigen::Vector3d harmonics = Eigen::Vector3d::Zero();
  const int revs = 30;
  for (int n = 0; n < revs * steps_per_rev; ++n) {
    if (n >= (revs - 1) * steps_per_rev) {
      const double psi = x[0], beta = x[r.beta_index(0)];
      harmonics += Eigen::Vector3d(beta, 2 * beta * std::cos(psi), 2 * beta * std::sin(psi));
    }
    f(x, &k1);
    f(x + 0.5 * dt * k1, &k2);
    f(x + 0.5 * dt * k2, &k3);
    f(x + dt * k3, &k4);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return harmonics / steps_per_rev;
}

}  // namespace

TEST_CASE("hover element sum reproduces the blade-element-momentum closed form", "[rotor]") {
  const BladeElementRotor rotor(TestRotor(8.0), LinearLiftTable());
  const double lambda = 0.02, theta_0 = common::DegToRad(12.0), theta_tw = rotor.config().twist;
  Eigen::VectorXd x = rotor.MakeInitialState(lambda);  // uniform inflow, unflapped blades
  RotorResult out;
  rotor.CalcLoads(Air(Eigen::Vector3d::Zero(), {theta_0, 0, 0}), x.data(), &out);
  const double sigma = rotor.solidity();
  const double C_T_closed = sigma * kLiftSlope / 2 * (theta_0 / 3 + theta_tw / 4 - lambda / 2);
  const double C_T = ThrustCoefficient(rotor, out.thrust);
  INFO("C_T element sum " << C_T << ", closed form " << C_T_closed);
  // The closed form uses small inflow angles; the element sum uses atan2 and U^2 = U_T^2 + U_P^2.
  CHECK(std::abs(C_T / C_T_closed - 1.0) < 0.005);
  // Axisymmetric hover: no in-plane force, no hub moment other than torque.
  CHECK(out.F_aero_H.head<2>().norm() < 1e-9 * out.thrust);
  CHECK(out.M_aero_hub_H.head<2>().norm() < 1e-9 * out.thrust * rotor.config().radius);
}

TEST_CASE("hover: Peters-He inflow settles at lambda_0 = sqrt(C_T / 2) with the element loads",
          "[rotor][inflow]") {
  const BladeElementRotor rotor(TestRotor(8.0), LinearLiftTable(0.01));
  const RotorInput in = Air(Eigen::Vector3d::Zero(), {common::DegToRad(10.0), 0, 0});
  Eigen::VectorXd x = rotor.MakeInitialState(0.05);
  const double dt = common::DegToRad(2.0) / rotor.config().rotor_speed;
  Eigen::VectorXd d(x.size());
  RotorResult out;
  for (int n = 0; n < 180 * 40; ++n) {  // 40 revolutions, explicit Euler is enough here
    rotor.CalcStateDerivativesFixedHub(in, x.data(), d.data(), &out);
    x += dt * d;
  }
  const double C_T = out.inflow_input.C_T;
  CHECK(C_T > 0.001);  // a loaded rotor
  CHECK(x[rotor.inflow_index()] == Approx(std::sqrt(C_T / 2)).epsilon(1e-3));
}

TEST_CASE("flapping in forward flight matches the classical closed form (central hinge)",
          "[rotor]") {
  const double gamma = 8.0;
  RotorConfig cfg = TestRotor(gamma);
  cfg.twist = common::DegToRad(-6.0);
  const BladeElementRotor rotor(cfg, LinearLiftTable());
  const double mu = 0.1, lambda = 0.03, theta_0 = common::DegToRad(10.0), theta_tw = cfg.twist;
  const double theta_1s = common::DegToRad(0.5), theta_1c = common::DegToRad(0.5);
  // Forward flight along x_B; H has x_H aft, so the in-plane wind blows along +x_H.
  const RotorInput in =
      Air(Eigen::Vector3d(mu * rotor.tip_speed(), 0, 0), {theta_0, theta_1c, theta_1s});
  const Eigen::Vector3d b = PeriodicFlapping(rotor, in, rotor.MakeInitialState(lambda));
  // Harmonic balance of I beta'' + I beta = (gamma/2) int r (U_T^2 theta - U_P U_T) dr with
  // U_T = r + mu sin psi, U_P = lambda + r beta' + mu beta cos psi (Johnson, Helicopter
  // Theory, Ch. 5; Padfield, Ch. 3), first harmonics only.
  const double mu2 = mu * mu;
  const double beta_0 = gamma / 8 *
                        (theta_0 * (1 + mu2) + 4.0 / 3 * mu * theta_1s +
                         theta_tw * (4.0 / 5 + 2.0 / 3 * mu2) - 4.0 / 3 * lambda);
  const double beta_1c =
      -(8.0 / 3 * mu * theta_0 + 2 * mu * theta_tw - 2 * mu * lambda + theta_1s * (1 + 1.5 * mu2)) /
      (1 - 0.5 * mu2);
  const double beta_1s = theta_1c - 4.0 / 3 * mu * beta_0 / (1 + 0.5 * mu2);
  INFO("beta_0 " << common::RadToDeg(b[0]) << " vs " << common::RadToDeg(beta_0) << " deg; beta_1c "
                 << common::RadToDeg(b[1]) << " vs " << common::RadToDeg(beta_1c) << "; beta_1s "
                 << common::RadToDeg(b[2]) << " vs " << common::RadToDeg(beta_1s));
  // Tolerances: the closed form drops the second and higher harmonics (O(mu^2)) and uses
  // small angles; 20 elements.
  CHECK(b[0] == Approx(beta_0).epsilon(0.01));
  CHECK(b[1] == Approx(beta_1c).epsilon(0.03));
  CHECK(std::abs(b[2] - beta_1s) < common::DegToRad(0.03));
  // Sign conventions pinned: in forward flight the disk flaps back (beta_1c < 0: blade low
  // over the tail at psi = 0) and tilts towards the advancing side less than theta_1c.
  CHECK(b[1] < 0.0);
  CHECK(b[0] > common::DegToRad(2.0));
}

TEST_CASE("only multiples of N per rev reach the hub in steady forward flight", "[rotor]") {
  RotorConfig cfg = TestRotor(8.0);
  cfg.num_blades = 5;
  cfg.hinge_offset = 0.3;
  cfg.root_cutout = 0.1;
  const BladeElementRotor rotor(cfg, LinearLiftTable(0.01));
  const RotorInput in = Air(Eigen::Vector3d(0.2 * rotor.tip_speed(), 0, 0), {common::DegToRad(9.0), 0, 0});
  Eigen::VectorXd x = rotor.MakeInitialState(0.03);
  const int steps_per_rev = 360;
  const double dt = 2 * common::kPi / steps_per_rev / cfg.rotor_speed;
  Eigen::VectorXd k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size());
  const auto f = [&](const Eigen::VectorXd& xs, Eigen::VectorXd* d) {
    rotor.CalcStateDerivativesFixedHub(in, xs.data(), d->data());
    d->segment<3>(rotor.inflow_index()).setZero();
  };
  for (int n = 0; n < 40 * steps_per_rev; ++n) {
    f(x, &k1);
    f(x + 0.5 * dt * k1, &k2);
    f(x + 0.5 * dt * k2, &k3);
    f(x + dt * k3, &k4);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  // Fourier analysis of the vertical hub force over one revolution.
  std::vector<double> cos_sum(11, 0.0), sin_sum(11, 0.0);
  RotorResult out;
  for (int n = 0; n < steps_per_rev; ++n) {
    rotor.CalcLoads(in, x.data(), &out);
    const double psi = x[0];
    for (int h = 1; h <= 10; ++h) {
      cos_sum[h] += out.F_aero_H.z() * std::cos(h * psi) * 2 / steps_per_rev;
      sin_sum[h] += out.F_aero_H.z() * std::sin(h * psi) * 2 / steps_per_rev;
    }
    f(x, &k1);
    f(x + 0.5 * dt * k1, &k2);
    f(x + 0.5 * dt * k2, &k3);
    f(x + dt * k3, &k4);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const auto amplitude = [&](int h) { return std::hypot(cos_sum[h], sin_sum[h]); };
  INFO("5/rev " << amplitude(5) << " N, 10/rev " << amplitude(10) << " N, 1/rev "
                << amplitude(1) << " N, thrust " << out.thrust << " N");
  CHECK(amplitude(5) > 1e-3 * out.thrust);  // blade passage is present
  for (int h : {1, 2, 3, 4, 6, 7, 8, 9})       // and nothing else (identical blades)
    CHECK(amplitude(h) < 1e-6 * amplitude(5));
}

TEST_CASE("the rotor's relative-inertial moment is the gyroscopic moment -w x (I_R Omega)",
          "[rotor]") {
  RotorConfig cfg = TestRotor(8.0);
  cfg.num_blades = 5;
  const BladeElementRotor rotor(cfg, LinearLiftTable());
  RotorInput in = Air(Eigen::Vector3d::Zero(), {0, 0, 0});
  in.w_EB_B = Eigen::Vector3d(0.3, -0.2, 0.1);
  const Eigen::VectorXd x = rotor.MakeInitialState(0.0);  // unflapped blades
  RotorResult out;
  rotor.CalcLoads(in, x.data(), &out);
  // Rotor angular momentum relative to the body: N I_beta Omega about the spin axis.
  const Eigen::Vector3d spin_axis_B = cfg.R_BH.col(2) * cfg.spin_sign;
  const Eigen::Vector3d h_B = cfg.num_blades * rotor.flap_inertia() * cfg.rotor_speed * spin_axis_B;
  // Only the in-plane body rates tilt the rotor's angular momentum; w x h is exactly that.
  const Eigen::Vector3d expected = -in.w_EB_B.cross(h_B);
  CHECK((out.M_inertial_Bcm_B - expected).norm() < 1e-9 * expected.norm());
  CHECK(out.F_inertial_B.norm() < 1e-9 * cfg.blade_mass * cfg.radius * cfg.rotor_speed);
}

TEST_CASE("a bad rotor configuration names the field and the valid range", "[rotor]") {
  RotorConfig cfg = TestRotor(8.0);
  cfg.num_blades = 0;
  CHECK_THROWS_WITH(BladeElementRotor(cfg, LinearLiftTable()),
                    Catch::Contains("num_blades = 0") && Catch::Contains("[1, 12]"));
  cfg = TestRotor(8.0);
  cfg.hinge_offset = 0.5;
  cfg.root_cutout = 0.05;
  CHECK_THROWS_WITH(BladeElementRotor(cfg, LinearLiftTable()),
                    Catch::Contains("root_cutout") && Catch::Contains("outboard of the hinge"));
  CHECK_THROWS_WITH(RotorConfig::CalcHubOrientation({0, 0, -1}, {0, 0, 2}),
                    Catch::Contains("parallel"));
}

}  // namespace hfm::rotor
