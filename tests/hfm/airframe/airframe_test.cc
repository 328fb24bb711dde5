// Fuselage and lifting-surface point loads.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "hfm/airframe/fuselage.h"
#include "hfm/airframe/lifting_surface.h"
#include "common/units.h"

namespace hfm::airframe {
namespace {

LiftingSurfaceConfig Tailplane() {
  LiftingSurfaceConfig c;
  c.name = "tailplane";
  c.p_Bcm_B = {-10.0, 0.0, -1.0};
  c.area = 2.0;
  c.lift_curve_slope = 3.5;
  c.zero_lift_drag = 0.01;
  c.aspect_ratio = 4.0;
  return c;
}

}  // namespace

TEST_CASE("lifting surface: thin-aerofoil slope at small alpha, flat plate at 90 deg", "[airframe]") {
  const LiftingSurface s(Tailplane());
  double C_L, C_D;
  s.CalcCoefficients(common::DegToRad(2.0), &C_L, &C_D);
  CHECK(C_L == Approx(3.5 * common::DegToRad(2.0)).epsilon(2e-3));
  CHECK(C_D == Approx(0.01 + C_L * C_L / (common::kPi * 4.0 * 0.8) + 2 * std::pow(std::sin(common::DegToRad(2.0)), 2)));
  s.CalcCoefficients(common::kPi / 2, &C_L, &C_D);
  CHECK(std::abs(C_L) < 1e-12);
  CHECK(C_D == Approx(2.01));
  // Symmetric section: C_L(-alpha) = -C_L(alpha).
  double C_L_neg;
  s.CalcCoefficients(common::DegToRad(-7.0), &C_L_neg, &C_D);
  s.CalcCoefficients(common::DegToRad(7.0), &C_L, &C_D);
  CHECK(C_L_neg == Approx(-C_L));
}

TEST_CASE("lifting surface loads: lift perpendicular to the flow, drag along it", "[airframe]") {
  const LiftingSurface s(Tailplane());
  const double rho = 1.225, V = 40.0, alpha = common::DegToRad(4.0);
  // Air coming from ahead and below (the surface sinks through the air): positive alpha.
  const Eigen::Vector3d v_air_rel_B(-V * std::cos(alpha), 0.0, -V * std::sin(alpha));
  const AirframeLoad l = s.CalcLoads(v_air_rel_B, rho);
  double C_L, C_D;
  s.CalcCoefficients(alpha, &C_L, &C_D);
  const double q = 0.5 * rho * V * V;
  const Eigen::Vector3d flow_dir = v_air_rel_B.normalized();
  CHECK(l.F_B.dot(flow_dir) == Approx(q * 2.0 * C_D));                  // drag along the flow
  CHECK((l.F_B - l.F_B.dot(flow_dir) * flow_dir).norm() == Approx(q * 2.0 * C_L));
  CHECK(l.F_B.z() < 0.0);                                               // lift is upwards
  CHECK(l.M_Bcm_B.isApprox(Tailplane().p_Bcm_B.cross(l.F_B)));
  CHECK(s.CalcLoads(Eigen::Vector3d::Zero(), rho).F_B.norm() == 0.0);   // no flow, no load
}

TEST_CASE("fuselage: drag opposes the motion, q S_x in axial flow, Munk moment destabilising",
          "[airframe]") {
  FuselageConfig c;
  c.drag_area_x = 2.8;
  c.drag_area_y = 30.0;
  c.drag_area_z = 34.0;
  c.munk_volume_pitch = 16.0;
  c.munk_volume_yaw = 20.0;
  const Fuselage f(c);
  const double rho = 1.225, V = 50.0;
  const AirframeLoad axial = f.CalcLoads({-V, 0, 0}, rho);
  CHECK(axial.F_B.x() == Approx(-0.5 * rho * V * V * 2.8));
  CHECK(axial.M_Bcm_B.norm() < 1e-9);
  // Nose up (flow from below): the Munk moment pitches further nose up.
  const double a = common::DegToRad(5.0);
  const AirframeLoad pitched = f.CalcLoads({-V * std::cos(a), 0, -V * std::sin(a)}, rho);
  CHECK(pitched.M_Bcm_B.y() == Approx(0.5 * rho * V * V * 16.0 * std::sin(2 * a)));
  CHECK(f.CalcLoads({0, 0, 0}, rho).F_B.norm() == 0.0);
}

TEST_CASE("bad airframe definitions are refused with the field and the expected range",
          "[airframe]") {
  LiftingSurfaceConfig c = Tailplane();
  c.area = 0.0;
  CHECK_THROWS_WITH(LiftingSurface(c), Catch::Contains("surface 'tailplane': area = 0") &&
                                           Catch::Contains("> 0 m^2"));
  c = Tailplane();
  c.normal_B = {1.0, 0.0, 0.0};
  CHECK_THROWS_WITH(LiftingSurface(c), Catch::Contains("not parallel"));
  FuselageConfig f;
  f.drag_area_y = -1.0;
  CHECK_THROWS_WITH(Fuselage(f), Catch::Contains("drag_area_y = -1") && Catch::Contains(">= 0"));
}

}  // namespace hfm::airframe
