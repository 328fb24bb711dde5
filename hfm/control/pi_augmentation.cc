#include "hfm/control/pi_augmentation.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/units.h"

namespace hfm::control {
namespace {
bool Finite(const Eigen::Vector4d& v) {
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(v(i))) return false;
  return true;
}
}  // namespace

void PiAugmentationConfig::Validate() const {
  if (!Finite(K_P) || !Finite(K_I) || !Finite(u_min) || !Finite(u_max))
    throw std::invalid_argument("PiAugmentationConfig: gains and limits must be finite");
  for (int i = 0; i < 4; ++i) {
    if (!(u_min(i) < u_max(i)))
      throw std::invalid_argument("PiAugmentationConfig: control " + std::to_string(i) +
                                  " needs u_min < u_max, got [" + std::to_string(u_min(i)) +
                                  ", " + std::to_string(u_max(i)) + "]");
    if (error_of_control[i] < 0 || error_of_control[i] > 3)
      throw std::invalid_argument("PiAugmentationConfig: error_of_control[" + std::to_string(i) +
                                  "] must be in [0, 3], got " +
                                  std::to_string(error_of_control[i]));
    for (int j = 0; j < i; ++j)
      if (error_of_control[i] == error_of_control[j])
        throw std::invalid_argument("PiAugmentationConfig: error_of_control pairs error " +
                                    std::to_string(error_of_control[i]) +
                                    " with two controls; each error must drive one control");
  }
}

VectorLayout PiIntegratorLayout(const PiAugmentationConfig& config) {
  static const char* kControls[4] = {"theta_0", "theta_1c", "theta_1s", "theta_0T"};
  static const char* kErrors[4] = {"longitudinal position", "lateral position", "down position",
                                   "heading"};
  VectorLayout layout;
  for (int i = 0; i < 4; ++i) {
    const int e = config.error_of_control[static_cast<size_t>(i)];
    layout.Add(std::string("pi_int_") + kControls[i], e == 3 ? "rad s" : "m s",
               std::string("integral of the ") + kErrors[e] + " error, PI channel of " +
                   kControls[i]);
  }
  return layout;
}

double WrapAngle(double angle) {
  double a = std::remainder(angle, 2.0 * common::kPi);  // [-pi, pi]
  if (a <= -common::kPi) a += 2.0 * common::kPi;
  return a;
}

AutopilotCommand CalcAutopilotCommand(const PiAugmentationConfig& config,
                                      const Eigen::Vector4d& u_trim,
                                      const Eigen::Vector4d& du_lqr, const Eigen::Vector3d& p_E,
                                      double psi, const TrackingReference& reference,
                                      const Eigen::Vector4d& integrator) {
  // Eq. (26), horizontal part optionally in the reference-heading frame.
  Eigen::Vector3d e_p = p_E - reference.p_E;
  if (config.heading_frame) {
    const double c = std::cos(reference.psi), s = std::sin(reference.psi);
    const double ex = c * e_p.x() + s * e_p.y();
    const double ey = -s * e_p.x() + c * e_p.y();
    e_p.x() = ex;
    e_p.y() = ey;
  }
  const Eigen::Vector4d e_all(e_p.x(), e_p.y(), e_p.z(), WrapAngle(psi - reference.psi));
  AutopilotCommand out;
  for (int i = 0; i < 4; ++i) out.error(i) = e_all(config.error_of_control[static_cast<size_t>(i)]);
  // Eqs (24)-(25) and (27).
  out.du_lqr = du_lqr;
  out.du_pi = -config.K_P.cwiseProduct(out.error) - config.K_I.cwiseProduct(integrator);
  out.u_unlimited = u_trim + du_lqr + out.du_pi;
  for (int i = 0; i < 4; ++i) {
    const double u = out.u_unlimited(i);
    const bool high = u > config.u_max(i), low = u < config.u_min(i);
    out.at_limit[static_cast<size_t>(i)] = high || low;
    out.u(i) = high ? config.u_max(i) : low ? config.u_min(i) : u;
    // Conditional integration: the integrator moves u at the rate -K_I e.
    const double push = -config.K_I(i) * out.error(i);
    const bool winds_up = (high && push > 0) || (low && push < 0);
    out.integratorDt(i) = winds_up ? 0.0 : out.error(i);
  }
  return out;
}

}  // namespace hfm::control
