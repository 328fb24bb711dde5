#include "hfm/airframe/lifting_surface.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/units.h"

namespace hfm::airframe {

void LiftingSurfaceConfig::Validate() const {
  auto require = [this](bool ok, const char* field, double v, const char* expected) {
    if (ok) return;
    std::ostringstream os;
    os << "surface '" << name << "': " << field << " = " << v << " is invalid; expected "
       << expected;
    throw std::invalid_argument(os.str());
  };
  require(area > 0.0, "area", area, "> 0 m^2");
  require(lift_curve_slope > 0.0 && lift_curve_slope < 2.0 * common::kPi, "lift_curve_slope",
          lift_curve_slope, "in (0, 2 pi) 1/rad");
  require(zero_lift_drag >= 0.0, "zero_lift_drag", zero_lift_drag, ">= 0");
  require(aspect_ratio > 0.0, "aspect_ratio", aspect_ratio, "> 0");
  require(oswald_efficiency > 0.0 && oswald_efficiency <= 1.0, "oswald_efficiency",
          oswald_efficiency, "in (0, 1]");
  require(chord_axis_B.norm() > 1e-9, "|chord_axis|", chord_axis_B.norm(), "> 0");
  require(normal_B.norm() > 1e-9, "|normal|", normal_B.norm(), "> 0");
  const double cosine = std::abs(chord_axis_B.normalized().dot(normal_B.normalized()));
  require(cosine < 0.99, "|cos(chord_axis, normal)|", cosine, "< 0.99 (not parallel)");
}

LiftingSurface::LiftingSurface(LiftingSurfaceConfig config) : config_(std::move(config)) {
  config_.Validate();
  c_ = config_.chord_axis_B.normalized();
  n_ = (config_.normal_B - config_.normal_B.dot(c_) * c_).normalized();
}

void LiftingSurface::CalcCoefficients(double alpha, double* C_L, double* C_D) const {
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  *C_L = config_.lift_curve_slope * sa * ca;
  *C_D = config_.zero_lift_drag +
         (*C_L) * (*C_L) / (common::kPi * config_.aspect_ratio * config_.oswald_efficiency) +
         2.0 * sa * sa;
}

AirframeLoad LiftingSurface::CalcLoads(const Eigen::Vector3d& v_air_rel_B, double density) const {
  AirframeLoad out;
  const Eigen::Vector3d V = -v_air_rel_B;
  const double Vc = V.dot(c_), Vn = V.dot(n_);
  const double V2 = Vc * Vc + Vn * Vn;
  if (V2 < 1e-12) return out;
  const double Vp = std::sqrt(V2);
  const double alpha = std::atan2(-Vn, Vc) + config_.incidence;
  double C_L, C_D;
  CalcCoefficients(alpha, &C_L, &C_D);
  const double qS = 0.5 * density * V2 * config_.area;
  const Eigen::Vector3d lift_dir = (Vc * n_ - Vn * c_) / Vp;
  const Eigen::Vector3d drag_dir = -(Vc * c_ + Vn * n_) / Vp;
  out.F_B = qS * (C_L * lift_dir + C_D * drag_dir);
  out.M_Bcm_B = config_.p_Bcm_B.cross(out.F_B);
  return out;
}

}  // namespace hfm::airframe
